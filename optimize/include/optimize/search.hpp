#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>
#include "optimize/design_space.hpp"
#include "optimize/evaluations.hpp"

// The optimization loop's search: NLopt's derivative-free algorithms over
// design spaces, each point asked for through Evaluations (docs/optimize.md).
namespace optimize {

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
  double polish = 0.25;
  // The surrogate search (algorithm gp): designs proposed at once (run side
  // by side over MPI ranks), and the seeded space-filling designs it starts
  // from (0: 2 n + 1 for n free parameters, the study's start among them).
  int batch = 1;
  int initial = 0;  // BOBYQA, Sbplx: charge per unit distance (normalised space) of a repaired point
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
