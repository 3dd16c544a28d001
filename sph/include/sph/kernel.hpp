#pragma once
#include <cmath>
#include <numbers>
#include <vector>

namespace sph {

// Modified (truncated, shifted) Gaussian kernel in 2D, support 3h (paper eq. 7):
//   W(R,h) = (exp(-R^2) - exp(-9)) / (h^2 pi (1 - 10 exp(-9))),  R = r/h <= 3.
// The shift makes W vanish at the support edge; the factor (1 - 10 e^-9)
// restores unit integral over the truncated disc.
class GaussianKernel {
 public:
  // Tabulation: W and F = (dW/dr)/r are smooth functions of q = r^2/h^2 on
  // [0, 9]; linear interpolation on kTable intervals is accurate to a relative
  // 1e-6 (docs/performance.md) and replaces an exp() per pair in the hot loops.
  static constexpr int kTable = 4096;

  explicit GaussianKernel(double h)
      : h_(h),
        inv_h2_(1.0 / (h * h)),
        support_(3.0 * h),
        support2_(9.0 * h * h),
        sigma_(1.0 / (h * h * std::numbers::pi * (1.0 - 10.0 * std::exp(-9.0)))),
        scale_(kTable / 9.0 * inv_h2_) {
    // value and slope per interval, interleaved so one lookup touches one line
    wt_.resize(2 * (kTable + 1));
    ft_.resize(2 * (kTable + 1));
    // Untruncated closed forms: F does not vanish at the support edge, so the
    // last interval must interpolate towards its true edge value, not zero.
    auto w = [&](double r2) { return sigma_ * (std::exp(-r2 * inv_h2_) - kE9); };
    auto f = [&](double r2) { return -2.0 * sigma_ * inv_h2_ * std::exp(-r2 * inv_h2_); };
    for (int k = 0; k <= kTable; ++k) {
      const double r2a = 9.0 * h * h * k / kTable, r2b = 9.0 * h * h * (k + 1) / kTable;
      wt_[2 * k] = w(r2a);
      wt_[2 * k + 1] = w(r2b) - w(r2a);
      ft_[2 * k] = f(r2a);
      ft_[2 * k + 1] = f(r2b) - f(r2a);
    }
  }

  double h() const { return h_; }
  double support() const { return support_; }
  double support2() const { return support2_; }

  // Exact closed forms, as a function of the squared distance.
  double W_exact(double r2) const {
    if (r2 >= support2_) return 0.0;
    return sigma_ * (std::exp(-r2 * inv_h2_) - kE9);
  }
  // F(r) = (dW/dr) / r, so that grad_i W_ij = F * (x_i - x_j).
  double F_exact(double r2) const {
    if (r2 >= support2_) return 0.0;
    return -2.0 * sigma_ * inv_h2_ * std::exp(-r2 * inv_h2_);
  }

  // Tabulated forms used by the solver; the caller guarantees r2 < support2.
  double W(double r2) const {
    if (r2 >= support2_) return 0.0;
    return W_inside(r2);
  }
  double F(double r2) const {
    if (r2 >= support2_) return 0.0;
    return F_inside(r2);
  }
  double F_inside(double r2) const { return F_view()(r2); }
  double W_inside(double r2) const { return Table{wt_.data(), scale_}(r2); }

  // A table as a plain pointer and scale, for SIMD loops where a lookup
  // through the owning vector would reload its data pointer; the same
  // arithmetic as F_inside.
  struct Table {
    const double* t;
    double scale;
    double operator()(double r2) const {
      const double u = r2 * scale;
      const int k = static_cast<int>(u);
      const double f = u - k;
      return t[2 * k] + f * t[2 * k + 1];
    }
  };
  Table F_view() const { return {ft_.data(), scale_}; }

 private:
  static constexpr double kE9 = 1.2340980408667956e-4;  // exp(-9)
  double h_, inv_h2_, support_, support2_, sigma_, scale_;
  std::vector<double> wt_, ft_;
};

}  // namespace sph
