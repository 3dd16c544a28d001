// Outputs that survive faults (issue 19, docs/faults.md): SIGKILL at seeded
// moments during run, study and optimize, a full disk (an LD_PRELOAD byte
// budget, tests/faults/full_disk.cpp, and a real small tmpfs where this
// process may mount one) and read-only folders. Every case must end with the
// previous complete outputs or the new complete ones, never a truncated file
// that a resume trusts, and every error is one line naming the file.
//
// All of them run the slosh program, as a user would, at one thread.
#include <catch2/catch.hpp>

#include "support.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "studies/run.hpp"

namespace fs = std::filesystem;
using test_support::slurp;
using test_support::TempDir;

namespace {

const fs::path kSource = SLOSH_SOURCE_DIR;

// A small rolling tank that writes every kind of output (histories, VTK
// snapshots and their .pvd): about 0.3 s of wall time.
std::string run_scene(double end, double snapshot_every = 0.2) {
  return fmt::format(R"(name: faults
tank: {{length: 0.6, height: 0.4}}
fluid: {{depth: 0.12}}
resolution: {{dx: 0.03}}
time: {{end: {}, dt: 2.5e-4}}
motion: {{type: roll, amplitude_deg: 8, omega: 8.0}}
probes: [{{name: P1, x: 0.57, y: 0.0}}]
output: {{probe_every: 0.005, snapshot_every: {}}}
)",
                     end, snapshot_every);
}

// Three tiny cases, about 0.3 s each (test_support::kTinyStudy).
const char* const kStudy = test_support::kTinyStudy;

const fs::path kOptimization = kSource / "tests" / "data" / "optimize_tiny.yaml";

using test_support::Cli;

// slosh at one thread, stdout and stderr captured; prefix goes before the
// program (environment assignments, or setpriv to drop root).
Cli slosh(const std::string& args, const fs::path& logs, const std::string& prefix = "") {
  return test_support::slosh_cli("--threads 1 " + args, logs, prefix);
}

// The environment that gives slosh a disk of `bytes` under dir. ASan (the
// sanitizer build) must not insist on coming first in the library list.
std::string full_disk(const fs::path& dir, long long bytes) {
  return fmt::format("LD_PRELOAD={} SLOSH_FAULT_DIR={} SLOSH_FAULT_BYTES={} ASAN_OPTIONS=verify_asan_link_order=0",
                     SLOSH_FAULT_PRELOAD, dir.string(), bytes);
}

// Starts slosh in the background (its own pid, not a shell's).
pid_t spawn(const std::string& args, const fs::path& log) {
  const std::string cmd = fmt::format("exec {} --threads 1 {} >{} 2>&1", SLOSH_BINARY, args, log.string());
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// SIGKILL after ms; true when the signal ended it (false: it had finished).
bool kill_after(pid_t pid, int ms) {
  std::this_thread::sleep_for(std::chrono::milliseconds(ms));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// What varies between two runs of the same input: wall times, rates, dates,
// the command line and what one session (of several, after a kill) did;
// dropped before outputs are compared.
bool volatile_key(const std::string& k) {
  static const std::set<std::string> keys = {"wall_seconds", "particle_steps_per_second", "phase_seconds",
                                             "seconds",      "finished",                  "date",
                                             "command",      "command_line",              "provenance",
                                             "resumed_with", "solver_seconds"};
  return keys.count(k) > 0 || k.ends_with("_this_session");
}

nlohmann::json stable(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json o = nlohmann::json::object();
    for (auto& [k, v] : j.items())
      if (!volatile_key(k)) o[k] = stable(v);
    return o;
  }
  if (j.is_array())
    for (auto& v : j) v = stable(v);
  return j;
}

std::string stable_csv(const std::string& text) {
  std::stringstream in(text);
  std::string line, out;
  std::vector<bool> drop;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    if (drop.empty())
      for (const auto& h : cells) drop.push_back(volatile_key(h));
    for (std::size_t k = 0; k < cells.size(); ++k)
      if (k >= drop.size() || !drop[k]) out += cells[k] + ";";
    out += "\n";
  }
  return out;
}

