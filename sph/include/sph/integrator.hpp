#pragma once
#include <vector>
#include "sph/eos.hpp"
#include "sph/particles.hpp"

// The kick-drift-kick leapfrog of the fluid state (docs/solver.md), one
// stage per function; the rates a, drho between them come from the forces.
namespace sph {

// v += dt/2 a(n), rho += dt/2 drho(n), then x += dt v.
void half_kick_drift(FluidParticles& f, double hdt, double dt);

// The predicted state at n+1 the sums are evaluated at: v* = v + dt/2 a(n),
// rho* = rho + dt/2 drho(n).
void predict(FluidParticles& f, double hdt);

// Pressure, sound speed, 1/rho and P/rho from the densities `rho` (the
// predicted rhos), so the pair loop needs no division; returns the largest
// sound speed.
double update_eos_from(const std::vector<double>& rho, const TaitEOS& eos, FluidParticles& f);

// v += dt/2 a(n+1), rho += dt/2 drho(n+1); returns the largest speed.
double half_kick(FluidParticles& f, double hdt);

}  // namespace sph
