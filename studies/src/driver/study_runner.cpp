// Running a study's cases into one folder, resumably: the cases resolved
// before anything is written, each run or skipped (case_folder.cpp), side by
// side on threads or farmed out over MPI ranks, and the summary rewritten
// after each (study_summary.cpp).
#include "studies/study_runner.hpp"
#include "studies/cluster.hpp"
#include "studies/ensemble.hpp"

#include <fcntl.h>
#include <omp.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>
#include <utility>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include "geometry/build.hpp"
#include "geometry/layout.hpp"
#include "sph/csv.hpp"
#include "sph/io.hpp"
#include "studies/scene_record.hpp"
#include "study_lock.hpp"

namespace studies {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace {

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02}m{:02}s", t / 3600, (t % 3600) / 60, t % 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{:.1f}s", s);
}

}  // namespace

namespace {

using Log = std::function<void(const std::string&)>;

std::string busy_reason(const std::vector<int>& busy) {
  return fmt::format("being written by process {}", fmt::join(busy, ", "));
}

// The study's cases resolved to scenes, before anything is written.
struct ResolvedCases {
  std::vector<bool> selected;
  std::vector<std::size_t> order;      // the selected cases' indices, in study order
  std::vector<geometry::Scene> scenes;
  std::vector<std::string> invalid;    // why an unselected case cannot be resolved; empty when it can
  std::vector<std::string> hashes;     // empty for an invalid case
  // Of the selected cases, for ranks that run them elsewhere (cluster.hpp):
  std::vector<std::string> documents;  // the scene document, overrides applied, as YAML text
  std::vector<double> cost;            // particles x steps, the farm's longest-first order
};

ResolvedCases resolve_cases(const Study& st, const StudyRunOptions& opt) {
  // The selection, in study order; unknown names throw (listing the cases).
  std::set<std::string> wanted;
  for (const auto& c : opt.cases) {
    (void)case_document(st, c);
    wanted.insert(c);
  }
  const std::size_t ncase = st.case_names.size();
  ResolvedCases rc;
  rc.selected.resize(ncase);
  for (std::size_t i = 0; i < ncase; ++i) rc.selected[i] = opt.cases.empty() || wanted.count(st.case_names[i]);
  // A selected case that cannot be resolved or built is an error before
  // anything is written; an unselected one only gets a row saying why (an
  // override meant for some cases may not suit the others).
  rc.scenes.resize(ncase);
  rc.invalid.resize(ncase);
  rc.documents.resize(ncase);
  rc.cost.resize(ncase);
  for (std::size_t i = 0; i < ncase; ++i) {
    try {
      rc.scenes[i] = load_study_case(st, st.case_names[i], opt.overrides);
      if (rc.selected[i]) {
        rc.cost[i] = geometry::planned_particle_steps(rc.scenes[i]);
        if (cluster::farming()) {
          YAML::Node doc = case_document(st, st.case_names[i]);
          geometry::apply_overrides(doc, opt.overrides);
          rc.documents[i] = YAML::Dump(doc);
        }
      }
    } catch (const std::exception& e) {
      if (rc.selected[i]) throw;
      rc.invalid[i] = one_line(e.what());
    }
  }
  rc.hashes.resize(ncase);
  for (std::size_t i = 0; i < ncase; ++i)
    if (rc.invalid[i].empty()) rc.hashes[i] = scene_hash(rc.scenes[i]);
  for (std::size_t i = 0; i < ncase; ++i)
    if (rc.selected[i]) rc.order.push_back(i);
  return rc;
}

// One study's run over its resolved cases: the summary rows of every case and
// the outcome of each selected one, guarded by one mutex while cases run side
// by side.
class CaseRunner {
 public:
  CaseRunner(const Study& st, const StudyRunOptions& opt, const ResolvedCases& rc, Log log)
      : st_(st), opt_(opt), rc_(rc), log_(std::move(log)) {}

  StudyRunResult dry_run() const {
    StudyRunResult res;
    for (std::size_t k = 0; k < rc_.order.size(); ++k) {
      const std::size_t i = rc_.order[k];
      std::vector<int> busy;
      const CaseState cs = state_of(i, busy);
      CaseOutcome o{st_.case_names[i], rc_.hashes[i], "", cs.status, cs.reason, "", cs.wall_seconds};
      if (!busy.empty()) {
        o.action = "busy";
        o.reason = busy_reason(busy);
        ++res.busy;
      } else {
        o.action = cs.done ? "would skip" : "would run";
      }
      log_(fmt::format("{}: {}, {} (scene {})", tag(k), o.action, o.reason, rc_.hashes[i]));
      res.cases.push_back(o);
    }
    return res;
  }

  StudyRunResult run() {
    prepare_output_dir(opt_.out);
    const StudyLock lock(opt_.out);
    const std::vector<std::size_t> to_run = take_stock();
    write_summaries();
    run_all(to_run);
    StudyRunResult res = tally();
    res.summary_csv = opt_.out / "summary.csv";
    res.summary_json = opt_.out / "summary.json";
    return res;
  }

