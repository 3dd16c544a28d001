// The surrogate-assisted search (optimizer.algorithm: gp; docs/optimize.md,
// "The surrogate search"): a seeded space-filling start, then batches of
// designs that maximise the expected improvement of a Gaussian-process model
// (gp.hpp) over the feasible set, each batch run side by side. A design is
// proposed from the designs' values alone, in the order they were asked for,
// so the search depends on its seed and batch size, never on which rank
// finished first.
#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <fmt/format.h>
#include "optimize/gp.hpp"
#include "search_parts.hpp"

namespace optimize::detail {

namespace {

// Candidates drawn per free parameter when the acquisition (or the model's
// minimum) is maximised: a seeded cloud, the best few refined by COBYLA.
constexpr int kCandidatesPerDim = 400;
constexpr int kRefined = 3;
constexpr double kLocalSpread = 0.05;
constexpr double kExplore = 0.01;  // of each range: the cloud around the best designs

struct Observed {
  std::vector<double> u;
  double value = 0.0;
  double noise = -1.0;     // variance of the value where known (an ensemble), else estimated (< 0)
  bool completed = false;  // the run completed: value is its objective
};

class GpSpace {
 public:
  GpSpace(Shared& sh, const DesignSpace& space, int si, SpaceOut& so, int budget)
      : sh_(sh), space_(space), si_(si), so_(so), budget_(budget), st_(start_state(sh, space, si, so, 0, budget)) {
    seed_ = (static_cast<std::uint64_t>(sh.opt.seed) << 32) ^ (0x9e3779b9ull * static_cast<std::uint64_t>(si + 1));
  }

  void run() {
    const std::size_t d = space_.size();
    const int q = std::max(1, sh_.opt.batch);
    const int n0 = sh_.opt.initial > 0 ? sh_.opt.initial : static_cast<int>(2 * d + 1);
    run_batch(initial_design(std::min(n0, budget_)), {});
    std::string why = "evaluation budget used";
    int rounds = 0;
    while (left() > 0) {
      if (ok_count() < 2) {  // too few completed designs to model: fill the space further
        const auto more = initial_design(static_cast<int>(data_.size()) + std::min(q, left()));
        std::vector<std::vector<double>> fresh(more.begin() + static_cast<long>(data_.size()), more.end());
        if (fresh.empty()) {
          why = "no further feasible design found";
          break;
        }
        run_batch(fresh, {});
        continue;
      }
      const gp::Model model = gp::Model::fit(xs(), ys(), noises());
      const gp::Prediction pmin = model_minimum(model, rounds);
      std::vector<std::vector<double>> batch;
      std::vector<NamedValues> notes;
      gp::Model believed = model;
      std::set<std::string> in_batch;
      // A round explores while the model expects more than ftol below the
      // incumbent less the margin, and otherwise refines next to the
      // incumbent (no margin); the search stops when neither is expected to
      // gain ftol.
      const double best = best_mean(model);
      if (margin_ < 0) margin_ = kExplore * value_range();  // fixed from the first model on
      double margin = margin_;
      for (int j = 0; j < std::min(q, left()); ++j) {
        auto pick = maximise_ei(believed, best - margin, in_batch, batch, rounds * q + j);
        if (j == 0 && margin > 0 && (!pick || pick->second < sh_.opt.ftol)) {
          margin = 0.0;
          pick = maximise_ei(believed, best, in_batch, batch, rounds * q + j);
        }
        if (!pick) break;
        const auto& [u, ei] = *pick;
        if (j == 0 && ei < sh_.opt.ftol) break;
        batch.push_back(u);
        notes.push_back({{"expected_improvement", ei}, {"predicted_min", pmin.mean}, {"predicted_sd", pmin.sd}});
        Layout l;
        check(st_, u, l);
        in_batch.insert(l.text());
        believed = believed.believing(u, believed.predict(u).mean);
      }
      ++rounds;
      if (batch.empty()) {
        why = "converged (expected improvement below ftol)";
        break;
      }
      run_batch(batch, notes);
    }
    so_.stops.push_back(fmt::format("{} gp ({} per batch, {} initial): {} after {} designs proposed; {} designs run "
                                    "in this space",
                                    space_.family, q, std::min(n0, budget_), why, asked_.size(), so_.seen.size()));
    so_.calls += static_cast<int>(asked_.size());
  }

