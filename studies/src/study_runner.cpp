#include "studies/study_runner.hpp"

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
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <fmt/format.h>
#include "geometry/build.hpp"
#include "geometry/layout.hpp"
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
  if (!fs::exists(dir, ec)) return pids;
  const std::string root = fs::weakly_canonical(dir, ec).string() + "/";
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
      if (!ec3 && target.string().rfind(root, 0) == 0) {
        pids.push_back(pid);
        break;
      }
    }
  }
  return pids;
}

History read_history(const fs::path& csv) {
  std::ifstream f(csv);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open", csv.string()));
  History h;
  std::string line;
  if (!std::getline(f, line)) throw std::runtime_error(fmt::format("{}: empty", csv.string()));
  {
    std::stringstream ss(line);
    std::string col;
    bool first = true;
    while (std::getline(ss, col, ',')) {
      if (first) {
        if (col != "t") throw std::runtime_error(fmt::format("{}:1: first column is '{}', expected t", csv.string(), col));
        first = false;
        continue;
      }
      h.names.push_back(col);
    }
  }
  h.values.resize(h.names.size());
  long lineno = 1;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty()) continue;
    const char* p = line.c_str();
    for (std::size_t k = 0; k <= h.names.size(); ++k) {
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(p, &end);
      if (end == p || (*end != ',' && *end != '\0') || (k < h.names.size()) != (*end == ','))
        throw std::runtime_error(fmt::format("{}:{}: expected {} numbers", csv.string(), lineno, h.names.size() + 1));
      if (k == 0)
        h.t.push_back(x);
      else
        h.values[k - 1].push_back(x);
      p = end + (*end == ',' ? 1 : 0);
    }
  }
  return h;
}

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
  row["motion"] = geometry::to_string(scene.motion.type);
  row["amplitude_deg"] = scene.motion.amplitude_deg;
  row["omega"] = scene.motion.omega;
  row["depth"] = scene.fluid.depth ? ojson(*scene.fluid.depth) : ojson(nullptr);
  row["filling"] = scene.fluid.depth ? ojson(*scene.fluid.depth / scene.tank.height) : ojson(nullptr);
  const double period = excitation_period(scene);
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
  row["diagnosis"] = done && s.contains("diagnosis") ? s["diagnosis"].get<std::string>() : std::string();
  if (!done) return row;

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

