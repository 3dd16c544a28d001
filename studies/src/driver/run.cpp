#include "studies/run.hpp"
#include "studies/study_runner.hpp"

#include <omp.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <fmt/format.h>
#include "geometry/build.hpp"
#include "sph/io.hpp"
#include "sph/solver.hpp"
#include "studies/reference.hpp"
#include "studies/scene_record.hpp"

namespace studies {

namespace fs = std::filesystem;

const std::vector<double>* History::column(const std::string& name) const {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return &values[k];
  return nullptr;
}

double excitation_period(const geometry::Scene& s) {
  const bool periodic = s.motion.type == geometry::MotionKind::roll || s.motion.type == geometry::MotionKind::sway;
  if (periodic && s.motion.omega > 0) return 2.0 * M_PI / s.motion.omega;
  return 0.0;
}

void prepare_output_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("output folder {}: cannot create ({})", dir.string(), ec.message()));
  const fs::path probe = dir / ".slosh-write-test";
  {
    std::ofstream f(probe);
    if (!f) throw std::runtime_error(fmt::format("output folder {}: not writable", dir.string()));
  }
  fs::remove(probe, ec);
}

namespace {

// out as an absolute path without a trailing separator ("a/b/" -> "/cwd/a/b").
fs::path absolute_folder(const fs::path& out) {
  fs::path abs = fs::absolute(out).lexically_normal();
  if (abs.filename().empty()) abs = abs.parent_path();
  return abs;
}

}  // namespace

fs::path staging_folder(const fs::path& out) {
  const fs::path abs = absolute_folder(out);
  return abs.parent_path() / ("." + abs.filename().string() + ".partial");
}

namespace {

// What a run writes into its folder (and `slosh report DIR` beside it); any
// of them may also be left as "<name>.part" by a run of an older version.
bool is_run_output(std::string name) {
  if (name.size() > 5 && name.ends_with(".part")) name.resize(name.size() - 5);
  for (const char* n : {"summary.json", "probes.csv", "gauges.csv", "loads.csv", "snapshots", "report"})
    if (name == n) return true;
  return false;
}

// A run's folder as one unit. The run writes into a hidden sibling,
// ".<name>.partial", and the finished folder takes the place of the old one
// in one rename (renameat2 RENAME_EXCHANGE, then the old one is removed), so
// that a kill, a full disk or an error at any moment leaves either the
// previous run's complete outputs or the new run's, never a mix of the two
// or a truncated file that a study's resume would trust. A kill leaves at
// most the hidden folder, which the next run into the same folder removes.
class StagedFolder {
 public:
  explicit StagedFolder(const fs::path& out) {
    const fs::path abs = absolute_folder(out);
    if (abs == abs.root_path())
      throw std::runtime_error(fmt::format("output folder {}: a run needs a folder of its own", out.string()));
    final_ = out;
    stage_ = staging_folder(out);
    std::error_code ec;
    const fs::file_status st = fs::status(final_, ec);
    if (fs::exists(st)) {
      if (!fs::is_directory(st))
        throw std::runtime_error(fmt::format("output folder {}: exists and is not a folder", out.string()));
      // The folder is replaced whole: refuse one that holds anything but a
      // run's outputs, and one made read-only, rather than lose what is there.
      if (::access(final_.c_str(), W_OK) != 0)
        throw std::runtime_error(fmt::format("output folder {}: not writable", out.string()));
      if (!fs::exists(final_ / "summary.json", ec))
        for (const auto& e : fs::directory_iterator(final_, ec))
          if (!is_run_output(e.path().filename().string()))
            throw std::runtime_error(fmt::format(
                "output folder {}: holds '{}', which is not a run's output (a rerun replaces the whole folder; "
                "give an empty or new folder)",
                out.string(), e.path().filename().string()));
    }
    fs::create_directories(abs.parent_path(), ec);
    if (ec)
      throw std::runtime_error(
          fmt::format("output folder {}: cannot create {} ({})", out.string(), abs.parent_path().string(), ec.message()));
    fs::remove_all(stage_, ec);  // what a killed run left
    if (ec) throw std::runtime_error(fmt::format("output folder {}: cannot remove {} ({})", out.string(), stage_.string(), ec.message()));
    if (!fs::create_directory(stage_, ec) || ec)
      throw std::runtime_error(fmt::format("output folder {}: cannot create {} beside it to write into ({})",
                                           out.string(), stage_.string(), ec ? ec.message() : "it exists"));
  }
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;
  ~StagedFolder() {
    std::error_code ec;
    if (!published_) fs::remove_all(stage_, ec);
  }

