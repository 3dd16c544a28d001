#pragma once
#include <filesystem>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

// The stability suite (docs/stability.md): a study of stiff and extreme
// scenes, each of which must either complete with the run-health invariants
// holding, or be stopped with a one-line diagnosis (refused at load, or caught
// by the health check while running). No case may leave NaN in its output.
namespace studies {

struct StabilityOptions {
  std::filesystem::path study;      // the suite's study file
  std::filesystem::path out;        // one folder per case, plus stability.{md,csv,json}
  double dx = 0.0;                  // run at this spacing instead (fixed steps scaled with dx); 0: the file's
  double end_cap = 0.0;             // cut every run to at most this simulated time; 0: no cut
  std::vector<std::string> overrides;
  bool progress = true;
};

// Runs every case and writes the report; returns the table. The table's
// "passed" is false when a case wrote a non-finite number, completed with an
// invariant broken, or, for a case named too_large_dt*, completed at all.
nlohmann::json run_stability(const StabilityOptions& opt);

// Whether a CSV file holds a non-finite number (nan, inf), the thing a run
// must never write. Missing: false (a run refused at load wrote none).
bool csv_has_nonfinite(const std::filesystem::path& csv);

std::string stability_markdown(const nlohmann::json& table);

}  // namespace studies
