// Optimization studies: the journal as cache and record (a line cut by a
// kill, a damaged one), a study killed and resumed, its outputs, study-file
// errors, and the shipped studies.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>
#include "geometry/layout.hpp"
#include "geometry/scene.hpp"
#include "optimize/design_space.hpp"
#include "optimize/evaluations.hpp"
#include "optimize/journal.hpp"
#include "optimize/search.hpp"
#include "optimize/sph_evaluator.hpp"
#include "optimize/study.hpp"
#include "studies/peaks.hpp"
#include "studies/scene_record.hpp"
#include "studies/study_file.hpp"
#include "optimize_support.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace optimize;
using namespace test_support::optimize_support;
using test_support::slurp;

TEST_CASE("optimize: the journal drops a line cut by a kill and refuses a damaged one", "[optimize]") {
  test_support::TempDir dir;
  const fs::path p = dir / "journal.jsonl";
  {
    Journal j(p, false);
    EvaluationRecord a, b;
    a.key = "a";
    a.seconds = 1.5;
    b.key = "b";
    b.seconds = 0.1 + 0.2;
    j.append(a);
    j.append(b);
  }
  { std::ofstream(p, std::ios::app) << R"({"key": "c", "v": 3)"; }
  Journal j(p, false);
  CHECK(j.loaded() == 2);
  CHECK(j.dropped_partial_line());
  REQUIRE(j.find("b"));
  CHECK(j.find("b")->seconds == 0.1 + 0.2);  // bit for bit
  CHECK_FALSE(j.find("c"));
  EvaluationRecord c;
  c.key = "c";
  j.append(c);
  CHECK(journal_lines(p, false).size() == 3);
  CHECK(journal_lines(p, false)[2]["n"] == 3);
  { std::ofstream(p, std::ios::app) << "not json\n{\"key\": \"d\"}\n"; }
  CHECK_THROWS_WITH(Journal(p, false), Catch::Contains("journal.jsonl:4") && Catch::Contains("damaged"));
}

namespace {

const char* kStudy = R"(
optimization: analytic
base:
  tank: {length: 1.2, height: 0.6}
  fluid: {depth: 0.18}
  time: {end: 10, dt: 5.0e-5}
  motion: {type: roll, amplitude_deg: 8, omega: 3.357}
  output: {snapshot_every: 0.25}
resolution: {dx: 0.008, fine_dx: 0.006, rerun_best: 3}
objective: {terms: {P1: 1}}
design:
  family: vertical
  params: {height: {min: 0.3, max: 1.6, start: 0.6}, x: {min: 0.15, max: 1.05, start: 0.8}}
  fixed: {thickness: 0.024}
constraints: {material_area: case10, wall_clearance: 0.05}
compare: {study: paper.yaml, cases: [case10, case11], fine_cases: [case10]}
optimizer: {algorithm: cobyla, max_evals: 30, starts: 2, xtol: 0.001, ftol: 1.0e-6}
)";

// The analytic objective with a resolution effect: at the fine dx a ripple in
// x reorders nearby designs.
double with_ripple(const Layout& l, Fidelity f) {
  return bowl(l, f) + (f == Fidelity::fine ? 0.02 * std::sin(200.0 * dim(l, "x")) : 0.0);
}

}  // namespace

