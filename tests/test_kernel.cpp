#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include "sph/eos.hpp"
#include "sph/kernel.hpp"
#include "sph/neighbours.hpp"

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

TEST_CASE("eos: Tait pressure and its inverse agree", "[eos]") {
  sph::Physics p;
  sph::TaitEOS eos(p);
  CHECK(eos.pressure(p.rho0) == 0.0);
  for (double P : {-500.0, 0.0, 1176.0, 5e4}) CHECK(eos.pressure(eos.density(P)) == Approx(P).margin(1e-6));
  // gamma = 7 fast path against the generic pow()
  sph::Physics q = p;
  q.gamma = 7.0000000001;
  sph::TaitEOS generic(q);
  CHECK(eos.pressure(1010.0) == Approx(generic.pressure(1010.0)).epsilon(1e-8));
  CHECK(eos.sound_speed(1010.0) == Approx(p.c0 * std::pow(1.01, 3.0)).epsilon(1e-12));
}

TEST_CASE("neighbours: the trimmed stencil keeps every cell the support reaches", "[neighbours]") {
  // cells of half the support, as the solver uses them
  const double support = 0.0369;
  const sph::CellGrid grid(0.0, 0.0, 1.0, 0.6, support / 2, 2);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0.1, 0.9), uy(0.1, 0.5), ang(0.0, 2 * std::numbers::pi), rad(0.0, 1.0);
  long cells = 0, points = 0, missed = 0;
  for (int n = 0; n < 4000; ++n) {
    const double x = ux(rng), y = uy(rng);
    const sph::Stencil st = grid.stencil(x, y);
    REQUIRE(st.c == grid.cell_of(x, y));
    for (int r = 0; r < st.rows; ++r) cells += st.e[r] - st.b[r];
    ++points;
    for (int k = 0; k < 50; ++k) {
      // neighbours anywhere in the support, many right at its edge
      const double a = ang(rng), d = support * (k % 2 ? std::sqrt(rad(rng)) : 1.0 - 1e-12);
      const int c = grid.cell_of(x + d * std::cos(a), y + d * std::sin(a));
      bool found = false;
      for (int r = 0; r < st.rows; ++r) found = found || (c >= st.b[r] && c < st.e[r]);
      missed += !found;
    }
  }
  CHECK(missed == 0);
  // and it does trim: the full block is 25 cells, the disc 4 pi = 12.6
  CHECK(double(cells) / points < 23.0);
  CHECK(double(cells) / points > 4 * std::numbers::pi);
}
