#pragma once
#include <vector>
#include "sph/config.hpp"
#include "sph/kernel.hpp"
#include "sph/neighbours.hpp"
#include "sph/particles.hpp"

namespace sph {

// One thread's neighbour buffers: a particle's fluid and dummy neighbours.
struct ForceScratch {
  NeighbourScratch fluid, wall;
};

// Continuity (eq. 8) with density diffusion and momentum with Monaghan
// viscosity (eqs. 9-10) for every fluid particle, gathering over fluid and
// dummy neighbours, at the predicted state (vxs, vys, rhos and its EOS
// fields): fills f.drho, f.ax, f.ay and returns the largest |a|. Each particle
// sums its own neighbours in a fixed order, so results do not depend on
// threads. `scratch` grows to one entry per thread.
double compute_interactions(const CellGrid& grid, const ParticleSort& sorted, const GaussianKernel& kernel,
                            const Physics& ph, const WallParticles& wl, FluidParticles& f,
                            std::vector<ForceScratch>& scratch);

// The precision study's switch (docs/performance.md, scripts/precision_study.sh):
// the pair terms in float, their sums in double, on the scalar gather's path.
// Off by default; SLOSH_PAIR_PRECISION=float in the environment turns it on
// for a whole run. Not a scene key: the solver's results are the double ones.
void set_float_pairs(bool on);
bool float_pairs_on();

}  // namespace sph
