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
  bool per_period = false;
};

void add_peaks_options(CLI::App& sub, PeaksArgs& a) {
  sub.add_option("run", a.run, "a finished run's output folder (summary.json, probes.csv, loads.csv)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub.add_option("--column", a.columns, "history columns (probes.csv or loads.csv), default P3");
  sub.add_option("--filter-hz", a.filters, "low-pass cut-offs to compare, Hz; 0 = raw (default 0 5 10 20 50)");
  sub.add_flag("--per-period", a.per_period,
               "also a table of each whole excitation period's largest value, per column and cut-off (from t = 0)");
}

// One row per whole period [kT, (k+1)T): each column's largest value in it,
// at each cut-off. How a start-up reaches (or does not reach) its periodic state.
void print_per_period(const std::vector<std::string>& columns, const std::vector<double>& filters,
                      const studies::History& probes, const studies::History& loads, double period) {
  std::vector<std::string> head = {"period", "t / s"};
  std::vector<std::vector<double>> cols;
  for (const std::string& col : columns) {
    const studies::History* h = probes.column(col) ? &probes : &loads;
    const double dt = (h->t.back() - h->t.front()) / static_cast<double>(h->t.size() - 1);
    for (double fc : filters) {
      const std::vector<double> v = fc > 0 ? studies::lowpass(*h->column(col), dt, fc) : *h->column(col);
      cols.push_back(studies::period_maxima(h->t, v, period));
      head.push_back(fmt::format("{} {}", col, fc > 0 ? fmt::format("{:g} Hz", fc) : "raw"));
    }
  }
  fmt::print("\nlargest value of each whole period (the periodic state is where a column stops changing)\n\n|");
  for (const auto& h : head) fmt::print(" {} |", h);
  fmt::print("\n|");
  for (std::size_t k = 0; k < head.size(); ++k) fmt::print("---|");
  fmt::print("\n");
  const std::size_t n = cols.empty() ? 0 : cols[0].size();
  for (std::size_t k = 0; k < n; ++k) {
    fmt::print("| {} | {:.2f}-{:.2f} |", k + 1, k * period, (k + 1) * period);
    for (const auto& c : cols) fmt::print(" {:.0f} |", k < c.size() ? c[k] : 0.0);
    fmt::print("\n");
  }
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
  if (a.per_period) print_per_period(a.columns, a.filters, probes, loads, period);
  return 0;
}

}  // namespace

Subcommand peaks_subcommand() {
  return make_subcommand("peaks", "a finished run's impact peaks again at other filter cut-offs (no rerun)", add_peaks_options, cmd_peaks);
}

}  // namespace slosh
