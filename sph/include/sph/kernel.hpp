#pragma once
#include <cmath>
#include <numbers>

namespace sph {

// Modified (truncated, shifted) Gaussian kernel in 2D, support 3h (paper eq. 7):
//   W(R,h) = (exp(-R^2) - exp(-9)) / (h^2 pi (1 - 10 exp(-9))),  R = r/h <= 3.
// The shift makes W vanish at the support edge; the factor (1 - 10 e^-9)
// restores unit integral over the truncated disc.
class GaussianKernel {
 public:
  explicit GaussianKernel(double h)
      : h_(h),
        inv_h2_(1.0 / (h * h)),
        support_(3.0 * h),
        support2_(9.0 * h * h),
        sigma_(1.0 / (h * h * std::numbers::pi * (1.0 - 10.0 * std::exp(-9.0)))) {}

  double h() const { return h_; }
  double support() const { return support_; }
  double support2() const { return support2_; }

  // W as a function of the squared distance (no square root needed).
  double W(double r2) const {
    if (r2 >= support2_) return 0.0;
    return sigma_ * (std::exp(-r2 * inv_h2_) - kE9);
  }
  // F(r) = (dW/dr) / r, so that grad_i W_ij = F * (x_i - x_j).
  double F(double r2) const {
    if (r2 >= support2_) return 0.0;
    return -2.0 * sigma_ * inv_h2_ * std::exp(-r2 * inv_h2_);
  }
  // Both at once, sharing the exponential: the hot loops need both.
  void WF(double r2, double& w, double& f) const {
    const double e = std::exp(-r2 * inv_h2_);
    w = sigma_ * (e - kE9);
    f = -2.0 * sigma_ * inv_h2_ * e;
  }

 private:
  static constexpr double kE9 = 1.2340980408667956e-4;  // exp(-9)
  double h_, inv_h2_, support_, support2_, sigma_;
};

}  // namespace sph
