#include "sph/shepard.hpp"

#include <algorithm>
#include <limits>
#include "sph/walls.hpp"

namespace sph {

// rho_i = sum_j V_j W_ij rho_j^(i) / sum_j V_j W_ij, V_j = m/rho_j, with
// rho_j^(i) the neighbour's density as particle i would see it.
//
// paper (eq. 13): rho_j^(i) = rho_j over every fluid and dummy neighbour, so
// rho_i = sum m W / sum (m/rho) W. A normalised average of a field with a
// gradient returns the field at the neighbourhood's centroid, not at x_i:
// wherever the neighbourhood is one-sided the filter moves rho_i towards the
// side that has neighbours. At a wall the dummies fill the missing side (a
// fluid-only filter lost 8% of the bottom pressure in 2 s at dx = 0.015); at
// the free surface nothing can, each application raises the top rows by
// rho0 g / c0^2 times the centroid's depth (81 Pa at dx = 0.02), and a tank
// at rest ratchets up (+330% at 3 cm depth in 20 s; docs/solver.md).
//
// hydrostatic, three changes, each measured on that tank (docs/solver.md):
//  - rho_j^(i) is rho_j carried to i's height along the hydrostatic profile
//    of the Tait liquid, to second order in dy = y_j - y_i:
//      rho_j + dy (G_j + c dy),  G_j = k (1 - (gamma - 2)(rho_j/rho0 - 1)),
//      c = -(gamma - 2) k^2 / (2 rho0),  k = rho0 g / c0^2,
//    so a hydrostatic field is the filter's fixed point whatever the shape
//    of the neighbourhood (the first-order term alone leaves the profile's
//    curvature, -0.1 Pa per application at dx = 0.02, downwards);
//  - free-surface particles (f.bulk = 0, sph/free_surface.hpp) are neither
//    filtered nor averaged over: without the filter the top row settles
//    about 50 Pa above the linear profile, the offset the truncated pressure
//    sum needs to hold it up, and a filter that smooths it away makes the
//    top row sink onto the next, 0.8 mm in 10 s at dx = 0.02;
//    but they are kept within a band of their own neighbourhood's filtered
//    value (over fluid of the layer and the bulk alike): +- band k h, the
//    hydrostatic density over a smoothing length, about five times the
//    resting top row's offset. Left wholly alone, a splash particle has no
//    filter and expands into tension: the bare tank under resonant roll at
//    dx 0.0089 stopped at t = 4.27 s with one at 0.80 rho0 and 10 m/s; a
//    floor at rho0 alone moved the stop to an impact spike of 1.24 rho0 at
//    3.25 s;
//  - dummies whose pressure was clamped (above the liquid, or where it
//    pulls away) continue no fluid and are left out.
// With k = 0, no surface and no dry dummies it is the paper's form, bit for
// bit: the extra sum is multiplied by zero and added.
std::size_t shepard_filter(const CellGrid& grid, const ParticleSort& sorted, const GaussianKernel& kernel,
                           const ShepardSettings& set, const WallParticles& wl, FluidParticles& f,
                           std::vector<double>& scratch) {
  const std::size_t n = f.size();
  const auto& start = sorted.fluid_start();
  const auto& wstart = sorted.wall_start();
  const double s2 = kernel.support2();
  const double k = set.hydro, rho0 = set.rho0;
  const double spread = set.gamma - 2.0, c = -0.5 * spread * k * k / rho0;
  const bool surface = set.surface;
  const bool limit = surface && set.surface_band >= 0.0;
  const double band = set.surface_band * k * kernel.h();
  const std::vector<double>& bulk = f.bulk;
  std::vector<double>& out = scratch;
  out.resize(n);
  std::size_t clamped = 0;  // an integer sum: the same at any thread count
#pragma omp parallel for schedule(static) reduction(+ : clamped)
  for (std::size_t i = 0; i < n; ++i) {
    const Stencil st = grid.stencil(f.x[i], f.y[i]);
    if (st.c < 0) { out[i] = f.rho[i]; continue; }
    const bool on_surface = surface && bulk[i] == 0.0;
    if (on_surface && !limit) { out[i] = f.rho[i]; continue; }
    // num = sum W, den = sum W / rho_j, lift = sum (W / rho_j) dy (G_j + c dy)
    // with dy = y_j - y_i; m common to all particles cancels.
    double num = 0, den = 0, lift = 0;
    auto fluid_term = [&](std::uint32_t j, double, double dyij, double r2) {
      if (surface && !on_surface && bulk[j] == 0.0) return;  // the layer averages over itself too
      const double w = kernel.W_inside(r2);
      const double v = w / f.rho[j];
      const double dy = -dyij, G = k * (1.0 - spread * (f.rho[j] / rho0 - 1.0));
      num += w;
      den += v;
      lift += v * dy * (G + c * dy);
    };
    auto dummy_term = [&](std::uint32_t j, double dx, double dyij, double r2) {
      if (!wetted_dummy(wl, j, dx, dyij, set.dry_p)) return;
      const double w = kernel.W_inside(r2);
      const double v = w / wl.rho[j];  // dummy particles carry the same mass
      const double dy = -dyij, G = k * (1.0 - spread * (wl.rho[j] / rho0 - 1.0));
      num += w;
      den += v;
      lift += v * dy * (G + c * dy);
    };
    // Row by row, fluid then dummies, as the sums have always been added:
    // a whole-stencil pass over each set in turn would reorder them.
    for (int row = 0; row < st.rows; ++row) {
      for_each_within_row(start, f.x, f.y, st, row, f.x[i], f.y[i], s2, fluid_term);
      if (set.with_walls) for_each_within_row(wstart, wl.x, wl.y, st, row, f.x[i], f.y[i], s2, dummy_term);
    }
    // sum V W rho_j^(i) = m (num + lift)
    const double filtered = (num + lift) / den;
    out[i] = on_surface ? std::clamp(f.rho[i], filtered - band, filtered + band) : filtered;
    clamped += on_surface && out[i] != f.rho[i];
  }
  f.rho.swap(out);
  return clamped;
}

ShepardSettings shepard_settings(const Physics& ph) {
  ShepardSettings s;
  s.with_walls = ph.shepard_walls;
  s.rho0 = ph.rho0;
  s.gamma = ph.gamma;
  if (ph.shepard_form == ShepardForm::paper) return s;
  s.hydro = ph.rho0 * ph.g / (ph.c0 * ph.c0);
  s.surface = ph.shepard_surface > 0.0;
  if (s.surface && ph.shepard_surface_limit) s.surface_band = ph.shepard_surface_band;
  s.dry_p = ph.clamp_wall_pressure ? std::max(0.0, ph.wall_pressure_min) : -std::numeric_limits<double>::infinity();
  return s;
}

}  // namespace sph
