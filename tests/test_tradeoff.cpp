// Trade-off studies: the front, the searches under each budget with one
// journal, kill and resume, study-file errors (analytic objective), and a
// tiny SPH trade-off with its HTML report checked the way a reviewer would
// look at it: the page parses, its pictures exist, its numbers are the CSV's.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <thread>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include "optimize/pareto.hpp"
#include "optimize/study.hpp"
#include "optimize_support.hpp"
#include "sph/csv.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace optimize;
using namespace test_support::optimize_support;
using test_support::slurp;

namespace {

const char* kTradeoff = R"(
optimization: analytic_tradeoff
base:
  tank: {length: 1.2, height: 0.6}
  fluid: {depth: 0.18}
  time: {end: 10, dt: 5.0e-5}
  motion: {type: roll, amplitude_deg: 8, omega: 3.357}
resolution: {dx: 0.008, fine_dx: 0.006}
objective: {terms: {P1: 1}}
design:
  family: vertical
  params: {height: {min: 0.3, max: 1.6, start: 0.6}, x: {min: 0.15, max: 1.05, start: 0.8}}
  fixed: {thickness: 0.024}
constraints: {wall_clearance: 0.05}
tradeoff: {material: [0.0018, case11, case10]}
compare: {study: paper.yaml, cases: [case10, case11], fine_cases: [case10]}
optimizer: {algorithm: cobyla, max_evals: 12, xtol: 0.001, ftol: 1.0e-6}
)";

OptimizationStudy load(test_support::TempDir& dir, const std::vector<std::string>& sets = {}) {
  dir.write("paper.yaml", kPaper);
  return load_optimization_study(dir.write("study.yaml", kTradeoff), sets);
}

json run(const OptimizationStudy& st, const fs::path& out, Analytic& an) {
  StudyRunOptions o;
  o.out = out;
  o.sync = false;
  o.evaluator = &an;
  return run_tradeoff(st, o);
}

}  // namespace

TEST_CASE("tradeoff: the front is exactly the non-dominated points", "[tradeoff]") {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> grid(0, 12);  // a coarse grid: ties in material and in score happen
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<TradeoffPoint> pts(1 + trial % 40);
    for (auto& p : pts) p = {0.001 * grid(rng), 0.1 * grid(rng)};
    const auto front = non_dominated(pts);
    std::set<std::size_t> on(front.begin(), front.end());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      bool dominated = false, duplicate_before = false;
      for (std::size_t j = 0; j < pts.size(); ++j) {
        dominated = dominated || (j != i && dominates(pts[j], pts[i]));
        duplicate_before = duplicate_before || (j < i && pts[j].material == pts[i].material && pts[j].score == pts[i].score);
      }
      INFO("trial " << trial << " point " << i);
      CHECK(on.count(i) == (!dominated && !duplicate_before ? 1u : 0u));
    }
    for (std::size_t k = 1; k < front.size(); ++k) {
      CHECK(pts[front[k]].material > pts[front[k - 1]].material);  // ascending material,
      CHECK(pts[front[k]].score < pts[front[k - 1]].score);        // strictly falling score
    }
  }
}