  const fs::path& stage() const { return stage_; }

  void publish() {
    std::error_code ec;
    if (!fs::exists(final_, ec)) {
      fs::rename(stage_, final_, ec);
      if (ec)
        throw std::runtime_error(
            fmt::format("output folder {}: cannot rename {} into place ({})", final_.string(), stage_.string(), ec.message()));
    } else if (::renameat2(AT_FDCWD, stage_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) != 0) {
      throw std::runtime_error(fmt::format("output folder {}: cannot exchange it with {} ({})", final_.string(),
                                           stage_.string(), std::strerror(errno)));
    }
    published_ = true;
    fs::remove_all(stage_, ec);  // the previous run's outputs, if any; a kill here leaves them hidden
  }

 private:
  fs::path final_, stage_;
  bool published_ = false;
};

}  // namespace

PeakSettings peak_settings(const geometry::Scene& scene) {
  PeakSettings ps;
  ps.filter_hz = scene.peak_filter_hz;
  ps.min_rise = scene.peak_min_rise;
  ps.skip_periods = scene.peak_skip_periods;
  ps.from = scene.peak_from;
  return ps;
}

double PeakSettings::window_start(double period) const { return std::max(from, skip_periods * period); }

SteadyState steady_state(const std::vector<double>& t, const std::vector<double>& v, double period) {
  SteadyState st;
  if (!(period > 0) || t.empty() || t.size() != v.size()) return st;
  st.period_max = period_maxima(t, v, period);
  const std::size_t whole = st.period_max.size();
  const int n = SteadyState::kSteadyPeriods;
  if (whole < static_cast<std::size_t>(n)) return st;
  double mean = 0.0, change = 0.0;
  for (std::size_t k = whole - n; k < whole; ++k) mean += st.period_max[k] / n;
  for (std::size_t k = whole - n + 1; k < whole; ++k)
    change = std::max(change, std::abs(st.period_max[k] - st.period_max[k - 1]));
  st.change = std::abs(mean) > 0 ? change / std::abs(mean) : (change > 0 ? std::numeric_limits<double>::infinity() : 0.0);
  return st;
}

const PeakStats* PeakSummary::stats(bool want_filtered) const {
  if (!measured) return nullptr;
  return want_filtered && filtered ? &*filtered : &raw;
}

namespace {

PeakStats peak_stats(const std::vector<double>& t, const std::vector<double>& series, const PeakOptions& opt,
                     const StructureOptions& so) {
  PeakStats st;
  st.peaks = impact_peaks(t, series, opt);
  st.mean_peak = mean_of(st.peaks);
  st.max_peak = max_of(st.peaks);
  double largest = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= opt.t_min) largest = std::max(largest, series[k]);
  st.largest = std::isfinite(largest) ? largest : 0.0;
  st.impacts = impact_structure(t, series, st.peaks, opt, so);
  double secondary_sum = 0.0;
  for (const Impact& im : st.impacts)
    if (im.is_double) {
      ++st.double_peaks;
      secondary_sum += im.secondary.value;
    }
  st.mean_secondary = st.double_peaks > 0 ? secondary_sum / st.double_peaks : 0.0;
  return st;
}

void put(nlohmann::json& dst, const PeakStats& st) {
  dst["peaks"] = nlohmann::json::array();
  for (const auto& p : st.peaks) dst["peaks"].push_back({{"t", p.t}, {"value", p.value}});
  dst["mean_peak"] = st.mean_peak;
  dst["max_peak"] = st.max_peak;
  dst["largest"] = st.largest;
  nlohmann::json impacts = nlohmann::json::array();
  for (const Impact& im : st.impacts) {
    nlohmann::json e = {{"t", im.peak.t}, {"value", im.peak.value}, {"t_start", im.t_start},
                        {"t_end", im.t_end}, {"double", im.is_double}};
    e["secondary"] = im.is_double ? nlohmann::json{{"t", im.secondary.t}, {"value", im.secondary.value}}
                                  : nlohmann::json(nullptr);
    e["dip"] = im.is_double ? nlohmann::json(im.dip) : nlohmann::json(nullptr);
    impacts.push_back(e);
  }
  dst["impacts"] = impacts;
  dst["double_peaks"] = st.double_peaks;
  dst["mean_secondary"] = st.mean_secondary;
}

}  // namespace

