// Studies over MPI ranks (studies/cluster.hpp, docs/cluster.md): the same
// answers as serial at any rank count, and a rank killed mid-study resumed
// with nothing finished rerun. Skipped, with a warning, when slosh is built
// without MPI or mpirun is not on the PATH.
#include <catch2/catch.hpp>

#include "support.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <set>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <fmt/format.h>

#include "studies/cluster.hpp"
#include "studies/ensemble.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

// Eight tiny cases, 0.5 to 3 s each at one thread.
const char* const kEightCases = R"(study: eight
base:
  tank: {length: 0.6, height: 0.4}
  fluid: {depth: 0.12}
  resolution: {dx: 0.03}
  time: {end: 2.4, dt: 2.5e-4}
  motion: {type: roll, amplitude_deg: 8, omega: 8.0}
  probes: [{name: P1, x: 0.57, y: 0.0}, {name: P3, x: 0.6, y: 0.06}]
  output: {probe_every: 0.005}
cases:
  a: {}
  b: {motion: {amplitude_deg: 4}}
  c: {baffles: [{type: vertical, x: 0.3, height: 0.09, thickness: 0.09}]}
  d: {time: {end: 3.6}}
  e: {resolution: {dx: 0.02}, time: {dt: 1.5e-4}}
  f: {motion: {omega: 6.0}}
  g: {fluid: {depth: 0.16}}
  h: {motion: {amplitude_deg: 6}, time: {end: 1.2}}
)";

bool mpi_ready() {
  if (!studies::cluster::built_with_mpi()) {
    WARN("slosh is built without MPI (SLOSH_MPI=OFF or no MPI found): the MPI tests are skipped");
    return false;
  }
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) {
    WARN("mpirun is not on the PATH (Debian: openmpi-bin): the MPI tests are skipped");
    return false;
  }
  // A launcher that cannot start two ranks of `true` here is this machine's
  // MPI set-up, not slosh: say so rather than fail on it.
  if (std::system("mpirun --allow-run-as-root --oversubscribe -np 2 true >/dev/null 2>&1") != 0) {
    WARN("mpirun cannot start 2 ranks of 'true' on this machine: the MPI tests are skipped");
    return false;
  }
  return true;
}

std::string mpirun(int np) {
  // Root in CI needs --allow-run-as-root; more ranks than cores, --oversubscribe.
  return fmt::format("mpirun --allow-run-as-root --oversubscribe -np {} ", np);
}

test_support::Cli run(const std::string& cmd, const fs::path& logs) {
  const fs::path o = logs / "out.txt", e = logs / "err.txt";
  const int rc = std::system((cmd + " >" + o.string() + " 2>" + e.string()).c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, test_support::slurp(o), test_support::slurp(e)};
}

// A CSV without its timing columns (wall_seconds, particle_steps_per_second):
// the one thing that differs between runs of the same scenes.
std::string without_wall_times(const fs::path& csv) {
  std::istringstream in(test_support::slurp(csv));
  std::string line, out;
  std::set<std::size_t> drop;
  bool head = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    if (head) {
      for (std::size_t k = 0; k < cells.size(); ++k)
        if (cells[k] == "wall_seconds" || cells[k] == "particle_steps_per_second") drop.insert(k);
      head = false;
    }
    for (std::size_t k = 0; k < cells.size(); ++k)
      if (!drop.count(k)) out += cells[k] + ",";
    out += "\n";
  }
  return out;
}

void same_cases(const fs::path& a, const fs::path& b, const std::vector<std::string>& cases) {
  CHECK(without_wall_times(a / "summary.csv") == without_wall_times(b / "summary.csv"));
  for (const auto& c : cases)
    for (const char* f : {"probes.csv", "loads.csv", "gauges.csv"}) {
      CAPTURE(c, f);
      CHECK(test_support::slurp(a / c / f) == test_support::slurp(b / c / f));
    }
}

// `cmd` started in the background (a shell's exec, so the pid is the
// launcher's), its output to `log`.
pid_t start_job(const std::string& cmd, const fs::path& log) {
  const pid_t job = ::fork();
  if (job == 0) {
    const std::string line = "exec " + cmd + " >" + log.string() + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return job;
}

// The pid of rank r of a job writing into `out`, 0 while there is none.
pid_t rank_pid(int r, const fs::path& out) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string cmd = test_support::slurp(e.path() / "cmdline");
    if (cmd.find(out.string()) == std::string::npos || cmd.rfind("mpirun", 0) == 0) continue;
    std::string env = test_support::slurp(e.path() / "environ");
    for (char& ch : env)
      if (ch == '\0') ch = '\n';
    if (env.find(fmt::format("\nOMPI_COMM_WORLD_RANK={}\n", r)) != std::string::npos ||
        env.rfind(fmt::format("OMPI_COMM_WORLD_RANK={}\n", r), 0) == 0)
      return static_cast<pid_t>(std::stol(name));
  }
  return 0;
}

}  // namespace

