// The NLopt search: the algorithms offered, the start points, one NLopt run
// per start (repair of infeasible points, the budget's stop) and the spaces
// searched at once. Every point goes through Evaluations (evaluations.cpp).
#include "optimize/search.hpp"
#include "search_parts.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <set>
#include <stdexcept>
#include <fmt/format.h>

namespace optimize {

// ---- algorithms ----------------------------------------------------------------

namespace {

struct AlgorithmInfo {
  const char* name;
  nlopt_algorithm alg;
  bool global, stochastic, constraints, repair;
};

// The surrogate search is not NLopt's: it has no nlopt_algorithm.
constexpr nlopt_algorithm kNotNlopt = NLOPT_NUM_ALGORITHMS;

const std::vector<AlgorithmInfo>& algorithms() {
  // COBYLA and ISRES take the constraints as constraints; the others see a
  // penalised objective (PenaltySpec).
  static const std::vector<AlgorithmInfo> a = {
      {"cobyla", NLOPT_LN_COBYLA, false, false, true, true},   {"bobyqa", NLOPT_LN_BOBYQA, false, false, false, true},
      {"sbplx", NLOPT_LN_SBPLX, false, false, false, true},     {"direct_l", NLOPT_GN_DIRECT_L, true, false, false, false},
      {"crs2", NLOPT_GN_CRS2_LM, true, true, false, false},     {"isres", NLOPT_GN_ISRES, true, true, true, false},
      // Seeded initial design; the feasible set is searched as such (gp_search.cpp).
      {"gp", kNotNlopt, true, true, true, false}};
  return a;
}

const AlgorithmInfo& info(const std::string& name) {
  for (const auto& a : algorithms())
    if (name == a.name) return a;
  throw std::invalid_argument(fmt::format("unknown algorithm '{}'", name));
}

}  // namespace

const std::vector<std::string>& algorithm_names() {
  static const std::vector<std::string> n = [] {
    std::vector<std::string> v;
    for (const auto& a : algorithms()) v.push_back(a.name);
    return v;
  }();
  return n;
}
bool algorithm_is_global(const std::string& n) { return info(n).global; }
bool algorithm_is_stochastic(const std::string& n) { return info(n).stochastic; }
bool algorithm_takes_constraints(const std::string& n) { return info(n).constraints; }

// ---- start points --------------------------------------------------------------

using detail::unit;

std::optional<ConstraintValue> no_feasible_start(const DesignSpace& space, unsigned seed, const Context& ctx,
                                                 const ConstraintSpec& cspec) {
  auto worst = [&](int k) {
    const auto cs = constraints(layout(space, start_point(space, k, seed, ctx, cspec), ctx), cspec, ctx);
    const ConstraintValue* w = worst_violation(cs, cspec.tolerance);
    return w ? std::optional<ConstraintValue>(*w) : std::nullopt;
  };
  const auto w0 = worst(0);
  return w0 && worst(1) ? w0 : std::nullopt;
}

std::vector<double> start_point(const DesignSpace& space, int k, unsigned seed, const Context& ctx,
                                const ConstraintSpec& cspec) {
  std::vector<double> x;
  for (const auto& p : space.free) x.push_back(p.start);
  if (k == 0) return x;
  std::uint64_t s = (static_cast<std::uint64_t>(seed) << 32) ^ static_cast<std::uint64_t>(k);
  std::vector<double> u(space.size());
  for (int draw = 0; draw < 200; ++draw) {
    for (double& v : u) v = unit(s);
    x = space.to_params(u);
    if (!worst_violation(constraints(layout(space, x, ctx), cspec, ctx), cspec.tolerance)) break;
  }
  return x;
}

// ---- the search ----------------------------------------------------------------

namespace detail {


std::vector<ConstraintValue> check(const StartState& st, const std::vector<double>& uu, Layout& l) {
  l = layout(*st.space, st.space->to_params(uu), *st.ctx);
  return constraints(l, *st.cspec, *st.ctx);
}

// Pull the point back along the line to the (feasible) anchor until the
// rounded layout is feasible, run it there, and charge the distance: the
// extended objective is continuous and never below the constrained
// optimum, so the local algorithms converge to the boundary without a
// tuned penalty (docs/optimize.md). Returns the charge; l, cs and
// extra.repaired_from become the repaired point's.
double pull_back(const StartState& st, const std::vector<double>& uv, Layout& l, std::vector<ConstraintValue>& cs,
                 RecordExtras& extra) {
  const std::size_t n = uv.size();
  const std::vector<double>& a = *st.anchor;
  double lo = 0.0, hi = 1.0;
  Layout trial;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    std::vector<double> um(n);
    for (std::size_t i = 0; i < n; ++i) um[i] = a[i] + mid * (uv[i] - a[i]);
    if (worst_violation(check(st, um, trial), st.cspec->tolerance)) hi = mid; else lo = mid;
  }
  std::vector<double> up(n);
  double d2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    up[i] = a[i] + lo * (uv[i] - a[i]);
    d2 += (uv[i] - up[i]) * (uv[i] - up[i]);
  }
  const double repair_cost = st.takes_constraints ? 0.0 : st.repair_slope * std::sqrt(d2);
  NamedValues from;
  const auto xs = st.space->to_params(uv);
  for (std::size_t i = 0; i < n; ++i) from[st.space->free[i].name] = xs[i];
  extra.repaired_from = from;
  cs = check(st, up, l);
  return repair_cost;
}

