#pragma once
// Pieces the optimization driver (driver.cpp) and the trade-off driver
// (tradeoff.cpp) share: how a record is shown in the outputs and the log, the
// progress tracker, the study copy, the comparison runs and the solver-time
// account. Internal to the optimize library.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>
#include "optimize/evaluations.hpp"
#include "optimize/journal.hpp"
#include "optimize/search.hpp"
#include "optimize/study.hpp"
#include "studies/run.hpp"

namespace optimize::detail {

using nlohmann::json;
using studies::hms;

std::string params_text(const NamedValues& params);
std::string params_text(const EvaluationRecord& rec);
// What the outputs say about one record: its journal fields and its score now.
json brief(const Evaluations& ev, const EvaluationRecord& rec);
// Relative paths of a scene document (motion file, reference series) made absolute.
void absolutise(YAML::Node doc, const std::filesystem::path& base_dir);
// DIR/study.yaml: the study as run. Returns the text it replaced when that
// differed (a resumed journal of another version of the study), else "".
std::string write_study_copy(const OptimizationStudy& st, const std::filesystem::path& out);

// Progress: the log lines of the stages and the one-line status with time left.
struct Tracker {
  const OptimizationStudy* st = nullptr;
  const StudyRunOptions* opt = nullptr;
  Evaluations* ev = nullptr;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  int search_fresh = 0;
  double search_fresh_s = 0.0;
  int runs = 0, budget = 0;
  double after_planned = 0.0;   // runs planned after the search (comparisons, re-runs), in search-run units
  double after_done = 0.0;
  double fine_cost = 1.0;
  const EvaluationRecord* best = nullptr;
  // record() and log_progress() come from the journal's callback and the
  // searches' progress, which run on several threads when spaces are
  // searched at once (cluster::concurrently): one at a time.
  std::mutex mu;

  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }

  void log(const std::string& line) const {
    if (opt->log) opt->log(line);
  }

  void status() const {
    if (!opt->status) return;
    const double per = search_fresh > 0 ? search_fresh_s / search_fresh : NAN;
    const double left = per * (std::max(0, budget - runs) + std::max(0.0, after_planned - after_done));
    const std::string b = best ? fmt::format("{:.4f}", ev->objective_of(*best)) : "-";
    opt->status(fmt::format("evaluation {} of {}, best {}, {} elapsed, ~{} left at most", runs, budget, b,
                            hms(elapsed()), hms(left)));
  }

  void record(const Evaluations::Result& r) {
    std::lock_guard<std::mutex> g(mu);
    const EvaluationRecord& rec = *r.record;
    if (r.fresh && r.ran && rec.fidelity == Fidelity::search) {
      ++search_fresh;
      search_fresh_s += rec.seconds;
    }
    const std::string& kind = rec.kind;
    if (kind != "design" && !(kind == "reference" && rec.fidelity == Fidelity::search))
      after_done += rec.fidelity == Fidelity::fine ? fine_cost : 1.0;
    std::string what;
    if (rec.status == Status::ok) {
      const auto sc = ev->score_of(rec);
      what = !sc ? "completed" : fmt::format("objective {:.4f}", sc->value);
    } else {
      what = fmt::format("{}: {}", to_string(rec.status), rec.reason.value_or(""));
    }
    const std::string how = !r.ran             ? ""
                            : rec.same_run_as ? fmt::format(" (the run of journal entry {})", *rec.same_run_as)
                            : r.fresh         ? fmt::format(" ({})", hms(rec.seconds))
                                              : " (journal)";
    if (kind == "design") return;  // the search progress prints these with its counter
    const std::string who = kind == "reference" ? "bare tank" : kind == "fine" ? "re-run" : "compare";
    std::string label = rec.label.value_or("");
    const std::string ptext = params_text(rec);
    if (!ptext.empty()) label += (label.empty() ? "" : " ") + ptext;
    log(fmt::format("{} at the {} dx{}{}: {}{}", who, to_string(rec.fidelity), label.empty() ? "" : ": ", label,
                    what, how));
    status();
  }
};

// The search's progress line for one evaluation.
void log_progress(Tracker& tr, const Evaluations& ev, const SearchProgress& p);

// The compared designs at the search dx (not held to the study's constraints:
// they are what the optimum is measured against).
std::vector<const EvaluationRecord*> compare_at_search(const OptimizationStudy& st, Evaluations& ev);

// Solver runs and time over the whole journal (every session).
struct Spent {
  int runs = 0, invalid = 0, failed = 0;
  double solver_seconds = 0.0;
};
Spent spent_of(const Journal& journal);
json evaluations_json(const Journal& journal, const Evaluations& ev, const Spent& sp);

// A design as a scene file (best.yaml, a budget's recommended design): at the
// fine dx when its fine re-run completed, with a header saying what it is.
void write_design_yaml(const OptimizationStudy& st, const Evaluations& ev, const EvaluationRecord& design,
                       const EvaluationRecord* fine, const std::string& title, const std::filesystem::path& file);

// What a study's run holds from its start: the output folder checked and its
// study.yaml written, the evaluator (the SPH one unless the options give one),
// the journal read back, and the evaluations over them. Not movable: the
// evaluations refer to the journal and the evaluator.
struct StudySession {
  StudySession(const OptimizationStudy& st, const StudyRunOptions& opt);
  StudySession(const StudySession&) = delete;
  StudySession& operator=(const StudySession&) = delete;
  std::string resumed_other;   // write_study_copy's answer
  std::unique_ptr<Evaluator> own_evaluator;
  Evaluator* evaluator = nullptr;
  Journal journal;
  Evaluations ev;
};

// Where the outputs came from: the command, the build, the date, the threads.
json provenance(const StudyRunOptions& opt);

}  // namespace optimize::detail
