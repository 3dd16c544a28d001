// The cell grid and its stencils (sph/neighbours.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include "sph/kernel.hpp"
#include "sph/neighbours.hpp"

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