 private:
  Shared& sh_;
  const DesignSpace& space_;
  int si_;
  SpaceOut& so_;
  int budget_;
  StartState st_;
  std::uint64_t seed_ = 0;
  std::vector<Observed> data_;
  std::set<std::string> asked_;  // layout texts proposed so far
  double worst_ok_ = -HUGE_VAL;
  int batches_ = 0;
  double margin_ = -1.0;  // the exploration margin; < 0 until the first model sets it

  int left() const { return budget_ - static_cast<int>(so_.seen.size()); }
  int ok_count() const {
    int n = 0;
    for (const auto& o : data_) n += o.completed;
    return n;
  }
  std::vector<std::vector<double>> xs() const {
    std::vector<std::vector<double>> v;
    for (const auto& o : data_) v.push_back(o.u);
    return v;
  }
  std::vector<double> ys() const {
    std::vector<double> v;
    for (const auto& o : data_) v.push_back(o.value);
    return v;
  }
  std::vector<double> noises() const {
    std::vector<double> v;
    for (const auto& o : data_) v.push_back(o.noise);
    return v;
  }

  bool feasible(const std::vector<double>& u, std::string* text = nullptr) const {
    Layout l;
    const auto cs = check(st_, u, l);
    if (text) *text = l.text();
    return !worst_violation(cs, sh_.cspec.tolerance);
  }

  // The study's start (when feasible) and seeded feasible points chosen one
  // by one as far as possible from those before them (maximin), from a pool
  // of a size fixed by the budget: the first k points are the same for
  // every n >= k.
  std::vector<std::vector<double>> initial_design(int n) const {
    std::vector<std::vector<double>> chosen;
    const auto u0 = space_.to_unit(start_point(space_, 0, sh_.opt.seed, sh_.ctx, sh_.cspec));
    if (feasible(u0)) chosen.push_back(u0);
    std::uint64_t s = seed_ ^ 0x5eedull;
    std::vector<std::vector<double>> pool;
    const int want = 64 * std::max(budget_, 1);
    for (int draw = 0; draw < 100 * want && static_cast<int>(pool.size()) < want; ++draw) {
      std::vector<double> u(space_.size());
      for (double& v : u) v = unit(s);
      if (feasible(u)) pool.push_back(u);
    }
    auto dist2 = [](const std::vector<double>& a, const std::vector<double>& b) {
      double s2 = 0.0;
      for (std::size_t k = 0; k < a.size(); ++k) s2 += (a[k] - b[k]) * (a[k] - b[k]);
      return s2;
    };
    while (static_cast<int>(chosen.size()) < n && !pool.empty()) {
      std::size_t pick = 0;
      double far = -1.0;
      for (std::size_t i = 0; i < pool.size(); ++i) {
        double m = HUGE_VAL;
        for (const auto& c : chosen) m = std::min(m, dist2(pool[i], c));
        if (chosen.empty()) m = 0.0;
        if (m > far) far = m, pick = i;
      }
      chosen.push_back(pool[pick]);
      pool.erase(pool.begin() + static_cast<long>(pick));
    }
    return chosen;
  }

