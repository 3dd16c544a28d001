// The Gaussian-process model of the surrogate search: Matern 5/2 kernel with
// one length scale per dimension, constant (GLS) mean, hyperparameters by
// maximum marginal likelihood. Only Cholesky solves and matrix-vector
// products: no threaded Eigen kernel runs, so the model is the same at any
// thread count.
#include "optimize/gp.hpp"

#include <nlopt.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace optimize::gp {

double matern52(double r) {
  const double s = std::sqrt(5.0) * r;
  return (1.0 + s + s * s / 3.0) * std::exp(-s);
}

double expected_improvement(const Prediction& p, double best) {
  const double d = best - p.mean;
  if (!(p.sd > 1e-12)) return std::max(d, 0.0);
  const double z = d / p.sd;
  const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi);
  const double cdf = 0.5 * std::erfc(-z / std::sqrt(2.0));
  return std::max(d * cdf + p.sd * pdf, 0.0);
}

namespace {

double scaled_distance(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& len) {
  double s = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double d = (a[k] - b[k]) / len[k];
    s += d * d;
  }
  return std::sqrt(s);
}

// A fraction of the signal variance on the diagonal: the Cholesky of
// nearly coincident points stays defined.
constexpr double kJitter = 1e-8;

// Bounds of the hyperparameters' logs, in standardised units.
constexpr double kLenLo = 0.03, kLenHi = 3.0, kSigLo = 0.05, kSigHi = 100.0, kNoiseLo = 1e-6, kNoiseHi = 1.0;

}  // namespace

bool Model::factorise() {
  const std::size_t n = x_.size();
  Eigen::MatrixXd K(n, n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < i; ++j)
      K(i, j) = K(j, i) = hyper_.signal * matern52(scaled_distance(x_[i], x_[j], hyper_.length));
    K(i, i) = hyper_.signal * (1.0 + kJitter) + (noise_[i] >= 0 ? noise_[i] : hyper_.noise);
  }
  Eigen::LLT<Eigen::MatrixXd> llt(K);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::MatrixXd L = llt.matrixL();
  chol_.assign(L.data(), L.data() + n * n);
  const Eigen::Map<const Eigen::VectorXd> z(z_.data(), static_cast<Eigen::Index>(n));
  const Eigen::VectorXd w = llt.solve(Eigen::VectorXd::Ones(static_cast<Eigen::Index>(n)));
  one_w_ = w.sum();
  mu_ = w.dot(z) / one_w_;
  const Eigen::VectorXd r = z.array() - mu_;
  const Eigen::VectorXd alpha = llt.solve(r);
  w_.assign(w.data(), w.data() + n);
  alpha_.assign(alpha.data(), alpha.data() + n);
  double logdet = 0.0;
  for (std::size_t i = 0; i < n; ++i) logdet += std::log(L(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)));
  lml_ = -0.5 * r.dot(alpha) - logdet - 0.5 * static_cast<double>(n) * std::log(2.0 * std::numbers::pi);
  return std::isfinite(lml_);
}

namespace {

struct FitState {
  Model* model;
  std::size_t d;
  bool estimate_noise;
};

// theta = log of (length scales, signal variance[, noise variance]).
Hyper hyper_of(const double* t, std::size_t d, bool estimate_noise) {
  Hyper h;
  for (std::size_t k = 0; k < d; ++k) h.length.push_back(std::exp(t[k]));
  h.signal = std::exp(t[d]);
  h.noise = estimate_noise ? std::exp(t[d + 1]) : kNoiseLo;
  return h;
}

}  // namespace

