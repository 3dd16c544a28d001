#include "sph/shepard.hpp"

#include "sph/walls.hpp"

namespace sph {

// rho_i = sum m W / sum (m/rho) W. Over fluid alone, a particle next to a
// wall averages a one-sided neighbourhood and loses the hydrostatic density
// gradient: every filter lowers the density at the bottom, and a tank at rest
// drifts ~8% below rho g D in 2 s (dx = 0.015). Including the dummy
// particles, whose density continues the hydrostatic field into the wall,
// removes that bias (physics.shepard_walls, default on; docs/solver.md).
void shepard_filter(const CellGrid& grid, const ParticleSort& sorted, const GaussianKernel& kernel, bool with_walls,
                    const WallParticles& wl, FluidParticles& f, std::vector<double>& scratch) {
  const std::size_t n = f.size();
  const auto& start = sorted.fluid_start();
  const auto& wstart = sorted.wall_start();
  const double s2 = kernel.support2();
  scratch.resize(n);
  std::vector<double>& out = scratch;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Stencil st = grid.stencil(f.x[i], f.y[i]);
    if (st.c < 0) { out[i] = f.rho[i]; continue; }
    double num = 0, den = 0;
    auto fluid_term = [&](std::uint32_t j, double, double, double r2) {
      const double w = kernel.W_inside(r2);
      num += w;  // m W with m common to all fluid particles
      den += w / f.rho[j];
    };
    auto dummy_term = [&](std::uint32_t j, double dx, double dy, double r2) {
      if (!dummy_faces(wl, j, dx, dy)) return;
      const double w = kernel.W_inside(r2);
      num += w;  // dummy particles carry the same mass
      den += w / wl.rho[j];
    };
    // Row by row, fluid then dummies, as the sums have always been added:
    // a whole-stencil pass over each set in turn would reorder them.
    for (int row = 0; row < st.rows; ++row) {
      for_each_within_row(start, f.x, f.y, st, row, f.x[i], f.y[i], s2, fluid_term);
      if (with_walls) for_each_within_row(wstart, wl.x, wl.y, st, row, f.x[i], f.y[i], s2, dummy_term);
    }
    out[i] = num / den;
  }
  f.rho.swap(scratch);
}

}  // namespace sph