PeakSummary summarise_peaks(const std::vector<double>& t, const std::vector<double>& v, double period,
                            const PeakSettings& ps) {
  PeakSummary s;
  if (period <= 0 || t.size() != v.size()) return s;
  PeakOptions opt;
  opt.period = period;
  opt.t_min = ps.window_start(period);
  opt.min_rise = ps.min_rise;
  s.measured = true;
  s.window_start = opt.t_min;
  s.raw = peak_stats(t, v, opt, ps.structure);
  if (ps.filter_hz > 0 && t.size() > 2) {
    const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
    s.filter_hz = ps.filter_hz;
    const std::vector<double> f = lowpass(v, dt, ps.filter_hz);
    s.filtered = peak_stats(t, f, opt, ps.structure);
    s.steady = steady_state(t, f, period);
  } else {
    s.steady = steady_state(t, v, period);
  }
  return s;
}

PeakSummary summarise_peaks(const History& h, const std::string& column, double period, const PeakSettings& ps) {
  const auto* v = h.column(column);
  if (!v) return {};
  return summarise_peaks(h.t, *v, period, ps);
}

nlohmann::json to_json(const PeakSummary& s) {
  nlohmann::json j;
  if (!s.measured) return j;
  put(j, s.raw);
  if (s.filtered) {
    nlohmann::json f;
    f["filter_hz"] = s.filter_hz;
    put(f, *s.filtered);
    j["filtered"] = f;
  }
  j["window_start"] = s.window_start;
  j["steady_state"] = {{"period_max", s.steady.period_max},
                       {"last_periods", SteadyState::kSteadyPeriods},
                       {"change", s.steady.change ? nlohmann::json(*s.steady.change) : nlohmann::json(nullptr)},
                       {"steady", s.steady.steady()},
                       {"of", s.filtered ? "filtered" : "raw"}};
  return j;
}

nlohmann::json peak_summary(const std::vector<double>& t, const std::vector<double>& v, double period,
                            const PeakSettings& ps) {
  return to_json(summarise_peaks(t, v, period, ps));
}

nlohmann::json peak_summary(const History& h, const std::string& column, double period, const PeakSettings& ps) {
  return to_json(summarise_peaks(h, column, period, ps));
}

const char* to_string(RunStatus status) { return status == RunStatus::completed ? "completed" : "unstable"; }

namespace {

bool all_finite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

}  // namespace

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, (t % 3600) / 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

namespace {

// The run's output files: histories as they are sampled, and snapshots.
struct Outputs {
  std::unique_ptr<sph::io::SeriesWriter> probes, gauges, loads;
  std::unique_ptr<sph::io::PvdWriter> pvd;
};

// One scene being run: the solver, the histories it fills, and where they go.
class SceneRun {
 public:
  SceneRun(const geometry::Scene& scene, const RunOptions& opt, sph::Problem problem)
      : scene_(scene), opt_(opt), kinds_(geometry::body_kinds(problem)), solver_(std::move(problem)) {
    const auto& f = scene.output.formats;
    want_vtp_ = std::find(f.begin(), f.end(), "vtp") != f.end();
    want_csv_ = std::find(f.begin(), f.end(), "csv") != f.end();
    snaps_ = !opt.out.empty() && opt.snapshots && scene.output.snapshot_every > 0;
  }

  sph::Solver& solver() { return solver_; }
  RunResult& result() { return r_; }

