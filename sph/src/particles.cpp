#include "sph/particles.hpp"

namespace sph {

void FluidParticles::resize(std::size_t n) {
  for (auto* a : {&x, &y, &vx, &vy, &rho, &vxs, &vys, &rhos, &p, &c, &ax, &ay, &drho}) a->assign(n, 0.0);
  id.assign(n, 0);
}

void WallParticles::resize(std::size_t n) {
  for (auto* a : {&X, &Y, &x, &y, &vx, &vy, &awx, &awy, &p, &rho, &c}) a->assign(n, 0.0);
  body.assign(n, 0);
  id.assign(n, 0);
}

}  // namespace sph