 private:
  // summary.csv/json, and ensemble.csv/json when the study has ensembles.
  // Called with mu_ held where cases run in parallel.
  void write_summaries() {
    write_study_summary(opt_.out, st_, opt_.overrides, rows_);
    if (std::any_of(rows_.begin(), rows_.end(), [](const ojson& r) { return r.contains("ensemble"); }))
      write_ensemble_summary(opt_.out, st_, rows_, rc_.scenes);
  }

  std::string tag(std::size_t k) const {
    return fmt::format("[{}/{}] {}", k + 1, rc_.order.size(), st_.case_names[rc_.order[k]]);
  }

  CaseState state_of(std::size_t i, std::vector<int>& busy) const {
    const fs::path dir = opt_.out / st_.case_names[i];
    busy = processes_writing(dir);
    return case_state(dir, rc_.hashes[i]);
  }

  // Every case's row as its folder stands, and each selected case skipped,
  // left alone (busy) or to run; returns the positions (in order) to run.
  std::vector<std::size_t> take_stock() {
    const std::size_t ncase = st_.case_names.size();
    rows_.assign(ncase, ojson());
    outcome_.assign(ncase, CaseOutcome());
    std::vector<std::size_t> to_run;
    for (std::size_t i = 0; i < ncase; ++i) {
      const std::string& name = st_.case_names[i];
      if (!rc_.invalid[i].empty()) {
        rows_[i] = ojson{{"case", name}, {"status", "invalid"}, {"diagnosis", rc_.invalid[i]}};
        continue;
      }
      std::vector<int> busy;
      CaseState cs = state_of(i, busy);
      if (!busy.empty()) cs.done = false;
      const fs::path dir = opt_.out / name;
      try {
        rows_[i] = case_row(name, rc_.scenes[i], dir, !busy.empty() ? "busy" : cs.done ? cs.status : "pending");
      } catch (const std::exception& e) {
        // A finished-looking folder whose histories cannot be read is not done.
        cs.done = false;
        cs.reason = one_line(e.what());
        rows_[i] = case_row(name, rc_.scenes[i], dir, "pending");
      }
      if (!rc_.selected[i]) continue;
      const std::size_t k =
          static_cast<std::size_t>(std::find(rc_.order.begin(), rc_.order.end(), i) - rc_.order.begin());
      if (sort_case(i, k, cs, busy)) to_run.push_back(k);
    }
    return to_run;
  }

  // The outcome of selected case i (at position k) before anything runs;
  // true when it is to run.
  bool sort_case(std::size_t i, std::size_t k, const CaseState& cs, const std::vector<int>& busy) {
    CaseOutcome& o = outcome_[i];
    o.name = st_.case_names[i];
    o.scene_hash = rc_.hashes[i];
    o.reason = cs.reason;
    if (!busy.empty()) {
      o.action = "busy";
      o.reason = busy_reason(busy);
      log_(fmt::format("{}: busy, {}; left alone", tag(k), o.reason));
      return false;
    }
    if (!cs.done) return true;
    o.action = "skipped";
    o.status = cs.status;
    o.seconds = cs.wall_seconds;
    o.diagnosis = rows_[i].value("diagnosis", std::string());
    log_(fmt::format("{}: skipped, {} earlier (run took {})", tag(k), cs.status, duration(cs.wall_seconds)));
    return false;
  }

  // The cases at positions to_run, one at a time on this thread or
  // opt.parallel_cases side by side; the first failure stops the rest and is
  // rethrown.
  void run_all(const std::vector<std::size_t>& to_run) {
    if (cluster::farming() && !to_run.empty()) {
      farm_all(to_run);
      return;
    }
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    const bool serial = opt_.parallel_cases == 1 || to_run.size() <= 1;
    auto worker = [&]() {
      if (opt_.threads_per_case > 0) omp_set_num_threads(opt_.threads_per_case);
      while (true) {
        {
          std::lock_guard<std::mutex> g(mu_);
          if (failure) return;
        }
        const std::size_t q = next.fetch_add(1);
        if (q >= to_run.size()) return;
        try {
          run_case(to_run[q], serial);
        } catch (...) {
          std::lock_guard<std::mutex> g(mu_);
          if (!failure) failure = std::current_exception();
          return;
        }
      }
    };
    if (serial) {
      // The worker runs on the caller's thread: give the caller its own
      // OpenMP setting back afterwards.
      const int before = omp_get_max_threads();
      worker();
      if (opt_.threads_per_case > 0) omp_set_num_threads(before);
    } else {
      std::vector<std::thread> pool;
      const int nt = std::min<int>(opt_.parallel_cases, static_cast<int>(to_run.size()));
      for (int w = 0; w < nt; ++w) pool.emplace_back(worker);
      for (auto& th : pool) th.join();
    }
    if (failure) std::rethrow_exception(failure);
  }

