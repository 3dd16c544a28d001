#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>
#include "sph/measurements.hpp"
#include "sph/motion.hpp"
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

// One health check: the first issue found, if any, the deepest any fluid
// particle lay beyond a tank wall surface (m), and the largest density
// variation |rho/rho0 - 1|, both of which the solver keeps over the run (the
// weakly compressible model wants the variation under about 1 %: what c0 a
// flow needs is measured by it).
struct HealthReport {
  std::optional<HealthIssue> issue;
  double max_penetration = 0.0;
  double max_density_variation = 0.0;
};

// Invariant checks: finite state, fluid inside the tank and outside solids,
// density within the weakly compressible band, every particle in the grid
// (`inside` of them binned), and the Courant number of the last step (dt at
// the largest sound speed).
HealthReport check_health(const ParticleState& s, std::size_t inside, double dt, double max_sound);

// What one pass of the solid guard did: particles moved, the deepest any
// was (m) before it was moved, and the moves per body (Problem::body_names:
// which solid leaks).
struct GuardReport {
  std::size_t moved = 0;
  double deepest = 0.0;
  std::vector<std::size_t> by_body;
};

// The solid guard (Problem::guard_solids; nothing when it is off): a fluid
// particle more than leak_tolerance dx inside a solid is moved back onto
// that depth below the nearest face that no other solid covers, and its
// velocity into the solid, relative to the solid, is removed. The nearest
// exit is a free face or a corner of the solids' union (sph/solids.hpp),
// never a tank wall's outer face. Particles and
// their order are untouched otherwise, so a run the check never stopped is
// the same with or without the guard.
GuardReport guard_solids(const Problem& prob, const RigidFrame& fr, FluidParticles& f);

// Fluid particles inside a solid at all (tank frame, no tolerance): those
// the guard put back sit one leak depth inside, and what stays there is fluid
// volume taken out of the flow.
std::size_t fluid_inside_solids(const ParticleState& s);

}  // namespace sph