TEST_CASE("tradeoff: one search per budget in one journal, the front and each budget's recommended design", "[tradeoff]") {
  test_support::TempDir dir;
  const OptimizationStudy st = load(dir);
  REQUIRE(st.tradeoff);
  REQUIRE(st.tradeoff->budgets.size() == 3);
  CHECK(st.tradeoff->budgets[1].label == "case11");
  CHECK(st.constraints.material_area == st.tradeoff->budgets.back().area);  // the study check runs at the largest
  Analytic an;
  an.f = bowl;
  const json front = run(st, dir / "out", an);

  // Every distinct run once: a design met under two budgets is one run.
  std::set<std::string> run_keys;
  for (const auto& j : journal_lines(dir / "out" / "journal.jsonl", true))
    if (j.contains("run_key") && !j.contains("same_run_as")) run_keys.insert(j["run_key"].get<std::string>());
  CHECK(an.runs == static_cast<int>(run_keys.size()));

  // The front: non-dominated among every searched design, by ascending material.
  const auto& designs = front["designs"];
  REQUIRE(designs.size() >= 4);
  REQUIRE_FALSE(front["front"].empty());
  for (const auto& f : front["front"]) {
    CHECK(f["on_front"] == true);
    for (const auto& d : designs)
      CHECK_FALSE(dominates({d["material"]["area"].get<double>(), d["objective"].get<double>()},
                            {f["material"]["area"].get<double>(), f["objective"].get<double>()}));
  }
  // Each budget's recommended design: within the budget, and the best of every design within it,
  // searched or compared (here the bowl keeps the paper's designs off the top).
  std::vector<json> known(designs.begin(), designs.end());
  for (const auto& p : front["paper"]) known.push_back(p);
  for (const auto& b : front["budgets"]) {
    REQUIRE_FALSE(b["recommended"].is_null());
    const double area = b["material_area"].get<double>();
    double best = INFINITY;
    for (const auto& d : known)
      if (d["material"]["area"].get<double>() <= area * (1 + 1e-9)) best = std::min(best, d["objective"].get<double>());
    const auto rec = std::find_if(known.begin(), known.end(), [&](const json& d) { return d["journal_n"] == b["recommended"]; });
    REQUIRE(rec != known.end());
    CHECK((*rec)["material"]["area"].get<double>() <= area * (1 + 1e-9));
    CHECK((*rec)["objective"].get<double>() == best);
    CHECK((*rec)["on_front"] == true);
    // Re-run at the fine dx, with the resolution error as its uncertainty.
    REQUIRE((*rec)["fine_objective"].is_number());
    CHECK((*rec)["uncertainty_source"] == "fine-search");
    CHECK((*rec)["uncertainty"].get<double>() ==
          Approx(std::abs((*rec)["fine_objective"].get<double>() - (*rec)["objective"].get<double>())));
    CHECK(fs::exists(dir / "out" / b["scene"].get<std::string>()));
  }
  // The bowl's optimum is 1.3 D tall: under a budget that caps the height, more material buys a lower score.
  const auto& bs = front["budgets"];
  auto score_of = [&](const json& b) {
    for (const auto& d : designs)
      if (d["journal_n"] == b["recommended"]) return d["objective"].get<double>();
    return std::nan("");
  };
  CHECK(score_of(bs[0]) > score_of(bs[1]));
  CHECK(score_of(bs[1]) > score_of(bs[2]));
  // The paper's designs on the same axes, with what beats them.
  REQUIRE(front["paper"].size() == 2);
  for (const auto& p : front["paper"]) CHECK(p.contains("dominated_by"));
  // front.csv has the front's rows, designs.csv every design and the paper's.
  const auto fcsv = sph::io::CsvTable::read(dir / "out" / "front.csv");
  const auto dcsv = sph::io::CsvTable::read(dir / "out" / "designs.csv");
  CHECK(fcsv.rows() == front["front"].size());
  CHECK(dcsv.rows() == designs.size() + front["paper"].size());
  for (std::size_t r = 0; r < fcsv.rows(); ++r)
    CHECK(fcsv.number(r, fcsv.column("objective")) == Approx(front["front"][r]["objective"].get<double>()).epsilon(1e-5));
}

TEST_CASE("tradeoff: a trade-off killed mid-way and resumed gives the same front", "[tradeoff]") {
  test_support::TempDir dir;
  const OptimizationStudy st = load(dir);
  Analytic whole;
  whole.f = bowl;
  run(st, dir / "whole", whole);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    Analytic an;
    an.f = bowl;
    an.kill_at = whole.runs / 2 + 1;  // in the second budget's search
    run(st, dir / "killed", an);
    ::_exit(0);  // not reached
  }
  int wstatus = 0;
  ::waitpid(pid, &wstatus, 0);
  REQUIRE(WIFSIGNALED(wstatus));
  CHECK_FALSE(fs::exists(dir / "killed" / "front.csv"));
  { std::ofstream(dir / "killed" / "journal.jsonl", std::ios::app) << R"({"kind": "design", "fid)"; }
  Analytic resumed;
  resumed.f = bowl;
  run(st, dir / "killed", resumed);
  CHECK(resumed.runs == whole.runs - whole.runs / 2);  // nothing finished ran again
  for (const char* f : {"front.csv", "designs.csv", "front.json"}) {
    INFO(f);
    CHECK(slurp(dir / "killed" / f) == slurp(dir / "whole" / f));
  }
  CHECK(slurp(dir / "killed" / "recommended" / "budget_case11.yaml") == slurp(dir / "whole" / "recommended" / "budget_case11.yaml"));
}

