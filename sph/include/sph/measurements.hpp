#pragma once
#include <cstdint>
#include <deque>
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

// A probe's reading now: surface_pressure at its point, or the mean over
// its sensing face (midpoint rule, points at most dx/4 apart; a dry point
// reads 0, as the dry part of a real face does).
double probe_pressure(const ParticleState& s, const ProbeSpec& p);

// The time average of the probes with a window: each step's reading
// weighted by its step, over the trailing window of simulated time (the
// oldest step is dropped once the rest cover the window). Probes without a
// window pass their reading through.
class SensorAverage {
 public:
  explicit SensorAverage(const std::vector<ProbeSpec>& probes);
  bool any() const { return any_; }
  // After each step: the windowed probes' readings now.
  void add(const ParticleState& s, double dt);
  // The value of every probe for a sample now: the windowed ones' means
  // (summed afresh in time order, so a result does not carry the round-off
  // of a running sum), the others' readings.
  std::vector<double> values(const ParticleState& s) const;

 private:
  struct Entry {
    double dt, p;
  };
  std::vector<ProbeSpec> probes_;
  std::vector<std::deque<Entry>> window_;  // per probe, the steps in its window, oldest first
  std::vector<double> span_;               // time the kept entries cover
  bool any_ = false;
};

// One value per Problem::probes, gauges, and load column.
std::vector<double> probe_pressures(const ParticleState& s);
std::vector<double> gauge_levels(const ParticleState& s);
std::vector<double> loads(const ParticleState& s);
// The names of the load columns: a normal-only group's name, or name_fx, name_fy.
std::vector<std::string> load_columns(const Problem& prob);

}  // namespace sph
