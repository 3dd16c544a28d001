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

// The optimization loop: NLopt's derivative-free algorithms over design
// spaces, every evaluation journalled and served from the journal when it is
// asked for again (docs/optimize.md).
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

  // Independent evaluations at once: the tasks run under
  // studies::cluster::concurrently (side by side over MPI ranks; in order on
  // one rank), and the journal entries they append are then put in the
  // order a serial run appends them: task by task, each task's in its own
  // order (Journal::reorder_tail). A record pointer a task kept names another
  // entry afterwards: map it through the returned Moved. Nested calls run
  // their tasks in order as part of the enclosing task.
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
  std::map<std::size_t, std::pair<int, int>> section_touched_;
  void touched(const EvaluationRecord& rec);  // under mu_
  void index_run(const EvaluationRecord& rec);
  // An infeasible point's record (journalled once per verdict).
  Result finish_invalid(EvaluationRecord rec, const Layout& layout, const std::string& reason, double value);
  // The evaluator's run; what it throws, and a non-finite part, is a failed outcome.
  Outcome run(const Layout& layout, Fidelity f);
  // The outcome's fields of a record, its objective scored when the reference is known.
  void record_outcome(EvaluationRecord& rec, const Outcome& o, bool reused) const;
};

// Algorithms offered (study key optimizer.algorithm).
const std::vector<std::string>& algorithm_names();
bool algorithm_is_global(const std::string& name);
bool algorithm_is_stochastic(const std::string& name);
bool algorithm_takes_constraints(const std::string& name);

struct LoopOptions {
  std::string algorithm = "cobyla";
  int max_evals = 30;        // solver runs of distinct designs, all spaces and starts together
  int max_calls = 0;         // objective calls per start, cache hits and infeasible points included; 0: 40 x its runs + 100
  int starts = 1;            // local searches from the first start point and then from seeded random points
  unsigned seed = 1;
  double xtol = 1e-3;        // step size at which to stop, as a fraction of each parameter's range
  double ftol = 1e-4;        // objective change at which to stop (the bare tank scores 1)
  double initial_step = 0.25;  // first step, fraction of each range (local algorithms)
  int population = 0;        // CRS2 and ISRES (0: NLopt's default)
  double repair_slope = 10.0;
  // Global algorithms: this fraction of each space's budget goes to a COBYLA
  // search from the best design the global one found (they locate a basin
  // quickly and its bottom slowly, most of all at an active constraint).
  double polish = 0.25;  // BOBYQA, Sbplx: charge per unit distance (normalised space) of a repaired point
};

struct SearchProgress {
  std::string family;
  int space = 0;                       // index of the design space in the search
  int start = 0, starts = 1;
  int runs = 0, budget = 0;            // distinct designs run so far, of the budget
  const Evaluations::Result* result = nullptr;
  const EvaluationRecord* best = nullptr;
};

struct SearchOutcome {
  const EvaluationRecord* best = nullptr;               // lowest objective among ok designs
  std::vector<const EvaluationRecord*> ranked;         // every distinct ok design, best first
  int runs = 0, calls = 0;
  std::vector<std::string> stops;                      // why each start ended
};

SearchOutcome search(const std::vector<DesignSpace>& spaces, const Context& ctx, const ConstraintSpec& cspec,
                     Evaluations& evals, const LoopOptions& opt,
                     const std::function<void(const SearchProgress&)>& progress = {});

// The start point (own units) of start k of a space: the study's start for
// k = 0, a seeded random point for the others (feasible when one is found in
// 200 draws).
std::vector<double> start_point(const DesignSpace& space, int k, unsigned seed, const Context& ctx,
                                const ConstraintSpec& cspec);

// Whether a space can be searched under these constraints: nullopt when its
// start point, or failing that one of the 200 seeded random points of start
// 1, is feasible; otherwise the start point's most violated constraint (for
// the message). The study check and each trade-off budget ask it.
std::optional<ConstraintValue> no_feasible_start(const DesignSpace& space, unsigned seed, const Context& ctx,
                                                 const ConstraintSpec& cspec);

}  // namespace optimize