  void start_result() {
    const sph::Problem& P = solver_.problem();
    r_.fluid_particles = solver_.fluid().size();
    r_.wall_particles = solver_.walls().size();
    r_.particles = solver_.particle_count();
    r_.threads = omp_get_max_threads();
    for (const auto& p : P.probes) r_.probes.names.push_back(p.name);
    for (const auto& g : P.gauges) r_.gauges.names.push_back(g.name);
    r_.loads.names = sph::load_columns(solver_.problem());
    for (History* h : {&r_.probes, &r_.gauges, &r_.loads}) h->values.resize(h->names.size());
  }

  // Opens the histories in dir, the run's (staged) folder.
  void open_outputs(const fs::path& dir) {
    dir_ = dir;
    out_.probes = std::make_unique<sph::io::SeriesWriter>(dir_ / "probes.csv", r_.probes.names);
    out_.gauges = std::make_unique<sph::io::SeriesWriter>(dir_ / "gauges.csv", r_.gauges.names);
    out_.loads = std::make_unique<sph::io::SeriesWriter>(dir_ / "loads.csv", r_.loads.names);
    if (!opt_.snapshot_at.empty()) fs::create_directories(dir_ / "snapshots");
    if (snaps_) {
      fs::create_directories(dir_ / "snapshots");
      out_.pvd = std::make_unique<sph::io::PvdWriter>(dir_ / "snapshots" / "particles.pvd");
    }
  }

  // Runs to the end time or the first health issue; returns that issue.
  std::optional<sph::HealthIssue> march();

  void commit_outputs() {
    if (!out_.probes) return;
    out_.probes->commit();
    out_.gauges->commit();
    out_.loads->commit();
  }

 private:
  void snapshot() {
    const std::string stem = fmt::format("snap_{:05d}", snap_index_++);
    const fs::path dir = dir_ / "snapshots";
    if (want_vtp_) {
      sph::io::write_vtp(dir / (stem + ".vtp"), solver_.fluid(), solver_.walls(), kinds_, solver_.time());
      out_.pvd->add(solver_.time(), stem + ".vtp");
    }
    if (want_csv_) sph::io::write_particles_csv(dir / (stem + ".csv"), solver_.fluid(), solver_.walls(), kinds_);
  }

  // A snapshot at a requested time (RunOptions::snapshot_at), named by that time.
  void phase_snapshot(double at) {
    const fs::path file = dir_ / "snapshots" / fmt::format("at_{:.4f}.vtp", at);
    sph::io::write_vtp(file, solver_.fluid(), solver_.walls(), kinds_, solver_.time());
  }

  // Samples the measurements; a non-finite value is not recorded: it is an
  // instability, diagnosed by the health check, and returned.
  std::optional<sph::HealthIssue> sample();
  // The progress line: on a terminal, one line rewritten every second; to a
  // file or pipe (logs, CI, batch jobs), a plain line each 5 % of the
  // simulated time or 30 s of wall time, whichever comes first, so that a
  // log shows the run is alive without filling up (and no two lines within
  // 2 s: a run of seconds needs none).
  struct Progress {
    enum class Mode { off, terminal, log } mode = Mode::off;
    double next_wall = 1.0;   // s of wall time
    double next_sim = 0.0;    // s of simulated time (log mode)
    double last_line = 0.0;   // wall time of the last line
  };
  void show_progress(double elapsed, Progress& p) const;

