#pragma once
#include <vector>
#include "sph/kernel.hpp"
#include "sph/neighbours.hpp"
#include "sph/particles.hpp"

namespace sph {

// Shepard re-initialisation of the fluid density (eq. 13), over the fluid
// and, with `with_walls` (physics.shepard_walls), the dummy particles.
// `scratch` holds the new densities until all are computed.
void shepard_filter(const CellGrid& grid, const ParticleSort& sorted, const GaussianKernel& kernel, bool with_walls,
                    const WallParticles& wl, FluidParticles& f, std::vector<double>& scratch);

}  // namespace sph