Model Model::fit(std::vector<std::vector<double>> x, std::vector<double> y, std::vector<double> noise) {
  const std::size_t n = x.size();
  if (n < 2 || y.size() != n || noise.size() != n) throw std::invalid_argument("gp: needs >= 2 points with values");
  const std::size_t d = x[0].size();
  Model m;
  double mean = 0.0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(n);
  double var = 0.0;
  for (double v : y) var += (v - mean) * (v - mean);
  var /= static_cast<double>(n - 1);
  m.shift_ = mean;
  m.scale_ = var > 1e-24 ? std::sqrt(var) : 1.0;
  m.x_ = std::move(x);
  for (double v : y) m.z_.push_back((v - m.shift_) / m.scale_);
  bool estimate_noise = false;
  for (double v : noise) {
    m.noise_.push_back(v >= 0 ? v / (m.scale_ * m.scale_) : -1.0);
    estimate_noise = estimate_noise || v < 0;
  }

  const unsigned np = static_cast<unsigned>(d + 1 + (estimate_noise ? 1 : 0));
  std::vector<double> lo, hi;
  for (std::size_t k = 0; k < d; ++k) lo.push_back(std::log(kLenLo)), hi.push_back(std::log(kLenHi));
  lo.push_back(std::log(kSigLo)), hi.push_back(std::log(kSigHi));
  if (estimate_noise) lo.push_back(std::log(kNoiseLo)), hi.push_back(std::log(kNoiseHi));
  FitState fs{&m, d, estimate_noise};
  auto nll = [](unsigned, const double* t, double*, void* data) -> double {
    auto& s = *static_cast<FitState*>(data);
    s.model->hyper_ = hyper_of(t, s.d, s.estimate_noise);
    return s.model->factorise() ? -s.model->lml_ : 1e30;
  };

  // A few fixed starts (short, middle and long length scales): the
  // likelihood of a handful of points has several maxima, and a fixed set
  // keeps the fit reproducible.
  std::vector<double> best_t;
  double best_f = HUGE_VAL;
  for (double len0 : {0.15, 0.4, 1.0}) {
    std::vector<double> t;
    for (std::size_t k = 0; k < d; ++k) t.push_back(std::log(len0));
    t.push_back(0.0);
    if (estimate_noise) t.push_back(std::log(1e-2));
    nlopt_opt o = nlopt_create(NLOPT_LN_BOBYQA, np);
    nlopt_set_lower_bounds(o, lo.data());
    nlopt_set_upper_bounds(o, hi.data());
    nlopt_set_min_objective(o, nll, &fs);
    nlopt_set_xtol_rel(o, 1e-5);
    nlopt_set_maxeval(o, 400);
    double f = 0.0;
    const nlopt_result r = nlopt_optimize(o, t.data(), &f);
    nlopt_destroy(o);
    if (r > 0 && f < best_f) best_f = f, best_t = t;
  }
  if (best_t.empty()) throw std::runtime_error("gp: the marginal likelihood could not be maximised");
  m.hyper_ = hyper_of(best_t.data(), d, estimate_noise);
  if (!m.factorise()) throw std::runtime_error("gp: the fitted covariance is not positive definite");
  return m;
}

Model Model::believing(const std::vector<double>& u, double y) const {
  Model m = *this;
  m.x_.push_back(u);
  m.z_.push_back((y - shift_) / scale_);
  // Believed exactly (no noise): the uncertainty there goes, so the batch's
  // next design is sought elsewhere, not next to this one.
  m.noise_.push_back(0.0);
  if (!m.factorise()) throw std::runtime_error("gp: the believed point made the covariance singular");
  return m;
}

Prediction Model::predict(const std::vector<double>& u) const {
  const std::size_t n = x_.size();
  const auto ni = static_cast<Eigen::Index>(n);
  Eigen::VectorXd k(ni);
  for (std::size_t i = 0; i < n; ++i)
    k(static_cast<Eigen::Index>(i)) = hyper_.signal * matern52(scaled_distance(u, x_[i], hyper_.length));
  const Eigen::Map<const Eigen::MatrixXd> L(chol_.data(), ni, ni);
  const Eigen::Map<const Eigen::VectorXd> alpha(alpha_.data(), ni), w(w_.data(), ni);
  const Eigen::VectorXd v = L.triangularView<Eigen::Lower>().solve(k);
  // The constant mean is estimated too: its uncertainty adds the last term
  // (universal kriging), which keeps the model honest far from every point.
  const double g = 1.0 - w.dot(k);
  const double var = hyper_.signal * (1.0 + kJitter) - v.squaredNorm() + g * g / one_w_;
  Prediction p;
  p.mean = shift_ + scale_ * (mu_ + k.dot(alpha));
  p.sd = scale_ * std::sqrt(std::max(var, 0.0));
  return p;
}

}  // namespace optimize::gp