  const geometry::Scene& scene_;
  const RunOptions& opt_;
  std::vector<std::string> kinds_;
  sph::Solver solver_;
  sph::SensorAverage sensors_{solver_.problem().probes};
  RunResult r_;
  Outputs out_;
  fs::path dir_;
  bool want_vtp_ = false, want_csv_ = false, snaps_ = false;
  int snap_index_ = 0;
};

std::optional<sph::HealthIssue> SceneRun::sample() {
  const sph::Problem& P = solver_.problem();
  std::vector<double> pv = !P.probes.empty() ? sensors_.values(solver_.state()) : std::vector<double>{};
  std::vector<double> gv = !P.gauges.empty() ? sph::gauge_levels(solver_.state()) : std::vector<double>{};
  std::vector<double> lv = sph::loads(solver_.state());
  if (!all_finite(pv) || !all_finite(gv) || !all_finite(lv)) {
    std::optional<sph::HealthIssue> issue = solver_.check_health();
    if (!issue) {
      issue = sph::HealthIssue{};
      issue->what = "non-finite measurement";
      issue->t = solver_.time();
      issue->step = solver_.steps();
    }
    return issue;
  }
  const double t = solver_.time();
  r_.probes.t.push_back(t);
  r_.gauges.t.push_back(t);
  r_.loads.t.push_back(t);
  for (std::size_t k = 0; k < pv.size(); ++k) r_.probes.values[k].push_back(pv[k]);
  for (std::size_t k = 0; k < gv.size(); ++k) r_.gauges.values[k].push_back(gv[k]);
  for (std::size_t k = 0; k < lv.size(); ++k) r_.loads.values[k].push_back(lv[k]);
  if (out_.probes) {
    out_.probes->row(t, pv);
    out_.gauges->row(t, gv);
    out_.loads->row(t, lv);
  }
  return std::nullopt;
}

void SceneRun::show_progress(double el, Progress& p) const {
  const double tiny = 1e-12, t_end = scene_.time.end, t = solver_.time();
  const double rate = static_cast<double>(solver_.steps()) * static_cast<double>(r_.particles) / el;
  const double left = el * (t_end - t) / std::max(t, tiny);
  if (p.mode == Progress::Mode::terminal) {
    std::fprintf(stderr, "\r  t = %.3f / %.3f s   %.3g particle-steps/s   %s left   ", t, t_end, rate, hms(left).c_str());
    p.next_wall = el + 1.0;
  } else {
    std::fprintf(stderr, "%s: t = %.3f / %.3f s (%.0f%%), %ld steps, %.3g particle-steps/s, %s elapsed, %s left\n",
                 scene_.name.empty() ? "run" : scene_.name.c_str(), t, t_end, 100.0 * t / std::max(t_end, tiny),
                 solver_.steps(), rate, hms(el).c_str(), hms(left).c_str());
    p.next_wall = el + 30.0;
    p.last_line = el;
    while (p.next_sim <= t + tiny) p.next_sim += 0.05 * t_end;
  }
  std::fflush(stderr);
}

std::optional<sph::HealthIssue> SceneRun::march() {
  const double t_end = scene_.time.end;
  const double probe_every = scene_.output.probe_every;
  const double snap_every = scene_.output.snapshot_every;
  double next_sample = 0.0, next_snap = 0.0;
  Progress progress;
  if (opt_.progress) progress.mode = isatty(fileno(stderr)) ? Progress::Mode::terminal : Progress::Mode::log;
  progress.next_sim = 0.05 * t_end;
  const auto wall0 = std::chrono::steady_clock::now();
  auto elapsed = [&]() { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); };
  const double tiny = 1e-12;

  std::optional<sph::HealthIssue> issue = sample();
  next_sample += probe_every;
  if (snaps_) { snapshot(); next_snap += snap_every; }
  std::vector<double> phase_times = opt_.out.empty() ? std::vector<double>{} : opt_.snapshot_at;
  std::sort(phase_times.begin(), phase_times.end());
  std::size_t next_phase = 0;
  const int health_every = std::max(1, solver_.problem().health_every);
  while (solver_.time() < t_end - tiny) {
    solver_.step();
    if (sensors_.any()) sensors_.add(solver_.state(), solver_.dt());
    if (solver_.steps() % health_every == 0) {
      issue = solver_.guard_and_check_health();
      if (issue) break;
    }
    if (solver_.time() >= next_sample - tiny) {
      if (auto bad = sample()) {
        issue = bad;
        break;
      }
      while (next_sample <= solver_.time() + tiny) next_sample += probe_every;
    }
    if (snaps_ && solver_.time() >= next_snap - tiny) {
      snapshot();
      while (next_snap <= solver_.time() + tiny) next_snap += snap_every;
    }
    while (next_phase < phase_times.size() && solver_.time() >= phase_times[next_phase] - tiny)
      phase_snapshot(phase_times[next_phase++]);
    if (progress.mode != Progress::Mode::off) {
      const double el = elapsed();
      if (el >= progress.next_wall ||
          (progress.mode == Progress::Mode::log && solver_.time() >= progress.next_sim - tiny &&
           el >= progress.last_line + 2.0))
        show_progress(el, progress);
    }
  }
  if (!issue) issue = solver_.guard_and_check_health();
  if (progress.mode == Progress::Mode::terminal) std::fprintf(stderr, "\r%80s\r", "");
  r_.wall_seconds = elapsed();
  return issue;
}

