#pragma once
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>
#include "optimize/design_space.hpp"
#include "optimize/evaluator.hpp"
#include "optimize/journal.hpp"
#include "optimize/objective.hpp"
#include "studies/load_stats.hpp"

// The optimization loop's evaluations: every evaluation journalled and served
// from the journal when it is asked for again (docs/optimize.md). The NLopt
// search over them is search.hpp.
namespace optimize {

// What the optimizer is handed for a point it cannot score. An infeasible
// point costs no solver time; its value rises with the violation so that the
// global algorithms, which sample it, are led back to the feasible side (the
// local ones repair it instead). A failed or unstable run has a flat value.
struct PenaltySpec {
  double infeasible = 2.0;   // base value of an infeasible point (the bare tank scores 1)
  double slope = 10.0;       // added per unit of summed constraint violation
  double failed = 3.0;       // a run that went unstable or failed
};

// What a caller adds to an evaluation's record (a compared case's label and
// the constraint values it is shown with, a search point's space and start).
struct RecordExtras {
  std::optional<std::string> label;
  std::optional<int> space, start, search_n;
  std::optional<NamedValues> repaired_from, constraints;
  std::optional<NamedValues> model;  // the surrogate search's prediction (EvaluationRecord::model)
  std::optional<MaterialUse> material;
};

// Evaluations with their journal: each is checked (constraints, then the
// evaluator's resolve), looked up, and only then run. Every record is
// appended to the journal once.
class Evaluations {
 public:
  Evaluations(Evaluator& evaluator, Journal& journal, ObjectiveSpec objective, PenaltySpec penalty, double tolerance);

  struct Result {
    const EvaluationRecord* record = nullptr;  // as journalled
    double value = 0.0;                      // what the optimizer sees
    bool ok = false;                         // feasible and the run completed: a candidate for the best
    bool ran = false;                        // it took (or once took) solver time: counts against the budget
    bool cache_hit = false;                  // served from the journal
    bool fresh = false;                      // evaluated now
  };

  // The tank without baffles at f (evaluated or read back first); its parts
  // normalise every other evaluation at f. Throws when it cannot be run.
  const EvaluationRecord& reference(Fidelity f);

  // kind: "design", "compare" or "fine"; extra fields go into the record.
  Result evaluate(const Layout& layout, const std::vector<ConstraintValue>& cs, Fidelity f, const std::string& kind,
                  const RecordExtras& extra = {});

  // The score of an ok record against the current reference (recomputed, so a
  // resumed study with other weights scores the journalled runs its way).
  double objective_of(const EvaluationRecord& record) const;
  // The score of an ok record, when its fidelity's reference is known.
  std::optional<Score> score_of(const EvaluationRecord& record) const;
  // The 95 % interval of an ensemble's objective from its members' parts
  // (record.members; none for a single run, or before the reference is known).
  std::optional<double> objective_interval(const EvaluationRecord& record) const;
  // The same members' objectives as a spread (its sd / sqrt(n) is the
  // noise of the mean the surrogate search is told).
  std::optional<studies::Spread> objective_spread(const EvaluationRecord& record) const;

  // Independent evaluations at once: the tasks run under
  // studies::cluster::concurrently (side by side over MPI ranks; in order on
  // one rank), and the journal entries they append are then put in the
  // order a serial run appends them: task by task, each task's in its own
  // order (Journal::reorder_tail). A record pointer a task kept names another
  // entry afterwards: map it through the returned Moved. A nested call (from
  // inside a task) runs its tasks side by side too; their entries are put in
  // the serial order when the outermost call ends, and it returns no moves.
  struct Moved {
    std::map<const EvaluationRecord*, const EvaluationRecord*> to;
    const EvaluationRecord* operator()(const EvaluationRecord* r) const {
      const auto it = to.find(r);
      return it == to.end() ? r : it->second;
    }
  };
  Moved concurrently(const std::vector<std::function<void()>>& tasks);

  const ObjectiveSpec& objective() const { return objective_; }
  Evaluator& evaluator() { return ev_; }
  Journal& journal() { return journal_; }
  double tolerance() const { return tol_; }

  int fresh_runs = 0, cache_hits = 0, invalid = 0, failed = 0;
  double fresh_seconds = 0.0;           // solver time spent in this session
  // Called after each evaluation, one at a time (under the journal's lock).
  std::function<void(const Result&)> on_result;

 private:
  Evaluator& ev_;
  Journal& journal_;
  ObjectiveSpec objective_;
  PenaltySpec penalty_;
  double tol_;
  std::map<std::string, Parts> reference_parts_;  // by fidelity
  std::map<std::string, const EvaluationRecord*> runs_;  // first record of each run ("fidelity|evaluator key")
  // evaluate() may be called from several searches at once
  // (cluster::concurrently): the journal, the run index and the counters
  // are kept under mu_, and a run asked for while it is running elsewhere
  // waits for it instead of running twice. The solver runs outside the lock.
  std::mutex mu_;
  std::condition_variable run_done_;
  std::set<std::string> running_;  // run keys being evaluated now
  // Inside concurrently(): for every journal entry a task was handed
  // (appended now, or found: a resumed run), its first (task, sequence in
  // task), by entry index.
  bool in_section_ = false;
  std::size_t section_start_ = 0;
  std::map<std::size_t, std::vector<int>> section_touched_;
  void touched(const EvaluationRecord& rec);  // under mu_
  void index_run(const EvaluationRecord& rec);
  // An infeasible point's record (journalled once per verdict).
  Result finish_invalid(EvaluationRecord rec, const Layout& layout, const std::string& reason, double value);
  // The evaluator's run; what it throws, and a non-finite part, is a failed outcome.
  Outcome run(const Layout& layout, Fidelity f);
  // Under g: the journal's record of key; else nullptr, with same set to the
  // journalled run of run_key when there is one. A run of run_key under way
  // in another search is waited for: its result serves both.
  const EvaluationRecord* look_up(const std::string& key, const std::string& run_key, std::unique_lock<std::mutex>& g,
                                  const EvaluationRecord*& same);
  // Under g: the new record of an evaluation, its outcome that of same or of
  // a run now (outside the lock), journalled and counted.
  const EvaluationRecord& journal_outcome(EvaluationRecord rec, const Layout& layout, const std::string& key,
                                          const std::string& run_key, const EvaluationRecord* same,
                                          std::unique_lock<std::mutex>& g, Result& res);
  // The outcome's fields of a record, its objective scored when the reference is known.
  void record_outcome(EvaluationRecord& rec, const Outcome& o, bool reused) const;
};

}  // namespace optimize
