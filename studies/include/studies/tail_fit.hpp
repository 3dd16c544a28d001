#pragma once
// Tail models of impact events, fitted by maximum likelihood (NLopt), and
// the profile-likelihood confidence interval of a tail quantile
// (docs/extremes.md has the formulas and why each choice).
//
// Both models describe the excesses y = x - u of the events x above a
// threshold u:
//  - Weibull, location at the threshold: P(Y > y) = exp(-(y / lambda)^k),
//    shape k > 0, scale lambda > 0 (the "three-parameter Weibull" of
//    sloshing practice with its location fixed at the threshold);
//  - generalized Pareto (GPD): P(Y > y) = (1 + xi y / sigma)^(-1/xi)
//    (exp(-y / sigma) at xi = 0), shape xi, scale sigma > 0, the limit law of
//    excesses over a high threshold (Pickands 1975).
#include <string>
#include <vector>

namespace studies {

enum class TailModel { weibull, gpd };
const char* to_string(TailModel model);

struct TailFit {
  TailModel model = TailModel::gpd;
  double threshold = 0.0;  // u: the fit describes x - u
  double shape = 0.0;      // Weibull k, GPD xi
  double scale = 0.0;      // Weibull lambda, GPD sigma
  int n = 0;               // excesses fitted
  double loglik = 0.0;     // at the optimum
  bool ok = false;         // the optimiser converged to a finite likelihood
};

// The GPD's shape is kept in [kGpdShapeMin, kGpdShapeMax]: below -1 the
// likelihood is unbounded, above 2 the tail has no finite mean and no
// sloshing load is that heavy.
inline constexpr double kGpdShapeMin = -0.95, kGpdShapeMax = 2.0;

// The maximum-likelihood fit of `model` to the excesses (each > 0) over u.
// Needs at least 5 excesses; fewer, or a non-positive one, throw
// std::invalid_argument.
TailFit fit_tail(TailModel model, const std::vector<double>& excesses, double threshold);

// P(X > x | X > u) of the fitted model (1 for x <= u).
double tail_survival(const TailFit& fit, double x);
// The level x with P(X > x | X > u) = p, p in (0, 1].
double tail_quantile(const TailFit& fit, double p);

// The log-likelihood of the excesses at given parameters (-inf outside the
// support); what the fit maximises.
double tail_loglik(TailModel model, const std::vector<double>& excesses, double shape, double scale);

// A value and its confidence interval; hi is +inf when the profile
// likelihood does not fall to the interval's level (a short record of a
// heavy tail cannot bound the quantile from above: say so, do not invent it).
struct Interval {
  double value = 0.0, lo = 0.0, hi = 0.0;
  double level = 0.95;
};

// The quantile tail_quantile(fit, p) and its profile-likelihood interval at
// `level`: every quantile whose profile log-likelihood lies within
// chi2_1(level) / 2 of the maximum (Coles 2001, sec. 2.6.6 and 4.3.3). The
// profile maximises over the shape with the scale fixed by the quantile.
Interval quantile_interval(const TailFit& fit, const std::vector<double>& excesses, double p, double level = 0.95);

}  // namespace studies
