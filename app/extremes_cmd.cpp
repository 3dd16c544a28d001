// slosh extremes: design values (MPM and the p-level in an exposure, with
// their intervals) of finished irregular runs; nothing is rerun
// (studies/extremes_report.hpp, docs/extremes.md).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <fmt/format.h>

#include "studies/extremes_report.hpp"
#include "subcommand.hpp"

namespace slosh {

namespace {

struct ExtremesArgs {
  std::string dir, out;
  double hours = 0, probability = 0;  // 0: the runs' own keys
  std::vector<std::string> columns;
  bool raw = false, no_plots = false;
};

void add_extremes_options(CLI::App& sub, ExtremesArgs& a) {
  sub.add_option("dir", a.dir, "a finished irregular run, or a study folder whose ensemble members are realisations")
      ->required()
      ->check(CLI::ExistingDirectory);
  add_out_option(sub, a.out, "folder for extremes.json, extremes.csv and the plots (replaced whole)");
  sub.add_option("--hours", a.hours, "exposure, hours at full scale (default: measurement.exposure_hours, 3)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--probability", a.probability,
                 "the design level's probability of exceedance in the exposure (default: measurement.design_probability, 0.1)")
      ->check(CLI::Range(1e-9, 1.0 - 1e-9));
  sub.add_option("--column", a.columns, "probe or load columns (default: all with events)");
  sub.add_flag("--raw", a.raw, "the raw events (default: the low-pass filtered ones)");
  sub.add_flag("--no-plots", a.no_plots, "no pictures");
}

std::string interval(const std::optional<studies::Interval>& iv) {
  if (!iv) return "-";
  return fmt::format("{:.4g} [{:.4g}, {}]", iv->value, iv->lo, std::isfinite(iv->hi) ? fmt::format("{:.4g}", iv->hi) : "unbounded");
}

int cmd_extremes(const ExtremesArgs& a) {
  studies::ExtremesOptions opt;
  if (a.hours > 0) opt.exposure_hours = a.hours;
  if (a.probability > 0) opt.probability = a.probability;
  opt.filtered = !a.raw;
  opt.columns = a.columns;
  const studies::ExtremesReport rep = studies::analyse_extremes(a.dir, opt);
  const auto files = studies::write_extremes(a.out, rep, !a.no_plots);
  for (const auto& g : rep.groups) {
    const bool full = g.settings.lambda != 1;
    fmt::print("\n{}: {} realisation(s); {} in {} h, p = {} ({}; 95 % profile-likelihood intervals)\n", g.name,
               g.members.size(), "MPM and p-level", g.settings.exposure_hours, g.settings.probability,
               full ? fmt::format("full scale, lambda {}", g.settings.lambda) : "model scale");
    for (const auto& s : g.skipped) fmt::print("  skipped {}\n", s);
    for (const auto& s : g.drifted)
      fmt::print("  warning: pressure level drifted in {} (docs/extremes.md): these values carry it\n", s);
    fmt::print("| column | record h | events | model | MPM | p-level | realisations' MPM mean +- sd | largest seen |\n"
               "|---|---|---|---|---|---|---|---|\n");
    for (const auto& e : g.columns) {
      if (!e.reason.empty()) {
        fmt::print("| {} | {:.3g} | {} | - | {} | | | {:.4g} |\n", e.column, e.record_hours, e.events.size(), e.reason,
                   e.max_observed);
        continue;
      }
      for (const auto& [model, d, sp] : {std::tuple{"Weibull", &e.weibull, &e.member_weibull},
                                         std::tuple{"GPD", &e.gpd, &e.member_gpd}}) {
        const std::string spread = sp->n >= 2 ? fmt::format("{:.4g} +- {:.3g} (n {})", sp->mean, sp->sd, sp->n) : "-";
        fmt::print("| {} | {:.3g} | {} | {} | {} | {} | {} | {:.4g} |\n", e.column, e.record_hours, e.events.size(),
                   model, *d ? interval((*d)->mpm) : "-", *d ? interval((*d)->p_level) : "-", spread, e.max_observed);
      }
    }
  }
  for (const auto& u : rep.unanalysed) fmt::print("\nnot analysed: {}\n", u);
  std::printf("\nextremes: %s (%zu files)\n", (std::filesystem::path(a.out) / "extremes.json").string().c_str(), files.size());
  return 0;
}

}  // namespace

Subcommand extremes_subcommand() {
  return make_subcommand("extremes", "design values (MPM, p-level, 95 % intervals) of finished irregular runs",
                         add_extremes_options, cmd_extremes);
}

}  // namespace slosh