bool better(const Evaluations& evals, const EvaluationRecord& rec, const EvaluationRecord* have) {
  return !have || evals.objective_of(rec) < evals.objective_of(*have);
}

void note_in_space(StartState& st, const Evaluations::Result& r) {
  const EvaluationRecord& rec = *r.record;
  if (r.ran) st.space_seen->insert(rec.key);
  if (r.ok) {
    if (st.space_ok_keys->insert(rec.key).second) st.space_ok->push_back(&rec);
    if (better(*st.evals, rec, *st.space_best)) *st.space_best = &rec;
  }
}

void note_in_search(StartState& st, const Evaluations::Result& r) {
  const EvaluationRecord& rec = *r.record;
  std::lock_guard<std::mutex> g(*st.shared_mu);
  if (r.ran) st.all_seen->insert(rec.key);
  if (r.ok && better(*st.evals, rec, *st.best)) *st.best = &rec;
  if (st.progress && *st.progress) {
    SearchProgress p;
    p.family = st.space->family;
    p.space = st.space_index;
    p.start = st.start;
    p.starts = st.starts;
    p.runs = static_cast<int>(st.all_seen->size());
    p.budget = st.budget_total;
    p.result = &r;
    p.best = *st.best;
    (*st.progress)(p);
  }
  if (st.opt && st.space_seen->size() >= st.stop_at) nlopt_force_stop(st.opt);
}

void eval_point(StartState& st, const double* u) {
  const std::size_t n = st.space->size();
  if (st.last_u.size() == n && std::equal(st.last_u.begin(), st.last_u.end(), u)) return;
  ++st.calls;
  const std::vector<double> uv(u, u + n);
  Layout l;
  auto cs = check(st, uv, l);
  // NLopt is told the constraints at the point it asked for, also when a
  // repaired point is what runs: COBYLA's model of them stays true.
  const auto cs_asked = cs;
  RecordExtras extra;
  extra.space = st.space_index;
  extra.start = st.start;
  double repair_cost = 0.0;
  if (st.repair && st.anchor && worst_violation(cs, st.cspec->tolerance)) repair_cost = pull_back(st, uv, l, cs, extra);
  const Evaluations::Result r = st.evals->evaluate(l, cs, Fidelity::search, "design", extra);
  note_in_space(st, r);
  st.last_u.assign(u, u + n);
  st.last_value = r.value + repair_cost;
  st.last_c.clear();
  for (const auto& c : cs_asked) st.last_c.push_back(c.value);
  note_in_search(st, r);
}

double objective_cb(unsigned n, const double* u, double* grad, void* data) {
  auto& st = *static_cast<StartState*>(data);
  (void)n;
  (void)grad;  // derivative-free algorithms only
  try {
    eval_point(st, u);
  } catch (...) {
    // An exception must not cross NLopt's C code: keep it, stop, rethrow after.
    st.error = std::current_exception();
    nlopt_force_stop(st.opt);
    return HUGE_VAL;
  }
  return st.last_value;
}

void constraints_cb(unsigned m, double* result, unsigned n, const double* u, double* grad, void* data) {
  auto& st = *static_cast<StartState*>(data);
  (void)n;
  (void)grad;
  try {
    eval_point(st, u);
    for (unsigned i = 0; i < m; ++i) result[i] = st.last_c.at(i);
  } catch (...) {
    st.error = std::current_exception();
    nlopt_force_stop(st.opt);
    for (unsigned i = 0; i < m; ++i) result[i] = 0.0;
  }
}