TEST_CASE("mpi: a study and an ensemble give the same outputs serially and at 1, 2 and 4 ranks",
          "[mpi][slow]") {
  if (!mpi_ready()) return;
  test_support::TempDir tmp;
  const fs::path study = tmp.write("eight.yaml", kEightCases);
  const std::vector<std::string> cases = {"a", "b", "c", "d", "e", "f", "g", "h"};
  const std::string args = fmt::format("{} study {} --quiet --out ", SLOSH_BINARY, study.string());
  const auto serial = run(fmt::format("{} --threads 1 study {} --quiet --out {}", SLOSH_BINARY, study.string(),
                                      (tmp / "serial").string()),
                          tmp.path);
  REQUIRE(serial.code == 0);
  for (int np : {1, 2, 4}) {
    const fs::path out = tmp / fmt::format("np{}", np);
    const auto r = run(mpirun(np) + args + out.string(), tmp.path);
    INFO(r.out << r.err);
    REQUIRE(r.code == 0);
    CHECK_THAT(r.out, Contains("8 ran, 0 skipped"));
    if (np > 1) CHECK_THAT(r.out, Contains(fmt::format("on rank {}", np - 1)));  // every rank took a case
    same_cases(tmp / "serial", out, cases);
  }
  // An ensemble is a study of its members: the same at 3 ranks as serially.
  const fs::path scene = tmp.write("small.yaml", test_support::kSmallRollingScene);
  const std::string ens = fmt::format("run {} --replicas 3 --quiet --out ", scene.string());
  REQUIRE(run(fmt::format("{} --threads 1 {}{}", SLOSH_BINARY, ens, (tmp / "ens1").string()), tmp.path).code == 0);
  REQUIRE(run(mpirun(3) + SLOSH_BINARY + " " + ens + (tmp / "ens3").string(), tmp.path).code == 0);
  CHECK(without_wall_times(tmp / "ens1" / "ensemble.csv") == without_wall_times(tmp / "ens3" / "ensemble.csv"));
  same_cases(tmp / "ens1", tmp / "ens3",
             {studies::member_name("small", 0, 3), studies::member_name("small", 1, 3), studies::member_name("small", 2, 3)});
}

TEST_CASE("mpi: a convergence study gives the same table and runs serially and at 2 and 3 ranks", "[mpi][slow]") {
  if (!mpi_ready()) return;
  test_support::TempDir tmp;
  const fs::path scene = tmp.write("small.yaml", test_support::kSmallRollingScene);
  const std::string args = fmt::format("convergence {} --dx 0.03,0.04,0.05 --adaptive-dx 0.04 --quiet --out ", scene.string());
  const auto serial = run(fmt::format("{} --threads 1 {}{}", SLOSH_BINARY, args, (tmp / "serial").string()), tmp.path);
  INFO(serial.out << serial.err);
  REQUIRE(serial.code == 0);
  const std::vector<std::string> runs = {"dx0.03", "dx0.04", "dx0.04_adaptive", "dx0.05"};
  for (int np : {2, 3}) {
    const fs::path out = tmp / fmt::format("np{}", np);
    const auto r = run(mpirun(np) + SLOSH_BINARY + " " + args + out.string(), tmp.path);
    INFO(r.out << r.err);
    REQUIRE(r.code == 0);
    CHECK_THAT(r.err, Contains(fmt::format("on rank {}", np - 1)));  // a worker took a run
    CHECK(without_wall_times(tmp / "serial" / "convergence.csv") == without_wall_times(out / "convergence.csv"));
    for (const auto& d : runs)
      for (const char* f : {"probes.csv", "loads.csv"}) {
        CAPTURE(d, f);
        CHECK(test_support::slurp(tmp / "serial" / d / f) == test_support::slurp(out / d / f));
      }
  }
}