  // The batch run side by side (Evaluations::concurrently puts the journal
  // in serial order), then accounted and learnt from in the order asked.
  void run_batch(const std::vector<std::vector<double>>& us, const std::vector<NamedValues>& notes) {
    std::vector<Evaluations::Result> res(us.size());
    std::vector<std::function<void()>> tasks;
    for (std::size_t k = 0; k < us.size(); ++k) {
      Layout l;
      const auto cs = check(st_, us[k], l);
      asked_.insert(l.text());
      RecordExtras extra;
      extra.space = si_;
      extra.start = 0;
      // The batch number lets the makespan replay (scripts/search_makespan.py)
      // run a batch's designs side by side.
      extra.model = k < notes.size() ? notes[k] : NamedValues{};
      (*extra.model)["batch"] = batches_;
      tasks.push_back([this, &res, k, l, cs, extra] {
        res[k] = sh_.evals.evaluate(l, cs, Fidelity::search, "design", extra);
      });
    }
    const Evaluations::Moved moved = sh_.evals.concurrently(tasks);
    ++batches_;
    for (std::size_t k = 0; k < us.size(); ++k) {
      Evaluations::Result& r = res[k];
      r.record = moved(r.record);
      note_in_space(st_, r);
      note_in_search(st_, r);
      Observed o;
      o.u = us[k];
      if (r.ok) {
        o.completed = true;
        o.value = sh_.evals.objective_of(*r.record);
        if (const auto sp = sh_.evals.objective_spread(*r.record); sp && sp->n >= 2)
          o.noise = sp->sd * sp->sd / sp->n;
        worst_ok_ = std::max(worst_ok_, o.value);
      } else {
        // A run that failed (or a scene that refused the design) is taught
        // to the model as the worst completed design: it steers away
        // without one flat penalty dwarfing the objective's scale.
        o.value = std::numeric_limits<double>::quiet_NaN();
      }
      data_.push_back(o);
    }
    for (auto& o : data_)
      if (!o.completed) o.value = worst_ok_ > -HUGE_VAL ? worst_ok_ : 1.0;  // the bare tank's score
  }

  // The plug-in incumbent of noisy EI: the lowest predicted mean at a design
  // run. While exploring, the improvement is counted below it less a margin
  // of 1 % of the values' range (Lizotte's xi = 0.01, margin_): without it
  // the noise keeps the expected improvement next to the incumbent above
  // that of unexplored regions, and the search stays in the first basin it
  // finds.
  double best_mean(const gp::Model& m) const {
    double b = HUGE_VAL;
    for (const auto& o : data_) b = std::min(b, m.predict(o.u).mean);
    return b;
  }

  double value_range() const {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (const auto& o : data_) lo = std::min(lo, o.value), hi = std::max(hi, o.value);
    return hi - lo;
  }


  // Seeded candidates: uniform over the box and a cloud around the designs
  // the model likes best; feasible ones only, each with its layout's text
  // (laid out once here, not again to tell a new design from one asked for).
  struct Candidate {
    std::vector<double> u;
    std::string text;
  };
  std::vector<Candidate> candidates(const gp::Model& m, int salt) const {
    const std::size_t d = space_.size();
    std::uint64_t s = seed_ ^ (0xacc0ull + static_cast<std::uint64_t>(salt) * 0x100000001b3ull);
    std::vector<Candidate> out;
    auto keep = [&](std::vector<double> u) {
      std::string t;
      if (feasible(u, &t)) out.push_back({std::move(u), std::move(t)});
    };
    for (int i = 0; i < kCandidatesPerDim * static_cast<int>(d); ++i) {
      std::vector<double> u(d);
      for (double& v : u) v = unit(s);
      keep(std::move(u));
    }
    std::vector<std::pair<double, std::size_t>> ranked;
    for (std::size_t i = 0; i < data_.size(); ++i) ranked.push_back({m.predict(data_[i].u).mean, i});
    std::sort(ranked.begin(), ranked.end());
    for (std::size_t r = 0; r < std::min<std::size_t>(3, ranked.size()); ++r)
      for (int i = 0; i < 40 * static_cast<int>(d); ++i) {
        std::vector<double> u = data_[ranked[r].second].u;
        for (double& v : u) v = std::clamp(v + kLocalSpread * (2.0 * unit(s) - 1.0), 0.0, 1.0);
        keep(std::move(u));
      }
    return out;
  }

