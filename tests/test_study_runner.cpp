// slosh study: every case of a study into one folder, resumable
// (studies/study_runner.hpp, docs/studies.md).
#include <catch2/catch.hpp>

#include "support.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include <nlohmann/json.hpp>

#include "studies/run.hpp"
#include "studies/scene_record.hpp"
#include "studies/study_file.hpp"
#include "studies/study_runner.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

const char* const kTiny = test_support::kTinyStudy;

struct Dir : test_support::TempDir {
  Dir() : test_support::TempDir("slosh_study_run_") {}
};

using test_support::Cli;
using test_support::slurp;

// slosh with arguments, stdout and stderr captured.
Cli slosh(const std::string& args, const fs::path& dir) { return test_support::slosh_cli(args, dir); }

// summary.csv without the wall time column: what two runs of the same study
// must agree on exactly.
std::string without_wall_time(const std::string& csv) {
  std::stringstream in(csv);
  std::string line, out;
  int drop = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    if (drop < 0)
      for (std::size_t k = 0; k < cells.size(); ++k)
        if (cells[k] == "wall_seconds") drop = static_cast<int>(k);
    for (std::size_t k = 0; k < cells.size(); ++k)
      if (static_cast<int>(k) != drop) out += cells[k] + ";";
    out += "\n";
  }
  return out;
}

fs::file_time_type mtime(const fs::path& p) { return fs::last_write_time(p); }

studies::StudyRunOptions quiet(const fs::path& out) {
  studies::StudyRunOptions o;
  o.out = out;
  o.progress = false;
  // One thread: on a loaded machine an OpenMP team waiting for busy cores
  // spins, and a tiny case takes ten times longer.
  o.threads_per_case = 1;
  o.log = [](const std::string&) {};
  return o;
}

const studies::CaseOutcome& outcome(const studies::StudyRunResult& r, const std::string& name) {
  for (const auto& c : r.cases)
    if (c.name == name) return c;
  FAIL("no outcome for case " << name);
  return r.cases.front();
}

}  // namespace

