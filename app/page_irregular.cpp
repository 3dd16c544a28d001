// The irregular page (an irregular run's folder, or a study folder whose
// ensemble members are realisations): the design values with their
// intervals, the exceedance and threshold-stability plots, the motion record
// and its spectrum against the target, and the largest events.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "geometry/scene.hpp"
#include "geometry/sea_state.hpp"
#include "report_pages.hpp"
#include "sph/csv.hpp"
#include "sph/io.hpp"
#include "studies/extremes_report.hpp"
#include "studies/plot.hpp"
#include "studies/run.hpp"
#include "studies/spectrum.hpp"

namespace slosh::pages {

using html::Cell;
using html::Row;

namespace {

// The irregular motion as the run's resolved scene records it.
geometry::MotionSpec motion_from_record(const json& m) {
  geometry::MotionSpec spec;
  spec.type = geometry::MotionKind::irregular;
  const json& r = m.at("irregular");
  geometry::IrregularSpec& irr = spec.irregular;
  irr.dof = r.at("dof") == "roll" ? sph::MotionDof::roll : sph::MotionDof::sway;
  irr.peak_period = r.at("peak_period").get<double>();
  irr.gamma = r.at("gamma").get<double>();
  irr.seed = r.at("seed").get<std::uint64_t>();
  irr.components = r.at("components").get<int>();
  irr.scale = r.at("scale").get<double>();
  if (r.at("form") == "spectrum") {
    irr.form = geometry::IrregularForm::motion_spectrum;
    irr.significant_amplitude = r.at("significant_amplitude").get<double>();
  } else {
    irr.form = geometry::IrregularForm::sea_state;
    irr.hs = r.at("hs").get<double>();
    irr.roll_period = r.at("roll_period").get<double>();
    irr.damping = r.at("damping").get<double>();
  }
  spec.ramp = m.value("ramp", 0.0);
  return spec;
}

std::string interval_text(const std::optional<studies::Interval>& iv) {
  if (!iv) return "-";
  return fmt::format("{} [{}, {}]", num(iv->value), num(iv->lo), std::isfinite(iv->hi) ? num(iv->hi) : "unbounded");
}

// The record's Welch spectrum against its target, both at model scale (the
// run's own time): roll in rad^2 s, sway in m^2 s.
void draw_spectrum(const fs::path& run, const json& summary, const fs::path& csv, const fs::path& png) {
  const json& scene = summary.at("resolved_scene");
  const geometry::MotionSpec spec = motion_from_record(scene.at("motion"));
  const double g = scene.at("physics").at("g").get<double>(), lambda = spec.irregular.scale;
  const bool roll = spec.irregular.dof == sph::MotionDof::roll;
  const auto t = sph::io::CsvTable::read(run / "motion.csv");
  std::vector<double> x;
  const double dt = std::stod(t.cell(1, 0)) - std::stod(t.cell(0, 0));
  const double ramp_end = spec.ramp * geometry::sea::model_peak_period(spec, g);
  for (std::size_t i = 0; i < t.rows(); ++i)
    if (std::stod(t.cell(i, 0)) >= ramp_end)
      x.push_back(roll ? std::stod(t.cell(i, 1)) * M_PI / 180.0 : std::stod(t.cell(i, 2)));
  const double tp = geometry::sea::model_peak_period(spec, g);
  const studies::SpectrumEstimate e = studies::welch(x, dt, std::min(20 * tp, x.size() * dt / 4));
  const geometry::sea::Spectrum target = geometry::sea::target_spectrum(spec, g);
  // Full scale -> model scale: w_m = w_f sqrt(lambda); the variance of an
  // angle is kept, of a sway divided by lambda^2.
  const double wf = std::sqrt(lambda), var = roll ? 1.0 : 1.0 / (lambda * lambda);
  std::string text = "omega,welch,target\n";
  for (std::size_t k = 0; k < e.omega.size(); ++k) {
    const double w = e.omega[k], w_full = w / wf;
    double s = 0;
    const auto& om = target.omega;
    if (w_full >= om.front() && w_full <= om.back()) {
      const std::size_t j = std::min<std::size_t>(
          std::upper_bound(om.begin(), om.end(), w_full) - om.begin(), om.size() - 1);
      const double a = (w_full - om[j - 1]) / (om[j] - om[j - 1]);
      s = ((1 - a) * target.density[j - 1] + a * target.density[j]) * var / wf;
    }
    if (w > 6 * 2 * M_PI / tp) break;
    text += fmt::format("{},{},{}\n", w, e.density[k], s);
  }
  sph::io::write_text_atomic(csv, text);
  studies::PlotSpec p;
  p.title = fmt::format("the realised {} record (after the ramp, model scale) against its target: m0 {:.4g} against {:.4g}",
                        roll ? "roll" : "sway", e.m0(), target.m0() * var);
  p.xlabel = "omega / (rad/s)";
  p.ylabel = roll ? "S / (rad^2 s)" : "S / (m^2 s)";
  p.series = {{csv.string(), 1, 2, "Welch", "lines lw 2 lc rgb '#1f77b4'"},
              {csv.string(), 1, 3, "target", "lines lw 2 dt 2 lc rgb '#d62728'"}};
  studies::plot_png(p, png);
}

}  // namespace

bool is_irregular_folder(const fs::path& dir) {
  for (const fs::path& run : studies::run_folders(dir)) {
    const json s = read_json(run / "summary.json");
    return s.contains("extremes");
  }
  return false;
}

void irregular_page(Report& r) {
  const std::vector<fs::path> runs = studies::run_folders(r.dir);
  const json first = read_json(runs.front() / "summary.json");
  const studies::ExtremesReport rep = studies::analyse_extremes(r.dir, {});
  r.page = html::Page(fmt::format("Irregular sea: {}", r.dir.filename().string()));
  const auto files = studies::write_extremes(r.out / "extremes", rep, r.plots);

  r.page.h2("Design values", "answer");
  for (const studies::ExtremesGroup& g : rep.groups) {
    r.page.para(fmt::format("{}: {} realisation(s){}; MPM and the level exceeded with probability {} in {} h, at {} "
                            "(docs/extremes.md). 95 % profile-likelihood intervals; beside them the spread of the "
                            "realisations' own MPMs.",
                            g.name, g.members.size(),
                            g.skipped.empty() ? "" : fmt::format(" ({} not completed, left out)", g.skipped.size()),
                            g.settings.probability, g.settings.exposure_hours,
                            g.settings.lambda == 1 ? "model scale" : fmt::format("full scale (1:{})", g.settings.lambda)),
                "answer");
    for (const std::string& d : g.drifted)
      r.page.para(fmt::format("Warning: the pressure level drifted in {} (docs/extremes.md, \"Does the pressure field "
                              "hold its level\"): the design values below carry that drift.",
                              d),
                  "answer");
    std::vector<Row> rows;
    for (const studies::ColumnExtremes& e : g.columns)
      for (const auto& [model, d, sp] : {std::tuple{"Weibull", &e.weibull, &e.member_weibull},
                                         std::tuple{"GPD", &e.gpd, &e.member_gpd}}) {
        Row row;
        row.cells = {{e.column, ""},
                     {to_string(e.quantity), ""},
                     {model, ""},
                     {std::to_string(e.events.size()), "num"},
                     ncell(e.record_hours),
                     {e.reason.empty() && *d ? interval_text((*d)->mpm) : e.reason, ""},
                     {*d ? interval_text((*d)->p_level) : "-", ""},
                     {sp->n >= 2 ? fmt::format("{} ± {} (n {})", num(sp->mean), num(sp->sd), sp->n) : "-", ""},
                     ncell(e.max_observed)};
        rows.push_back(row);
      }
    r.page.table({"history", "quantity", "model", "events", "record / h", "MPM [95 %]", "p-level [95 %]",
                  "realisations' MPM", "largest seen"},
                 rows, "design-" + g.name);
    if (r.plots)
      for (const studies::ColumnExtremes& e : g.columns) {
        const std::string tag = studies::extremes_file_tag(g.name, e.column);
        for (const auto& [file, caption] :
             {std::pair{"exceedance_" + tag + ".png", "exceedance per event: the events, both tails with their 95 % bands, the MPMs"},
              std::pair{"stability_" + tag + ".png", "the GPD's MPM against its threshold: a valid threshold is where it stops moving"}})
          if (fs::exists(r.out / "extremes" / file)) {
            r.images.push_back(r.out / "extremes" / file);
            r.page.figure("extremes/" + file, fmt::format("{} {}: {}", g.name, e.column, caption));
          }
      }
  }

  r.page.h2("The motion and its spectrum", "motion");
  r.page.para(fmt::format("Motion: {}. The record is written beside each run (motion.csv, the columns of a motion "
                          "table, so it can be replayed).",
                          first.value("motion", std::string())));
  if (fs::exists(runs.front() / "motion.csv"))
    r.picture("spectrum.png", "The first realisation's Welch spectrum against the target.", [&](const fs::path& out) {
      draw_spectrum(runs.front(), first, r.out / "spectrum.csv", out);
    });

  r.page.h2("The largest events", "events");
  r.page.para("Impact events of the first realisation (filtered; docs/peaks.md, \"Impact events\"): the ten largest "
              "of each history, at model scale.");
  std::vector<Row> rows;
  for (const char* part : {"probes", "loads"})
    if (first.contains(part))
      for (const auto& [name, c] : first[part].items()) {
        if (!c.is_object() || !c.contains("events") || !c["events"].is_object()) continue;
        const json& ev = c["events"].contains("filtered") ? c["events"]["filtered"] : c["events"];
        std::vector<json> list(ev["events"].begin(), ev["events"].end());
        std::sort(list.begin(), list.end(), [](const json& a, const json& b) { return a["value"] > b["value"]; });
        for (std::size_t k = 0; k < std::min<std::size_t>(10, list.size()); ++k) {
          Row row;
          row.cells = {{name, ""},
                       {std::to_string(k + 1), "num"},
                       ncell(list[k]["t"]),
                       ncell(list[k]["value"]),
                       ncell(list[k]["rise_time"]),
                       {fmt::format("{} of {}", k + 1, ev.value("count", 0)), "dim"}};
          rows.push_back(row);
        }
      }
  r.page.table({"history", "rank", "t / s", "peak", "rise time / s", ""}, rows, "events");
  provenance(r, nullptr,
             {fmt::format("folder: {}", r.dir.string()), fmt::format("{} realisation folder(s)", runs.size()),
              fmt::format("extremes folder: {} ({} files)", (r.out / "extremes").string(), files.size())});
}

}  // namespace slosh::pages
