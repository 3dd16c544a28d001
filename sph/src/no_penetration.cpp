#include "sph/no_penetration.hpp"

#include "sph/solids.hpp"

namespace sph {

// Why: a baffle plate of the paper is four layers thick at its dx, so each
// face has only two dummy layers of its own and a plate's top or tip about
// one column. Under impacts, fluid with negative pressure is drawn through
// that thin repulsion into the plate (docs/solver.md, "The solid guard").
// The continuum condition at a solid surface is u.n = u_wall.n; SPH's
// dummies impose it only through pressure, which a tensile pressure undoes.
// Imposing it on the velocity of the particles that reached the surface
// stops the drift inwards without moving anything: the dummies' pressure
// still pushes them back out.
std::size_t keep_out_of_plates(const Problem& prob, const std::vector<std::size_t>& plates, const RigidFrame& fr,
                               FluidParticles& f) {
  if (plates.empty()) return 0;
  // The guard's exits without its depth: the surface itself.
  const WayOutRule rule{0.25 * prob.dx, 0.0, 0.0, prob.domain_lo, prob.domain_hi};
  const std::size_t n = f.size();
  std::size_t corrected = 0;
#pragma omp parallel for schedule(static) reduction(+ : corrected)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 X = fr.to_tank({f.x[i], f.y[i]});
    for (const std::size_t k : plates) {
      if (!inside(prob.solids[k], X, 0.0)) continue;
      const Vec2 n = fr.rotate(way_out(prob.solids, k, X, rule).N);
      if (remove_inward_velocity(f.vx[i], f.vy[i], n, fr.velocity({f.x[i], f.y[i]}))) ++corrected;
      break;
    }
  }
  return corrected;
}

}  // namespace sph
