#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include "sph/eos.hpp"
#include "sph/kernel.hpp"
#include "sph/motion.hpp"
#include "sph/neighbours.hpp"
#include "sph/particles.hpp"
#include "sph/problem.hpp"

namespace sph {

// The solver's state as measurements and checks read it: the fluid in cell
// order with the grid and sort that find neighbours, the tank's pose and
// time, and the kernel and EOS that turn neighbours into values. A view:
// it lives no longer than the solver it came from (Solver::state).
struct ParticleState {
  const Problem& problem;
  const GaussianKernel& kernel;
  const TaitEOS& eos;
  const CellGrid& grid;
  const std::vector<std::uint32_t>& fluid_start;
  const FluidParticles& fluid;
  const RigidState& rigid;
  double t;
  long step;
};

// Pressure at a surface point (tank frame X, normal n into the fluid; n = 0 for
// an interior point) extrapolated from fluid particles on the fluid side.
double surface_pressure(const ParticleState& s, Vec2 X, Vec2 n);

// One value per Problem::probes, gauges, and load column.
std::vector<double> probe_pressures(const ParticleState& s);
std::vector<double> gauge_levels(const ParticleState& s);
std::vector<double> loads(const ParticleState& s);
// The names of the load columns: a normal-only group's name, or name_fx, name_fy.
std::vector<std::string> load_columns(const Problem& prob);

}  // namespace sph
