#include "studies/convergence.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <fmt/format.h>
#include "geometry/build.hpp"
#include "sph/io.hpp"
#include "studies/cluster.hpp"
#include "studies/plot.hpp"
#include "studies/run.hpp"
#include "studies/scene_record.hpp"
#include "studies/study_runner.hpp"

namespace studies {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::string> overrides_at(const geometry::Scene& base, double dx, bool adaptive) {
  std::vector<std::string> o = {fmt::format("resolution.dx={:.17g}", dx)};
  if (adaptive) o.push_back("time.dt=adaptive");
  else if (base.time.dt > 0) o.push_back(fmt::format("time.dt={:.17g}", base.time.dt * dx / base.dx));
  return o;
}

double observed_order(double h1, double h2, double h3, double f1, double f2, double f3) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double d21 = f2 - f1, d32 = f3 - f2;
  if (d21 == 0.0 || d32 == 0.0 || (d21 > 0) != (d32 > 0)) return nan;
  const double target = d32 / d21;
  // g(p) = (h3^p - h2^p) / (h2^p - h1^p) grows monotonically with p for h1 < h2 < h3.
  auto g = [&](double p) { return (std::pow(h3, p) - std::pow(h2, p)) / (std::pow(h2, p) - std::pow(h1, p)); };
  double lo = 0.05, hi = 10.0;
  if (target < g(lo) || target > g(hi)) return nan;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

// The peak list a table reports: the filtered one when the run has it (the
// definition the validation uses, docs/peaks.md), else the raw one.
const json& chosen(const json& pj) { return pj.contains("filtered") ? pj["filtered"] : pj; }

double num_or_nan(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::numeric_limits<double>::quiet_NaN();
}

std::string cell(double v, const char* f = "{:.1f}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : std::string("-");
}

// Coarse to fine; an adaptive run after the fixed-step run of its spacing.
std::vector<const json*> coarse_to_fine(const std::vector<json>& summaries) {
  std::vector<const json*> rows;
  for (const auto& s : summaries) rows.push_back(&s);
  std::sort(rows.begin(), rows.end(), [](const json* a, const json* b) {
    const double da = (*a)["dx"], db = (*b)["dx"];
    if (da != db) return da > db;
    return !(*a)["dt"].is_string() && (*b)["dt"].is_string();
  });
  return rows;
}

// The probes with peaks in any run, in order of first appearance.
std::vector<std::string> probes_with_peaks(const std::vector<const json*>& rows) {
  std::vector<std::string> names;
  for (const json* r : rows)
    for (const auto& [name, pj] : (*r)["probes"].items())
      if (chosen(pj).contains("peaks") && std::find(names.begin(), names.end(), name) == names.end())
        names.push_back(name);
  return names;
}

// One probe of one run: its peaks, their errors against the reference, and
// the mean peak and first peak against the finest run's.
json probe_entry(const json& s, const std::string& name, const json* finest) {
  const json& pj = chosen(s["probes"][name]);
  json p;
  json values = json::array();
  for (const auto& pk : pj["peaks"]) values.push_back(pk["value"]);
  p["peaks"] = values;
  p["mean_peak"] = pj["mean_peak"];
  if (pj.contains("reference_peaks")) {
    p["error_vs_reference_pct"] = pj["reference_peaks"].value("mean_abs_error_pct", json(nullptr));
    p["mean_error_vs_reference_pct"] = pj["reference_peaks"].value("mean_peak_error_pct", json(nullptr));
  }
  if (s["probes"][name].contains("reference_series")) p["series_nrms"] = s["probes"][name]["reference_series"]["nrms"];
  if (finest && (*finest)["probes"].contains(name)) {
    const json& fj = chosen((*finest)["probes"][name]);
    const double mf = num_or_nan(fj, "mean_peak"), m = num_or_nan(pj, "mean_peak");
    if (std::isfinite(mf) && mf != 0 && std::isfinite(m)) p["mean_vs_finest_pct"] = 100.0 * (m - mf) / mf;
    if (!fj["peaks"].empty() && !pj["peaks"].empty()) {
      const double f1 = fj["peaks"][0]["value"], v1 = pj["peaks"][0]["value"];
      p["peak1_vs_finest_pct"] = 100.0 * (v1 - f1) / f1;
    }
  }
  return p;
}

json convergence_row(const json& s, const std::vector<std::string>& probe_names, const json* finest) {
  json row = {{"dx", s["dx"]},
              {"dt", s["dt"]},
              {"status", s["status"]},
              {"particles", s["particles"]},
              {"fluid_particles", s["fluid_particles"]},
              {"steps", s["steps"]},
              {"wall_seconds", s["wall_seconds"]},
              {"particle_steps_per_second", s["particle_steps_per_second"]},
              {"threads", s["threads"]}};
  if (s.contains("dt_range")) row["dt_range"] = s["dt_range"];
  if (s.contains("diagnosis")) row["diagnosis"] = s["diagnosis"];
  json probes = json::object();
  for (const auto& name : probe_names)
    if (s["probes"].contains(name)) probes[name] = probe_entry(s, name, finest);
  row["probes"] = probes;
  return row;
}

// Observed order per probe from the three finest completed fixed-step runs.
json observed_orders(const json& rows, const std::vector<std::string>& probe_names) {
  std::vector<const json*> fixed;
  for (const auto& row : rows)
    if (!row["dt"].is_string() && row["status"] == "completed") fixed.push_back(&row);
  json order = json::object();
  if (fixed.size() < 3) return order;
  const json &c = *fixed[fixed.size() - 3], &m = *fixed[fixed.size() - 2], &f = *fixed.back();
  for (const auto& name : probe_names) {
    auto get = [&](const json& row, const char* what) {
      const json& p = row["probes"].contains(name) ? row["probes"][name] : json();
      if (std::string(what) == "mean") return num_or_nan(p, "mean_peak");
      return p.contains("peaks") && !p["peaks"].empty() ? p["peaks"][0].get<double>()
                                                        : std::numeric_limits<double>::quiet_NaN();
    };
    json o;
    for (const char* what : {"mean", "peak1"}) {
      const double p = observed_order(f["dx"], m["dx"], c["dx"], get(f, what), get(m, what), get(c, what));
      o[std::string(what) == "mean" ? "mean_peak" : "peak1"] = std::isfinite(p) ? json(p) : json(nullptr);
    }
    o["from_dx"] = {c["dx"], m["dx"], f["dx"]};
    order[name] = o;
  }
  return order;
}

}  // namespace