TEST_CASE("optimize: a study killed mid-way and resumed gives the same journal and optimum", "[optimize]") {
  // gp in batches of 3: the kill falls inside a batch, whose designs were
  // all proposed before any of them ran.
  for (const std::string alg : {"cobyla", "crs2", "gp"}) {
    DYNAMIC_SECTION(alg) {
      test_support::TempDir dir;
      dir.write("paper.yaml", kPaper);
      const fs::path file = dir.write("study.yaml", kStudy);
      std::vector<std::string> sets = {"optimizer.algorithm=" + alg};
      if (alg == "gp") sets.push_back("optimizer.batch=3");
      const OptimizationStudy st = load_optimization_study(file, sets);
      auto run = [&](const fs::path& out, Analytic& an) {
        StudyRunOptions o;
        o.out = out;
        o.sync = false;
        o.evaluator = &an;
        return run_study(st, o);
      };
      // Uninterrupted.
      Analytic whole;
      whole.f = with_ripple;
      const json s1 = run(dir / "whole", whole);
      REQUIRE_FALSE(s1["best"].is_null());
      // Killed at its 9th run, a partial line left as a kill mid-write would,
      // then started again.
      std::fflush(nullptr);
      const pid_t pid = ::fork();
      REQUIRE(pid >= 0);
      if (pid == 0) {
        Analytic an;
        an.f = with_ripple;
        an.kill_at = 9;
        run(dir / "killed", an);
        ::_exit(0);  // not reached
      }
      int wstatus = 0;
      ::waitpid(pid, &wstatus, 0);
      REQUIRE(WIFSIGNALED(wstatus));
      REQUIRE(WTERMSIG(wstatus) == SIGKILL);
      const auto before = journal_lines(dir / "killed" / "journal.jsonl", true);
      CHECK(before.size() >= 8);
      CHECK_FALSE(fs::exists(dir / "killed" / "summary.json"));
      { std::ofstream(dir / "killed" / "journal.jsonl", std::ios::app) << R"({"kind": "design", "fidel)"; }
      Analytic resumed;
      resumed.f = with_ripple;
      const json s2 = run(dir / "killed", resumed);
      // Nothing that had finished ran again.
      CHECK(resumed.runs == whole.runs - 8);
      CHECK(journal_lines(dir / "killed" / "journal.jsonl", true) == journal_lines(dir / "whole" / "journal.jsonl", true));
      CHECK(s2["best"] == s1["best"]);
      CHECK(s2["fine"] == s1["fine"]);
      CHECK(slurp(dir / "killed" / "best.yaml") == slurp(dir / "whole" / "best.yaml"));
      CHECK(slurp(dir / "killed" / "summary.csv") == slurp(dir / "whole" / "summary.csv"));
      CHECK(s2["evaluations"]["resumed_with"].get<int>() == static_cast<int>(before.size()));
      // A third start is all cache hits.
      Analytic again;
      again.f = with_ripple;
      const json s3 = run(dir / "killed", again);
      CHECK(again.runs == 0);
      CHECK(s3["best"] == s1["best"]);
    }
  }
}

TEST_CASE("optimize: a study's outputs: best design, comparison with the paper, fine re-runs", "[optimize]") {
  test_support::TempDir dir;
  dir.write("paper.yaml", kPaper);
  const fs::path file = dir.write("study.yaml", kStudy);
  const OptimizationStudy st = load_optimization_study(file, {"optimizer.starts=1"});
  CHECK(st.constraints.material_area == Approx(0.024 * 0.18));
  Analytic an;
  an.f = with_ripple;
  StudyRunOptions o;
  o.out = dir / "out";
  o.sync = false;
  o.evaluator = &an;
  std::vector<std::string> lines;
  o.log = [&](const std::string& l) { lines.push_back(l); };
  const json s = run_study(st, o);
  const json& b = s["best"];
  CHECK(b["params"]["height"].get<double>() == Approx(1.0).margin(2e-3));
  CHECK(b["params"]["x"].get<double>() == Approx(0.45).margin(5e-3));
  // Against the paper's designs of the same family: case 10 is (1.0 D, 0.6 m).
  REQUIRE(b["against_paper_same_family"].size() == 2);
  const json& c10 = b["against_paper_same_family"][0];
  CHECK(c10["case"] == "case10");
  CHECK(c10["case_objective"].get<double>() == Approx(0.0225 / 0.1 + 0.09 + 0.2));
  CHECK(c10["best_minus_case"].get<double>() < -0.2);
  CHECK(c10.contains("fine"));
  // Fine re-runs: three, with the ripple reordering them or not; order_holds
  // says which, from the fine objectives.
  REQUIRE(s["fine"]["reruns"].size() == 3);
  std::vector<double> fv;
  for (const auto& r : s["fine"]["reruns"]) fv.push_back(r["fine"]["objective"].get<double>());
  CHECK(s["fine"]["order_holds"].get<bool>() == (fv[0] <= fv[1] && fv[1] <= fv[2]));
  // best.yaml is a runnable scene of the best design, at the fine dx, with the base's snapshots.
  const geometry::Scene best = geometry::load_scene(dir / "out" / "best.yaml");
  REQUIRE(best.baffles.size() == 1);
  CHECK(best.baffles[0].type == "vertical");
  CHECK(best.dx == 0.006);
  CHECK(best.output.snapshot_every == 0.25);
  CHECK(best.baffles[0].plates[0].y1 == Approx(b["dims"]["height"].get<double>()));
  const std::string csv = slurp(dir / "out" / "summary.csv");
  CHECK(csv.rfind("label,kind,fidelity,family,status,objective,base/P1 ratio,", 0) == 0);
  CHECK_THAT(csv, Catch::Contains("\ncase10,compare,search,vertical,ok,"));
  CHECK_THAT(csv, Catch::Contains("\nbare,reference,fine,bare,ok,1,"));
  for (const char* f : {"journal.jsonl", "best.yaml", "summary.json", "summary.csv", "study.yaml"})
    CHECK(fs::exists(dir / "out" / f));
  // Each journal line has what the issue asks for.
  for (const auto& e : journal_lines(dir / "out" / "journal.jsonl", false))
    for (const char* k : {"params", "objective", "status", "key", "constraints", "seconds", "kind", "fidelity"})
      CHECK(e.contains(k));
  CHECK_THAT(lines.back(), Catch::Contains("fine dx 0.006: the order of the best 3"));
}