// A journal's lines as a set, each without its wall time.
std::string stable_jsonl(const std::string& text) {
  std::stringstream in(text);
  std::string line;
  std::multiset<std::string> lines;
  while (std::getline(in, line))
    if (!line.empty()) lines.insert(stable(nlohmann::json::parse(line)).dump());
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

using Tree = std::map<std::string, std::string>;

// Every file under dir and its bytes (hidden files included).
Tree raw_tree(const fs::path& dir) {
  Tree t;
  if (!fs::exists(dir)) return t;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) t[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return t;
}

// The same with what varies between two runs of the same input left out,
// the folder's own path written as OUT (summaries name their files), and the
// logs (not outputs) dropped.
Tree stable_tree(const fs::path& dir) {
  Tree t;
  for (auto [name, bytes] : raw_tree(dir)) {
    for (std::size_t at = 0; (at = bytes.find(dir.string(), at)) != std::string::npos;)
      bytes.replace(at, dir.string().size(), "OUT");
    if (name.ends_with(".log")) continue;
    if (name.ends_with(".json"))
      t[name] = stable(nlohmann::json::parse(bytes)).dump(1);
    else if (name.ends_with(".jsonl"))
      t[name] = stable_jsonl(bytes);
    else if (name.ends_with(".csv"))
      t[name] = stable_csv(bytes);
    else
      t[name] = bytes;
  }
  return t;
}

// Names in a but not in b, or with other contents: for the failure message.
std::string differences(const Tree& a, const Tree& b) {
  std::string d;
  for (const auto& [k, v] : a)
    if (!b.count(k)) d += " -" + k;
    else if (b.at(k) != v) d += " ~" + k;
  for (const auto& [k, v] : b)
    if (!a.count(k)) d += " +" + k;
  return d.empty() ? "(none)" : d;
}

std::size_t total_bytes(const Tree& t) {
  std::size_t n = 0;
  for (const auto& [k, v] : t) n += v.size();
  return n;
}

// One line, ending in a newline: the errors' contract.
bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == s.size() - 1; }

// Cases of a study folder that are finished (their folder holds summary.json).
std::set<std::string> finished_cases(const fs::path& study) {
  std::set<std::string> done;
  for (const char* c : {"a", "b", "c"})
    if (fs::exists(study / c / "summary.json")) done.insert(c);
  return done;
}

}  // namespace

TEST_CASE("faults: a run killed at 10 seeded moments leaves the previous outputs or the new ones, whole",
          "[slow][faults]") {
  TempDir d("slosh_faults_");
  const fs::path old_scene = d.write("old.yaml", run_scene(0.4)), new_scene = d.write("new.yaml", run_scene(0.6));
  const fs::path out = d / "out", ref = d / "ref";
  REQUIRE(slosh(fmt::format("run {} --out {} --no-progress", new_scene.string(), ref.string()), d.path).code == 0);
  const Tree fresh = stable_tree(ref);
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(slosh(fmt::format("run {} --out {} --no-progress", old_scene.string(), out.string()), d.path).code == 0);
  const double whole = seconds_since(t0) * 1.5;  // the longer scene, roughly
  const Tree old = raw_tree(out);
  REQUIRE(old.count("summary.json"));

  std::mt19937 rng(1915);
  int killed = 0, as_old = 0, as_new = 0;
  for (int k = 0; k < 10; ++k) {
    // A fresh copy of the old outputs each time, so every kill meets them.
    fs::remove_all(out);
    for (const auto& [name, bytes] : old) {
      fs::create_directories((out / name).parent_path());
      std::ofstream(out / name, std::ios::binary) << bytes;
    }
    const int ms = std::uniform_int_distribution<int>(0, static_cast<int>(1000 * whole))(rng);
    const pid_t pid = spawn(fmt::format("run {} --out {} --no-progress", new_scene.string(), out.string()), d / "kill.log");
    killed += kill_after(pid, ms) ? 1 : 0;
    INFO("kill " << k << " after " << ms << " ms");
    const Tree now = raw_tree(out);
    const bool is_old = now == old, is_new = stable_tree(out) == fresh;
    CHECK((is_old || is_new));
    as_old += is_old ? 1 : 0;
    as_new += is_new ? 1 : 0;
  }
  WARN(killed << " of 10 kills struck a running process; " << as_old << " left the old outputs, " << as_new
              << " the new");
  CHECK(killed >= 5);
  CHECK(as_old >= 1);
  // A run after a kill removes what the killed one left hidden.
  REQUIRE(slosh(fmt::format("run {} --out {} --no-progress", new_scene.string(), out.string()), d.path).code == 0);
  CHECK(stable_tree(out) == fresh);
  CHECK_FALSE(fs::exists(studies::staging_folder(out)));
}

