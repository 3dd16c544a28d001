// The cell grid and its stencils (sph/neighbours.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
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

TEST_CASE("neighbours: the vector gather finds the scalar gather's neighbours, bit for bit, in order", "[neighbours]") {
  // Particles scattered over a tank-sized box, sorted into cells as the solver
  // sorts them; some of them given dummy faces that half the candidates fail.
  const double support = 0.0369, s2 = support * support;
  const sph::CellGrid grid(0.0, 0.0, 1.0, 0.6, support / 2, 2);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.0, 1.0), uy(0.0, 0.6), un(-1.0, 1.0), ur(0.0, 0.01);
  const std::size_t n = 20000;
  std::vector<double> x0(n), y0(n);
  std::vector<int> cells(n);
  std::vector<std::uint32_t> ids(n);
  for (std::size_t i = 0; i < n; ++i) {
    x0[i] = ux(rng);
    y0[i] = uy(rng);
    cells[i] = grid.cell_of(x0[i], y0[i]);
    ids[i] = static_cast<std::uint32_t>(i);
  }
  sph::CellSort sort;
  sort.sort(cells, ids, grid.ncells());
  std::vector<double> x(n), y(n), nx(n), ny(n), reach(n);
  for (std::size_t k = 0; k < n; ++k) {
    x[k] = x0[sort.perm()[k]];
    y[k] = y0[sort.perm()[k]];
    const double a = un(rng), b = un(rng), l = std::hypot(a, b);
    nx[k] = a / l;
    ny[k] = b / l;
    reach[k] = ur(rng);
  }
  const sph::FaceTest faces{nx.data(), ny.data(), reach.data()};
  const bool vector = sph::vector_gather_available();
  if (!vector) WARN("this CPU has no AVX-512: only the scalar gather is checked, against brute force");
  sph::NeighbourScratch a, b;
  long pairs = 0, face_pairs = 0;
  for (int q = 0; q < 3000; ++q) {
    const double xi = 0.05 + 0.9 * ux(rng), yi = 0.05 + (0.5 / 0.6) * uy(rng);
    const sph::Stencil st = grid.stencil(xi, yi);
    for (const bool with_faces : {false, true}) {
      const sph::FaceTest f = with_faces ? faces : sph::FaceTest{};
      sph::set_vector_gather(false);
      const std::size_t ns = sph::gather(a, sort.start(), x, y, st, xi, yi, s2, f);
      // brute force over every particle, in storage order within each stencil row
      std::size_t nb = 0;
      for (int r = 0; r < st.rows; ++r)
        for (std::uint32_t j = sort.start()[st.b[r]]; j < sort.start()[st.e[r]]; ++j) {
          const double dx = xi - x[j], dy = yi - y[j];
          if (dx * dx + dy * dy < s2 && (!with_faces || dx * nx[j] + dy * ny[j] > -reach[j])) {
            REQUIRE(nb < ns);
            REQUIRE(a.idx[nb] == j);
            ++nb;
          }
        }
      std::size_t all = 0;  // and nothing within the support outside the stencil
      for (std::size_t j = 0; j < n; ++j)
        all += (xi - x[j]) * (xi - x[j]) + (yi - y[j]) * (yi - y[j]) < s2 &&
               (!with_faces || (xi - x[j]) * nx[j] + (yi - y[j]) * ny[j] > -reach[j]);
      REQUIRE(nb == ns);
      REQUIRE(all == ns);
      (with_faces ? face_pairs : pairs) += static_cast<long>(ns);
      if (!vector) continue;
      sph::set_vector_gather(true);
      const std::size_t nv = sph::gather(b, sort.start(), x, y, st, xi, yi, s2, f);
      REQUIRE(nv == ns);
      for (std::size_t k = 0; k < ns; ++k) {
        REQUIRE(b.idx[k] == a.idx[k]);
        REQUIRE(std::memcmp(&b.dx[k], &a.dx[k], sizeof(double)) == 0);
        REQUIRE(std::memcmp(&b.dy[k], &a.dy[k], sizeof(double)) == 0);
        REQUIRE(std::memcmp(&b.r2[k], &a.r2[k], sizeof(double)) == 0);
      }
    }
  }
  sph::set_vector_gather(true);
  // the faces must have removed a real share, or the face test was not exercised
  CHECK(face_pairs < 0.8 * pairs);
  CHECK(face_pairs > 0.2 * pairs);
}
