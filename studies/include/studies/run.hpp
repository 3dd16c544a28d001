#pragma once
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "geometry/scene.hpp"
#include "studies/peaks.hpp"

namespace studies {

struct RunOptions {
  std::filesystem::path out;      // output folder; empty = write nothing (in-process use)
  bool progress = true;           // progress on stderr: a line redrawn on a terminal, plain lines to a file or pipe
  bool snapshots = true;          // honour output.snapshot_every
  // Extra snapshots, each at the first step at or after its time, written as
  // snapshots/at_<t>.vtp (a report's picture at a chosen phase, e.g. 3T/4 of
  // the last whole period). Output only: not part of the scene or its hash.
  std::vector<double> snapshot_at;
};

// The sampled histories of one run, kept in memory for peak statistics.
struct History {
  std::vector<double> t;
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;  // values[column][sample]
  const std::vector<double>* column(const std::string& name) const;
};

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

enum class RunStatus { completed, unstable };
const char* to_string(RunStatus status);

struct RunResult {
  RunStatus status = RunStatus::completed;
  std::string diagnosis;              // one line when unstable
  std::size_t particles = 0, fluid_particles = 0, wall_particles = 0;
  long steps = 0;
  double t_end = 0.0, wall_seconds = 0.0, particle_steps_per_second = 0.0;
  int threads = 1;
  History probes, gauges, loads;
  std::map<std::string, PeakSummary> probe_peaks, load_peaks;   // by column
  nlohmann::json summary;             // what summary.json holds
};

// Period of the scene's excitation (2 pi / omega), 0 when it has none.
double excitation_period(const geometry::Scene& scene);

// Run a scene to its end time (or until it goes unstable) and, when opt.out is
// set, write probes.csv, gauges.csv, loads.csv, summary.json and snapshots.
// The folder is replaced whole, in one rename, when the run ends: until then
// it holds the previous run's complete outputs, or nothing.
// Throws std::runtime_error (one line) for an output folder that cannot be used.
RunResult run_scene(const geometry::Scene& scene, const RunOptions& opt);

// A finished run read back from its folder, as run_scene returned it: the
// histories from the CSV files (17 digits: the same doubles), status, counts
// and health from summary.json, and the peak statistics recomputed by the
// same definitions. How a run made by another rank reaches the caller
// (docs/cluster.md). Throws std::runtime_error naming the file.
RunResult read_run(const std::filesystem::path& dir, const geometry::Scene& scene);

// A duration for progress lines: "42s", "5m34s", "1h05m"; "?" when unknown.
std::string hms(double seconds);

// Where a run into `out` writes until it is complete: the hidden sibling
// ".<name>.partial", renamed into place at the end (docs/faults.md).
std::filesystem::path staging_folder(const std::filesystem::path& out);

// Check that an output folder can be created and written, before any work.
void prepare_output_dir(const std::filesystem::path& dir);

}  // namespace studies