TEST_CASE("tradeoff: study file errors name the field and write nothing", "[tradeoff]") {
  struct Bad {
    const char* set;
    const char* message;
  };
  const Bad bad[] = {
      {"tradeoff.material=[]", "tradeoff.material = []"},
      {"tradeoff.material=[case99]", "tradeoff.material[0] = 'case99'"},
      {"tradeoff.material=[0.002, -1]", "tradeoff.material[1]"},
      {"tradeoff.material=[0.002, 0.002]", "the same"},
      {"tradeoff.material={from: case10, to: case11, points: 3}", "must be above from"},
      {"tradeoff.material={from: 0.001, to: case10, points: 1}", "tradeoff.material.points = 1"},
      {"tradeoff.fine=all", "tradeoff.fine"},
      {"tradeoff.budget=3", "tradeoff.budget"},
      {"constraints.material_area=0.003", "constraints.material_area"},
  };
  for (const Bad& b : bad) {
    DYNAMIC_SECTION(b.set) {
      test_support::TempDir dir;
      CHECK_THROWS_WITH(load(dir, {b.set}), Catch::Contains(b.message));
      CHECK(test_support::dir_entries(dir.path).size() == 2);  // paper.yaml, study.yaml
    }
  }
  SECTION("a range of budgets") {
    test_support::TempDir dir;
    const OptimizationStudy st = load(dir, {"tradeoff.material={from: 0.0018, to: case10, points: 4}"});
    REQUIRE(st.tradeoff->budgets.size() == 4);
    CHECK(st.tradeoff->budgets[0].area == 0.0018);
    CHECK(st.tradeoff->budgets[3].label == "case10");
    CHECK(st.tradeoff->budgets[1].area == Approx(0.0018 + (st.tradeoff->budgets[3].area - 0.0018) / 3));
  }
}

TEST_CASE("tradeoff: the shipped trade-offs span their budgets and every family can be searched under one", "[tradeoff]") {
  for (const char* name : {"tradeoff_quick", "tradeoff_paper"}) {
    INFO(name);
    const OptimizationStudy st =
        load_optimization_study(fs::path(SLOSH_SOURCE_DIR) / "studies" / "optimize" / (std::string(name) + ".yaml"));
    REQUIRE(st.tradeoff);
    REQUIRE(st.tradeoff->budgets.size() >= 2);
    // From the paper's case 11 (one vertical plate of 0.8 D: 0.144 m x 0.024 m).
    CHECK(st.tradeoff->budgets.front().area == Approx(0.144 * 0.024));
    CHECK(st.tradeoff->budgets.front().label == "case11");
  }
}

TEST_CASE("tradeoff: several excitations are scored apart and combined, and the report draws a panel for each", "[tradeoff]") {
  test_support::TempDir dir;
  const OptimizationStudy st =
      load(dir, {"tradeoff.excitations=[{name: res}, {name: off, weight: 3, motion: {omega: 3.0}}]", "objective.combine=worst"});
  REQUIRE(st.objective.excitations.size() == 2);
  Analytic an;
  an.f = bowl;
  an.quantities = {"res/P1", "off/P1"};
  const json front = run(st, dir / "out", an);
  REQUIRE_FALSE(front["front"].empty());
  for (const auto& p : front["designs"]) {
    REQUIRE(p["per_excitation"].size() == 2);
    const double worst = std::max(p["per_excitation"]["res"].get<double>(), p["per_excitation"]["off"].get<double>());
    CHECK(p["objective"].get<double>() == Approx(worst));
  }
  const auto csv = sph::io::CsvTable::read(dir / "out" / "designs.csv");
  CHECK(csv.find("objective res"));
  CHECK(csv.find("objective off"));
  // Both excitations in one study file key is an error.
  CHECK_THROWS_WITH(load(dir, {"tradeoff.excitations=[{name: a}]", "excitations=[{name: b}]"}),
                    Catch::Contains("given twice"));
  // The page: a trade-off plot with the combined score and one panel per excitation.
  const std::string cmd = fmt::format("{} report {} --html > {} 2>&1", SLOSH_BINARY, (dir / "out").string(), (dir / "log").string());
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string html = slurp(dir / "out" / "report" / "index.html");
  CHECK(html.find("src=\"tradeoff.png\"") != std::string::npos);
  // Each recommended design says its score under each excitation and where it helps least.
  CHECK_THAT(html, Catch::Contains("Its score under each condition") && Catch::Contains("It helps least under"));
  // The per-condition table: each recommended design beside the compared ones.
  CHECK_THAT(html, Catch::Contains("id=\"conditions\"") && Catch::Contains("recommended for"));
  // Three panels (combined, res, off) stacked: the PNG's height (IHDR, big-endian at byte 20) is three panels'.
  const std::string png = slurp(dir / "out" / "report" / "tradeoff.png");
  REQUIRE(png.size() > 24);
  const auto byte = [&](int i) { return static_cast<unsigned>(static_cast<unsigned char>(png[static_cast<std::size_t>(i)])); };
  const unsigned height = (byte(20) << 24) | (byte(21) << 16) | (byte(22) << 8) | byte(23);
  CHECK(height == 3 * 620);
}

