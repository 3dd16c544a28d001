#pragma once
#include <limits>
#include "sph/kernel.hpp"
#include "sph/neighbours.hpp"
#include "sph/particles.hpp"

namespace sph {

// Which fluid particles lie at the free surface (docs/solver.md, "Shepard
// filter"): those whose kernel sum sum_j V_j W_ij, over fluid and the
// wetted dummies (a wall is not a free surface, whatever the filter sums
// over), is below `cut` (a full neighbourhood sums to 1; on a lattice
// the top row sums to about 0.5 and the second to 0.96). The hydrostatic Shepard filter and
// the density diffusion leave them out: at rest their density sits above
// the hydrostatic profile by what the truncated pressure sum needs to hold
// them up, and smoothing it away makes the surface sink.
struct FreeSurfaceSettings {
  double cut = 0.97;
  // Dummies at or below this pressure were clamped: they continue no fluid
  // and are not counted.
  double dry_p = -std::numeric_limits<double>::infinity();
};

// f.bulk[i] = 1 inside the liquid, 0 at the free surface (or outside the grid).
void find_free_surface(const CellGrid& grid, const ParticleSort& sorted, const GaussianKernel& kernel,
                       const FreeSurfaceSettings& set, const WallParticles& wl, FluidParticles& f);

}  // namespace sph
