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

// One slosh study per output folder at a time: two would pick the same
// pending case and write into each other's files. flock is released by the
// kernel when the process dies, so a killed study never blocks its restart.
class StudyLock {
 public:
  explicit StudyLock(const fs::path& dir) {
    const fs::path p = dir / ".slosh-study.lock";
    fd_ = ::open(p.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw std::runtime_error(fmt::format("output folder {}: cannot create {} ({})", dir.string(), p.filename().string(),
                                           std::strerror(errno)));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw std::runtime_error(
          fmt::format("output folder {}: another slosh study is running there (it holds {})", dir.string(), p.string()));
    }
  }
  ~StudyLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  StudyLock(const StudyLock&) = delete;
  StudyLock& operator=(const StudyLock&) = delete;

 private:
  int fd_ = -1;
};

std::string csv_cell(const ojson& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return fmt::format("{}", v.get<long long>());
  if (v.is_number_unsigned()) return fmt::format("{}", v.get<unsigned long long>());
  // Shortest text that reads back to the same double: two runs with equal
  // results give equal files, and nothing is lost to rounding.
  if (v.is_number_float()) return fmt::format("{}", v.get<double>());
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::vector<std::string> columns_of(const std::vector<ojson>& rows) {
  std::vector<std::string> cols;
  std::set<std::string> seen;
  for (const auto& r : rows)
    for (const auto& [k, v] : r.items())
      if (seen.insert(k).second) cols.push_back(k);
  return cols;
}

// The peak statistics columns of one history.
void put_series(ojson& row, const std::string& name, const std::vector<double>& t, const std::vector<double>& v,
                double period, const PeakSettings& ps) {
  const nlohmann::json j = peak_summary(t, v, period, ps);
  auto put = [&](const std::string& prefix, const nlohmann::json& src) {
    const bool has = src.is_object() && src.contains("peaks");
    row[prefix + "_peaks"] = has ? ojson(src["peaks"].size()) : ojson(nullptr);
    row[prefix + "_mean_peak"] = has ? ojson(src["mean_peak"].get<double>()) : ojson(nullptr);
    row[prefix + "_max_peak"] = has ? ojson(src["max_peak"].get<double>()) : ojson(nullptr);
    row[prefix + "_double_peaks"] = has ? ojson(src["double_peaks"].get<int>()) : ojson(nullptr);
    row[prefix + "_largest"] = has && src.contains("largest") ? ojson(src["largest"].get<double>()) : ojson(nullptr);
  };
  put(name, j);
  put(name + "_filtered", j.is_object() && j.contains("filtered") ? j["filtered"] : nlohmann::json());
}

nlohmann::json read_json(const fs::path& p, std::string& why) {
  std::ifstream f(p);
  if (!f) {
    why = "no summary.json";
    return nullptr;
  }
  try {
    return nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception&) {
    why = "summary.json does not parse (truncated?)";
    return nullptr;
  }
}

}  // namespace

CaseState case_state(const fs::path& dir, const std::string& hash) {
  CaseState st;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    st.reason = "no case folder";
    return st;
  }
  std::string why;
  const nlohmann::json s = read_json(dir / "summary.json", why);
  if (s.is_null()) {
    st.reason = why;
    return st;
  }
  if (!s.is_object() || !s.contains("scene_hash") || !s["scene_hash"].is_string()) {
    st.reason = "summary.json has no scene_hash";
    return st;
  }
  const std::string have = s["scene_hash"].get<std::string>();
  if (have != hash) {
    st.reason = fmt::format("scene changed (hash {} in summary.json, {} now)", have, hash);
    return st;
  }
  const std::string status = s.contains("status") && s["status"].is_string() ? s["status"].get<std::string>() : "";
  if (status != "completed" && status != "unstable") {
    st.reason = fmt::format("status '{}' is not a finished run", status);
    return st;
  }
  for (const char* f : {"probes.csv", "gauges.csv", "loads.csv"})
    if (!fs::is_regular_file(dir / f, ec)) {
      st.reason = fmt::format("{} missing", f);
      return st;
    }
  st.done = true;
  st.status = status;
  st.wall_seconds = s.value("wall_seconds", 0.0);
  st.reason = fmt::format("finished ({})", status);
  return st;
}

