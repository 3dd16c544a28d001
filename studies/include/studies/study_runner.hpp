#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "geometry/scene.hpp"
#include "studies/run.hpp"
#include "studies/study_file.hpp"

// Running every case of a study into one folder, resumably (docs/studies.md):
//
//   DIR/<case>/        what slosh run writes for the case (studies::run_scene)
//   DIR/summary.csv    one row per case of the study
//   DIR/summary.json   the same rows, typed
//
// A case folder is reused, never rerun, when it holds a finished run of the
// very scene the case resolves to now: run_scene writes summary.json last and
// atomically, so its presence with the right scene_hash and a final status
// means every other file of the run is complete. Anything else is rerun from
// an emptied folder.
namespace studies {

// What a case folder holds, judged against the scene hash it should have.
struct CaseState {
  bool done = false;
  std::string status;      // when done: completed | unstable
  double wall_seconds = 0.0;  // when done: the run's wall time, from its summary.json
  std::string reason;      // one line: why it is done, or why it must run
};
CaseState case_state(const std::filesystem::path& case_dir, const std::string& scene_hash);

// Ids of the processes, other than this one, that hold a file open under dir:
// a run still writing there (slosh run does not lock its folder). Processes
// whose descriptors cannot be read (another user's) are not seen.
std::vector<int> processes_writing(const std::filesystem::path& dir);

struct StudyRunOptions {
  std::filesystem::path out;
  std::vector<std::string> cases;        // empty: every case, in file order
  std::vector<std::string> overrides;    // --set, applied to every case
  int parallel_cases = 1;                // cases run at the same time (threads of this process)
  int threads_per_case = 0;              // OpenMP threads of each case; 0: leave the current setting
  bool dry_run = false;                  // say what would be skipped or run; write nothing
  bool progress = true;                  // run_scene's progress line (only when one case runs at a time)
  // Receives each progress line (no newline); default: stdout.
  std::function<void(const std::string&)> log;
};

struct CaseOutcome {
  std::string name, scene_hash;
  std::string action;      // skipped | ran | busy | would skip | would run
  std::string status;      // completed | unstable; empty when not run
  std::string reason;      // CaseState::reason at the start, or the busy processes
  std::string diagnosis;   // when unstable
  double seconds = 0.0;    // wall time of the run (a skipped case: of the run that made it)
};

struct StudyRunResult {
  std::vector<CaseOutcome> cases;        // the selected cases, in study order
  int ran = 0, skipped = 0, unstable = 0, busy = 0;
  std::filesystem::path summary_csv, summary_json;  // empty after a dry run
};

// Run the selected cases of a study. Every selected case is resolved and
// built before any folder is touched, so bad input (an unknown case, a bad
// --set, an impossible layout, an unwritable DIR) throws with one line and
// leaves nothing behind. A case folder in use by another process is left
// alone and reported busy. summary.csv and summary.json cover every case of
// the study (unselected ones as they stand in DIR) and are rewritten after
// each case, so an interrupted study leaves a truthful summary. Throws
// std::runtime_error when another slosh study holds DIR.
StudyRunResult run_cases(const Study& study, const StudyRunOptions& opt);

// A time series CSV as written by run_scene (header "t,NAME,...", 17 digits);
// a bad file throws sph::io::CsvError naming the file, line and column.
History read_history(const std::filesystem::path& csv);

// The summary row of one case (docs/studies.md lists the columns): the
// case's scene facts, and when its folder holds a finished run, the run's
// facts and the peak statistics of every probe and load, computed by
// peak_summary from the written histories so that every folder, whichever
// build made it, is measured by the same definitions. status: the case's
// status, "pending" or "busy" when it has no finished run.
nlohmann::ordered_json case_row(const std::string& case_name, const geometry::Scene& scene,
                                const std::filesystem::path& case_dir, const std::string& status);

// Write DIR/summary.csv and DIR/summary.json (atomically) from rows: the
// columns are the union of the rows' keys in order of first appearance.
void write_study_summary(const std::filesystem::path& dir, const Study& study,
                         const std::vector<std::string>& overrides,
                         const std::vector<nlohmann::ordered_json>& rows);

// Rows as CSV text (the columns as write_study_summary chooses them).
std::string rows_to_csv(const std::vector<nlohmann::ordered_json>& rows);

}  // namespace studies
