#include "sph/solids.hpp"

#include <cmath>

namespace sph {

namespace {

// Out: outside every solid and inside the container.
bool free_point(const std::vector<SolidBox>& solids, const WayOutRule& r, Vec2 O) {
  return in_container(r.lo, r.hi, O, 0.0) && !inside_any(solids, O, 0.0);
}

// Where the health check would not stop the run.
bool clean_target(const std::vector<SolidBox>& solids, const WayOutRule& r, Vec2 T) {
  return in_container(r.lo, r.hi, T, r.tol) && !inside_any(solids, T, r.tol);
}

}  // namespace

WayOut way_out(const std::vector<SolidBox>& solids, std::size_t k, Vec2 X, const WayOutRule& rule) {
  const SolidBox& b = solids[k];
  const Vec2 N[4] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  const double depth[4] = {X.x - b.lo.x, b.hi.x - X.x, X.y - b.lo.y, b.hi.y - X.y};
  // Onto the `back` plane under the face: written per face (not X + (depth -
  // back) N) so that a face exit's arithmetic is what it has always been.
  const Vec2 face_target[4] = {{b.lo.x + rule.back, X.y},
                               {b.hi.x - rule.back, X.y},
                               {X.x, b.lo.y + rule.back},
                               {X.x, b.hi.y - rule.back}};
  int any = 0;
  for (int q = 1; q < 4; ++q)
    if (depth[q] < depth[any]) any = q;
  WayOut best{N[any], depth[any], any, face_target[any]};
  bool found = false;
  for (int q = 0; q < 4; ++q) {
    const Vec2 O{X.x + (depth[q] + rule.eps) * N[q].x, X.y + (depth[q] + rule.eps) * N[q].y};
    if ((!found || depth[q] < best.depth) && free_point(solids, rule, O) && clean_target(solids, rule, face_target[q])) {
      best = {N[q], depth[q], q, face_target[q]};
      found = true;
    }
  }
  // Corners: where a vertical face line of one solid meets a horizontal one
  // of another (or the same), nearer than the best face. The union's nearest
  // free point is a face projection or such a point, so nothing nearer is
  // missed. Only reached for the few particles inside a solid.
  const double e = rule.eps;
  const Vec2 off[4] = {{-e, -e}, {e, -e}, {-e, e}, {e, e}};
  for (const SolidBox& v : solids)
    for (const double a : {v.lo.x, v.hi.x})
      for (const SolidBox& w : solids)
        for (const double c : {w.lo.y, w.hi.y}) {
          const Vec2 E{a, c};
          const double dxE = E.x - X.x, dyE = E.y - X.y;
          const double d2 = dxE * dxE + dyE * dyE;
          if (d2 <= 0 || (found && d2 >= best.depth * best.depth)) continue;
          bool open = false;
          for (const Vec2& o : off) open = open || free_point(solids, rule, {E.x + o.x, E.y + o.y});
          if (!open) continue;
          const double d = std::sqrt(d2);
          const Vec2 n{dxE / d, dyE / d};
          const Vec2 T{X.x + (d - rule.back) * n.x, X.y + (d - rule.back) * n.y};
          if (!clean_target(solids, rule, T)) continue;
          best = {n, d, kCorner, T};
          found = true;
        }
  return best;
}

}  // namespace sph