TEST_CASE("mpi: a rank killed mid-study, the command rerun: identical final outputs, nothing finished rerun",
          "[mpi][slow][faults]") {
  if (!mpi_ready()) return;
  test_support::TempDir tmp;
  const fs::path study = tmp.write("eight.yaml", kEightCases);
  const std::vector<std::string> cases = {"a", "b", "c", "d", "e", "f", "g", "h"};
  REQUIRE(run(fmt::format("{} --threads 1 study {} --quiet --out {}", SLOSH_BINARY, study.string(),
                          (tmp / "serial").string()),
              tmp.path)
              .code == 0);
  const fs::path out = tmp / "killed";
  const std::string cmd = mpirun(3) + fmt::format("{} study {} --quiet --out {}", SLOSH_BINARY, study.string(), out.string());
  const pid_t job = start_job(cmd, tmp / "kill.log");
  // Kill rank 1 once the first case is finished and others are running.
  pid_t victim = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    int finished = 0;
    for (const auto& c : cases) finished += fs::exists(out / c / "summary.json");
    victim = rank_pid(1, out);
    if (finished >= 1 && victim) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  REQUIRE(victim > 0);
  ::kill(victim, SIGKILL);
  int status = 0;
  ::waitpid(job, &status, 0);
  INFO(test_support::slurp(tmp / "kill.log"));
  CHECK_FALSE((WIFEXITED(status) && WEXITSTATUS(status) == 0));  // the job died with its rank
  // What was finished before the rerun, and when its folder was written.
  std::map<std::string, long> done;
  for (const auto& c : cases) {
    struct stat st {};
    if (::stat((out / c / "summary.json").c_str(), &st) == 0) done[c] = st.st_mtim.tv_sec * 1000000000L + st.st_mtim.tv_nsec;
  }
  REQUIRE(!done.empty());
  REQUIRE(done.size() < cases.size());
  const auto again = run(mpirun(2) + fmt::format("{} study {} --quiet --out {}", SLOSH_BINARY, study.string(), out.string()),
                         tmp.path);
  INFO(again.out << again.err);
  REQUIRE(again.code == 0);
  CHECK_THAT(again.out, Contains(fmt::format("{} ran, {} skipped", cases.size() - done.size(), done.size())));
  for (const auto& [c, mtime] : done) {
    struct stat st {};
    REQUIRE(::stat((out / c / "summary.json").c_str(), &st) == 0);
    CAPTURE(c);
    CHECK(st.st_mtim.tv_sec * 1000000000L + st.st_mtim.tv_nsec == mtime);  // not rerun
  }
  same_cases(tmp / "serial", out, cases);
  // No staging folder is left behind.
  for (const auto& e : fs::directory_iterator(out)) CHECK(e.path().filename().string().find(".partial") == std::string::npos);
}

// A journal's entries in order, without the times each took.
std::vector<std::string> journal_lines(const fs::path& p) {
  std::vector<std::string> out;
  std::istringstream in(test_support::slurp(p));
  std::string line;
  while (std::getline(in, line)) {
    nlohmann::json j = nlohmann::json::parse(line);
    for (const char* k : {"seconds", "finished", "started"}) j.erase(k);
    out.push_back(j.dump());
  }
  return out;
}

// A CSV without the named column.
std::string without_column(const fs::path& csv, const std::string& column) {
  std::istringstream in(test_support::slurp(csv));
  std::string line, out;
  int drop = -1;
  bool head = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    if (head)
      for (std::size_t k = 0; k < cells.size(); ++k)
        if (cells[k] == column) drop = static_cast<int>(k);
    head = false;
    for (std::size_t k = 0; k < cells.size(); ++k)
      if (static_cast<int>(k) != drop) out += cells[k] + ",";
    out += "\n";
  }
  return out;
}

