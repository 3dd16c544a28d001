#pragma once
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "geometry/scene.hpp"
#include "studies/load_stats.hpp"
#include "studies/peaks.hpp"
#include "studies/weight_balance.hpp"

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
  std::optional<WeightBalance> weight;  // the loads against the weight, for a record of three windows or more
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