TEST_CASE("faults: a study killed at 20 seeded moments and resumed each time ends as an uninterrupted one, "
          "with nothing finished rerun",
          "[slow][faults]") {
  TempDir d("slosh_faults_");
  const fs::path study = d.write("study.yaml", kStudy);
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(slosh(fmt::format("study {} --out {} --quiet", study.string(), (d / "whole").string()), d.path).code == 0);
  const double whole = seconds_since(t0);
  const Tree want = stable_tree(d / "whole");
  REQUIRE(want.count("summary.csv"));

  std::mt19937 rng(2019);
  int struck = 0;
  std::size_t kept = 0;  // cases finished at a kill, skipped by the resume
  for (int k = 0; k < 20; ++k) {
    const fs::path out = d / fmt::format("k{:02d}", k);
    const int ms = std::uniform_int_distribution<int>(0, static_cast<int>(1000 * whole))(rng);
    const pid_t pid = spawn(fmt::format("study {} --out {} --quiet", study.string(), out.string()), d / "kill.log");
    struck += kill_after(pid, ms) ? 1 : 0;
    const std::set<std::string> done = finished_cases(out);
    kept += done.size();
    const Cli resumed = slosh(fmt::format("study {} --out {}", study.string(), out.string()), d.path);
    INFO("kill " << k << " after " << ms << " ms; resumed:\n" << resumed.out << resumed.err);
    REQUIRE(resumed.code == 0);
    for (const auto& c : done) CHECK(resumed.out.find(c + ": skipped") != std::string::npos);
    const Tree got = stable_tree(out);
    INFO("differences:" << differences(want, got));
    CHECK(got == want);
    fs::remove_all(out);
  }
  WARN(struck << " of 20 kills struck a running study; the resumes skipped " << kept << " finished cases");
  CHECK(struck >= 10);
}

TEST_CASE("faults: an optimization killed at 5 seeded moments resumes to the same journal, best design and "
          "summary",
          "[slow][faults]") {
  TempDir d("slosh_faults_");
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(slosh(fmt::format("optimize {} --out {} --quiet", kOptimization.string(), (d / "whole").string()), d.path)
              .code == 0);
  const double whole = seconds_since(t0);
  const Tree want = stable_tree(d / "whole");
  REQUIRE(want.count("best.yaml"));
  REQUIRE(want.count("journal.jsonl"));

  std::mt19937 rng(2020);
  int struck = 0;
  for (int k = 0; k < 5; ++k) {
    const fs::path out = d / fmt::format("k{}", k);
    const int ms = std::uniform_int_distribution<int>(0, static_cast<int>(1000 * whole))(rng);
    const pid_t pid = spawn(fmt::format("optimize {} --out {} --quiet", kOptimization.string(), out.string()), d / "kill.log");
    struck += kill_after(pid, ms) ? 1 : 0;
    const Cli resumed = slosh(fmt::format("optimize {} --out {} --quiet", kOptimization.string(), out.string()), d.path);
    INFO("kill " << k << " after " << ms << " ms; resumed:\n" << resumed.out << resumed.err);
    REQUIRE(resumed.code == 0);
    const Tree got = stable_tree(out);
    INFO("differences:" << differences(want, got));
    CHECK(got == want);
  }
  WARN(struck << " of 5 kills struck a running optimization");
  CHECK(struck >= 3);
}