std::string stop_text(nlopt_result r, bool budget) {
  switch (r) {
    case NLOPT_SUCCESS: return "converged";
    case NLOPT_STOPVAL_REACHED: return "stopval reached";
    case NLOPT_FTOL_REACHED: return "converged (objective change below ftol)";
    case NLOPT_XTOL_REACHED: return "converged (step below xtol)";
    case NLOPT_MAXEVAL_REACHED: return "max_calls reached";
    case NLOPT_MAXTIME_REACHED: return "time limit reached";
    case NLOPT_FORCED_STOP: return budget ? "evaluation budget used" : "stopped";
    case NLOPT_ROUNDOFF_LIMITED: return "stopped by roundoff";
    case NLOPT_OUT_OF_MEMORY: return "out of memory";
    case NLOPT_INVALID_ARGS: return "invalid arguments";
    default: return fmt::format("NLopt failure ({})", static_cast<int>(r));
  }
}

struct OptHandle {
  nlopt_opt o;
  ~OptHandle() { nlopt_destroy(o); }
};


StartState start_state(Shared& sh, const DesignSpace& space, int si, SpaceOut& so, int k, int budget) {
  StartState st;
  st.space = &space;
  st.ctx = &sh.ctx;
  st.cspec = &sh.cspec;
  st.evals = &sh.evals;
  st.space_index = si;
  st.start = k;
  st.starts = sh.opt.starts;
  st.space_seen = &so.seen;
  st.all_seen = &sh.all_seen;
  st.budget_total = sh.opt.max_evals;
  st.stop_at = so.seen.size() + static_cast<std::size_t>(budget);
  st.space_ok = &so.ok;
  st.space_ok_keys = &so.ok_keys;
  st.best = &sh.best;
  st.space_best = &so.best;
  st.progress = &sh.progress;
  st.shared_mu = &sh.mu;
  return st;
}

// NLopt's settings for a start: the unit box, the stopping rules, the first
// step, the population and the seed.
void set_up(nlopt_opt o, const AlgorithmInfo& alg, const LoopOptions& opt, unsigned n, int budget, const char* label,
            int si, int k) {
  const std::vector<double> lo(n, 0.0), hi(n, 1.0);
  nlopt_set_lower_bounds(o, lo.data());
  nlopt_set_upper_bounds(o, hi.data());
  const std::vector<double> xtol(n, opt.xtol);
  nlopt_set_xtol_abs(o, xtol.data());
  if (opt.ftol > 0) nlopt_set_ftol_abs(o, opt.ftol);
  nlopt_set_maxeval(o, opt.max_calls > 0 ? opt.max_calls : 40 * budget + 100);
  if (!alg.global) {
    // A polish starts where the global search left off: a smaller first step.
    const std::vector<double> step(n, std::string(label) == "polish" ? 0.25 * opt.initial_step : opt.initial_step);
    nlopt_set_initial_step(o, step.data());
  }
  if (opt.population > 0 && alg.global) nlopt_set_population(o, static_cast<unsigned>(opt.population));
  // NLopt seeds its generator from the clock unless told: a fixed seed per
  // start makes the stochastic algorithms replay exactly on resume.
  nlopt_srand(static_cast<unsigned long>(opt.seed) * 1000003ul + static_cast<unsigned long>(si) * 1009ul +
              static_cast<unsigned long>(k));
}

// One NLopt run from u0 until it converges or has run `budget` new designs.
void run_start(Shared& sh, const DesignSpace& space, int si, SpaceOut& so, const AlgorithmInfo& alg, int k,
               std::vector<double> u, int budget, const char* label) {
  const unsigned n = static_cast<unsigned>(space.size());
  OptHandle h{nlopt_create(alg.alg, n)};
  if (!h.o) throw std::runtime_error("NLopt: cannot create the optimizer");
  StartState st = start_state(sh, space, si, so, k, budget);
  st.opt = h.o;
  set_up(h.o, alg, sh.opt, n, budget, label, si, k);
  nlopt_set_min_objective(h.o, objective_cb, &st);
  for (double& v : u) v = std::clamp(v, 0.0, 1.0);
  const std::vector<double> anchor = u;
  st.repair = alg.repair;
  st.repair_slope = sh.opt.repair_slope;
  st.takes_constraints = alg.constraints;
  const auto cs0 = constraints(layout(space, space.to_params(u), sh.ctx), sh.cspec, sh.ctx);
  if (!worst_violation(cs0, sh.cspec.tolerance)) st.anchor = &anchor;
  if (alg.constraints) {
    const std::vector<double> tol(cs0.size(), 0.0);
    nlopt_add_inequality_mconstraint(h.o, static_cast<unsigned>(cs0.size()), constraints_cb, &st, tol.data());
  }
  double f = 0.0;
  const nlopt_result r = nlopt_optimize(h.o, u.data(), &f);
  if (st.error) std::rethrow_exception(st.error);
  so.calls += st.calls;
  so.stops.push_back(fmt::format("{} {} {} ({}): {} after {} calls; {} designs run in this space", space.family,
                                 label, k, alg.name, stop_text(r, so.seen.size() >= st.stop_at), st.calls,
                                 so.seen.size()));
}

