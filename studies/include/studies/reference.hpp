#pragma once
#include <filesystem>
#include <vector>
#include <nlohmann/json.hpp>

// Reference data a scene names per probe (docs/scenes.md, `reference:`):
// experimental peak values, and/or a measured time series. This is how every
// command that compares against data (run, validate, convergence, study)
// measures the error, so the definition lives in one place.
namespace studies {

struct ReferenceSeries {
  std::vector<double> t, v;
};

// A CSV of (t, value) rows, t strictly increasing; a first row that is not
// numeric is a header, blank lines and '#' lines are skipped (sph/csv.hpp).
// Throws std::runtime_error naming the file and line.
ReferenceSeries read_reference_series(const std::filesystem::path& csv);

// Error of a sampled history (t, v) against a reference series, over the
// reference samples inside the history's time span, with the history
// linearly interpolated to each reference time:
//   rms, bias (mean of ours - ref), max_abs, nrms = rms / max |ref|.
struct SeriesError {
  std::size_t samples = 0;
  double rms = 0.0, bias = 0.0, max_abs = 0.0, nrms = 0.0;
  nlohmann::json to_json() const;
};
SeriesError compare_series(const std::vector<double>& t, const std::vector<double>& v, const ReferenceSeries& ref);

// Per-peak comparison against reference peak values, k-th with k-th: each
// row {k, reference, value, error_pct}; plus the summary figures
// mean_abs_error_pct (over the peaks both have) and mean_peak_error_pct (of
// the mean of those peaks). `peaks` is a summary.json peak list
// ([{t, value}, ...]).
nlohmann::json compare_peaks(const nlohmann::json& peaks, const std::vector<double>& reference);

}  // namespace studies