TEST_CASE("faults: a full disk at any write fails a run in one line naming the file and leaves the previous "
          "outputs",
          "[slow][faults]") {
  TempDir d("slosh_faults_");
  std::mt19937 rng(1919);
  std::set<std::string> named;
  int disks = 0;
  // With VTK snapshots (most of the bytes) and without (histories and summary only).
  for (const double snapshot_every : {0.2, 0.0}) {
    const fs::path old_scene = d.write("old.yaml", run_scene(0.4, snapshot_every));
    const fs::path new_scene = d.write("new.yaml", run_scene(0.6, snapshot_every));
    const fs::path disk = d / fmt::format("disk{}", disks), out = disk / "out", ref = d / fmt::format("ref{}", disks);
    fs::create_directories(disk);
    REQUIRE(slosh(fmt::format("run {} --out {} --no-progress", new_scene.string(), ref.string()), d.path).code == 0);
    const Tree fresh = stable_tree(ref);
    REQUIRE(slosh(fmt::format("run {} --out {} --no-progress", old_scene.string(), out.string()), d.path).code == 0);
    const Tree old = raw_tree(out);

    // Budgets below the new outputs' size: each run must fail somewhere. Not
    // up to the last byte: summary.json's wall times are a few bytes longer
    // or shorter from run to run.
    const long long size = static_cast<long long>(total_bytes(raw_tree(ref))) - 100;
    std::vector<long long> budgets = {0, 1, size};
    for (int k = 0; k < 6; ++k) budgets.push_back(std::uniform_int_distribution<long long>(0, size)(rng));
    for (const long long b : budgets) {
      ++disks;
      const Cli c = slosh(fmt::format("run {} --out {} --no-progress", new_scene.string(), out.string()), d.path,
                          full_disk(disk, b));
      INFO("budget " << b << " of " << size << " bytes: exit " << c.code << ", stderr: " << c.err);
      CHECK(c.code != 0);
      CHECK(one_line(c.err));
      CHECK(c.err.find("No space left on device") != std::string::npos);
      CHECK(c.err.find(disk.string()) != std::string::npos);  // names the file
      CHECK(raw_tree(out) == old);
      CHECK_FALSE(fs::exists(studies::staging_folder(out)));
      const auto q = c.err.find('\'');
      if (q != std::string::npos) named.insert(fs::path(c.err.substr(q + 1, c.err.find('\'', q + 1) - q - 1)).filename());
    }
    // With room again, the same command gives the complete new outputs.
    REQUIRE(slosh(fmt::format("run {} --out {} --no-progress", new_scene.string(), out.string()), d.path).code == 0);
    CHECK(stable_tree(out) == fresh);
  }
  WARN(disks << " full disks; the files they filled up at:" << [&] {
    std::string s;
    for (const auto& n : named) s += " " + n;
    return s;
  }());
  CHECK(named.size() >= 3);
}

TEST_CASE("faults: a study and an optimization stopped by a full disk resume to the uninterrupted outputs",
          "[slow][faults]") {
  TempDir d("slosh_faults_");
  const fs::path study = d.write("study.yaml", kStudy);
  REQUIRE(slosh(fmt::format("study {} --out {} --quiet", study.string(), (d / "s_whole").string()), d.path).code == 0);
  REQUIRE(slosh(fmt::format("optimize {} --out {} --quiet", kOptimization.string(), (d / "o_whole").string()), d.path)
              .code == 0);
  struct Job {
    std::string name, command;
    fs::path whole;
  };
  const std::vector<Job> jobs = {
      {"study", fmt::format("study {} --quiet", study.string()), d / "s_whole"},
      {"optimize", fmt::format("optimize {} --quiet", kOptimization.string()), d / "o_whole"},
  };
  std::mt19937 rng(2021);
  for (const Job& job : jobs) {
    const Tree want = stable_tree(job.whole);
    const long long size = static_cast<long long>(total_bytes(raw_tree(job.whole))) - 100;  // as above
    for (int k = 0; k < 3; ++k) {
      const fs::path disk = d / fmt::format("{}_disk{}", job.name, k), out = disk / "out";
      fs::create_directories(disk);
      const long long b = std::uniform_int_distribution<long long>(0, size)(rng);
      const Cli full = slosh(fmt::format("{} --out {}", job.command, out.string()), d.path, full_disk(disk, b));
      INFO(job.name << ", budget " << b << " of " << size << " bytes: exit " << full.code << ", stderr: " << full.err);
      CHECK(full.code != 0);
      CHECK(one_line(full.err));
      CHECK(full.err.find("No space left on device") != std::string::npos);
      CHECK(full.err.find(disk.string()) != std::string::npos);
      const Cli resumed = slosh(fmt::format("{} --out {}", job.command, out.string()), d.path);
      REQUIRE(resumed.code == 0);
      const Tree got = stable_tree(out);
      INFO("differences:" << differences(want, got));
      CHECK(got == want);
    }
  }
}