  // COBYLA from u on f (maximised) within the constraints; the result only
  // where it is feasible and better.
  struct Local {
    const GpSpace* self;
    std::function<double(const std::vector<double>&)> f;
  };
  std::pair<std::vector<double>, double> refine(const std::function<double(const std::vector<double>&)>& f,
                                                std::vector<double> u, double fu) const {
    const unsigned n = static_cast<unsigned>(space_.size());
    Local loc{this, f};
    nlopt_opt o = nlopt_create(NLOPT_LN_COBYLA, n);
    const std::vector<double> lo(n, 0.0), hi(n, 1.0), step(n, kLocalSpread);
    nlopt_set_lower_bounds(o, lo.data());
    nlopt_set_upper_bounds(o, hi.data());
    nlopt_set_initial_step(o, step.data());
    nlopt_set_maxeval(o, 150);
    nlopt_set_xtol_abs1(o, 1e-4);
    nlopt_set_max_objective(
        o,
        [](unsigned nn, const double* x, double*, void* data) {
          const auto& l = *static_cast<Local*>(data);
          return l.f(std::vector<double>(x, x + nn));
        },
        &loc);
    Layout l0;
    const std::size_t m = check(st_, u, l0).size();
    if (m > 0) {
      const std::vector<double> tol(m, 0.0);
      nlopt_add_inequality_mconstraint(
          o, static_cast<unsigned>(m),
          [](unsigned mm, double* result, unsigned nn, const double* x, double*, void* data) {
            const auto& l = *static_cast<Local*>(data);
            Layout lay;
            const auto cs = check(l.self->st_, std::vector<double>(x, x + nn), lay);
            for (unsigned i = 0; i < mm; ++i) result[i] = cs[i].value;
          },
          &loc, tol.data());
    }
    std::vector<double> x = u;
    double fx = 0.0;
    const nlopt_result r = nlopt_optimize(o, x.data(), &fx);
    nlopt_destroy(o);
    if (r > 0 && feasible(x) && fx > fu) return {x, fx};
    return {u, fu};
  }

  // The feasible design of highest expected improvement below `best` that
  // is not a design already asked for (or in this batch).
  // A batch's designs are also kept xtol apart (the step below which a
  // search stops: a closer pair measures the same thing twice).
  std::optional<std::pair<std::vector<double>, double>> maximise_ei(
      const gp::Model& m, double best, const std::set<std::string>& in_batch,
      const std::vector<std::vector<double>>& batch, int salt) const {
    auto fresh_text = [&](const std::vector<double>& u, const std::string& t) {
      if (asked_.count(t) || in_batch.count(t)) return false;
      for (const auto& b : batch) {
        double far = 0.0;
        for (std::size_t k = 0; k < u.size(); ++k) far = std::max(far, std::abs(u[k] - b[k]));
        if (far < sh_.opt.xtol) return false;
      }
      return true;
    };
    auto fresh = [&](const std::vector<double>& u) {
      std::string t;
      feasible(u, &t);
      return fresh_text(u, t);
    };
    auto ei = [&](const std::vector<double>& u) { return gp::expected_improvement(m.predict(u), best); };
    std::vector<std::pair<double, std::vector<double>>> scored;
    for (auto& c : candidates(m, salt))
      if (fresh_text(c.u, c.text)) scored.push_back({ei(c.u), std::move(c.u)});
    if (scored.empty()) return std::nullopt;
    std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::pair<std::vector<double>, double> top{scored[0].second, scored[0].first};
    for (std::size_t r = 0; r < std::min<std::size_t>(kRefined, scored.size()); ++r) {
      auto got = refine(ei, scored[r].second, scored[r].first);
      if (got.second > top.second && fresh(got.first)) top = got;
    }
    return top;
  }

  // Where the model puts its minimum, and how sure it is there (the search
  // history shows it as the search goes).
  gp::Prediction model_minimum(const gp::Model& m, int salt) const {
    auto neg_mean = [&](const std::vector<double>& u) { return -m.predict(u).mean; };
    std::vector<double> bu;
    double bf = -HUGE_VAL;
    for (auto& c : candidates(m, salt + 7919))
      if (const double f = neg_mean(c.u); f > bf) bf = f, bu = std::move(c.u);
    if (bu.empty()) return m.predict(data_.front().u);
    return m.predict(refine(neg_mean, bu, bf).first);
  }
};

}  // namespace

void search_space_gp(Shared& sh, const DesignSpace& space, int si, int nspaces, SpaceOut& so) {
  // The budget is shared between spaces as for the other algorithms; no
  // starts and no polish: the model spends the whole share.
  const int share = space_share(sh.opt, si, nspaces);
  if (share <= 0) return;
  GpSpace(sh, space, si, so, share).run();
}

}  // namespace optimize::detail
