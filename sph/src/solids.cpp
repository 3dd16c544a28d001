#include "sph/solids.hpp"

namespace sph {

WayOut way_out(const std::vector<SolidBox>& solids, std::size_t k, Vec2 X, double eps) {
  const SolidBox& b = solids[k];
  auto covered = [&](Vec2 O) {
    for (std::size_t j = 0; j < solids.size(); ++j)
      if (j != k && inside(solids[j], O, 0.0)) return true;
    return false;
  };
  const Vec2 N[4] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  const double depth[4] = {X.x - b.lo.x, b.hi.x - X.x, X.y - b.lo.y, b.hi.y - X.y};
  int best = -1, any = 0;
  for (int q = 1; q < 4; ++q)
    if (depth[q] < depth[any]) any = q;
  for (int q = 0; q < 4; ++q) {
    const Vec2 O{X.x + (depth[q] + eps) * N[q].x, X.y + (depth[q] + eps) * N[q].y};
    if (!covered(O) && (best < 0 || depth[q] < depth[best])) best = q;
  }
  if (best < 0) best = any;
  return {N[best], depth[best], best};
}

}  // namespace sph