// Space si's starts, then (a global algorithm) a polish from its best design.
void search_space(Shared& sh, const DesignSpace& space, int si, int nspaces, const AlgorithmInfo& main_alg,
                  SpaceOut& so) {
  const LoopOptions& opt = sh.opt;
  if (main_alg.alg == kNotNlopt) return search_space_gp(sh, space, si, nspaces, so);
  // The budget is shared evenly between spaces, then between starts; what a
  // start leaves unused (it converged) goes to the starts after it.
  const int share = space_share(opt, si, nspaces);
  const int polish_share = main_alg.global ? static_cast<int>(std::floor(opt.polish * share)) : 0;
  const std::set<std::string>& space_seen = so.seen;

  const int search_share = share - polish_share;
  for (int k = 0; k < opt.starts; ++k) {
    const int left = search_share - static_cast<int>(space_seen.size());
    if (left <= 0) break;
    const int start_share = (left + (opt.starts - k) - 1) / (opt.starts - k);
    run_start(sh, space, si, so, main_alg, k, space.to_unit(start_point(space, k, opt.seed, sh.ctx, sh.cspec)),
              start_share, "start");
  }
  if (polish_share > 0 && so.best) {
    std::vector<double> x;
    for (const auto& p : space.free) x.push_back(so.best->params.at(p.name));
    const int left = share - static_cast<int>(space_seen.size());
    if (left > 0) run_start(sh, space, si, so, info("cobyla"), opt.starts, space.to_unit(x), left, "polish");
  }
}

// The spaces' results, merged in space order.
SearchOutcome merged(const std::vector<SpaceOut>& per, const Evaluations::Moved& moved, const Evaluations& evals,
                     int runs) {
  SearchOutcome out;
  std::set<std::string> ranked_keys;
  for (const SpaceOut& so : per) {
    const EvaluationRecord* b = moved(so.best);
    if (b && (!out.best || evals.objective_of(*b) < evals.objective_of(*out.best))) out.best = b;
    for (const EvaluationRecord* r : so.ok)
      if (ranked_keys.insert(moved(r)->key).second) out.ranked.push_back(moved(r));
    out.calls += so.calls;
    out.stops.insert(out.stops.end(), so.stops.begin(), so.stops.end());
  }
  out.runs = runs;
  // In the order the designs were first evaluated (space by space), so ties
  // keep the earlier design, as the best does.
  std::stable_sort(out.ranked.begin(), out.ranked.end(), [&](const EvaluationRecord* a, const EvaluationRecord* b) {
    return evals.objective_of(*a) < evals.objective_of(*b);
  });
  return out;
}

}  // namespace detail

SearchOutcome search(const std::vector<DesignSpace>& spaces, const Context& ctx, const ConstraintSpec& cspec,
                     Evaluations& evals, const LoopOptions& opt,
                     const std::function<void(const SearchProgress&)>& progress) {
  using namespace detail;
  const AlgorithmInfo& main_alg = info(opt.algorithm);
  const int nspaces = static_cast<int>(spaces.size());
  for (const DesignSpace& space : spaces)
    if (opt.algorithm == "bobyqa" && space.size() < 2)
      throw std::invalid_argument(fmt::format("optimizer.algorithm = 'bobyqa': needs at least 2 free parameters "
                                              "(family {} has {}); use cobyla or sbplx",
                                              space.family, space.size()));
  // Each space's search depends on nothing but its own designs' values: its
  // budget is fixed in advance, and a design counts against it when the
  // space asks for it, run now or found in the journal. So the spaces can be
  // searched at once (under MPI, studies::cluster::concurrently) with the
  // answer of a serial search: the best is merged in space order, ties to
  // the earlier space, as the serial order has it.
  std::vector<SpaceOut> per(spaces.size());
  Shared sh(ctx, cspec, evals, opt, progress);
  std::vector<std::function<void()>> tasks;
  for (int si = 0; si < nspaces; ++si)
    tasks.push_back([&, si] {
      const auto i = static_cast<std::size_t>(si);
      search_space(sh, spaces[i], si, nspaces, main_alg, per[i]);
    });
  const Evaluations::Moved moved = evals.concurrently(tasks);
  return merged(per, moved, evals, static_cast<int>(sh.all_seen.size()));
}

}  // namespace optimize
