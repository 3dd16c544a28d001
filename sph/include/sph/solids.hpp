#pragma once
#include <cstddef>
#include <vector>
#include "sph/problem.hpp"
#include "sph/vec2.hpp"

// Which face of a solid box a fluid particle found inside it belongs to.
// The solid guard and the plate no-penetration condition both ask, and must
// agree, so there is one answer.
namespace sph {

// A tank-frame point more than `margin` inside a solid box along both axes
// (margin 0: anywhere inside).
inline bool inside(const SolidBox& b, Vec2 X, double margin) {
  return X.x > b.lo.x + margin && X.x < b.hi.x - margin && X.y > b.lo.y + margin && X.y < b.hi.y - margin;
}

// The way out of a solid: its outward unit normal (tank frame) and how deep
// below that face the point lies.
struct WayOut {
  Vec2 N;
  double depth = 0.0;
  int face = 0;  // 0..3: the -x, +x, -y, +y face
};

// The shortest way out of solids[k] from X through a face no other solid
// covers (a joined plate's inner face, a plate's face on a tank wall); the
// shortest of all where every face is covered. A face is covered where
// another solid lies `eps` outside it.
WayOut way_out(const std::vector<SolidBox>& solids, std::size_t k, Vec2 X, double eps);

// Removes the part of velocity (vx, vy) that goes into a solid whose
// outward normal is n and whose surface moves at vw (inertial frame);
// returns whether there was one. The tangential part is kept.
inline bool remove_inward_velocity(double& vx, double& vy, Vec2 n, Vec2 vw) {
  const double vn = (vx - vw.x) * n.x + (vy - vw.y) * n.y;
  if (vn >= 0) return false;
  vx -= vn * n.x;
  vy -= vn * n.y;
  return true;
}

}  // namespace sph