TEST_CASE("mpi: two design spaces searched at once give the serial journal, in order, and the same outputs",
          "[mpi][slow][optimize]") {
  if (!mpi_ready()) return;
  test_support::TempDir tmp;
  const fs::path study = fs::path(SLOSH_SOURCE_DIR) / "tests" / "data" / "optimize_tiny_families.yaml";
  const auto serial = run(fmt::format("{} --threads 1 optimize {} --quiet --out {}", SLOSH_BINARY, study.string(),
                                      (tmp / "serial").string()),
                          tmp.path);
  REQUIRE(serial.code == 0);
  const auto lines = journal_lines(tmp / "serial" / "journal.jsonl");
  REQUIRE(lines.size() >= 8);  // the bare tank, 2 x 3 designs, 2 compared cases
  for (int np : {3, 4}) {
    const fs::path out = tmp / fmt::format("np{}", np);
    const auto r = run(mpirun(np) + fmt::format("{} optimize {} --quiet --out {}", SLOSH_BINARY, study.string(), out.string()),
                       tmp.path);
    INFO(r.out << r.err);
    REQUIRE(r.code == 0);
    CHECK_THAT(r.err, Contains("the design spaces are searched at once"));
    // The entries as a serial search appends them, numbered alike, the
    // reuse of a run by another description (same_run_as) included.
    CHECK(journal_lines(out / "journal.jsonl") == lines);
    CHECK(test_support::slurp(tmp / "serial" / "best.yaml") == test_support::slurp(out / "best.yaml"));
    CHECK(test_support::slurp(tmp / "serial" / "summary.csv") == test_support::slurp(out / "summary.csv"));
  }
  // A trade-off: two families under each of two budgets, the fine re-runs
  // of the recommended designs and case 13: the same front and journal.
  const fs::path tiny = fs::path(SLOSH_SOURCE_DIR) / "tests" / "data" / "tradeoff_tiny.yaml";
  REQUIRE(run(fmt::format("{} --threads 1 tradeoff {} --quiet --out {}", SLOSH_BINARY, tiny.string(),
                          (tmp / "t_serial").string()),
              tmp.path)
              .code == 0);
  const auto t3 = run(mpirun(3) + fmt::format("{} tradeoff {} --quiet --out {}", SLOSH_BINARY, tiny.string(),
                                              (tmp / "t_np3").string()),
                      tmp.path);
  INFO(t3.out << t3.err);
  REQUIRE(t3.code == 0);
  CHECK(journal_lines(tmp / "t_np3" / "journal.jsonl") == journal_lines(tmp / "t_serial" / "journal.jsonl"));
  for (const char* f : {"front.csv", "designs.csv"}) {
    CAPTURE(f);
    CHECK(without_column(tmp / "t_serial" / f, "seconds") == without_column(tmp / "t_np3" / f, "seconds"));
  }
}

TEST_CASE("mpi: surrogate searches in batches, two spaces at once, give the serial journal at 3 ranks",
          "[mpi][slow][optimize][gp]") {
  // Each space's batches (3 initial designs, then 2 proposed at once) run
  // side by side inside the spaces' own side by side search: nested
  // sections, whose entries must still land in the serial order.
  if (!mpi_ready()) return;
  test_support::TempDir tmp;
  const fs::path study = fs::path(SLOSH_SOURCE_DIR) / "tests" / "data" / "optimize_tiny_families.yaml";
  const std::string sets =
      "--set optimizer.algorithm=gp --set optimizer.batch=2 --set optimizer.initial=3 --set optimizer.max_evals=10";
  const auto serial = run(fmt::format("{} --threads 1 optimize {} {} --quiet --out {}", SLOSH_BINARY, study.string(),
                                      sets, (tmp / "serial").string()),
                          tmp.path);
  INFO(serial.out << serial.err);
  REQUIRE(serial.code == 0);
  const auto lines = journal_lines(tmp / "serial" / "journal.jsonl");
  int proposed = 0;
  for (const auto& l : lines) proposed += l.find("\"expected_improvement\"") != std::string::npos;
  CHECK(proposed >= 2);  // the model proposed designs, not only the initial ones
  const auto r = run(mpirun(3) + fmt::format("{} optimize {} {} --quiet --out {}", SLOSH_BINARY, study.string(), sets,
                                             (tmp / "np3").string()),
                     tmp.path);
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  CHECK(journal_lines(tmp / "np3" / "journal.jsonl") == lines);
  CHECK(test_support::slurp(tmp / "serial" / "best.yaml") == test_support::slurp(tmp / "np3" / "best.yaml"));
}

