#pragma once
#include <limits>
#include <vector>
#include "sph/config.hpp"
#include "sph/kernel.hpp"
#include "sph/neighbours.hpp"
#include "sph/particles.hpp"

namespace sph {

// What the filter sums over and how it carries a neighbour's density to the
// filtered particle (physics.shepard_walls, shepard_form, shepard_surface).
// The defaults are the paper's form.
struct ShepardSettings {
  bool with_walls = true;  // the dummy particles in the sums
  double rho0 = 1000.0, gamma = 7.0;
  double hydro = 0.0;      // k = rho0 g / c0^2 for the hydrostatic form, 0 for the paper's
  // Free-surface particles (FluidParticles::bulk = 0, marked by
  // find_free_surface just before) are neither filtered nor averaged over.
  bool surface = false;
  // Layer particles are kept within +- band x k h of their neighbourhood's
  // filtered density (k = hydro); < 0: left as they are.
  double surface_band = -1.0;
  // Dummies whose pressure is at or below this were clamped: they continue
  // no fluid and are left out; -inf: every dummy is summed.
  double dry_p = -std::numeric_limits<double>::infinity();
};
ShepardSettings shepard_settings(const Physics& ph);

// Shepard re-initialisation of the fluid density (eq. 13, in the form that
// `set` selects; shepard.cpp says why there are two). `scratch` holds the
// new densities until all are computed. Returns how many of the free
// surface's layer the band pulled back (0 without the band): whether the
// limit acted at all in a run is a fact a summary reports.
std::size_t shepard_filter(const CellGrid& grid, const ParticleSort& sorted, const GaussianKernel& kernel,
                           const ShepardSettings& set, const WallParticles& wl, FluidParticles& f,
                           std::vector<double>& scratch);

}  // namespace sph
