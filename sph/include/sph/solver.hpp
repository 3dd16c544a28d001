#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>
#include "sph/eos.hpp"
#include "sph/kernel.hpp"
#include "sph/neighbours.hpp"
#include "sph/particles.hpp"
#include "sph/problem.hpp"

namespace sph {

// What a failed invariant check found: what, where, when, which particle.
struct HealthIssue {
  std::string what;       // e.g. "non-finite velocity", "fluid particle outside the tank"
  std::uint32_t particle = 0;
  double t = 0.0;
  long step = 0;
  Vec2 X;                 // tank-frame position of the particle
  std::string message() const;
};

// Per-thread buffers of one particle's neighbours (index, offset, squared distance).
struct NeighbourScratch {
  std::vector<std::uint32_t> idx;
  std::vector<double> dx, dy, r2;
  // per-pair terms of the interaction sums, evaluated lane-parallel and then
  // added in neighbour order (Solver::compute_interactions)
  std::vector<double> t_rho, t_diff, t_ax, t_ay;
  void resize(std::size_t n);
};

// Wall-clock seconds spent per phase, for the benchmark.
struct PhaseTimes {
  double motion = 0, neighbours = 0, wall_pressure = 0, fluid_forces = 0, integration = 0,
         shepard = 0, measurement = 0, health = 0;
};

// Weakly compressible SPH solver of spec sections 1-2.
//
// One step (kick-drift-kick leapfrog; docs/solver.md):
//   v   += dt/2 a(n),  rho += dt/2 drho(n)              half kick
//   x   += dt v                                        drift
//   v*   = v + dt/2 a(n), rho* = rho + dt/2 drho(n)    predicted state at n+1
//   walls to t(n+1); cell sort; wall pressure (eqs. 14-16) from (x, rho*, P(rho*))
//   a(n+1), drho(n+1) from eqs. 8-10 at (x, v*, rho*)
//   v   += dt/2 a(n+1), rho += dt/2 drho(n+1)         half kick
//   every shepard_every steps: Shepard re-initialisation of rho (eq. 13)
// Second order in dt, one neighbour sweep per step.
class Solver {
 public:
  explicit Solver(Problem problem);

  void step();
  double time() const { return t_; }
  long steps() const { return step_; }
  double dt() const { return dt_; }            // step used by the last step()
  double next_dt() const;                      // step the next step() will use
  double h() const { return kernel_.h(); }
  std::size_t particle_count() const { return fluid_.size() + wall_.size(); }

  const Problem& problem() const { return prob_; }
  const FluidParticles& fluid() const { return fluid_; }
  const WallParticles& walls() const { return wall_; }
  const RigidState& rigid_state() const { return rigid_; }

  // Measurements at the current state.
  std::vector<double> probe_pressures() const;
  std::vector<double> gauge_levels() const;
  std::vector<std::string> load_columns() const;
  std::vector<double> loads() const;
  // Pressure at a surface point (tank frame X, normal n into the fluid; n = 0 for
  // an interior point) extrapolated from fluid particles on the fluid side.
  double surface_pressure(Vec2 X, Vec2 n) const;

  // Invariant checks (finite state, fluid inside the tank and outside solids,
  // density within the weakly compressible band, Courant number).
  std::optional<HealthIssue> check_health() const;
  // The solid guard, run just before each health check (where that check
  // would stop the run for "fluid particle inside solid"): a fluid particle
  // more than leak_tolerance dx inside a solid is moved back onto that depth
  // below the nearest face that no other solid covers, and its velocity into
  // the solid, relative to the solid, is removed. Returns how many particles
  // it moved; none when Problem::guard_solids is off. Particles and their
  // order are untouched otherwise, so a run the check never stopped is the
  // same with or without the guard.
  std::size_t guard_solids();
  // What a run does at each health check: the guard, then the check.
  std::optional<HealthIssue> guard_and_check_health() {
    guard_solids();
    return check_health();
  }
  // Particles moved by guard_solids so far, and the deepest any was (m)
  // before it was moved.
  std::size_t guarded() const { return guarded_; }
  double max_guarded_depth() const { return max_guarded_depth_; }
  double total_fluid_mass() const;
  double max_courant() const { return max_courant_; }
  // Steps taken so far: the smallest and largest, and (adaptive step) how many
  // were set by each criterion: CFL, force, viscous.
  struct StepStats {
    double dt_min = 0.0, dt_max = 0.0;
    long limited_by[3] = {0, 0, 0};
  };
  const StepStats& step_stats() const { return step_stats_; }
  // Deepest a fluid particle has been found beyond a tank wall surface (m), over the health checks so far.
  double max_penetration() const { return max_penetration_; }
  std::array<double, 2> density_range() const;   // min, max of fluid rho / rho0

  const PhaseTimes& phase_times() const { return times_; }

  // For tests of the health checks: direct access to the state.
  FluidParticles& mutable_fluid() { return fluid_; }

 private:
  void place_walls(double t);
  void wall_kinematics();
  void bin(const std::vector<double>& x, const std::vector<double>& y);
  void sort_particles();
  void compute_wall_pressure();
  void compute_interactions();
  void shepard_filter();
  void update_eos_from(const std::vector<double>& rho);
  double adaptive_dt(int* limiter = nullptr) const;

  Problem prob_;
  GaussianKernel kernel_;
  TaitEOS eos_;
  CellGrid grid_;
  CellSort fluid_sort_, wall_sort_;
  std::vector<int> cells_scratch_;
  std::vector<double> dscratch_;
  std::vector<std::vector<double>> permute_scratch_;  // one per thread
  std::vector<std::pair<std::vector<double>*, const std::vector<std::uint32_t>*>> permute_jobs_;
  std::vector<std::uint32_t> uscratch_;
  std::vector<std::uint16_t> bscratch_;
  FluidParticles fluid_;
  WallParticles wall_;
  struct ThreadScratch {
    NeighbourScratch fluid, wall;
  };
  std::vector<ThreadScratch> scratch_;
  RigidState rigid_;
  double t_ = 0.0, dt_ = 0.0;
  long step_ = 0;
  double max_accel_ = 0.0, max_sound_ = 0.0, max_speed_ = 0.0;
  double max_courant_ = 0.0;
  StepStats step_stats_;
  mutable double max_penetration_ = 0.0;
  std::size_t guarded_ = 0;
  double max_guarded_depth_ = 0.0;
  PhaseTimes times_;
  bool moving_ = true;
};

}  // namespace sph
