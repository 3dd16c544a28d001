#include "sph/particles.hpp"

namespace sph {

void FluidParticles::resize(std::size_t n) {
  for (auto* a : {&x, &y, &vx, &vy, &rho, &vxs, &vys, &rhos, &p, &c, &irho, &prho, &ax, &ay, &drho}) a->assign(n, 0.0);
  id.assign(n, 0);
  bulk.assign(n, 1.0);
}

void WallParticles::resize(std::size_t n) {
  for (auto* a : {&X, &Y, &x, &y, &vx, &vy, &awx, &awy, &NX, &NY, &nx, &ny, &reach, &p, &rho, &c, &irho, &prho}) a->assign(n, 0.0);
  body.assign(n, 0);
  id.assign(n, 0);
}

}  // namespace sph
