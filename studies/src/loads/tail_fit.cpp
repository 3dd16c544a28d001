// Maximum-likelihood tail fits and profile-likelihood quantile intervals
// (studies/tail_fit.hpp, docs/extremes.md).
#include "studies/tail_fit.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/weibull.hpp>
#include <fmt/format.h>
#include <nlopt.hpp>

namespace studies {

const char* to_string(TailModel model) { return model == TailModel::weibull ? "weibull" : "gpd"; }

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// What the optimiser sees outside the support: finite, so Nelder-Mead's
// simplex can step back from it.
constexpr double kOutside = 1e300;

// Minimise f over a box with Nelder-Mead from x (updated in place). Nelder-
// Mead because the likelihoods are cheap, smooth inside their support and
// walled outside it, where a gradient method would need the gradient of a
// wall. Returns the minimum.
double minimise(const std::function<double(const std::vector<double>&)>& f, std::vector<double>& x,
                const std::vector<double>& lo, const std::vector<double>& hi, const std::vector<double>& step) {
  nlopt::opt o(nlopt::LN_NELDERMEAD, static_cast<unsigned>(x.size()));
  o.set_lower_bounds(lo);
  o.set_upper_bounds(hi);
  o.set_initial_step(step);
  o.set_xtol_rel(1e-10);
  o.set_ftol_abs(1e-12);
  o.set_maxeval(4000);
  auto thunk = [](const std::vector<double>& v, std::vector<double>&, void* data) {
    const double r = (*static_cast<const std::function<double(const std::vector<double>&)>*>(data))(v);
    return std::isfinite(r) ? r : kOutside;
  };
  o.set_min_objective(thunk, const_cast<void*>(static_cast<const void*>(&f)));
  double fmin = kOutside;
  try {
    o.optimize(x, fmin);
  } catch (const nlopt::roundoff_limited&) {
    fmin = f(x);  // converged as far as round-off lets it: x is the best point found
  }
  return fmin;
}

double mean_of(const std::vector<double>& y) {
  double s = 0;
  for (double v : y) s += v;
  return s / static_cast<double>(y.size());
}

// The Weibull log-likelihood with the scale at its optimum for shape k
// (lambda^k = mean y^k), of excesses divided by their mean (so y^k neither
// overflows nor underflows at large k); `log_sum` = sum ln y of those.
double weibull_profile_k(const std::vector<double>& z, double log_sum, double k) {
  double s = 0;
  for (double v : z) s += std::pow(v, k);
  const double n = static_cast<double>(z.size());
  return n * std::log(k) - n * std::log(s / n) + (k - 1) * log_sum - n;
}

// The GPD's scale from its excess quantile y_p at tail probability p and shape xi.
double gpd_scale_from_quantile(double yp, double p, double xi) {
  const double lp = -std::log(p);
  if (std::abs(xi) < 1e-9) return yp / lp;
  return yp * xi / std::expm1(xi * lp);
}

double weibull_scale_from_quantile(double yp, double p, double k) { return yp / std::pow(-std::log(p), 1.0 / k); }

}  // namespace

double tail_loglik(TailModel model, const std::vector<double>& y, double shape, double scale) {
  if (!(scale > 0)) return -kInf;
  const double n = static_cast<double>(y.size());
  double l = -n * std::log(scale);
  if (model == TailModel::weibull) {
    if (!(shape > 0)) return -kInf;
    l += n * std::log(shape);
    for (double v : y) {
      const double z = v / scale;
      l += (shape - 1) * std::log(z) - std::pow(z, shape);
    }
    return l;
  }
  if (std::abs(shape) < 1e-9) {
    for (double v : y) l -= v / scale;
    return l;
  }
  for (double v : y) {
    const double a = 1 + shape * v / scale;
    if (!(a > 0)) return -kInf;
    l -= (1 + 1 / shape) * std::log(a);
  }
  return l;
}