TEST_CASE("optimize: study file errors name the field and write nothing", "[optimize]") {
  test_support::TempDir dir;
  dir.write("paper.yaml", kPaper);
  const fs::path file = dir.write("study.yaml", kStudy);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"optimizer.algorithm=cobila", "optimizer.algorithm = 'cobila': unknown algorithm (cobyla, bobyqa, sbplx"},
      {"design.params.height=[1.2, 0.5]", "design.params.height = [1.2, 0.5]: min must be below max"},
      {"design.family=verticle", "design.family = 'verticle': unknown family"},
      {"design.params.heigth=[0.1, 1]", "design.params.heigth: not a parameter of family vertical (height, x, thickness)"},
      {"optimizer.max_eval=3", "unknown key 'optimizer.max_eval'"},
      {"objective.terms.P9=1", "objective.terms.P9: no probe or load of that name"},
      {"constraints.material_area=case12", "constraints.material_area = 'case12': neither a number nor a case"},
      {"resolution.fine_dx=0.01", "resolution.fine_dx = 0.01: not finer than the search dx"},
      {"resolution.dx=0.02", "no feasible design"},
      {"time.dt=0.001", "exceeds the CFL limit"},
      {"design.params.x.start=2", "design.params.x.start = 2: outside [0.15, 1.05]"},
      {"optimizer.xtol=0", "optimizer.xtol = 0: must be in (0, 1]"},
      {"optimizer.batch=4", "optimizer.batch = 4: only optimizer.algorithm = 'gp' takes it (this study's is 'cobyla')"},
      {"optimizer.initial=0", "optimizer.initial = 0: only optimizer.algorithm = 'gp' takes it"},
  };
  for (const auto& [set, words] : bad) {
    INFO(set);
    try {
      load_optimization_study(file, {set});
      FAIL("accepted");
    } catch (const StudyError& e) {
      const std::string m = e.what();
      CHECK_THAT(m, Catch::Contains(words));
      CHECK(m.find('\n') == std::string::npos);
    }
  }
  // The command: one line, a non-zero exit, no output folder.
  const fs::path out = dir / "out";
  const std::string cmd = fmt::format("{} optimize {} --out {} --set optimizer.algorithm=cobila >{} 2>{}", SLOSH_BINARY,
                                      file.string(), out.string(), (dir / "o.txt").string(), (dir / "e.txt").string());
  const int rc = std::system(cmd.c_str());
  CHECK(WIFEXITED(rc));
  CHECK(WEXITSTATUS(rc) == 1);
  const std::string err = slurp(dir / "e.txt");
  CHECK_THAT(err, Catch::StartsWith("slosh: error: ") && Catch::Contains("optimizer.algorithm = 'cobila'"));
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("optimize: the shipped studies load and every family's start point is feasible", "[optimize]") {
  for (const char* name : {"single_vertical", "layouts", "quick", "tradeoff_quick", "tradeoff_paper"}) {
    INFO(name);
    const OptimizationStudy st =
        load_optimization_study(fs::path(SLOSH_SOURCE_DIR) / "studies" / "optimize" / (std::string(name) + ".yaml"));
    for (const auto& sp : st.spaces) {
      INFO(sp.family);
      const auto cs = constraints(layout(sp, start_point(sp, 0, st.optimizer.seed, st.context, st.constraints), st.context),
                                  st.constraints, st.context);
      CHECK_FALSE(worst_violation(cs, st.constraints.tolerance));
    }
    for (const auto& c : st.compare) {
      INFO(c.name);
      CHECK_NOTHROW(st.plan.scene(c.layout.baffles, Fidelity::search, 0));
    }
  }
  const OptimizationStudy sv =
      load_optimization_study(fs::path(SLOSH_SOURCE_DIR) / "studies" / "optimize" / "single_vertical.yaml");
  CHECK(sv.constraints.material_area == Approx(0.00432));
  CHECK(sv.compare.size() == 3);
}
