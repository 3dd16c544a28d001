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

// A tank-frame point in any of the solids by more than `margin`.
inline bool inside_any(const std::vector<SolidBox>& solids, Vec2 X, double margin) {
  for (const SolidBox& b : solids)
    if (inside(b, X, margin)) return true;
  return false;
}

// A tank-frame point within the container [lo, hi] or at most `margin`
// outside it: the health check's "inside the tank" and the guard's exits
// use this one test, so they agree.
inline bool in_container(Vec2 lo, Vec2 hi, Vec2 X, double margin) {
  return X.x >= lo.x - margin && X.x <= hi.x + margin && X.y >= lo.y - margin && X.y <= hi.y + margin;
}

// Where a point inside the solids leaves them: the outward unit direction
// (tank frame), how far the exit lies, and where a guarded particle goes.
struct WayOut {
  Vec2 N;
  double depth = 0.0;  // distance from the point to the exit
  int face = 0;        // 0..3: the -x, +x, -y, +y face of the solid; kCorner: a corner
  Vec2 target;         // `back` short of the exit along N
};
inline constexpr int kCorner = 4;

// What counts as out: a point `eps` beyond the exit that lies outside every
// solid and inside the container [lo, hi] (a tank wall's outer face is not a
// way out); a target not deeper than `tol` in any solid, nor further than
// `tol` outside the container (the health check's own test).
struct WayOutRule {
  double eps = 0.0;
  double back = 0.0;
  double tol = 0.0;
  Vec2 lo, hi;
};

// The shortest way out of the solids from X, a point inside solids[k]:
// through a face of solids[k] that no other solid covers (not a joined
// plate's inner face, nor a plate's face on a tank wall), or through a
// corner of the solids' union, such as the foot of a plate standing on the
// bottom, where every face near X is covered. Faces come first on a tie, so
// a point that leaves through a free face leaves as it always did. Where
// nothing qualifies, the shallowest face of solids[k].
WayOut way_out(const std::vector<SolidBox>& solids, std::size_t k, Vec2 X, const WayOutRule& rule);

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
