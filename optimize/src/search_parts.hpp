#pragma once
// What the searches share inside optimize/: the state of one start, of one
// space and of the whole search, and the accounting every point goes
// through, so the NLopt starts (search.cpp) and the surrogate search
// (gp_search.cpp) count runs, bests and budgets the same way. Not a public
// header.
#include <nlopt.h>

#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <vector>
#include "optimize/search.hpp"

namespace optimize::detail {

// splitmix64: a fixed, portable sequence (std:: distributions are not the
// same across standard libraries, and resume relies on the same points).
inline std::uint64_t mix(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

inline double unit(std::uint64_t& s) { return static_cast<double>(mix(s) >> 11) * 0x1.0p-53; }

struct StartState {
  const DesignSpace* space = nullptr;
  const Context* ctx = nullptr;
  const ConstraintSpec* cspec = nullptr;
  Evaluations* evals = nullptr;
  int space_index = 0, start = 0, starts = 1;
  std::set<std::string>* space_seen = nullptr;   // designs run in this space
  std::set<std::string>* all_seen = nullptr;     // designs run in the whole search (under shared_mu)
  int budget_total = 0;
  std::size_t stop_at = 0;                        // space_seen size that ends this start
  std::vector<const EvaluationRecord*>* space_ok = nullptr;  // this space's ok designs, first evaluation first
  std::set<std::string>* space_ok_keys = nullptr;
  const EvaluationRecord** best = nullptr;        // over the whole search so far, for progress (under shared_mu)
  const EvaluationRecord** space_best = nullptr;  // in this space (where a polish starts)
  const std::function<void(const SearchProgress&)>* progress = nullptr;
  // The state spaces share when they are searched at once (cluster::concurrently).
  std::mutex* shared_mu = nullptr;
  nlopt_opt opt = nullptr;
  std::exception_ptr error;
  int calls = 0;
  std::vector<double> last_u;
  double last_value = 0.0;
  std::vector<double> last_c;
  bool repair = false;                            // local algorithms: infeasible points are repaired
  const std::vector<double>* anchor = nullptr;    // feasible point (unit space) repairs pull towards
  double repair_slope = 10.0;
  bool takes_constraints = false;
};

// What the spaces' searches share; all_seen and best under mu, as the spaces
// may be searched at once (cluster::concurrently).
struct Shared {
  Shared(const Context& c, const ConstraintSpec& cs, Evaluations& e, const LoopOptions& o,
         const std::function<void(const SearchProgress&)>& p)
      : ctx(c), cspec(cs), evals(e), opt(o), progress(p) {}
  const Context& ctx;
  const ConstraintSpec& cspec;
  Evaluations& evals;
  const LoopOptions& opt;
  const std::function<void(const SearchProgress&)>& progress;
  std::mutex mu;
  std::set<std::string> all_seen;
  const EvaluationRecord* best = nullptr;
};

struct SpaceOut {
  const EvaluationRecord* best = nullptr;
  std::vector<const EvaluationRecord*> ok;
  std::set<std::string> ok_keys, seen;
  std::vector<std::string> stops;
  int calls = 0;
};


// The layout at a point of the unit space, and its constraints.
std::vector<ConstraintValue> check(const StartState& st, const std::vector<double>& uu, Layout& l);
// Ties keep the earlier design, so the best is the same on every replay.
bool better(const Evaluations& evals, const EvaluationRecord& rec, const EvaluationRecord* have);
// The evaluation in this space's account: the designs run, the ok ones, its best.
void note_in_space(StartState& st, const Evaluations::Result& r);
// The evaluation in the whole search's account (shared by the spaces), the
// progress, and (an NLopt start) the stop when the start's budget is spent.
void note_in_search(StartState& st, const Evaluations::Result& r);
// Start k of space si, to end when it has run `budget` new designs.
StartState start_state(Shared& sh, const DesignSpace& space, int si, SpaceOut& so, int k, int budget);

// Space si's share of the budget: max_evals split evenly between the
// spaces, the remainder to the first ones.
inline int space_share(const LoopOptions& opt, int si, int nspaces) {
  return opt.max_evals / nspaces + (si < opt.max_evals % nspaces ? 1 : 0);
}

// The surrogate search of space si (optimizer.algorithm: gp): its whole
// share of the budget, in batches of opt.batch designs (gp_search.cpp).
void search_space_gp(Shared& sh, const DesignSpace& space, int si, int nspaces, SpaceOut& so);

}  // namespace optimize::detail
