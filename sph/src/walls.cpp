#include "sph/walls.hpp"

namespace sph {

void load_walls(const Problem& prob, WallParticles& w) {
  const std::size_t nw = prob.wall.size();
  w.resize(nw);
  w.mass = prob.physics.rho0 * prob.dx * prob.dx;
  for (std::size_t i = 0; i < nw; ++i) {
    w.X[i] = prob.wall[i].x;
    w.Y[i] = prob.wall[i].y;
    w.body[i] = i < prob.wall_body.size() ? prob.wall_body[i] : 0;
    if (i < prob.wall_normal.size()) {
      w.NX[i] = prob.wall_normal[i].x;
      w.NY[i] = prob.wall_normal[i].y;
    }
    w.reach[i] = i < prob.wall_reach.size() ? prob.wall_reach[i] : kFaceSlack * prob.dx;
    w.id[i] = static_cast<std::uint32_t>(i);
    w.rho[i] = prob.physics.rho0;
  }
}

void place_walls(const RigidFrame& fr, WallParticles& w) {
  const std::size_t n = w.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 x = fr.to_world({w.X[i], w.Y[i]});
    w.x[i] = x.x; w.y[i] = x.y;
  }
}

void wall_kinematics(const RigidFrame& fr, WallParticles& w) {
  const std::size_t n = w.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 x{w.x[i], w.y[i]};
    const Vec2 v = fr.velocity(x), a = fr.acceleration(x);
    const Vec2 nw = fr.rotate({w.NX[i], w.NY[i]});
    w.nx[i] = nw.x; w.ny[i] = nw.y;
    w.vx[i] = v.x; w.vy[i] = v.y;
    w.awx[i] = a.x; w.awy[i] = a.y;
  }
}

// Adami form with the wall's own acceleration: a kernel-weighted average of
// the fluid neighbours' pressure, each carried to the wall particle through
// the local hydrostatic and inertial gradient rho (g - a_w) . (x_w - x_j).
void compute_wall_pressure(const CellGrid& grid, const std::vector<std::uint32_t>& start, const FluidParticles& f,
                           const GaussianKernel& kernel, const TaitEOS& eos, const Physics& ph, WallParticles& w) {
  const std::size_t n = w.size();
  const double s2 = kernel.support2();
  const double gy = -ph.g;
  const double rho0 = ph.rho0;
  const double p_dry = ph.clamp_wall_pressure ? std::max(0.0, ph.wall_pressure_min) : 0.0;
  const double c_dry = eos.sound_speed(rho0), irho_dry = 1.0 / rho0;
  // Dynamic chunks: the dummies with fluid nearby are bunched where the liquid
  // lies (the bottom rows), so equal static halves leave one thread idle.
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t k = 0; k < n; ++k) {
    const double xw = w.x[k], yw = w.y[k];
    // The whole block, not the trimmed stencil: half the dummies have no fluid
    // near (the roof, dry walls), and for them the trimming costs more than
    // it saves (callgrind).
    const Stencil st = grid.block(xw, yw);
    double num = 0, den = 0;
    if (st.c >= 0) {
      const double gax = -w.awx[k], gay = gy - w.awy[k];
      const double nwx = w.nx[k], nwy = w.ny[k];
      // Fluid behind the dummy is not extrapolated from; nor, for a plate's
      // far-side layer (negative reach), fluid behind the plate's mid-plane.
      const double behind = std::min(0.0, w.reach[k]);
      for_each_within(start, f.x, f.y, st, xw, yw, s2, [&](std::uint32_t j, double dx, double dy, double r2) {
        if (dx * nwx + dy * nwy > behind) return;  // fluid behind this particle's face
        const double wk = kernel.W_inside(r2);
        num += wk * (f.p[j] + f.rhos[j] * (gax * dx + gay * dy));
        den += wk;
      });
    }
    if (den == 0.0) {
      // No fluid in reach (a dry wall, the roof): no fluid particle can feel
      // this dummy either, so it takes the resting state without an EOS call.
      w.p[k] = p_dry;
      w.rho[k] = rho0;
      w.c[k] = c_dry;
      w.irho[k] = irho_dry;
      w.prho[k] = p_dry * irho_dry;
      continue;
    }
    const double p = clamp_wall_pressure(num / den, ph);
    w.p[k] = p;
    w.rho[k] = eos.density(p);
    w.c[k] = eos.sound_speed(w.rho[k]);
    w.irho[k] = 1.0 / w.rho[k];
    w.prho[k] = p * w.irho[k];
  }
}

}  // namespace sph
