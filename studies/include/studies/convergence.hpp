#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "geometry/scene.hpp"

// Resolution studies: one scene at several particle spacings, and what each
// spacing buys in accuracy for its run time (docs/convergence.md).
namespace studies {

struct ConvergenceOptions {
  std::vector<double> dx;          // spacings to run (any order; run coarse to fine)
  double adaptive_dx = 0.0;        // also run the adaptive step at this spacing (0: no)
  std::filesystem::path out;       // DIR: one folder per run, plus the table
  bool progress = true;
  // Under MPI (studies/cluster.hpp) the runs are farmed over the ranks, the
  // costliest first; a worker is sent each scene as the YAML document this
  // gives for the same extra overrides, resolved from base_dir. Unset: the
  // runs stay on this rank.
  std::function<std::string(const std::vector<std::string>& extra_overrides)> document;
  std::string base_dir;
  int threads = 0;                 // OpenMP threads per run when farmed (0: this process's)
};

// Loads the scene with extra key=value overrides applied after the user's,
// so every spacing's scene is parsed and checked like a scene file.
using SceneLoader = std::function<geometry::Scene(const std::vector<std::string>& extra_overrides)>;

// The overrides of one spacing's run: dx set, and a fixed step scaled with dx
// (dt_k = dt * dx_k / dx), so every run has the scene's Courant number; the
// adaptive run has time.dt = adaptive.
std::vector<std::string> overrides_at(const geometry::Scene& base, double dx, bool adaptive);

// Observed order p of convergence from three spacings h1 < h2 < h3 and their
// results f1, f2, f3, assuming f(h) = f0 + C h^p:
//   (f3 - f2) / (f2 - f1) = (h3^p - h2^p) / (h2^p - h1^p),
// solved by bisection on p in [0.05, 10]. NaN when the differences change sign
// (oscillating, not in the asymptotic range) or p falls outside that range.
double observed_order(double h1, double h2, double h3, double f1, double f2, double f3);

// Run (or reuse: a folder whose summary.json has the same scene hash is not
// rerun) each spacing, then write DIR/convergence.csv, .md and .json and the
// log-log plot DIR/error_vs_time.png (when gnuplot is available). Returns the
// table as JSON: {"rows": [...], "probes": {...}, "order": {...}}.
nlohmann::json run_convergence(const SceneLoader& load, const ConvergenceOptions& opt);

// The table from finished runs' summary.json documents (rows in any order;
// the finest fixed-step row is the reference for "error against the finest").
nlohmann::json convergence_table(const std::vector<nlohmann::json>& summaries);

// Markdown and CSV renderings of convergence_table's result.
std::string convergence_markdown(const nlohmann::json& table);
std::string convergence_csv(const nlohmann::json& table);

}  // namespace studies