  // Under MPI (cluster.hpp): the cases over this rank's local slot and the
  // other ranks, costliest first; the bookkeeping stays here, on rank 0.
  void farm_all(const std::vector<std::size_t>& to_run) {
    const int threads = opt_.threads_per_case > 0 ? opt_.threads_per_case : omp_get_max_threads();
    const fs::path base_dir = fs::absolute(st_.file).parent_path();
    std::vector<cluster::Job> jobs(to_run.size());
    std::vector<std::size_t> order(to_run.size());
    for (std::size_t q = 0; q < to_run.size(); ++q) {
      const std::size_t i = rc_.order[to_run[q]];
      jobs[q] = {rc_.documents[i], base_dir.string(), (opt_.out / st_.case_names[i]).string(), rc_.hashes[i], threads,
                 true, {}};
      order[q] = q;
    }
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return rc_.cost[rc_.order[to_run[a]]] > rc_.cost[rc_.order[to_run[b]]];
    });
    cluster::farm(
        jobs, order, [&](std::size_t q) { return begin_case(to_run[q]); },
        [&](std::size_t q) {
          RunOptions ro;
          ro.out = jobs[q].out;
          ro.progress = false;
          return cluster::run_job_here(rc_.scenes[rc_.order[to_run[q]]], ro, threads);
        },
        [&](std::size_t q, const cluster::JobResult& res) {
          end_case(to_run[q], res.status == "completed" ? RunStatus::completed : RunStatus::unstable, res.diagnosis,
                   res.wall_seconds, fmt::format(" on rank {}", res.rank));
        });
  }

  // Run the case at position k into its folder, unless another
  // process has started writing there; the summary is rewritten after it.
  void run_case(std::size_t k, bool serial) {
    if (!begin_case(k)) return;
    // An old scene's outputs stay until the new run replaces the folder
    // whole (run_scene), so they never mix with the new run's files.
    RunOptions ro;
    ro.out = opt_.out / st_.case_names[rc_.order[k]];
    ro.progress = opt_.progress && serial;
    const RunResult r = run_scene(rc_.scenes[rc_.order[k]], ro);
    end_case(k, r.status, r.diagnosis, r.wall_seconds, "");
  }

  // Before the case at position k runs: false (and reported busy) when
  // another process has started writing its folder since the stock-taking,
  // e.g. a slosh run started by hand while earlier cases ran.
  bool begin_case(std::size_t k) {
    const std::size_t i = rc_.order[k];
    const fs::path dir = opt_.out / st_.case_names[i];
    const std::vector<int> busy = processes_writing(dir);
    std::lock_guard<std::mutex> g(mu_);
    if (!busy.empty()) {
      CaseOutcome& o = outcome_[i];
      o.action = "busy";
      o.reason = busy_reason(busy);
      rows_[i]["status"] = "busy";
      write_summaries();
      log_(fmt::format("{}: busy, {}; left alone", tag(k), o.reason));
      return false;
    }
    log_(fmt::format("{}: running ({})", tag(k), outcome_[i].reason));
    return true;
  }

  // After it ran (where: " on rank N" under MPI, else empty): its row from
  // its folder, the summaries rewritten.
  void end_case(std::size_t k, RunStatus status, const std::string& diagnosis, double seconds,
                const std::string& where) {
    const std::size_t i = rc_.order[k];
    const std::string& name = st_.case_names[i];
    std::lock_guard<std::mutex> g(mu_);
    CaseOutcome& o = outcome_[i];
    o.action = "ran";
    o.status = to_string(status);
    o.diagnosis = diagnosis;
    o.seconds = seconds;
    rows_[i] = case_row(name, rc_.scenes[i], opt_.out / name, to_string(status));
    write_summaries();
    log_(fmt::format("{}: ran{}, {} in {}{}", tag(k), where, to_string(status), duration(seconds),
                     status == RunStatus::completed ? "" : ": " + diagnosis));
  }

  StudyRunResult tally() const {
    StudyRunResult res;
    for (std::size_t i : rc_.order) {
      const CaseOutcome& o = outcome_[i];
      res.cases.push_back(o);
      if (o.action == "ran") ++res.ran;
      if (o.action == "skipped") ++res.skipped;
      if (o.action == "busy") ++res.busy;
      if (o.status == "unstable") ++res.unstable;
    }
    return res;
  }

  const Study& st_;
  const StudyRunOptions& opt_;
  const ResolvedCases& rc_;
  Log log_;
  std::vector<ojson> rows_;
  std::vector<CaseOutcome> outcome_;
  std::mutex mu_;
};

}  // namespace

StudyRunResult run_cases(const Study& st, const StudyRunOptions& opt) {
  Log log = opt.log ? opt.log : [](const std::string& s) {
    std::printf("%s\n", s.c_str());
    std::fflush(stdout);
  };
  if (opt.out.empty()) throw std::runtime_error("study: no output folder");
  if (opt.parallel_cases < 1)
    throw std::runtime_error(fmt::format("--parallel-cases = {}: must be >= 1", opt.parallel_cases));
  // Each case that asks for replicas runs as its members (docs/ensembles.md).
  const ExpandedStudy ex = expand_replicas(st, opt.cases, opt.overrides);
  StudyRunOptions o = opt;
  o.cases = ex.selection;
  const ResolvedCases rc = resolve_cases(ex.study, o);
  CaseRunner runner(ex.study, o, rc, std::move(log));
  return o.dry_run ? runner.dry_run() : runner.run();
}

}  // namespace studies
