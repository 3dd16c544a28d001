#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>
#include "sph/config.hpp"
#include "sph/motion.hpp"
#include "sph/vec2.hpp"

namespace sph {

// A point on a solid surface, tank frame, with the unit normal pointing into
// the fluid and the surface length it stands for (for load integration).
struct SurfacePoint {
  Vec2 X, n;
  double dl = 0.0;
};

// A named group of surface points whose pressure integrates to one load.
// normal_only: report the normal force (N/m) as one column `name`; otherwise
// report the tank-frame components as `name_fx`, `name_fy`.
struct LoadGroup {
  std::string name;
  bool normal_only = true;
  std::vector<SurfacePoint> points;
};

// A pressure probe at a tank-fixed point. n != 0: the probe sits on a surface
// with that normal and reads only fluid on its side (docs/solver.md).
// A probe may model a pressure transducer (docs/peaks.md, "Sensors"): its
// sensing face of `diameter` averages the pressure over the wall segment it
// covers, and its `window` (1 / its sampling rate) averages it over the
// last window of simulated time, every step, as an integrating transducer
// delivers it; 0 for either: a point, sampled instantaneously.
struct ProbeSpec {
  std::string name;
  Vec2 X, n;
  double diameter = 0.0;  // m
  double window = 0.0;    // s
};

// A wave gauge: free-surface elevation along the tank-fixed vertical line x,
// searched between y0 and y1 (tank frame).
struct GaugeSpec {
  std::string name;
  double x = 0.0, y0 = 0.0, y1 = 0.0;
};

// An axis-aligned solid in the tank frame (a wall slab or a baffle plate); fluid
// found inside one is a leak.
struct SolidBox {
  Vec2 lo, hi;
  std::uint16_t body = 0;
  bool plate = false;  // a baffle plate (Physics::plate_no_penetration acts on these)
};

// Everything the solver needs, already discretised. sph/ knows nothing of
// scenes or baffles: geometry/ builds this.
struct Problem {
  Physics physics;
  TimeControl time;
  double dx = 0.0;

  std::vector<Vec2> fluid;          // tank-frame positions at t = 0
  std::vector<double> fluid_rho;    // initial density per particle
  std::vector<Vec2> wall;           // tank-frame dummy particle positions
  std::vector<std::uint16_t> wall_body;
  // Unit normal (tank frame) of the solid face nearest each dummy particle,
  // pointing into the fluid. A dummy particle extrapolates its pressure only
  // from fluid on that side, so a thin plate's two faces see their own fluid.
  // Empty: no side filter.
  std::vector<Vec2> wall_normal;
  // How far (m) a fluid particle may lie behind each dummy, along its normal,
  // and still interact with it, so that each face's dummies act on that
  // face's fluid only. Empty: 1.5 dx for all. A thin plate's far-side copies
  // reach only to its mid-plane (negative beyond it; see
  // geometry::baffle_dummies).
  std::vector<double> wall_reach;
  std::vector<std::string> body_names;
  std::vector<SolidBox> solids;

  Vec2 domain_lo, domain_hi;        // the container's interior, tank frame
  std::shared_ptr<const Motion> motion;

  std::vector<ProbeSpec> probes;
  std::vector<GaugeSpec> gauges;
  std::vector<LoadGroup> loads;
  double probe_min_support = 0.1;   // below this fluid kernel sum a probe reads 0 (dry)
  int health_every = 20;            // steps between invariant checks
  double density_band = 0.2;        // |rho/rho0 - 1| beyond this stops the run
  double leak_tolerance = 1.0;      // particle spacings beyond a wall surface that count as a leak
  // Put a fluid particle found deeper than leak_tolerance inside a solid back
  // on that depth, instead of stopping the run (Solver::guard_solids).
  bool guard_solids = true;
};

}  // namespace sph
