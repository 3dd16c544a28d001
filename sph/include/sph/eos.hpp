#pragma once
#include <cmath>
#include "sph/config.hpp"

namespace sph {

// Tait equation of state (paper eqs. 11-12) and its inverse (eq. 16).
class TaitEOS {
 public:
  explicit TaitEOS(const Physics& p)
      : rho0_(p.rho0), inv_rho0_(1.0 / p.rho0), gamma_(p.gamma), B_(p.B()), c0_(p.c0), is7_(p.gamma == 7.0) {}

  double pressure(double rho) const {
    const double x = rho * inv_rho0_;
    if (is7_) {  // the usual water exponent: powers by multiplication, pow() is slow in the hot loop
      const double x3 = x * x * x;
      return B_ * (x3 * x3 * x - 1.0);
    }
    return B_ * (std::pow(x, gamma_) - 1.0);
  }
  double density(double p) const { return rho0_ * std::pow(p / B_ + 1.0, 1.0 / gamma_); }
  // c^2 = dP/drho = c0^2 (rho/rho0)^(gamma-1)
  double sound_speed(double rho) const {
    const double x = rho * inv_rho0_;
    if (is7_) return c0_ * x * x * x;
    return c0_ * std::pow(x, 0.5 * (gamma_ - 1.0));
  }
  double B() const { return B_; }
  double rho0() const { return rho0_; }
  double c0() const { return c0_; }

 private:
  double rho0_, inv_rho0_, gamma_, B_, c0_;
  bool is7_;
};

}  // namespace sph