TEST_CASE("mpi: searches at once killed mid-way and rerun: the serial journal, nothing finished rerun",
          "[mpi][slow][optimize][faults]") {
  if (!mpi_ready()) return;
  test_support::TempDir tmp;
  const fs::path study = fs::path(SLOSH_SOURCE_DIR) / "tests" / "data" / "optimize_tiny_families.yaml";
  REQUIRE(run(fmt::format("{} --threads 1 optimize {} --quiet --out {}", SLOSH_BINARY, study.string(),
                          (tmp / "serial").string()),
              tmp.path)
              .code == 0);
  const fs::path out = tmp / "killed";
  const std::string cmd = mpirun(3) + fmt::format("{} optimize {} --quiet --out {}", SLOSH_BINARY, study.string(), out.string());
  const pid_t job = start_job(cmd, tmp / "kill.log");
  // Kill rank 0, the owner, once the bare tank and some designs of the two
  // searches are journalled: they finished in whatever order they did.
  auto lines_in = [&](const fs::path& p) {
    return fs::exists(p) ? journal_lines(p).size() : std::size_t{0};
  };
  pid_t victim = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    victim = rank_pid(0, out);
    if (victim && lines_in(out / "journal.jsonl") >= 4) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  REQUIRE(victim > 0);
  ::kill(victim, SIGKILL);
  int status = 0;
  ::waitpid(job, &status, 0);
  INFO(test_support::slurp(tmp / "kill.log"));
  const auto before = journal_lines(out / "journal.jsonl");
  REQUIRE(before.size() >= 4);
  REQUIRE(before.size() < journal_lines(tmp / "serial" / "journal.jsonl").size());
  int ran_before = 0;
  for (const auto& l : before) {
    const auto j = nlohmann::json::parse(l);
    if (j["status"] != "invalid" && !j.contains("same_run_as")) ++ran_before;
  }
  const auto again = run(cmd, tmp.path);
  INFO(again.out << again.err);
  REQUIRE(again.code == 0);
  CHECK(journal_lines(out / "journal.jsonl") == journal_lines(tmp / "serial" / "journal.jsonl"));
  CHECK(test_support::slurp(tmp / "serial" / "best.yaml") == test_support::slurp(out / "best.yaml"));
  CHECK(test_support::slurp(tmp / "serial" / "summary.csv") == test_support::slurp(out / "summary.csv"));
  // Nothing finished was run again.
  std::ifstream sf(out / "summary.json");
  const auto summary = nlohmann::json::parse(sf);
  const auto& e = summary["evaluations"];
  CHECK(e["solver_runs_this_session"].get<int>() == e["solver_runs"].get<int>() - ran_before);
}

TEST_CASE("mpi: an optimization with replicas gives the same journal and best design at 1 and 3 ranks",
          "[mpi][slow][optimize]") {
  if (!mpi_ready()) return;
  test_support::TempDir tmp;
  const fs::path study = fs::path(SLOSH_SOURCE_DIR) / "tests" / "data" / "optimize_tiny.yaml";
  const std::string args = fmt::format("{} optimize {} --replicas 3 --quiet --out ", SLOSH_BINARY, study.string());
  const auto serial = run(fmt::format("{} --threads 1 optimize {} --replicas 3 --quiet --out {}", SLOSH_BINARY,
                                      study.string(), (tmp / "serial").string()),
                          tmp.path);
  REQUIRE(serial.code == 0);
  const auto three = run(mpirun(3) + args + (tmp / "np3").string(), tmp.path);
  INFO(three.out << three.err);
  REQUIRE(three.code == 0);
  CHECK_THAT(three.err, Contains("the design spaces are searched at once"));
  CHECK(test_support::slurp(tmp / "serial" / "best.yaml") == test_support::slurp(tmp / "np3" / "best.yaml"));
  // The journals as sets of entries, without the times each took.
  auto entries = [](const fs::path& p) {
    const auto lines = journal_lines(p);
    return std::multiset<std::string>(lines.begin(), lines.end());
  };
  const auto a = entries(tmp / "serial" / "journal.jsonl"), b = entries(tmp / "np3" / "journal.jsonl");
  CHECK(a.size() >= 4);
  CHECK(a == b);
  // Runs that are not kept go through scratch folders, removed once read.
  const std::string none = " --set output.keep_runs=none";
  REQUIRE(run(fmt::format("{} --threads 1 optimize {} --replicas 3 --quiet{} --out {}", SLOSH_BINARY, study.string(),
                          none, (tmp / "serial_none").string()),
              tmp.path)
              .code == 0);
  REQUIRE(run(mpirun(3) + fmt::format("{} optimize {} --replicas 3 --quiet{} --out {}", SLOSH_BINARY, study.string(),
                                      none, (tmp / "np3_none").string()),
              tmp.path)
              .code == 0);
  CHECK(entries(tmp / "serial_none" / "journal.jsonl") == entries(tmp / "np3_none" / "journal.jsonl"));
  CHECK(entries(tmp / "serial_none" / "journal.jsonl") == a);
  CHECK_FALSE(fs::exists(tmp / "np3_none" / "runs" / ".farm" / "x"));
  if (fs::exists(tmp / "np3_none" / "runs" / ".farm")) CHECK(fs::is_empty(tmp / "np3_none" / "runs" / ".farm"));
}
