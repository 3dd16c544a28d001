#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>
#include "sph/config.hpp"
#include "sph/eos.hpp"
#include "sph/kernel.hpp"
#include "sph/motion.hpp"
#include "sph/neighbours.hpp"
#include "sph/particles.hpp"
#include "sph/problem.hpp"

// The wall model: dummy particles fixed in the tank frame (spec section 2).
namespace sph {

// How far (in particle spacings) a fluid particle may lie behind a tank-wall
// dummy and still feel it, where the problem gives no reach of its own.
constexpr double kFaceSlack = 1.5;

// A dummy acts on a fluid particle unless the particle lies further behind the
// dummy (along its face normal) than the dummy's reach (Problem::wall_reach).
// In a plate only a few layers thick the far layers belong to the other face
// and carry the other side's pressure, and must not act through the plate; a
// thin plate's faces get layers of their own instead (the far-side copies of
// geometry::baffle_dummies, whose reach ends at the mid-plane).
// (dx, dy) = fluid - dummy.
inline FaceTest dummy_face_test(const WallParticles& w) { return {w.nx.data(), w.ny.data(), w.reach.data()}; }
inline bool dummy_faces(const WallParticles& w, std::uint32_t j, double dx, double dy) {
  return dummy_face_test(w).keeps(j, dx, dy);
}

// A dummy that faces the fluid particle and continues fluid: its pressure
// is above `dry_p`, the clamp's floor (at or below it the extrapolation was
// clamped: above the liquid, or where it pulls away). The hydrostatic
// Shepard form and the free-surface detection sum only these.
inline bool wetted_dummy(const WallParticles& w, std::uint32_t j, double dx, double dy, double dry_p) {
  return dummy_faces(w, j, dx, dy) && w.p[j] > dry_p;
}

// The P/rho a fluid particle brings to its pairs with dummies. Without wall
// tension (physics.wall_tension = false) its own negative pressure does not
// act against a wall: (P_i + P_w) with P_i < 0 would pull it towards the dummies.
inline double wall_pair_prho(double prho, bool wall_tension) { return wall_tension ? prho : std::max(prho, 0.0); }

// Pressure extrapolated onto a wall, held at physics.wall_pressure_min when
// clamp_wall_pressure is on (docs/solver.md: a negative dummy pressure glues
// liquid to roof and walls).
inline double clamp_wall_pressure(double p, const Physics& ph) {
  return ph.clamp_wall_pressure ? std::max(p, ph.wall_pressure_min) : p;
}

// The dummies of a problem in their tank-frame place (body, normal, reach;
// reach kFaceSlack dx where the problem gives none), at rest density, in
// problem order; inertial positions come from place_walls.
void load_walls(const Problem& prob, WallParticles& w);

// Inertial positions at the frame's pose: they decide the cell order, so they
// come before the sort; the rest of the kinematics follows it.
void place_walls(const RigidFrame& fr, WallParticles& w);

// Rigid-body velocity, acceleration and inertial normals at the frame's pose,
// after the sort, so they are never permuted.
void wall_kinematics(const RigidFrame& fr, WallParticles& w);

// Dummy pressure, density, sound speed (eqs. 14-16) from the fluid at its
// predicted density (rhos, p).
void compute_wall_pressure(const CellGrid& grid, const std::vector<std::uint32_t>& fluid_start,
                           const FluidParticles& f, const GaussianKernel& kernel, const TaitEOS& eos,
                           const Physics& ph, WallParticles& w);

}  // namespace sph