json convergence_table(const std::vector<json>& summaries) {
  const std::vector<const json*> rows = coarse_to_fine(summaries);
  const json* finest = nullptr;
  for (const json* r : rows)
    if (!(*r)["dt"].is_string() && (*r)["status"] == "completed") finest = r;
  const std::vector<std::string> probe_names = probes_with_peaks(rows);
  json table;
  table["probes"] = probe_names;
  table["finest_dx"] = finest ? json((*finest)["dx"]) : json(nullptr);
  json out_rows = json::array();
  for (const json* r : rows) out_rows.push_back(convergence_row(*r, probe_names, finest));
  table["rows"] = out_rows;
  table["order"] = observed_orders(table["rows"], probe_names);
  return table;
}

std::string convergence_markdown(const json& t) {
  std::string md;
  for (const auto& name : t["probes"]) {
    const std::string pn = name;
    md += fmt::format("### {}\n\n", pn);
    md += "| dx / m | dt / s | particles | steps | wall / s | particle-steps/s | peaks / Pa | mean peak / Pa | "
          "error vs reference (mean abs, mean) | mean vs finest | peak 1 vs finest |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : t["rows"]) {
      const std::string dt = r["dt"].is_string()
                                 ? fmt::format("adaptive {:.3g}-{:.3g}", r["dt_range"][0].get<double>(),
                                               r["dt_range"][1].get<double>())
                                 : fmt::format("{:.3g}", r["dt"].get<double>());
      const json p = r["probes"].contains(pn) ? r["probes"][pn] : json::object();
      std::string peaks;
      if (p.contains("peaks"))
        for (const auto& v : p["peaks"]) peaks += fmt::format("{}{:.0f}", peaks.empty() ? "" : ", ", v.get<double>());
      const std::string ref = p.contains("error_vs_reference_pct")
                                  ? fmt::format("{} %, {} %", cell(num_or_nan(p, "error_vs_reference_pct")),
                                                cell(num_or_nan(p, "mean_error_vs_reference_pct"), "{:+.1f}"))
                                  : "-";
      md += fmt::format("| {:g} | {} | {} | {} | {:.1f} | {:.3g} | {} | {} | {} | {} | {} |{}\n", r["dx"].get<double>(), dt,
                        r["particles"].get<long>(), r["steps"].get<long>(), r["wall_seconds"].get<double>(),
                        r["particle_steps_per_second"].get<double>(), peaks.empty() ? "-" : peaks,
                        cell(num_or_nan(p, "mean_peak"), "{:.0f}"), ref,
                        cell(num_or_nan(p, "mean_vs_finest_pct"), "{:+.1f} %"),
                        cell(num_or_nan(p, "peak1_vs_finest_pct"), "{:+.1f} %"),
                        r["status"] == "completed" ? "" : fmt::format(" {}", r["status"].get<std::string>()));
    }
    if (t["order"].contains(pn)) {
      const auto& o = t["order"][pn];
      auto show = [](const json& v) { return v.is_number() ? fmt::format("{:.2f}", v.get<double>()) : std::string("none (the differences change sign or do not shrink: not in the asymptotic range)"); };
      md += fmt::format("\nObserved order (dx = {:g}, {:g}, {:g}): mean peak {}, peak 1 {}.\n", o["from_dx"][0].get<double>(),
                        o["from_dx"][1].get<double>(), o["from_dx"][2].get<double>(), show(o["mean_peak"]),
                        show(o["peak1"]));
    }
    md += "\n";
  }
  return md;
}

