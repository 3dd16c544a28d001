#include "sph/free_surface.hpp"

#include "sph/walls.hpp"

namespace sph {

void find_free_surface(const CellGrid& grid, const ParticleSort& sorted, const GaussianKernel& kernel,
                       const FreeSurfaceSettings& set, const WallParticles& wl, FluidParticles& f) {
  const std::size_t n = f.size();
  const auto& start = sorted.fluid_start();
  const auto& wstart = sorted.wall_start();
  const double s2 = kernel.support2();
  f.bulk.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Stencil st = grid.stencil(f.x[i], f.y[i]);
    if (st.c < 0) { f.bulk[i] = 0.0; continue; }
    double den = 0;
    auto fluid_term = [&](std::uint32_t j, double, double, double r2) { den += kernel.W_inside(r2) / f.rho[j]; };
    auto dummy_term = [&](std::uint32_t j, double dx, double dy, double r2) {
      if (!wetted_dummy(wl, j, dx, dy, set.dry_p)) return;
      den += kernel.W_inside(r2) / wl.rho[j];
    };
    for (int row = 0; row < st.rows; ++row) {
      for_each_within_row(start, f.x, f.y, st, row, f.x[i], f.y[i], s2, fluid_term);
      for_each_within_row(wstart, wl.x, wl.y, st, row, f.x[i], f.y[i], s2, dummy_term);
    }
    f.bulk[i] = f.mass * den < set.cut ? 0.0 : 1.0;
  }
}

}  // namespace sph