StudyRunResult run_study(const Study& st, const StudyRunOptions& opt) {
  const auto log = opt.log ? opt.log : [](const std::string& s) {
    std::printf("%s\n", s.c_str());
    std::fflush(stdout);
  };
  if (opt.out.empty()) throw std::runtime_error("study: no output folder");
  if (opt.parallel_cases < 1)
    throw std::runtime_error(fmt::format("--parallel-cases = {}: must be >= 1", opt.parallel_cases));

  // The selection, in study order; unknown names throw (listing the cases).
  std::set<std::string> wanted;
  for (const auto& c : opt.cases) {
    (void)case_document(st, c);
    wanted.insert(c);
  }
  const std::size_t ncase = st.case_names.size();
  std::vector<bool> selected(ncase);
  for (std::size_t i = 0; i < ncase; ++i) selected[i] = opt.cases.empty() || wanted.count(st.case_names[i]);

  // Resolve every case. A selected case that cannot be resolved or built is
  // an error before anything is written; an unselected one only gets a row
  // saying why (an override meant for some cases may not suit the others).
  std::vector<geometry::Scene> scenes(ncase);
  std::vector<std::string> invalid(ncase);
  for (std::size_t i = 0; i < ncase; ++i) {
    try {
      scenes[i] = load_study_case(st, st.case_names[i], opt.overrides);
      if (selected[i]) (void)geometry::build_problem(scenes[i]);
    } catch (const std::exception& e) {
      if (selected[i]) throw;
      invalid[i] = one_line(e.what());
    }
  }
  std::vector<std::string> hashes(ncase);
  for (std::size_t i = 0; i < ncase; ++i)
    if (invalid[i].empty()) hashes[i] = scene_hash(scenes[i]);

  StudyRunResult res;
  std::vector<std::size_t> order;  // selected case indices
  for (std::size_t i = 0; i < ncase; ++i)
    if (selected[i]) order.push_back(i);
  const std::size_t n = order.size();
  auto tag = [&](std::size_t k) { return fmt::format("[{}/{}] {}", k + 1, n, st.case_names[order[k]]); };

  auto state_of = [&](std::size_t i, std::vector<int>& busy) {
    const fs::path dir = opt.out / st.case_names[i];
    busy = processes_writing(dir);
    return case_state(dir, hashes[i]);
  };

  if (opt.dry_run) {
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = order[k];
      std::vector<int> busy;
      const CaseState cs = state_of(i, busy);
      CaseOutcome o{st.case_names[i], hashes[i], "", cs.status, cs.reason, "", cs.wall_seconds};
      if (!busy.empty()) {
        o.action = "busy";
        o.reason = fmt::format("being written by process {}", fmt::join(busy, ", "));
        ++res.busy;
      } else {
        o.action = cs.done ? "would skip" : "would run";
      }
      log(fmt::format("{}: {}, {} (scene {})", tag(k), o.action, o.reason, hashes[i]));
      res.cases.push_back(o);
    }
    return res;
  }

  prepare_output_dir(opt.out);
  const StudyLock lock(opt.out);
  res.summary_csv = opt.out / "summary.csv";
  res.summary_json = opt.out / "summary.json";

  std::vector<ojson> rows(ncase);
  std::vector<CaseOutcome> outcome(ncase);
  std::vector<std::size_t> to_run;  // positions k in order
  for (std::size_t i = 0; i < ncase; ++i) {
    const std::string& name = st.case_names[i];
    const fs::path dir = opt.out / name;
    if (!invalid[i].empty()) {
      rows[i] = ojson{{"case", name}, {"status", "invalid"}, {"diagnosis", invalid[i]}};
      continue;
    }
    std::vector<int> busy;
    CaseState cs = state_of(i, busy);
    if (!busy.empty()) cs.done = false;
    try {
      rows[i] = case_row(name, scenes[i], dir, !busy.empty() ? "busy" : cs.done ? cs.status : "pending");
    } catch (const std::exception& e) {
      // A finished-looking folder whose histories cannot be read is not done.
      cs.done = false;
      cs.reason = one_line(e.what());
      rows[i] = case_row(name, scenes[i], dir, "pending");
    }
    if (!selected[i]) continue;
    CaseOutcome& o = outcome[i];
    o.name = name;
    o.scene_hash = hashes[i];
    o.reason = cs.reason;
    const std::size_t k = static_cast<std::size_t>(std::find(order.begin(), order.end(), i) - order.begin());
    if (!busy.empty()) {
      o.action = "busy";
      o.reason = fmt::format("being written by process {}", fmt::join(busy, ", "));
      log(fmt::format("{}: busy, {}; left alone", tag(k), o.reason));
    } else if (cs.done) {
      o.action = "skipped";
      o.status = cs.status;
      o.seconds = cs.wall_seconds;
      o.diagnosis = rows[i].value("diagnosis", std::string());
      log(fmt::format("{}: skipped, {} earlier (run took {})", tag(k), cs.status, duration(cs.wall_seconds)));
    } else {
      to_run.push_back(k);
    }
  }
  write_study_summary(opt.out, st, opt.overrides, rows);

  std::mutex mu;
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  const bool serial = opt.parallel_cases == 1 || to_run.size() <= 1;
  auto worker = [&]() {
    if (opt.threads_per_case > 0) omp_set_num_threads(opt.threads_per_case);
    while (true) {
      {
        std::lock_guard<std::mutex> g(mu);
        if (failure) return;
      }
      const std::size_t q = next.fetch_add(1);
      if (q >= to_run.size()) return;
      const std::size_t k = to_run[q];
      const std::size_t i = order[k];
      const std::string& name = st.case_names[i];
      const fs::path dir = opt.out / name;
      try {
        // Checked again here: a slosh run may have been started by hand into
        // this folder while earlier cases ran.
        const std::vector<int> busy = processes_writing(dir);
        if (!busy.empty()) {
          std::lock_guard<std::mutex> g(mu);
          CaseOutcome& o = outcome[i];
          o.action = "busy";
          o.reason = fmt::format("being written by process {}", fmt::join(busy, ", "));
          rows[i]["status"] = "busy";
          write_study_summary(opt.out, st, opt.overrides, rows);
          log(fmt::format("{}: busy, {}; left alone", tag(k), o.reason));
          continue;
        }
        {
          std::lock_guard<std::mutex> g(mu);
          log(fmt::format("{}: running ({})", tag(k), outcome[i].reason));
        }
        // What an earlier attempt left (partial histories, an old scene's
        // outputs) must not mix with the new run's files.
        std::error_code ec;
        fs::remove_all(dir, ec);
        if (ec)
          throw std::runtime_error(
              fmt::format("case folder {}: cannot remove old outputs ({})", dir.string(), ec.message()));
        RunOptions ro;
        ro.out = dir;
        ro.progress = opt.progress && serial;
        const RunResult r = run_scene(scenes[i], ro);
        std::lock_guard<std::mutex> g(mu);
        CaseOutcome& o = outcome[i];
        o.action = "ran";
        o.status = to_string(r.status);
        o.diagnosis = r.diagnosis;
        o.seconds = r.wall_seconds;
        rows[i] = case_row(name, scenes[i], dir, to_string(r.status));
        write_study_summary(opt.out, st, opt.overrides, rows);
        log(fmt::format("{}: ran, {} in {}{}", tag(k), to_string(r.status), duration(r.wall_seconds),
                        r.status == RunStatus::completed ? "" : ": " + r.diagnosis));
      } catch (...) {
        std::lock_guard<std::mutex> g(mu);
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
    if (opt.threads_per_case > 0) omp_set_num_threads(before);
  } else {
    std::vector<std::thread> pool;
    const int nt = std::min<int>(opt.parallel_cases, static_cast<int>(to_run.size()));
    for (int w = 0; w < nt; ++w) pool.emplace_back(worker);
    for (auto& th : pool) th.join();
  }
  if (failure) std::rethrow_exception(failure);

  for (std::size_t i : order) {
    const CaseOutcome& o = outcome[i];
    res.cases.push_back(o);
    if (o.action == "ran") ++res.ran;
    if (o.action == "skipped") ++res.skipped;
    if (o.action == "busy") ++res.busy;
    if (o.status == "unstable") ++res.unstable;
  }
  return res;
}

}  // namespace studies
