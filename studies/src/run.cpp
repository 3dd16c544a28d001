#include "studies/run.hpp"

#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <cstdio>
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

PeakSettings peak_settings(const geometry::Scene& scene) {
  return {scene.peak_filter_hz, scene.peak_min_rise};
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
  opt.t_min = 0.25 * period;
  opt.min_rise = ps.min_rise;
  s.measured = true;
  s.raw = peak_stats(t, v, opt, ps.structure);
  if (ps.filter_hz > 0 && t.size() > 2) {
    const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
    s.filter_hz = ps.filter_hz;
    s.filtered = peak_stats(t, lowpass(v, dt, ps.filter_hz), opt, ps.structure);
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

RunResult run_scene(const geometry::Scene& scene, const RunOptions& opt) {
  const bool write = !opt.out.empty();
  // Everything that can reject the input happens before the output folder is
  // touched, so bad input leaves nothing behind.
  sph::Problem problem = geometry::build_problem(scene);
  const auto kinds = geometry::body_kinds(problem);
  sph::Solver solver(std::move(problem));
  std::map<std::string, ReferenceSeries> reference_series;
  for (const auto& [name, ref] : scene.reference)
    if (!ref.series.empty()) reference_series.emplace(name, read_reference_series(ref.series));
  if (write) prepare_output_dir(opt.out);
  const sph::Problem& P = solver.problem();

  RunResult r;
  r.fluid_particles = solver.fluid().size();
  r.wall_particles = solver.walls().size();
  r.particles = solver.particle_count();
  r.threads = omp_get_max_threads();

  for (const auto& p : P.probes) r.probes.names.push_back(p.name);
  for (const auto& g : P.gauges) r.gauges.names.push_back(g.name);
  r.loads.names = solver.load_columns();
  for (History* h : {&r.probes, &r.gauges, &r.loads}) h->values.resize(h->names.size());

  std::unique_ptr<sph::io::SeriesWriter> wp, wg, wl;
  std::unique_ptr<sph::io::PvdWriter> pvd;
  const bool snaps = write && opt.snapshots && scene.output.snapshot_every > 0;
  if (write) {
    wp = std::make_unique<sph::io::SeriesWriter>(opt.out / "probes.csv", r.probes.names);
    wg = std::make_unique<sph::io::SeriesWriter>(opt.out / "gauges.csv", r.gauges.names);
    wl = std::make_unique<sph::io::SeriesWriter>(opt.out / "loads.csv", r.loads.names);
    if (snaps) {
      fs::create_directories(opt.out / "snapshots");
      pvd = std::make_unique<sph::io::PvdWriter>(opt.out / "snapshots" / "particles.pvd");
    }
  }
  const bool want_vtp = std::find(scene.output.formats.begin(), scene.output.formats.end(), "vtp") != scene.output.formats.end();
  const bool want_csv = std::find(scene.output.formats.begin(), scene.output.formats.end(), "csv") != scene.output.formats.end();

  const bool has_probes = !P.probes.empty(), has_gauges = !P.gauges.empty();
  int snap_index = 0;
  auto snapshot = [&]() {
    const std::string stem = fmt::format("snap_{:05d}", snap_index++);
    if (want_vtp) {
      sph::io::write_vtp(opt.out / "snapshots" / (stem + ".vtp"), solver.fluid(), solver.walls(), kinds, solver.time());
      pvd->add(solver.time(), stem + ".vtp");
    }
    if (want_csv) sph::io::write_particles_csv(opt.out / "snapshots" / (stem + ".csv"), solver.fluid(), solver.walls(), kinds);
  };

  std::optional<sph::HealthIssue> issue;
  // Sample the measurements; refuse to record a non-finite value: that is an
  // instability, diagnosed by the health check.
  auto sample = [&]() -> bool {
    std::vector<double> pv = has_probes ? solver.probe_pressures() : std::vector<double>{};
    std::vector<double> gv = has_gauges ? solver.gauge_levels() : std::vector<double>{};
    std::vector<double> lv = solver.loads();
    if (!all_finite(pv) || !all_finite(gv) || !all_finite(lv)) {
      issue = solver.check_health();
      if (!issue) {
        issue = sph::HealthIssue{};
        issue->what = "non-finite measurement";
        issue->t = solver.time();
        issue->step = solver.steps();
      }
      return false;
    }
    const double t = solver.time();
    r.probes.t.push_back(t);
    r.gauges.t.push_back(t);
    r.loads.t.push_back(t);
    for (std::size_t k = 0; k < pv.size(); ++k) r.probes.values[k].push_back(pv[k]);
    for (std::size_t k = 0; k < gv.size(); ++k) r.gauges.values[k].push_back(gv[k]);
    for (std::size_t k = 0; k < lv.size(); ++k) r.loads.values[k].push_back(lv[k]);
    if (write) {
      wp->row(t, pv);
      wg->row(t, gv);
      wl->row(t, lv);
    }
    return true;
  };

  const double t_end = scene.time.end;
  const double probe_every = scene.output.probe_every;
  const double snap_every = scene.output.snapshot_every;
  double next_sample = 0.0, next_snap = 0.0;
  const bool tty = opt.progress && isatty(fileno(stderr));
  const auto wall0 = std::chrono::steady_clock::now();
  auto elapsed = [&]() { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); };
  double next_progress = 1.0;
  const double tiny = 1e-12;
  const auto mass0 = solver.total_fluid_mass();

  sample();
  next_sample += probe_every;
  if (snaps) { snapshot(); next_snap += snap_every; }
  const int health_every = std::max(1, P.health_every);
  while (solver.time() < t_end - tiny) {
    solver.step();
    if (solver.steps() % health_every == 0) {
      issue = solver.guard_and_check_health();
      if (issue) break;
    }
    if (solver.time() >= next_sample - tiny) {
      if (!sample()) break;
      while (next_sample <= solver.time() + tiny) next_sample += probe_every;
    }
    if (snaps && solver.time() >= next_snap - tiny) {
      snapshot();
      while (next_snap <= solver.time() + tiny) next_snap += snap_every;
    }
    if (tty && elapsed() >= next_progress) {
      const double el = elapsed();
      const double rate = static_cast<double>(solver.steps()) * static_cast<double>(r.particles) / el;
      const double left = el * (t_end - solver.time()) / std::max(solver.time(), tiny);
      std::fprintf(stderr, "\r  t = %.3f / %.3f s   %.3g particle-steps/s   %s left   ", solver.time(), t_end, rate,
                   hms(left).c_str());
      std::fflush(stderr);
      next_progress = el + 1.0;
    }
  }
  if (!issue) issue = solver.guard_and_check_health();
  if (tty) std::fprintf(stderr, "\r%80s\r", "");

  r.wall_seconds = elapsed();
  r.steps = solver.steps();
  r.t_end = solver.time();
  r.particle_steps_per_second = r.wall_seconds > 0 ? static_cast<double>(r.steps) * static_cast<double>(r.particles) / r.wall_seconds : 0.0;
  if (issue) {
    r.status = RunStatus::unstable;
    r.diagnosis = issue->message();
  }

  const double period = excitation_period(scene);
  nlohmann::json& s = r.summary;
  s["scene"] = scene.name;
  s["scene_hash"] = scene_hash(scene);
  s["resolved_scene"] = scene_record(scene);
  s["status"] = to_string(r.status);
  if (issue) s["diagnosis"] = r.diagnosis;
  s["particles"] = r.particles;
  s["fluid_particles"] = r.fluid_particles;
  s["wall_particles"] = r.wall_particles;
  s["steps"] = r.steps;
  s["t_end"] = r.t_end;
  s["dx"] = scene.dx;
  s["h"] = solver.h();
  s["dt"] = scene.time.dt > 0 ? nlohmann::json(scene.time.dt) : nlohmann::json("adaptive");
  {
    const auto& st = solver.step_stats();
    s["dt_range"] = {st.dt_min, st.dt_max};
    if (scene.time.dt <= 0)
      s["dt_limited_by"] = {{"cfl", st.limited_by[0]}, {"force", st.limited_by[1]}, {"viscous", st.limited_by[2]}};
  }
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
                 {"max_wall_penetration_dx", solver.max_penetration() / scene.dx},
                 {"guard_solids", P.guard_solids},
                 {"guarded", solver.guarded()},
                 {"max_guarded_depth_dx", solver.max_guarded_depth() / scene.dx},
                 {"leak_tolerance_dx", P.leak_tolerance},
                 {"fluid_mass_initial", mass0},
                 {"fluid_mass_final", solver.total_fluid_mass()}};
  const auto& pt = solver.phase_times();
  s["phase_seconds"] = {{"motion", pt.motion},           {"neighbours", pt.neighbours},
                        {"wall_pressure", pt.wall_pressure}, {"fluid_forces", pt.fluid_forces},
                        {"integration", pt.integration}, {"shepard", pt.shepard},
                        {"health", pt.health}};
  nlohmann::json probes = nlohmann::json::object();
  const PeakSettings ps = peak_settings(scene);
  for (const auto& name : r.probes.names) {
    r.probe_peaks[name] = summarise_peaks(r.probes, name, period, ps);
    nlohmann::json pj = to_json(r.probe_peaks[name]);
    auto ref = scene.reference.find(name);
    if (ref != scene.reference.end()) {
      // Error against data, one definition for every command (studies/reference.hpp).
      if (!ref->second.peaks.empty()) {
        if (pj.contains("peaks")) pj["reference_peaks"] = compare_peaks(pj["peaks"], ref->second.peaks);
        if (pj.contains("filtered"))
          pj["filtered"]["reference_peaks"] = compare_peaks(pj["filtered"]["peaks"], ref->second.peaks);
      }
      if (!ref->second.series.empty()) {
        const auto* v = r.probes.column(name);
        pj["reference_series"] = compare_series(r.probes.t, *v, reference_series.at(name)).to_json();
      }
    }
    probes[name] = pj;
  }
  s["probes"] = probes;
  nlohmann::json loads = nlohmann::json::object();
  for (const auto& name : r.loads.names) {
    r.load_peaks[name] = summarise_peaks(r.loads, name, period, ps);
    loads[name] = to_json(r.load_peaks[name]);
  }
  s["loads"] = loads;

  if (write) {
    wp->commit();
    wg->commit();
    wl->commit();
    sph::io::write_text_atomic(opt.out / "summary.json", s.dump(2) + "\n");
  }
  return r;
}

}  // namespace studies
