#include "sph/integrator.hpp"

#include <algorithm>
#include <cmath>

namespace sph {

void half_kick_drift(FluidParticles& f, double hdt, double dt) {
  const std::size_t n = f.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    f.vx[i] += hdt * f.ax[i];
    f.vy[i] += hdt * f.ay[i];
    f.rho[i] += hdt * f.drho[i];
    f.x[i] += dt * f.vx[i];
    f.y[i] += dt * f.vy[i];
  }
}

void predict(FluidParticles& f, double hdt) {
  const std::size_t n = f.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    f.vxs[i] = f.vx[i] + hdt * f.ax[i];
    f.vys[i] = f.vy[i] + hdt * f.ay[i];
    f.rhos[i] = f.rho[i] + hdt * f.drho[i];
  }
}

double update_eos_from(const std::vector<double>& rho, const TaitEOS& eos, FluidParticles& f) {
  const std::size_t n = f.size();
  double cmax = 0;
#pragma omp parallel for schedule(static) reduction(max : cmax)
  for (std::size_t i = 0; i < n; ++i) {
    f.p[i] = eos.pressure(rho[i]);
    f.c[i] = eos.sound_speed(rho[i]);
    f.irho[i] = 1.0 / rho[i];
    f.prho[i] = f.p[i] / rho[i];
    cmax = std::max(cmax, f.c[i]);
  }
  return cmax;
}

double half_kick(FluidParticles& f, double hdt) {
  const std::size_t n = f.size();
  double vmax = 0;
#pragma omp parallel for schedule(static) reduction(max : vmax)
  for (std::size_t i = 0; i < n; ++i) {
    f.vx[i] += hdt * f.ax[i];
    f.vy[i] += hdt * f.ay[i];
    f.rho[i] += hdt * f.drho[i];
    vmax = std::max(vmax, f.vx[i] * f.vx[i] + f.vy[i] * f.vy[i]);
  }
  return std::sqrt(vmax);
}

}  // namespace sph