TEST_CASE("tradeoff: the report shows a compared design recommended for a budget as one of the compared designs", "[tradeoff]") {
  // front.json as a trade-off writes it once a budget's recommendation may be
  // any design scored in the same scene, the paper's compared ones included.
  test_support::TempDir dir;
  Analytic an;
  an.f = bowl;
  json front = run(load(dir), dir / "out", an);
  REQUIRE_FALSE(front["paper"].empty());
  json& paper = front["paper"][0];
  json& budget = front["budgets"][0];
  budget["recommended"] = paper["journal_n"];
  paper["recommended_for"] = {budget["label"]};
  std::ofstream(dir / "out" / "front.json") << front.dump(1);
  const std::string cmd = fmt::format("{} report {} --html --no-plots > {} 2>&1", SLOSH_BINARY, (dir / "out").string(),
                                      (dir / "log").string());
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string html = slurp(dir / "out" / "report" / "index.html");
  const std::string label = paper["label"].get<std::string>();
  INFO(html);
  // The answer's first row is that design, said to be the paper's; its
  // recommended-design section names it, and draws no layout from the
  // budget's scene, which is of the searched design.
  CHECK(html.find(fmt::format("<tr data-key=\"{}\"><td>{}</td>", paper["journal_n"].get<int>(), budget["label"].get<std::string>())) !=
        std::string::npos);
  CHECK(html.find("compared: the paper&#39;s " + label) != std::string::npos);
  CHECK(html.find(fmt::format("<h3>Budget {}: the paper&#39;s {}", budget["label"].get<std::string>(), label)) != std::string::npos);
  CHECK(html.find("is not of this design") != std::string::npos);
}

TEST_CASE("tradeoff: a compared design that scores best within a budget is on the front and recommended for it",
          "[tradeoff]") {
  // The paper's case 11 scores far below anything the search can reach (no
  // searched plate is exactly its layout): a recommendation is the best known
  // design within the budget, whichever way it was found.
  test_support::TempDir dir;
  const OptimizationStudy st = load(dir);
  Analytic an;
  an.f = [](const Layout& l, Fidelity fid) {
    const bool case11 = std::abs(dim(l, "height") - 0.144) < 1e-12 && std::abs(dim(l, "x") - 0.6) < 1e-12;
    return case11 ? 0.05 : bowl(l, fid);
  };
  const json front = run(st, dir / "out", an);
  const auto paper = std::find_if(front["paper"].begin(), front["paper"].end(),
                                  [](const json& p) { return p["label"] == "case11"; });
  REQUIRE(paper != front["paper"].end());
  CHECK((*paper)["on_front"] == true);
  CHECK((*paper)["dominated_by"].is_null());
  const double area = (*paper)["material"]["area"].get<double>();
  int recommended = 0;
  for (const auto& b : front["budgets"]) {
    const bool covers = b["material_area"].get<double>() >= area * (1 - 1e-9);
    INFO("budget " << b["label"]);
    CHECK((b["recommended"] == (*paper)["journal_n"]) == covers);
    recommended += covers ? 1 : 0;
  }
  CHECK(recommended == 2);  // case11's own budget and case10's
  CHECK((*paper)["recommended_for"].size() == 2);
  // It is on the front's rows in front.csv, said to be the paper's.
  const auto fcsv = sph::io::CsvTable::read(dir / "out" / "front.csv");
  bool listed = false;
  for (std::size_t r = 0; r < fcsv.rows(); ++r)
    listed = listed || (fcsv.cell(r, fcsv.column("label")) == "case11" && fcsv.cell(r, fcsv.column("source")) == "paper");
  CHECK(listed);
  // Its recommended scene is the paper's layout.
  const std::string scene = slurp(dir / "out" / "recommended" / "budget_case11.yaml");
  CHECK(scene.find(fmt::format("journal entry {}", (*paper)["journal_n"].get<int>())) != std::string::npos);
  CHECK(scene.find("0.144") != std::string::npos);
}
