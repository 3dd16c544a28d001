// slosh peaks: a finished run's impact peaks again, at other filter cut-offs,
// from its CSV histories; nothing is rerun.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "studies/run.hpp"
#include "studies/study_runner.hpp"
#include "subcommand.hpp"

namespace fs = std::filesystem;

namespace slosh {

namespace {

struct PeaksArgs {
  std::string run;  // a run's output folder
  std::vector<std::string> columns = {"P3"};
  std::vector<double> filters = {0, 5, 10, 20, 50};
};

void add_peaks_options(CLI::App& sub, PeaksArgs& a) {
  sub.add_option("run", a.run, "a finished run's output folder (summary.json, probes.csv, loads.csv)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub.add_option("--column", a.columns, "history columns (probes.csv or loads.csv), default P3");
  sub.add_option("--filter-hz", a.filters, "low-pass cut-offs to compare, Hz; 0 = raw (default 0 5 10 20 50)");
}

int cmd_peaks(const PeaksArgs& a) {
  const fs::path dir(a.run);
  std::ifstream sf(dir / "summary.json");
  if (!sf) throw std::runtime_error(fmt::format("{}: no summary.json (not a finished run)", a.run));
  const nlohmann::json summary = nlohmann::json::parse(sf);
  const double period = summary.value("excitation_period", 0.0);
  if (!(period > 0)) throw std::runtime_error(fmt::format("{}: excitation_period = {}: no periodic excitation", a.run, period));
  // The run's own window (measurement.peak_skip_periods / peak_from), as its
  // summary.json gives it; runs from before the window keys: a quarter period.
  double window_start = geometry::kDefaultPeakSkipPeriods * period;
  if (summary.contains("probes") && summary["probes"].is_object())
    for (const auto& [name, pj] : summary["probes"].items())  // one window for the whole run
      if (pj.is_object() && pj.contains("window_start") && pj["window_start"].is_number()) {
        window_start = pj["window_start"].get<double>();
        break;
      }
  for (double f : a.filters)
    if (f < 0) throw std::invalid_argument(fmt::format("--filter-hz {}: must be >= 0", f));
  const studies::History probes = studies::read_history(dir / "probes.csv");
  const studies::History loads = studies::read_history(dir / "loads.csv");
  fmt::print("impact peaks of {} (period {:.4f} s, from t = {:.4g} s; definitions docs/peaks.md)\n\n", a.run, period,
             window_start);
  fmt::print("| column | filter | mean impact peak | peaks |\n|---|---|---|---|\n");
  for (const std::string& col : a.columns) {
    const studies::History* h = probes.column(col) ? &probes : loads.column(col) ? &loads : nullptr;
    if (!h) throw std::invalid_argument(fmt::format("--column {}: not in probes.csv or loads.csv", col));
    for (double fc : a.filters) {
      studies::PeakSettings ps;
      ps.filter_hz = 0.0;
      ps.skip_periods = 0.0;
      ps.from = window_start;
      const double dt = (h->t.back() - h->t.front()) / static_cast<double>(h->t.size() - 1);
      const std::vector<double> v = fc > 0 ? studies::lowpass(*h->column(col), dt, fc) : *h->column(col);
      const auto j = studies::peak_summary(h->t, v, period, ps);
      std::string list;
      for (const auto& p : j["peaks"]) list += fmt::format("{}{:.0f}", list.empty() ? "" : ", ", p["value"].get<double>());
      fmt::print("| {} | {} | {:.0f} | {} |\n", col, fc > 0 ? fmt::format("{:g} Hz", fc) : "raw",
                 j.value("mean_peak", 0.0), list);
    }
  }
  return 0;
}

}  // namespace

Subcommand peaks_subcommand() {
  return make_subcommand("peaks", "a finished run's impact peaks again at other filter cut-offs (no rerun)", add_peaks_options, cmd_peaks);
}

}  // namespace slosh
