#include "sph/health.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <fmt/format.h>
#include "sph/solids.hpp"

namespace sph {

namespace {

bool finite(double v) { return std::isfinite(v); }

}  // namespace

std::string HealthIssue::message() const {
  return fmt::format("{} (particle {}, tank-frame position ({:.4f}, {:.4f}) m, t = {:.5f} s, step {})",
                     what, particle, X.x, X.y, t, step);
}

// Where a run would stop because a fluid particle is inside a solid, the
// guard puts it back instead. Under impacts near the free surface, fluid with
// negative pressure is drawn into the ends and tops of baffle plates only
// four layers thick (each face of such a plate has two layers of its own);
// eight of the paper's thirteen baffle cases stopped so at its dx = 0.006 m
// (docs/geometry.md). The guard uses the health check's own test, at its
// cadence, so it moves nothing in a run that check would not have stopped.
GuardReport guard_solids(const Problem& prob, const RigidFrame& fr, FluidParticles& f) {
  if (!prob.guard_solids || prob.solids.empty()) return {};
  const double tol = prob.leak_tolerance * prob.dx;
  // A hair short of tol, so that the health check, after the round trip
  // through the tank frame, never finds the particle still inside.
  const double back = (1.0 - 1e-7) * tol;
  const auto& solids = prob.solids;
  const WayOutRule rule{0.25 * prob.dx, back, tol, prob.domain_lo, prob.domain_hi};
  const std::size_t n = f.size();
  std::size_t moved = 0;
  double deepest = 0;
  std::vector<std::size_t> by_body(prob.body_names.size() + 1, 0);
  std::size_t* per_body = by_body.data();
  const std::size_t nb = by_body.size();
#pragma omp parallel for schedule(static) reduction(+ : moved, per_body[:nb]) reduction(max : deepest)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 X = fr.to_tank({f.x[i], f.y[i]});
    for (std::size_t k = 0; k < solids.size(); ++k) {
      if (!inside(solids[k], X, tol)) continue;
      // Onto the tol plane under the exit of the shortest way out.
      const WayOut w = way_out(solids, k, X, rule);
      deepest = std::max(deepest, w.depth);
      const Vec2 x = fr.to_world(w.target);
      f.x[i] = x.x;
      f.y[i] = x.y;
      remove_inward_velocity(f.vx[i], f.vy[i], fr.rotate(w.N), fr.velocity(x));
      ++moved;
      ++per_body[std::min<std::size_t>(solids[k].body, nb - 1)];
      break;
    }
  }
  return {moved, deepest, std::move(by_body)};
}

std::size_t fluid_inside_solids(const ParticleState& s) {
  const Problem& prob = s.problem;
  const RigidFrame fr = prob.motion->frame(s.rigid);
  std::size_t count = 0;
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    if (inside_any(prob.solids, fr.to_tank({s.fluid.x[i], s.fluid.y[i]}), 0.0)) ++count;
  }
  return count;
}

namespace {

// A non-finite field of fluid particle i, in the order a diagnosis wants it
// (a non-finite value before a position it makes meaningless); nullptr when
// all are finite.
const char* nonfinite_field(const FluidParticles& fluid, std::size_t i) {
  if (!finite(fluid.x[i]) || !finite(fluid.y[i])) return "non-finite position";
  if (!finite(fluid.vx[i]) || !finite(fluid.vy[i])) return "non-finite velocity";
  if (!finite(fluid.rho[i])) return "non-finite density";
  return nullptr;
}

// What is wrong with a finite fluid particle i at X (the tank's frame):
// outside the tank, inside a solid, or outside the density band; empty when
// nothing is.
std::string placement_fault(const Problem& prob, const FluidParticles& fluid, std::size_t i, const Vec2& X,
                            double tol) {
  if (!in_container(prob.domain_lo, prob.domain_hi, X, tol)) return "fluid particle outside the tank";
  for (const auto& b : prob.solids)
    if (sph::inside(b, X, tol))
      return fmt::format("fluid particle inside solid '{}'",
                         b.body < prob.body_names.size() ? prob.body_names[b.body] : "?");
  const double r = fluid.rho[i] / prob.physics.rho0;
  if (r < 1.0 - prob.density_band || r > 1.0 + prob.density_band)
    return fmt::format("density {:.4g} rho0 outside the weakly compressible band 1 +- {:g}", r, prob.density_band);
  return {};
}

HealthIssue issue_at(const ParticleState& s, std::string what) {
  HealthIssue hi;
  hi.what = std::move(what);
  hi.t = s.t;
  hi.step = s.step;
  return hi;
}

}  // namespace

HealthReport check_health(const ParticleState& s, std::size_t inside, double dt, double max_sound) {
  const Problem& prob = s.problem;
  const FluidParticles& fluid = s.fluid;
  // The same transform as the solid guard's, so the two agree on every particle.
  const RigidFrame fr = prob.motion->frame(s.rigid);
  const double tol = prob.leak_tolerance * prob.dx;
  const std::size_t n = fluid.size();
  HealthReport report;
  // Scan in storage order; the first offender by id is reported so the message
  // does not depend on threads.
  std::uint32_t best = std::numeric_limits<std::uint32_t>::max();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 X = fr.to_tank({fluid.x[i], fluid.y[i]});
    const char* nonfinite = nonfinite_field(fluid, i);
    if (!nonfinite) {
      report.max_penetration = std::max(report.max_penetration,
                                        std::max({prob.domain_lo.x - X.x, X.x - prob.domain_hi.x,
                                                  prob.domain_lo.y - X.y, X.y - prob.domain_hi.y, 0.0}));
      report.max_density_variation =
          std::max(report.max_density_variation, std::abs(fluid.rho[i] / prob.physics.rho0 - 1.0));
    }
    const std::string what = nonfinite ? nonfinite : placement_fault(prob, fluid, i, X, tol);
    if (!what.empty() && fluid.id[i] < best) {
      best = fluid.id[i];
      report.issue = issue_at(s, what);
      report.issue->particle = fluid.id[i];
      report.issue->X = X;
    }
  }
  if (report.issue) return report;
  // Particles carry constant equal masses, so the fluid mass is conserved
  // exactly as long as every particle is still binned in the grid; one that
  // left it would silently stop interacting.
  if (inside != n) {
    report.issue = issue_at(
        s, fmt::format("fluid mass not conserved: {} of {} particles left the neighbour grid", n - inside, n));
    return report;
  }
  const double courant = max_sound * dt / s.kernel.h();
  if (dt > 0 && courant > 2.0 * prob.time.cfl)
    report.issue = issue_at(s, fmt::format("Courant number c dt / h = {:.3g} exceeds twice the CFL number {:g}",
                                           courant, prob.time.cfl));
  return report;
}

}  // namespace sph