TEST_CASE("faults: run, study and optimize refuse a read-only folder in one line and change nothing",
          "[slow][faults]") {
  TempDir d("slosh_faults_");
  // Root writes through permission bits: the commands run as nobody then.
  const std::string as_user = ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups" : "";
  // Nobody must reach the program and every file it reads: a clone in root's
  // home (mode 700) is out of its reach, so they are copied under d, the
  // optimization beside the study file its base names, as in the source tree.
  const fs::path binary = d / "bin" / "slosh";
  const fs::path optimization = d / "tests" / "data" / "optimize_tiny.yaml";
  for (const auto& [from, to] : {std::pair{fs::path(SLOSH_BINARY), binary},
                                 std::pair{kOptimization, optimization},
                                 std::pair{kSource / "studies" / "paper" / "table4.yaml",
                                           d / "studies" / "paper" / "table4.yaml"}}) {
    fs::create_directories(to.parent_path());
    fs::copy_file(from, to);
  }
  const fs::path scene = d.write("scene.yaml", run_scene(0.2)), study = d.write("study.yaml", kStudy);
  const fs::path ro = d / "ro";
  fs::create_directories(ro);
  REQUIRE(slosh(fmt::format("run {} --out {} --no-progress", scene.string(), (ro / "run").string()), d.path).code == 0);
  fs::permissions(d.path, fs::perms::all, fs::perm_options::add);  // nobody writes its logs here
  fs::permissions(ro / "run", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                  fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                          fs::perms::others_read | fs::perms::others_exec);
  const Tree before = raw_tree(ro);
  struct Try {
    std::string what, args, names;
  };
  const std::vector<Try> tries = {
      {"a run over an earlier run in a read-only folder",
       fmt::format("run {} --out {} --no-progress", scene.string(), (ro / "run").string()), (ro / "run").string()},
      {"a run into a new folder in a read-only one",
       fmt::format("run {} --out {} --no-progress", scene.string(), (ro / "new").string()), (ro / "new").string()},
      {"a study into a read-only folder", fmt::format("study {} --out {} --quiet", study.string(), ro.string()),
       ro.string()},
      {"an optimization into a new folder in a read-only one",
       fmt::format("optimize {} --out {} --quiet", optimization.string(), (ro / "opt").string()),
       (ro / "opt").string()},
  };
  for (const Try& t : tries) {
    const Cli c = test_support::slosh_cli("--threads 1 " + t.args, d.path, as_user, binary);
    INFO(t.what << ": exit " << c.code << ", stderr: " << c.err);
    CHECK(c.code != 0);
    CHECK(one_line(c.err));
    CHECK(c.err.find(t.names) != std::string::npos);
    CHECK(raw_tree(ro) == before);
    CHECK(test_support::dir_entries(ro) == std::vector<std::string>{"run"});
  }
  fs::permissions(ro, fs::perms::owner_all, fs::perm_options::add);
  fs::permissions(ro / "run", fs::perms::owner_all, fs::perm_options::add);
}

TEST_CASE("faults: a real full file system (a 128 KiB tmpfs) fails a run and a study in one line, leaving no "
          "partial file",
          "[slow][faults]") {
  TempDir d("slosh_faults_");
  const fs::path mnt = d / "mnt";
  fs::create_directories(mnt);
  if (std::system(fmt::format("mount -t tmpfs -o size=128k slosh_faults {} 2>/dev/null", mnt.string()).c_str()) != 0) {
    WARN("cannot mount a tmpfs here (needs root and CAP_SYS_ADMIN): the LD_PRELOAD full-disk tests stand alone");
    return;
  }
  struct Unmount {
    fs::path m;
    ~Unmount() { [[maybe_unused]] const int rc = std::system(fmt::format("umount {}", m.string()).c_str()); }
  } unmount{mnt};
  // Both write more than 128 KiB: the run's snapshots, the study's three cases (185 KB).
  const fs::path scene = d.write("scene.yaml", run_scene(1.0)), study = d.write("study.yaml", kStudy);
  for (const std::string& cmd : {fmt::format("run {} --out {} --no-progress", scene.string(), (mnt / "run").string()),
                                 fmt::format("study {} --out {} --quiet", study.string(), (mnt / "study").string())}) {
    const Cli c = slosh(cmd, d.path);
    INFO(cmd << ": exit " << c.code << ", stderr: " << c.err);
    CHECK(c.code != 0);
    CHECK(one_line(c.err));
    CHECK(c.err.find("No space left on device") != std::string::npos);
    CHECK(c.err.find(mnt.string()) != std::string::npos);
    for (const auto& [name, bytes] : raw_tree(mnt)) {
      INFO("left on the full disk: " << name);
      CHECK_FALSE(name.ends_with(".part"));
    }
  }
}