std::string convergence_csv(const json& t) {
  std::string csv = "dx,dt,status,particles,fluid_particles,steps,wall_seconds,particle_steps_per_second,threads";
  for (const auto& name : t["probes"]) {
    const std::string n = name;
    csv += fmt::format(",{0}_peaks,{0}_mean_peak,{0}_error_vs_reference_pct,{0}_mean_error_vs_reference_pct,"
                       "{0}_mean_vs_finest_pct,{0}_peak1_vs_finest_pct",
                       n);
  }
  csv += "\n";
  auto val = [](const json& p, const char* k) {
    return p.contains(k) && p[k].is_number() ? fmt::format("{:.6g}", p[k].get<double>()) : std::string();
  };
  for (const auto& r : t["rows"]) {
    csv += fmt::format("{:g},{},{},{},{},{},{:.3f},{:.4g},{}", r["dx"].get<double>(),
                       r["dt"].is_string() ? "adaptive" : fmt::format("{:.6g}", r["dt"].get<double>()),
                       r["status"].get<std::string>(), r["particles"].get<long>(), r["fluid_particles"].get<long>(),
                       r["steps"].get<long>(), r["wall_seconds"].get<double>(),
                       r["particle_steps_per_second"].get<double>(), r["threads"].get<int>());
    for (const auto& name : t["probes"]) {
      const json p = r["probes"].contains(name.get<std::string>()) ? r["probes"][name.get<std::string>()] : json::object();
      std::string peaks;
      if (p.contains("peaks"))
        for (const auto& v : p["peaks"]) peaks += fmt::format("{}{:.1f}", peaks.empty() ? "" : ";", v.get<double>());
      csv += fmt::format(",{},{},{},{},{},{}", peaks, val(p, "mean_peak"), val(p, "error_vs_reference_pct"),
                         val(p, "mean_error_vs_reference_pct"), val(p, "mean_vs_finest_pct"),
                         val(p, "peak1_vs_finest_pct"));
    }
    csv += "\n";
  }
  return csv;
}