std::vector<int> processes_writing(const fs::path& dir) {
  std::vector<int> pids;
  std::error_code ec;
  // A run writes into its staging folder until it ends (run.hpp).
  std::vector<std::string> roots;
  for (const fs::path& d : {dir, staging_folder(dir)})
    if (fs::exists(d, ec)) roots.push_back(fs::weakly_canonical(d, ec).string() + "/");
  if (roots.empty()) return pids;
  const int self = static_cast<int>(::getpid());
  for (const auto& e : fs::directory_iterator("/proc", fs::directory_options::skip_permission_denied, ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const int pid = std::atoi(name.c_str());
    if (pid == self) continue;
    std::error_code ec2;
    for (const auto& fd : fs::directory_iterator(e.path() / "fd", fs::directory_options::skip_permission_denied, ec2)) {
      std::error_code ec3;
      const fs::path target = fs::read_symlink(fd.path(), ec3);
      const bool inside = !ec3 && std::any_of(roots.begin(), roots.end(), [&](const std::string& r) {
        return target.string().rfind(r, 0) == 0;
      });
      if (inside) {
        pids.push_back(pid);
        break;
      }
    }
  }
  return pids;
}

History read_history(const fs::path& csv) {
  const sph::io::CsvTable table = sph::io::CsvTable::read(csv);
  if (table.header().empty()) throw std::runtime_error(fmt::format("{}: empty", csv.string()));
  if (table.header()[0] != "t")
    table.fail(table.header_line(), fmt::format("first column is '{}', expected t", table.header()[0]));
  History h;
  h.names.assign(table.header().begin() + 1, table.header().end());
  h.t = table.numbers(0);
  for (std::size_t k = 1; k < table.width(); ++k) h.values.push_back(table.numbers(k));
  return h;
}

namespace {

// The run's own facts from its summary.json (s), when it finished.
void put_run_facts(ojson& row, const nlohmann::json& s, bool done, const std::string& status) {
  auto fact = [&](const char* key) -> ojson {
    if (!done || !s.contains(key)) return nullptr;
    return ojson::parse(s[key].dump());
  };
  row["particles"] = fact("particles");
  row["steps"] = fact("steps");
  row["t_end"] = fact("t_end");
  row["wall_seconds"] = fact("wall_seconds");
  // Particles the solid guard moved. A run that completed before the guard
  // existed has no count, and by construction the guard would have moved
  // none in it.
  if (done && s.contains("health") && s["health"].contains("guarded"))
    row["guarded"] = ojson::parse(s["health"]["guarded"].dump());
  else
    row["guarded"] = status == "completed" ? ojson(0) : ojson(nullptr);
}

// What the scene says: motion, filling, excitation period, baffles and their material.
void put_scene_facts(ojson& row, const geometry::Scene& scene, double period) {
  row["motion"] = geometry::to_string(scene.motion.type);
  row["amplitude_deg"] = scene.motion.amplitude_deg;
  row["omega"] = scene.motion.omega;
  row["depth"] = scene.fluid.depth ? ojson(*scene.fluid.depth) : ojson(nullptr);
  row["filling"] = scene.fluid.depth ? ojson(*scene.fluid.depth / scene.tank.height) : ojson(nullptr);
  row["period"] = period;
  row["filter_hz"] = scene.peak_filter_hz;
  std::string types;
  for (const auto& b : scene.baffles) {
    if (!types.empty()) types += '+';
    types += b.type;
  }
  row["baffles"] = types.empty() ? "none" : types;
  const geometry::Material m = geometry::material(scene);
  row["baffle_area"] = m.area;
  row["baffle_length"] = m.length;
}

// The peak statistics of every probe and load history the run wrote.
void put_peak_columns(ojson& row, const geometry::Scene& scene, const fs::path& dir, double period) {
  const PeakSettings ps = peak_settings(scene);
  const History probes = read_history(dir / "probes.csv");
  for (std::size_t k = 0; k < probes.names.size(); ++k)
    put_series(row, probes.names[k], probes.t, probes.values[k], period, ps);
  const History loads = read_history(dir / "loads.csv");
  std::set<std::string> vector_loads;  // baffle components: they push both ways
  for (const auto& b : scene.baffles) {
    vector_loads.insert(b.name + "_fx");
    vector_loads.insert(b.name + "_fy");
  }
  for (std::size_t k = 0; k < loads.names.size(); ++k) {
    const std::string& name = loads.names[k];
    put_series(row, name, loads.t, loads.values[k], period, ps);
    if (vector_loads.count(name)) {
      // The liquid strikes a baffle from both sides in each period; the
      // impact peaks of the negated history are those of the other side.
      std::vector<double> neg(loads.values[k].size());
      std::transform(loads.values[k].begin(), loads.values[k].end(), neg.begin(), [](double x) { return -x; });
      put_series(row, name + "_neg", loads.t, neg, period, ps);
    }
  }
}

}  // namespace

ojson case_row(const std::string& case_name, const geometry::Scene& scene, const fs::path& dir,
               const std::string& status) {
  ojson row;
  row["case"] = case_name;
  row["status"] = status;
  row["scene_hash"] = scene_hash(scene);
  row["dx"] = scene.dx;
  nlohmann::json s;
  const bool done = status == "completed" || status == "unstable";
  if (done) {
    std::ifstream f(dir / "summary.json");
    s = nlohmann::json::parse(f);
  }
  put_run_facts(row, s, done, status);
  const double period = excitation_period(scene);
  put_scene_facts(row, scene, period);
  row["diagnosis"] = done && s.contains("diagnosis") ? s["diagnosis"].get<std::string>() : std::string();
  if (scene.ensemble.perturbed()) {
    // A member "<case>.r<kk>" of <case>'s ensemble (expand_replicas).
    const std::size_t dot = case_name.rfind(".r");
    row["ensemble"] = dot == std::string::npos ? case_name : case_name.substr(0, dot);
    row["replica"] = scene.ensemble.replica;
  }
  if (done) put_peak_columns(row, scene, dir, period);
  return row;
}

std::string rows_to_csv(const std::vector<ojson>& rows) {
  const auto cols = columns_of(rows);
  std::string out;
  for (std::size_t k = 0; k < cols.size(); ++k) {
    if (k) out += ',';
    out += csv_cell(ojson(cols[k]));
  }
  out += '\n';
  for (const auto& r : rows) {
    for (std::size_t k = 0; k < cols.size(); ++k) {
      if (k) out += ',';
      if (r.contains(cols[k])) out += csv_cell(r[cols[k]]);
    }
    out += '\n';
  }
  return out;
}

void write_study_summary(const fs::path& dir, const Study& study, const std::vector<std::string>& overrides,
                         const std::vector<ojson>& rows) {
  sph::io::write_text_atomic(dir / "summary.csv", rows_to_csv(rows));
  ojson j;
  j["study"] = study.name;
  j["file"] = study.file.string();
  j["overrides"] = overrides;
  j["columns"] = columns_of(rows);
  j["cases"] = rows;
  sph::io::write_text_atomic(dir / "summary.json", j.dump(2) + "\n");
}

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