TEST_CASE("study: a study killed mid-case and restarted ends with the summary of an uninterrupted run",
          "[study][cli]") {
  Dir d;
  const fs::path study = d.write("tiny.yaml", kTiny);
  // Uninterrupted, two cases at a time with one thread each.
  const fs::path whole = d / "whole";
  const Cli u = slosh("--threads 2 study " + study.string() + " --parallel-cases 2 --out " + whole.string(), d.path);
  INFO(u.out << u.err);
  REQUIRE(u.code == 0);
  CHECK_THAT(u.out, Contains("3 ran, 0 skipped"));

  // The same study killed while case b runs: its histories exist only as
  // .part files in its staging folder (the case folder appears whole, when
  // the run ends).
  const fs::path killed = d / "killed";
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int fd = ::open((d / "killed.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execl(SLOSH_BINARY, SLOSH_BINARY, "--threads", "1", "study", study.c_str(), "--out", killed.c_str(),
            "--no-progress", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const fs::path part = studies::staging_folder(killed / "b") / "probes.csv.part";
  bool mid_case = false;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    std::error_code ec;
    if (fs::exists(killed / "b" / "summary.json", ec)) break;  // too late: b finished
    if (fs::exists(part, ec) && fs::file_size(part, ec) > 0 && !ec) {
      mid_case = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(mid_case);
  REQUIRE(WIFSIGNALED(status));
  CHECK(fs::exists(killed / "a" / "summary.json"));
  CHECK_FALSE(fs::exists(killed / "b"));
  CHECK_FALSE(fs::exists(killed / "c"));
  // The summary written so far tells the truth: a done, b and c pending.
  const std::string partial = slurp(killed / "summary.csv");
  CHECK_THAT(partial, Contains("\na,completed,") && Contains("\nb,pending,") && Contains("\nc,pending,"));

  const Cli again = slosh("--threads 1 study " + study.string() + " --out " + killed.string(), d.path);
  INFO(again.out << again.err);
  REQUIRE(again.code == 0);
  CHECK_THAT(again.out, Contains("[1/3] a: skipped"));
  CHECK_THAT(again.out, Contains("[2/3] b: running (no case folder)"));
  CHECK_THAT(again.out, Contains("[2/3] b: ran, completed"));
  CHECK_THAT(again.out, Contains("[3/3] c: ran, completed"));
  for (const auto& e : fs::recursive_directory_iterator(killed)) {
    CHECK(e.path().extension() != ".part");
    CHECK(e.path().extension() != ".partial");  // the killed run's staging folder, removed by the rerun
  }
  const std::string a = slurp(whole / "summary.csv"), b = slurp(killed / "summary.csv");
  CHECK(without_wall_time(a) == without_wall_time(b));
  CHECK_THAT(a, Contains("P3_filtered_mean_peak") && Contains("right_mean_peak") && Contains("b0_fx_neg_mean_peak") &&
                    Contains("baffle_area") && Contains("P3_double_peaks"));
  const auto j = nlohmann::json::parse(slurp(killed / "summary.json"));
  REQUIRE(j["cases"].size() == 3);
  CHECK(j["cases"][2]["baffles"] == "vertical");
  CHECK(j["cases"][2]["baffle_area"].get<double>() == Approx(0.09 * 0.09));
  CHECK(j["cases"][0]["P3_peaks"].get<int>() >= 1);
}

TEST_CASE("study: a finished case is skipped, and a missing, truncated or changed one rerun", "[study]") {
  Dir d;
  const fs::path file = d.write("tiny.yaml", kTiny);
  const studies::Study st = studies::load_study(file);
  const fs::path out = d / "out";
  const auto first = studies::run_cases(st, quiet(out));
  CHECK(first.ran == 3);
  const std::string summary = slurp(out / "summary.csv");

  // Everything finished: nothing runs, nothing is rewritten.
  const auto t_a = mtime(out / "a" / "summary.json");
  const auto again = studies::run_cases(st, quiet(out));
  CHECK(again.ran == 0);
  CHECK(again.skipped == 3);
  CHECK(mtime(out / "a" / "summary.json") == t_a);
  CHECK(without_wall_time(slurp(out / "summary.csv")) == without_wall_time(summary));

  // b lost its summary.json, c's is cut short: both rerun from empty folders.
  fs::remove(out / "b" / "summary.json");
  const std::string cs = slurp(out / "c" / "summary.json");
  std::ofstream(out / "c" / "summary.json") << cs.substr(0, cs.size() / 2);
  std::ofstream(out / "c" / "stale.txt") << "left by an earlier attempt";
  const auto fix = studies::run_cases(st, quiet(out));
  CHECK(outcome(fix, "a").action == "skipped");
  CHECK(outcome(fix, "b").action == "ran");
  CHECK(outcome(fix, "b").reason == "no summary.json");
  CHECK(outcome(fix, "c").action == "ran");
  CHECK_THAT(outcome(fix, "c").reason, Contains("does not parse"));
  CHECK_FALSE(fs::exists(out / "c" / "stale.txt"));
  CHECK(mtime(out / "a" / "summary.json") == t_a);
  CHECK(without_wall_time(slurp(out / "summary.csv")) == without_wall_time(summary));

  // A --set changes the resolved scene: the selected case reruns with the new
  // hash; the others are left as they are and show as pending.
  auto o = quiet(out);
  o.cases = {"a"};
  o.overrides = {"time.end=0.6"};
  const auto changed = studies::run_cases(st, o);
  REQUIRE(changed.cases.size() == 1);
  CHECK(changed.cases[0].action == "ran");
  CHECK_THAT(changed.cases[0].reason, Contains("scene changed"));
  const auto sa = nlohmann::json::parse(slurp(out / "a" / "summary.json"));
  CHECK(sa["scene_hash"] == studies::scene_hash(studies::load_study_case(st, "a", {"time.end=0.6"})));
  CHECK(fs::exists(out / "b" / "summary.json"));
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  CHECK(j["cases"][0]["status"] == "completed");
  CHECK(j["cases"][1]["status"] == "pending");
  CHECK(j["overrides"][0] == "time.end=0.6");
  // ... and the same --set again skips it.
  CHECK(studies::run_cases(st, o).cases[0].action == "skipped");
}

TEST_CASE("study: folders written by slosh run --case count as done", "[study][cli]") {
  Dir d;
  // The paper's study with the override an engineer runs it with, cut to a
  // few steps: slosh run into DIR/case06, then slosh study over DIR.
  const std::string t4 = (fs::path(SLOSH_SOURCE_DIR) / "studies/paper/table4.yaml").string();
  const std::string sets = " --set resolution.dx=0.008 --set time.end=0.004 --set output.snapshot_every=0";
  const fs::path out = d / "t4";
  const Cli r = slosh(
      "--threads 1 run " + t4 + " --case case06" + sets + " --no-progress --out " + (out / "case06").string(), d.path);
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  const Cli dry = slosh(
      "--threads 1 study " + t4 + " --case case06 --case case10" + sets + " --dry-run --out " + out.string(), d.path);
  INFO(dry.out << dry.err);
  CHECK(dry.code == 0);
  CHECK_THAT(dry.out, Contains("case06: would skip, finished (completed)"));
  CHECK_THAT(dry.out, Contains("case10: would run, no case folder"));
  CHECK_FALSE(fs::exists(out / "summary.csv"));  // a dry run writes nothing
  const auto t = mtime(out / "case06" / "summary.json");
  const Cli s = slosh("--threads 1 study " + t4 + " --case case06" + sets + " --out " + out.string(), d.path);
  INFO(s.out << s.err);
  CHECK(s.code == 0);
  CHECK_THAT(s.out, Contains("[1/1] case06: skipped"));
  CHECK(mtime(out / "case06" / "summary.json") == t);
  CHECK_THAT(slurp(out / "summary.csv"), Contains("\ncase06,completed,"));
  CHECK_THAT(slurp(out / "summary.csv"), Contains("\ncase10,pending,"));
}

TEST_CASE("study: an unstable case is a finished result, reported, and the exit is non-zero", "[study][cli]") {
  Dir d;
  const fs::path study = d.write("s.yaml", std::string(kTiny) + "  wild: {health: {density_band: 1.0e-5}}\n");
  const fs::path out = d / "out";
  // --quiet: on a slow build (the sanitizers) case a runs long enough for
  // progress lines, and this counts the error's lines.
  const Cli r = slosh("--threads 1 study " + study.string() + " --case wild --case a --quiet --out " + out.string(), d.path);
  INFO(r.out << r.err);
  CHECK(r.code == 3);
  CHECK_THAT(r.err, Contains("1 case(s) unstable (wild)"));
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  const std::string csv = slurp(out / "summary.csv");
  CHECK_THAT(csv, Contains("\nwild,unstable,"));
  CHECK_THAT(csv, Contains("\na,completed,"));
  const Cli again = slosh("--threads 1 study " + study.string() + " --case wild --out " + out.string(), d.path);
  CHECK(again.code == 3);
  CHECK_THAT(again.out, Contains("wild: skipped, unstable earlier"));
}

TEST_CASE("study: bad input is one line naming the field and value, and writes nothing", "[study][cli]") {
  Dir d;
  const fs::path study = d.write("tiny.yaml", kTiny);
  const fs::path out = d / "out";
  auto one_line_error = [](const Cli& c) {
    INFO(c.err);
    CHECK(c.code != 0);
    CHECK(std::count(c.err.begin(), c.err.end(), '\n') == 1);
  };
  Cli c = slosh("study " + study.string() + " --case a --case zz --out " + out.string(), d.path);
  one_line_error(c);
  CHECK_THAT(c.err, Contains("no case 'zz'") && Contains("cases: a, b, c"));
  c = slosh("study " + study.string() + " --set resolution.dx=-1 --out " + out.string(), d.path);
  one_line_error(c);
  CHECK_THAT(c.err, Contains("resolution.dx = -1"));
  c = slosh("study " + study.string() + " --set 'baffles=[{type: vertical, x: 0.3, height: 0.09, thickness: 0.01}]' --out " +
                out.string(),
            d.path);
  one_line_error(c);
  CHECK_THAT(c.err, Contains("thickness"));
  CHECK_FALSE(fs::exists(out));
  const fs::path file = d.write("file.txt", "x");
  c = slosh("study " + study.string() + " --out " + (file / "out").string(), d.path);
  one_line_error(c);
  CHECK_THAT(c.err, Contains("cannot create"));
  const fs::path scene = d.write("scene.yaml", "fluid: {depth: 0.1}\n");
  c = slosh("study " + scene.string() + " --out " + out.string(), d.path);
  one_line_error(c);
  CHECK_THAT(c.err, Contains("not a study file"));
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("study: a case folder that another process writes in is left alone", "[study]") {
  Dir d;
  const fs::path file = d.write("tiny.yaml", kTiny);
  const studies::Study st = studies::load_study(file);
  const fs::path out = d / "out";
  fs::create_directories(out / "a");
  const fs::path part = out / "a" / "probes.csv.part";
  // A stand-in for a slosh run still writing case a: a process holding its file open.
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int fd = ::open(part.c_str(), O_WRONLY | O_CREAT, 0644);
    (void)!::write(ready[1], "x", 1);
    ::pause();
    ::_exit(fd >= 0 ? 0 : 1);
  }
  char x;
  REQUIRE(::read(ready[0], &x, 1) == 1);
  auto o = quiet(out);
  o.cases = {"a"};
  const auto r = studies::run_cases(st, o);
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  ::close(ready[0]);
  ::close(ready[1]);
  REQUIRE(r.cases.size() == 1);
  CHECK(r.cases[0].action == "busy");
  CHECK(r.busy == 1);
  CHECK_THAT(r.cases[0].reason, Contains(std::to_string(pid)));
  CHECK(fs::exists(part));
  CHECK_THAT(slurp(out / "summary.csv"), Contains("\na,busy,"));
}