// summary.json's account of the run itself: scene, counts, steps, health, time.
nlohmann::json run_record(const geometry::Scene& scene, const sph::Solver& solver, const RunResult& r, double mass0,
                          double period) {
  const sph::Problem& P = solver.problem();
  nlohmann::json s;
  s["scene"] = scene.name;
  s["scene_hash"] = scene_hash(scene);
  s["resolved_scene"] = scene_record(scene);
  s["status"] = to_string(r.status);
  if (r.status != RunStatus::completed) s["diagnosis"] = r.diagnosis;
  s["particles"] = r.particles;
  s["fluid_particles"] = r.fluid_particles;
  s["wall_particles"] = r.wall_particles;
  s["steps"] = r.steps;
  s["t_end"] = r.t_end;
  s["dx"] = scene.dx;
  s["h"] = solver.h();
  s["dt"] = scene.time.dt > 0 ? nlohmann::json(scene.time.dt) : nlohmann::json("adaptive");
  const auto& st = solver.step_stats();
  s["dt_range"] = {st.dt_min, st.dt_max};
  if (scene.time.dt <= 0)
    s["dt_limited_by"] = {{"cfl", st.limited_by[0]}, {"force", st.limited_by[1]}, {"viscous", st.limited_by[2]}};
  s["wall_seconds"] = r.wall_seconds;
  s["particle_steps_per_second"] = r.particle_steps_per_second;
  s["threads"] = r.threads;
  s["motion"] = P.motion->describe();
  s["excitation_period"] = period;
  const auto dr = solver.density_range();
  s["health"] = {{"density_min_over_rho0", dr[0]},
                 {"density_max_over_rho0", dr[1]},
                 {"density_band", P.density_band},
                 {"max_courant", solver.max_courant()},
                 {"max_speed", solver.max_speed()},
                 {"max_speed_over_c0", solver.max_speed() / P.physics.c0},
                 {"max_wall_penetration_dx", solver.max_penetration() / scene.dx},
                 {"guard_solids", P.guard_solids},
                 {"guarded", solver.guarded()},
                 {"max_guarded_depth_dx", solver.max_guarded_depth() / scene.dx},
                 {"leak_tolerance_dx", P.leak_tolerance},
                 {"fluid_mass_initial", mass0},
                 {"fluid_mass_final", solver.total_fluid_mass()}};
  // Only when on: summaries of the paper's model keep their fields.
  if (P.physics.plate_no_penetration) s["health"]["plate_corrections"] = solver.plate_corrections();
  const auto& pt = solver.phase_times();
  s["phase_seconds"] = {{"motion", pt.motion},           {"neighbours", pt.neighbours},
                        {"wall_pressure", pt.wall_pressure}, {"fluid_forces", pt.fluid_forces},
                        {"integration", pt.integration}, {"shepard", pt.shepard},
                        {"health", pt.health}};
  return s;
}

// A probe's peaks in summary.json, with the error against its reference data
// (one definition for every command: studies/reference.hpp).
nlohmann::json probe_json(const PeakSummary& peaks, const std::vector<double>* v, const std::vector<double>& t,
                          const geometry::ReferenceSpec* ref, const ReferenceSeries* series) {
  nlohmann::json pj = to_json(peaks);
  if (!ref) return pj;
  if (!ref->peaks.empty()) {
    if (pj.contains("peaks")) pj["reference_peaks"] = compare_peaks(pj["peaks"], ref->peaks);
    if (pj.contains("filtered")) pj["filtered"]["reference_peaks"] = compare_peaks(pj["filtered"]["peaks"], ref->peaks);
  }
  if (series) pj["reference_series"] = compare_series(t, *v, *series).to_json();
  return pj;
}

// The peak statistics of every probe and load: kept typed in the result,
// and as summary.json's "probes" and "loads".
// The typed peak statistics of every probe and load history: of a run
// just made, and of one read back from its folder (read_run).
void summarise_histories(const geometry::Scene& scene, double period, RunResult& r) {
  const PeakSettings ps = peak_settings(scene);
  for (const auto& name : r.probes.names) r.probe_peaks[name] = summarise_peaks(r.probes, name, period, ps);
  for (const auto& name : r.loads.names) r.load_peaks[name] = summarise_peaks(r.loads, name, period, ps);
}