TailFit fit_tail(TailModel model, const std::vector<double>& y, double threshold) {
  if (y.size() < 5) throw std::invalid_argument(fmt::format("tail fit: {} excesses: needs at least 5", y.size()));
  for (double v : y)
    if (!(v > 0) || !std::isfinite(v)) throw std::invalid_argument(fmt::format("tail fit: excess {}: must be > 0", v));
  TailFit f;
  f.model = model;
  f.threshold = threshold;
  f.n = static_cast<int>(y.size());
  const double m = mean_of(y);
  if (model == TailModel::weibull) {
    std::vector<double> z(y.size());
    double log_sum = 0;
    for (std::size_t i = 0; i < y.size(); ++i) {
      z[i] = y[i] / m;
      log_sum += std::log(z[i]);
    }
    std::vector<double> x = {0.0};  // ln k, from k = 1 (exponential)
    minimise([&](const std::vector<double>& v) { return -weibull_profile_k(z, log_sum, std::exp(v[0])); }, x,
             {std::log(0.05)}, {std::log(50.0)}, {0.3});
    f.shape = std::exp(x[0]);
    double s = 0;
    for (double v : z) s += std::pow(v, f.shape);
    f.scale = m * std::pow(s / static_cast<double>(z.size()), 1.0 / f.shape);
  } else {
    // From the moment estimates (Hosking and Wallis 1987), clipped into the box.
    double var = 0;
    for (double v : y) var += (v - m) * (v - m);
    var /= static_cast<double>(y.size() - 1);
    const double xi0 = std::clamp(0.5 * (1 - m * m / var), kGpdShapeMin + 0.05, 0.9);
    std::vector<double> x = {std::log(m * (1 - xi0)), xi0};
    minimise([&](const std::vector<double>& v) { return -tail_loglik(TailModel::gpd, y, v[1], std::exp(v[0])); }, x,
             {std::log(m) - 20, kGpdShapeMin}, {std::log(m) + 20, kGpdShapeMax}, {0.2, 0.1});
    f.scale = std::exp(x[0]);
    f.shape = x[1];
  }
  f.loglik = tail_loglik(model, y, f.shape, f.scale);
  f.ok = std::isfinite(f.loglik);
  return f;
}

double tail_survival(const TailFit& f, double x) {
  const double y = x - f.threshold;
  if (y <= 0) return 1.0;
  if (f.model == TailModel::weibull)
    return boost::math::cdf(boost::math::complement(boost::math::weibull_distribution<>(f.shape, f.scale), y));
  if (std::abs(f.shape) < 1e-9) return std::exp(-y / f.scale);
  const double a = 1 + f.shape * y / f.scale;
  return a > 0 ? std::pow(a, -1 / f.shape) : 0.0;
}

double tail_quantile(const TailFit& f, double p) {
  if (!(p > 0 && p <= 1)) throw std::invalid_argument(fmt::format("tail quantile: p = {}: must be in (0, 1]", p));
  if (f.model == TailModel::weibull)
    return f.threshold +
           boost::math::quantile(boost::math::complement(boost::math::weibull_distribution<>(f.shape, f.scale), p));
  const double lp = -std::log(p);
  return f.threshold + (std::abs(f.shape) < 1e-9 ? f.scale * lp : f.scale * std::expm1(f.shape * lp) / f.shape);
}

Interval quantile_interval(const TailFit& fit, const std::vector<double>& y, double p, double level) {
  Interval iv;
  iv.level = level;
  iv.value = tail_quantile(fit, p);
  const double yq = iv.value - fit.threshold;
  const double cut = fit.loglik - 0.5 * boost::math::quantile(boost::math::chi_squared(1), level);
  // The profile log-likelihood at excess quantile q: the best shape with the
  // scale the quantile fixes. Warm-started from the last shape, so the
  // profile is followed continuously along the search.
  double shape = fit.model == TailModel::weibull ? std::log(fit.shape) : fit.shape;
  auto profile = [&](double q) {
    std::vector<double> x = {shape};
    double best;
    if (fit.model == TailModel::weibull) {
      best = -minimise([&](const std::vector<double>& v) {
        const double k = std::exp(v[0]);
        return -tail_loglik(TailModel::weibull, y, k, weibull_scale_from_quantile(q, p, k));
      }, x, {std::log(0.05)}, {std::log(50.0)}, {0.1});
    } else {
      best = -minimise([&](const std::vector<double>& v) {
        return -tail_loglik(TailModel::gpd, y, v[0], gpd_scale_from_quantile(q, p, v[0]));
      }, x, {kGpdShapeMin}, {kGpdShapeMax}, {0.05});
    }
    shape = x[0];
    return best;
  };
  // Each side: step out geometrically until the profile drops below the
  // cut, then bisect on log q to 1e-4 relative.
  auto bound = [&](double dir) {
    shape = fit.model == TailModel::weibull ? std::log(fit.shape) : fit.shape;
    double inside = std::log(yq), outside = inside;
    const double step = std::log(1.25);
    bool found = false;
    for (int k = 0; k < 80; ++k) {
      outside = inside + dir * step;
      if (profile(std::exp(outside)) < cut) {
        found = true;
        break;
      }
      inside = outside;
    }
    if (!found) return dir > 0 ? kInf : 0.0;
    while (std::abs(outside - inside) > 1e-4) {
      const double mid = 0.5 * (inside + outside);
      (profile(std::exp(mid)) < cut ? outside : inside) = mid;
    }
    return std::exp(0.5 * (inside + outside));
  };
  iv.lo = fit.threshold + bound(-1.0);
  const double hi = bound(+1.0);
  iv.hi = std::isfinite(hi) ? fit.threshold + hi : kInf;
  return iv;
}

}  // namespace studies
