// The modified Gaussian kernel (sph/kernel.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include "sph/kernel.hpp"

using sph::GaussianKernel;

TEST_CASE("kernel: sums to one on a regular lattice", "[kernel]") {
  for (double h_factor : {1.0, 1.23, 1.5}) {
    const double dx = 0.01, h = h_factor * dx;
    GaussianKernel k(h);
    for (double ox : {0.0, 0.3, 0.5}) {
      double sum = 0;
      for (int i = -10; i <= 10; ++i)
        for (int j = -10; j <= 10; ++j) {
          const double x = (i + ox) * dx, y = (j + 0.5 * ox) * dx;
          sum += dx * dx * k.W(x * x + y * y);
        }
      INFO("h/dx = " << h_factor << ", offset " << ox);
      CHECK(std::abs(sum - 1.0) < 1e-3);
    }
  }
}

TEST_CASE("kernel: integrates to one and vanishes at the support edge", "[kernel]") {
  const double h = 0.02;
  GaussianKernel k(h);
  // radial integral by the midpoint rule
  const int n = 20000;
  const double dr = 3 * h / n;
  double s = 0;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * dr;
    s += 2 * M_PI * r * k.W_exact(r * r) * dr;
  }
  CHECK(s == Approx(1.0).epsilon(1e-6));
  CHECK(std::abs(k.W_exact(9 * h * h * (1 - 1e-12))) < 1e-9 * k.W_exact(0));
  CHECK(k.W_exact(9 * h * h * 1.0001) == 0.0);
}

TEST_CASE("kernel: gradient is antisymmetric and matches dW/dr", "[kernel]") {
  const double h = 0.0123;
  GaussianKernel k(h);
  for (double r : {0.1 * h, 0.7 * h, 1.5 * h, 2.9 * h}) {
    const double ex = 0.6, ey = 0.8;  // a unit direction
    const double xij = r * ex, yij = r * ey;
    const double F = k.F_exact(r * r);
    // grad_i W_ij = F x_ij, grad_j W_ji = F x_ji = -grad_i W_ij
    const double gix = F * xij, giy = F * yij;
    const double gjx = F * -xij, gjy = F * -yij;
    CHECK(gix == -gjx);
    CHECK(giy == -gjy);
    // finite-difference dW/dr
    const double e = 1e-7 * h;
    const double dWdr = (k.W_exact((r + e) * (r + e)) - k.W_exact((r - e) * (r - e))) / (2 * e);
    CHECK(F * r == Approx(dWdr).epsilon(1e-6));
    CHECK(F < 0);  // W decreases outward: the gradient points from j to i reversed
  }
}

TEST_CASE("kernel: the tabulated kernel matches the closed form", "[kernel]") {
  const double h = 0.00738;
  GaussianKernel k(h);
  double werr = 0, ferr = 0;
  const double w0 = k.W_exact(0), f0 = std::abs(k.F_exact(0));
  for (int i = 0; i < 100000; ++i) {
    const double r2 = 9 * h * h * (i + 0.37) / 100000.0;
    werr = std::max(werr, std::abs(k.W(r2) - k.W_exact(r2)) / w0);
    ferr = std::max(ferr, std::abs(k.F(r2) - k.F_exact(r2)) / f0);
  }
  INFO("max relative error W " << werr << ", F " << ferr);
  CHECK(werr < 1e-6);
  CHECK(ferr < 1e-6);
  CHECK(k.W(9 * h * h) == 0.0);
  CHECK(k.F(9 * h * h * 1.01) == 0.0);
}