void measure_peaks(const geometry::Scene& scene, const std::map<std::string, ReferenceSeries>& reference_series,
                   double period, RunResult& r) {
  summarise_histories(scene, period, r);
  nlohmann::json& s = r.summary;
  nlohmann::json probes = nlohmann::json::object();
  for (const auto& name : r.probes.names) {
    const auto ref = scene.reference.find(name);
    const geometry::ReferenceSpec* rs = ref != scene.reference.end() ? &ref->second : nullptr;
    const ReferenceSeries* series = rs && !rs->series.empty() ? &reference_series.at(name) : nullptr;
    probes[name] = probe_json(r.probe_peaks[name], r.probes.column(name), r.probes.t, rs, series);
  }
  s["probes"] = probes;
  nlohmann::json loads = nlohmann::json::object();
  for (const auto& name : r.loads.names) loads[name] = to_json(r.load_peaks[name]);
  s["loads"] = loads;
}

}  // namespace

RunResult read_run(const fs::path& dir, const geometry::Scene& scene) {
  std::ifstream f(dir / "summary.json");
  if (!f) throw std::runtime_error(fmt::format("{}: no summary.json (not a finished run)", dir.string()));
  RunResult r;
  try {
    r.summary = nlohmann::json::parse(f);
    r.status = r.summary.at("status").get<std::string>() == "completed" ? RunStatus::completed : RunStatus::unstable;
    r.diagnosis = r.summary.value("diagnosis", std::string());
    r.particles = r.summary.at("particles").get<std::size_t>();
    r.fluid_particles = r.summary.at("fluid_particles").get<std::size_t>();
    r.wall_particles = r.summary.at("wall_particles").get<std::size_t>();
    r.steps = r.summary.at("steps").get<long>();
    r.t_end = r.summary.at("t_end").get<double>();
    r.wall_seconds = r.summary.at("wall_seconds").get<double>();
    r.particle_steps_per_second = r.summary.at("particle_steps_per_second").get<double>();
    r.threads = r.summary.at("threads").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("{}: {}", (dir / "summary.json").string(), e.what()));
  }
  r.probes = read_history(dir / "probes.csv");
  r.gauges = read_history(dir / "gauges.csv");
  r.loads = read_history(dir / "loads.csv");
  summarise_histories(scene, excitation_period(scene), r);
  return r;
}

RunResult run_scene(const geometry::Scene& scene, const RunOptions& opt) {
  // Everything that can reject the input happens before the output folder is
  // touched, so bad input leaves nothing behind.
  SceneRun run(scene, opt, geometry::build_problem(scene));
  std::map<std::string, ReferenceSeries> reference_series;
  for (const auto& [name, ref] : scene.reference)
    if (!ref.series.empty()) reference_series.emplace(name, read_reference_series(ref.series));
  std::optional<StagedFolder> staged;
  if (!opt.out.empty()) staged.emplace(opt.out);

  run.start_result();
  if (staged) run.open_outputs(staged->stage());
  const auto mass0 = run.solver().total_fluid_mass();
  const std::optional<sph::HealthIssue> issue = run.march();

  RunResult& r = run.result();
  const sph::Solver& solver = run.solver();
  r.steps = solver.steps();
  r.t_end = solver.time();
  r.particle_steps_per_second = r.wall_seconds > 0 ? static_cast<double>(r.steps) * static_cast<double>(r.particles) / r.wall_seconds : 0.0;
  if (issue) {
    r.status = RunStatus::unstable;
    r.diagnosis = issue->message();
  }
  const double period = excitation_period(scene);
  r.summary = run_record(scene, solver, r, mass0, period);
  measure_peaks(scene, reference_series, period, r);
  if (staged) {
    run.commit_outputs();
    sph::io::write_text_atomic(staged->stage() / "summary.json", r.summary.dump(2) + "\n");
    staged->publish();
  }
  return std::move(r);
}

}  // namespace studies
