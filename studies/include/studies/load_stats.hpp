#pragma once
// Load statistics: what the tool reports of a load history. The impact peaks
// and their structure (studies/peaks.hpp), the peak summary of one history
// (raw and filtered, over the measurement window), whether the record has
// reached a periodic state, and the spread of a value over an ensemble's
// replicas. Definitions in studies/src/loads/; docs/peaks.md and
// docs/ensembles.md say what each measures.
#include <optional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "geometry/scene.hpp"
#include "studies/peaks.hpp"

namespace studies {

struct History;

// How peaks are measured (docs/peaks.md); from the scene's measurement keys.
struct PeakSettings {
  double filter_hz = 10.0;
  double min_rise = 0.25;
  // The window: peaks from max(skip_periods x period, from) on
  // (measurement.peak_skip_periods, measurement.peak_from).
  double skip_periods = geometry::kDefaultPeakSkipPeriods;
  double from = 0.0;
  double window_start(double period) const;
  // Not scene keys: the scene hash would then have to change for every
  // finished run; fixed definitions (docs/peaks.md) keep old runs comparable.
  StructureOptions structure{};
};
PeakSettings peak_settings(const geometry::Scene& scene);

// The impact peaks of one history and their structure (docs/peaks.md).
struct PeakStats {
  std::vector<Peak> peaks;
  double mean_peak = 0.0, max_peak = 0.0;
  // The largest value after T/4 (0 when there is none): what stands in for
  // the mean peak of a history with no impact peak (a bottom force that
  // barely moves).
  double largest = 0.0;
  std::vector<Impact> impacts;   // parallel to peaks
  int double_peaks = 0;          // impacts that are double
  double mean_secondary = 0.0;   // mean of the secondary maxima, 0 when none
};

// Peak statistics of one history column: the raw impact peaks and the same
// on the zero-phase low-pass filtered history. Not measured when the scene
// has no excitation period or the column is not there.
// Whether a record has reached a periodic state: the largest value of each
// whole excitation period, and the largest change between consecutive ones
// over the last kSteadyPeriods periods, relative to their mean
// (docs/peaks.md). Of the filtered history when the scene filters.
struct SteadyState {
  static constexpr int kSteadyPeriods = 4;
  static constexpr double kSteadyChange = 0.05;  // "steady" below 5 %
  std::vector<double> period_max;                // every whole period, from t = 0
  std::optional<double> change;                  // none with fewer than kSteadyPeriods whole periods
  bool steady() const { return change && *change < kSteadyChange; }
};
SteadyState steady_state(const std::vector<double>& t, const std::vector<double>& v, double period);

struct PeakSummary {
  bool measured = false;
  PeakStats raw;
  std::optional<PeakStats> filtered;   // when the scene filters (measurement.peak_filter_hz > 0)
  double filter_hz = 0.0;
  double window_start = 0.0;           // s: the first time a peak may come from
  SteadyState steady;
  // The filtered statistics when asked for and there, else the raw ones;
  // nullptr when not measured.
  const PeakStats* stats(bool want_filtered) const;
};

PeakSummary summarise_peaks(const std::vector<double>& t, const std::vector<double>& v, double period,
                            const PeakSettings& ps);
PeakSummary summarise_peaks(const History& h, const std::string& column, double period, const PeakSettings& ps);

// A summary as summary.json holds it: "peaks" [{t, value}], "mean_peak",
// "max_peak", "largest", "impacts" [{t, value, t_start, t_end, double,
// secondary: {t, value} | null, dip | null}] parallel to "peaks",
// "double_peaks", "mean_secondary", and "filtered" {filter_hz, the same
// keys}; null when not measured.
nlohmann::json to_json(const PeakSummary& summary);
// to_json(summarise_peaks(...)).
nlohmann::json peak_summary(const History& h, const std::string& column, double period, const PeakSettings& ps);
nlohmann::json peak_summary(const std::vector<double>& t, const std::vector<double>& v, double period,
                            const PeakSettings& ps);

// The two-sided 95 % quantile of Student's t with dof degrees of freedom
// (t_{0.975, dof}); dof >= 1.
double student_t975(int dof);

// A sample's mean, standard deviation (n - 1) and the half-width of the 95 %
// confidence interval of its mean, t_{0.975, n-1} sd / sqrt(n). With one
// value the sd and the interval are not known (NaN).
struct Spread {
  int n = 0;
  double mean = 0.0, sd = 0.0, ci95 = 0.0;
};
Spread spread(const std::vector<double>& values);

// The combined uncertainty of a value measured with a resolution error and a
// replica interval: the two in quadrature (independent sources); a NaN part
// counts as zero.
double combined_uncertainty(double resolution_error, double ci95);

}  // namespace studies