namespace {

void plot_error_vs_time(const json& t, const fs::path& dir) {
  if (!gnuplot_available() || t["probes"].empty()) return;
  // The first probe with reference data (else the first probe) is plotted.
  std::string name = t["probes"][0];
  for (const auto& r : t["rows"])
    for (const auto& [n, p] : r["probes"].items())
      if (p.contains("error_vs_reference_pct")) { name = n; goto found; }
found:
  std::string ref = "wall_seconds,error_pct\n", fin = ref, ada = ref;
  std::size_t nref = 0, nfin = 0, nada = 0;
  for (const auto& r : t["rows"]) {
    if (r["status"] != "completed" || !r["probes"].contains(name)) continue;
    if (r["dt"].is_string()) {  // the adaptive run: its own point, not on the spacing curve
      const auto& p = r["probes"][name];
      if (p.contains("error_vs_reference_pct") && p["error_vs_reference_pct"].is_number()) {
        ada += fmt::format("{:.3f},{:.4g}\n", r["wall_seconds"].get<double>(),
                           std::max(1e-3, p["error_vs_reference_pct"].get<double>()));
        ++nada;
      }
      continue;
    }
    const auto& p = r["probes"][name];
    const double w = r["wall_seconds"];
    if (p.contains("error_vs_reference_pct") && p["error_vs_reference_pct"].is_number()) {
      ref += fmt::format("{:.3f},{:.4g}\n", w, std::max(1e-3, p["error_vs_reference_pct"].get<double>()));
      ++nref;
    }
    if (p.contains("mean_vs_finest_pct") && r["dx"] != t["finest_dx"]) {
      fin += fmt::format("{:.3f},{:.4g}\n", w, std::max(1e-3, std::abs(p["mean_vs_finest_pct"].get<double>())));
      ++nfin;
    }
  }
  PlotSpec spec;
  spec.title = fmt::format("{}: error against run time (each point one spacing)", name);
  spec.xlabel = "wall time / s";
  spec.ylabel = "error / %";
  spec.logx = spec.logy = true;
  if (nref) {
    sph::io::write_text_atomic(dir / "error_vs_reference.csv", ref);
    spec.series.push_back({(dir / "error_vs_reference.csv").string(), 1, 2,
                           "mean |error| of the peaks against the reference", "linespoints pt 7 lw 2"});
  }
  if (nfin) {
    sph::io::write_text_atomic(dir / "error_vs_finest.csv", fin);
    spec.series.push_back({(dir / "error_vs_finest.csv").string(), 1, 2, "|mean peak - finest run's| / finest",
                           "linespoints pt 5 lw 2"});
  }
  if (nada) {
    sph::io::write_text_atomic(dir / "error_vs_reference_adaptive.csv", ada);
    spec.series.push_back({(dir / "error_vs_reference_adaptive.csv").string(), 1, 2,
                           "adaptive step: mean |error| against the reference", "points pt 9 ps 2"});
  }
  if (!spec.series.empty()) plot_png(spec, dir / "error_vs_time.png");
}

// The runs of a convergence study: one per spacing (and the adaptive step),
// coarsest first, each scene loaded (and so checked) before any run starts,
// so that a spacing the layout or the CFL limit rejects fails at once, not
// an hour in.
struct ConvergenceRuns {
  std::vector<std::pair<double, bool>> spacing;   // dx, adaptive
  std::vector<geometry::Scene> scenes;
  std::vector<std::vector<std::string>> extras;   // each run's overrides, its name included
  std::vector<fs::path> dirs;
};

ConvergenceRuns plan_runs(const SceneLoader& load, const geometry::Scene& scene, const ConvergenceOptions& opt) {
  ConvergenceRuns r;
  for (double dx : opt.dx) {
    if (!(dx > 0)) throw std::invalid_argument(fmt::format("convergence: --dx {}: must be > 0", dx));
    r.spacing.emplace_back(dx, false);
  }
  if (opt.adaptive_dx > 0) r.spacing.emplace_back(opt.adaptive_dx, true);
  std::sort(r.spacing.begin(), r.spacing.end(),
            [](auto& a, auto& b) { return a.first > b.first || (a.first == b.first && !a.second); });
  r.spacing.erase(std::unique(r.spacing.begin(), r.spacing.end()), r.spacing.end());
  for (const auto& [dx, adaptive] : r.spacing) {
    std::vector<std::string> o = overrides_at(scene, dx, adaptive);
    o.push_back(fmt::format("name={}_dx{:g}{}", scene.name, dx, adaptive ? "_adaptive" : ""));
    r.scenes.push_back(load(o));
    r.extras.push_back(std::move(o));
    r.dirs.push_back(opt.out / fmt::format("dx{:g}{}", r.scenes.back().dx, adaptive ? "_adaptive" : ""));
  }
  return r;
}

// The runs without a finished folder, by the study runner's rule for a
// finished run (study_runner.hpp); an unfinished or other-scene folder is
// emptied and rerun.
std::vector<std::size_t> runs_to_do(const ConvergenceRuns& r) {
  std::vector<std::size_t> todo;
  const std::size_t nrun = r.scenes.size();
  for (std::size_t k = 0; k < nrun; ++k) {
    const auto& s = r.scenes[k];
    const bool adaptive = r.spacing[k].second;
    const CaseState state = case_state(r.dirs[k], scene_hash(s));
    if (state.done) {
      std::fprintf(stderr, "convergence: dx = %g%s: reusing the finished run in %s\n", s.dx,
                   adaptive ? " (adaptive)" : "", r.dirs[k].c_str());
      continue;
    }
    std::fprintf(stderr, "convergence: dx = %g%s: to run (%zu of %zu): %s\n", s.dx, adaptive ? " (adaptive)" : "",
                 k + 1, nrun, state.reason.c_str());
    todo.push_back(k);
  }
  return todo;
}

void clear_folder(const fs::path& dir) {
  std::error_code ec;
  fs::remove_all(dir, ec);
}

// Over the MPI ranks, the finest first: with as many ranks as runs the job
// takes as long as the finest run, and with fewer the coarse ones fill in
// beside it.
void farm_runs(const ConvergenceRuns& r, const std::vector<std::size_t>& todo, const ConvergenceOptions& opt) {
  const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  std::vector<cluster::Job> jobs;
  std::vector<double> cost;
  for (const std::size_t k : todo) {
    jobs.push_back({opt.document(r.extras[k]), opt.base_dir, r.dirs[k].string(), scene_hash(r.scenes[k]), threads, true, {}});
    cost.push_back(geometry::planned_particle_steps(r.scenes[k]));
  }
  std::vector<std::size_t> order(todo.size());
  for (std::size_t q = 0; q < order.size(); ++q) order[q] = q;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  cluster::farm(
      jobs, order,
      [&](std::size_t q) {
        clear_folder(r.dirs[todo[q]]);
        return true;
      },
      [&](std::size_t q) {
        RunOptions ro;
        ro.out = r.dirs[todo[q]];
        ro.progress = false;
        return cluster::run_job_here(r.scenes[todo[q]], ro, threads);
      },
      [&](std::size_t q, const cluster::JobResult& res) {
        std::fprintf(stderr, "convergence: dx = %g: %s on rank %d in %.1f s\n", r.scenes[todo[q]].dx,
                     res.status.c_str(), res.rank, res.wall_seconds);
      });
}

void run_here(const ConvergenceRuns& r, const std::vector<std::size_t>& todo, const ConvergenceOptions& opt) {
  for (const std::size_t k : todo) {
    std::fprintf(stderr, "convergence: dx = %g%s: running\n", r.scenes[k].dx, r.spacing[k].second ? " (adaptive)" : "");
    clear_folder(r.dirs[k]);
    RunOptions ro;
    ro.out = r.dirs[k];
    ro.progress = opt.progress;
    (void)run_scene(r.scenes[k], ro);
  }
}

// Every row from its folder, as written: a run made now and one reused are
// read the same way.
std::vector<json> read_summaries(const ConvergenceRuns& r) {
  std::vector<json> summaries;
  for (const fs::path& dir : r.dirs) {
    std::ifstream f(dir / "summary.json");
    if (!f) throw std::runtime_error(fmt::format("convergence: {}: no summary.json after its run", dir.string()));
    summaries.push_back(json::parse(f));
  }
  return summaries;
}

}  // namespace

json run_convergence(const SceneLoader& load, const ConvergenceOptions& opt) {
  if (opt.dx.empty()) throw std::invalid_argument("convergence: no spacings given");
  const geometry::Scene scene = load({});
  const ConvergenceRuns runs = plan_runs(load, scene, opt);
  prepare_output_dir(opt.out);
  const std::vector<std::size_t> todo = runs_to_do(runs);
  if (cluster::farming() && opt.document && !todo.empty())
    farm_runs(runs, todo, opt);
  else
    run_here(runs, todo, opt);
  json table = convergence_table(read_summaries(runs));
  table["scene"] = scene.name;
  sph::io::write_text_atomic(opt.out / "convergence.json", table.dump(2) + "\n");
  sph::io::write_text_atomic(opt.out / "convergence.csv", convergence_csv(table));
  sph::io::write_text_atomic(opt.out / "convergence.md", convergence_markdown(table));
  plot_error_vs_time(table, opt.out);
  return table;
}

}  // namespace studies
