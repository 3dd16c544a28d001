#include "sph/fluid_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include "sph/walls.hpp"

namespace sph {

namespace {

// Monaghan artificial viscosity (eq. 10) as the momentum pair term subtracts
// it from the pressure term: alpha h (c_i + c_j) v_ij.r_ij / ((rho_i + rho_j)
// (r^2 + 0.01 h^2)) for approaching pairs (v_ij.r_ij < 0), none otherwise.
// The case is selected, not branched on, so the pair loop stays on SIMD lanes.
struct MonaghanViscosity {
  double ah, eta2;  // alpha h, 0.01 h^2
  double operator()(double vr, double ci, double cj, double rhoi, double rhoj, double r2) const {
    const double approach = vr < 0 ? vr : 0.0;
    return ah * (ci + cj) * approach / ((rhoi + rhoj) * (r2 + eta2));
  }
};

// Density diffusion between fluid particles: psi_ij . grad W = -2 (rho_j -
// rho_i - rho_ji^H) F, where the hydrostatic part rho_ji^H = rho0 g (y_i -
// y_j) / c0^2 is what a fluid at rest must keep. A pair's term is summed
// over the neighbours, and the sum times m scaled by 2 delta h c0.
struct DensityDiffusion {
  double hydro, coef;  // rho0 g / c0^2, 2 delta h c0
  double operator()(double rhoi, double rhoj, double irhoj, double dy, double F) const {
    return irhoj * (rhoj - rhoi - hydro * dy) * F;
  }
  double rate(double m, double sum) const { return coef * m * sum; }
};

// The pair terms of continuity and momentum (eqs. 8-10) of particle i with
// the neighbours gathered in s, one independent evaluation per lane; the
// caller adds them up in neighbour order. Built for AVX2 too where the CPU has
// it, and for AVX-512's eight lanes (without FMA, -ffp-contract=off:
// contracting a*b+c would change the result's bits, and the same scene must
// give the same numbers on any machine of this build).
struct PairSelf {
  double vx, vy, rho, c, irho, prho;
};
struct PairConst {
  double m;
  MonaghanViscosity viscosity;
  DensityDiffusion diffusion;
};

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(SLOSH_NO_CLONES)
#define SLOSH_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define SLOSH_SIMD_CLONES
#endif

// The neighbour set's fields a pair term reads: fluid (predicted velocity
// and density) or dummy particles (prescribed velocity, extrapolated pressure).
struct PairSide {
  const double *vx, *vy, *rho, *irho, *prho, *c;
};

// With `diffusion`, also the density-diffusion term into s.t_diff; there is
// none across a wall (dummies, eqs. 14-16).
SLOSH_SIMD_CLONES
void pair_terms(GaussianKernel::Table F_of, PairSide b, bool diffusion, NeighbourScratch& s, std::size_t n,
                PairSelf a, PairConst q) {
  const std::uint32_t* __restrict idx = s.idx.data();
  const double* __restrict pdx = s.dx.data();
  const double* __restrict pdy = s.dy.data();
  const double* __restrict pr2 = s.r2.data();
  const double* __restrict vx = b.vx;
  const double* __restrict vy = b.vy;
  const double* __restrict rho = b.rho;
  const double* __restrict irho = b.irho;
  const double* __restrict prho = b.prho;
  const double* __restrict c = b.c;
  double* __restrict t_rho = s.t_rho.data();
  double* __restrict t_diff = s.t_diff.data();
  double* __restrict t_ax = s.t_ax.data();
  double* __restrict t_ay = s.t_ay.data();
  const MonaghanViscosity viscosity = q.viscosity;
  const DensityDiffusion diffusion_term = q.diffusion;
  // One loop body, instantiated with and without the diffusion term: a
  // branch (or masked store) inside the loop stops it vectorising.
  auto sweep = [&](auto with_diffusion) {
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t j = idx[k];
      const double dx = pdx[k], dy = pdy[k], r2 = pr2[k];
      const double F = F_of(r2);
      const double vr = (a.vx - vx[j]) * dx + (a.vy - vy[j]) * dy;
      t_rho[k] = irho[j] * vr * F;
      if constexpr (decltype(with_diffusion)::value) t_diff[k] = diffusion_term(a.rho, rho[j], irho[j], dy, F);
      // (P_i + P_j)/(rho_i rho_j) = (P_i/rho_i)(1/rho_j) + (P_j/rho_j)(1/rho_i)
      const double term = a.prho * irho[j] + prho[j] * a.irho - viscosity(vr, a.c, c[j], a.rho, rho[j], r2);
      const double coef = q.m * term * F;
      t_ax[k] = coef * dx;
      t_ay[k] = coef * dy;
    }
  };
  if (diffusion)
    sweep(std::true_type{});
  else
    sweep(std::false_type{});
}

}  // namespace

double compute_interactions(const CellGrid& grid, const ParticleSort& sorted, const GaussianKernel& kernel,
                            const Physics& ph, const WallParticles& wl, FluidParticles& f,
                            std::vector<ForceScratch>& scratch) {
  const std::size_t n = f.size();
  const auto& fstart = sorted.fluid_start();
  const auto& wstart = sorted.wall_start();
  const double s2 = kernel.support2();
  const double h = kernel.h();
  const MonaghanViscosity viscosity{ph.alpha * h, 0.01 * h * h};
  const DensityDiffusion diffusion{ph.rho0 * ph.g / (ph.c0 * ph.c0), 2.0 * ph.delta * h * ph.c0};
  const double g = ph.g;
  const double mf = f.mass, mw = wl.mass;
  const GaussianKernel::Table F_of = kernel.F_view();
  const PairSide fluid_side{f.vxs.data(), f.vys.data(), f.rhos.data(), f.irho.data(), f.prho.data(), f.c.data()};
  const PairSide wall_side{wl.vx.data(), wl.vy.data(), wl.rho.data(), wl.irho.data(), wl.prho.data(), wl.c.data()};
  // The paper's model has no density diffusion (delta = 0): its pair term and
  // sum are then not evaluated at all.
  const bool diffuse = ph.delta != 0.0;
  const FaceTest faces = dummy_face_test(wl);
  double amax = 0;
  const auto threads = static_cast<std::size_t>(std::max(1, omp_get_max_threads()));
  if (scratch.size() < threads) scratch.resize(threads);
#pragma omp parallel reduction(max : amax)
  {
    // Two passes per particle: gather the candidates inside the support into
    // a compact list (branch-free), then evaluate the pair terms over the list
    // with no distance test; the order of the sum is unchanged.
    NeighbourScratch& fs = scratch[static_cast<std::size_t>(omp_get_thread_num())].fluid;
    NeighbourScratch& ws = scratch[static_cast<std::size_t>(omp_get_thread_num())].wall;
    // Dynamic chunks: particles at the free surface have half the neighbours
    // of those below, and static halves of the cell-ordered list split the
    // liquid into a bottom and a top part.
#pragma omp for schedule(dynamic, 128)
    for (std::size_t i = 0; i < n; ++i) {
      const Stencil st = grid.stencil(f.x[i], f.y[i]);
      if (st.c < 0) {  // escaped: no neighbours, the health check reports it
        f.ax[i] = 0; f.ay[i] = -g; f.drho[i] = 0;
        continue;
      }
      const double xi = f.x[i], yi = f.y[i], vxi = f.vxs[i], vyi = f.vys[i];
      const double rhoi = f.rhos[i], ci = f.c[i], irhoi = f.irho[i], prhoi = f.prho[i];
      const double prhoi_wall = wall_pair_prho(prhoi, ph.wall_tension);
      const std::size_t nf = gather(fs, fstart, f.x, f.y, st, xi, yi, s2);
      const std::size_t nw = gather(ws, wstart, wl.x, wl.y, st, xi, yi, s2, faces);
      // Pair terms first, in a loop with no reduction so that it runs on SIMD
      // lanes (and with no branch: the viscous term is selected, not jumped
      // over), then the sums in neighbour order, exactly as a sequential loop
      // would add them: the result does not depend on the vector width.
      pair_terms(F_of, fluid_side, diffuse, fs, nf, {vxi, vyi, rhoi, ci, irhoi, prhoi}, {mf, viscosity, diffusion});
      pair_terms(F_of, wall_side, false, ws, nw, {vxi, vyi, rhoi, ci, irhoi, prhoi_wall}, {mw, viscosity, diffusion});
      double sdrho = 0, sdrhow = 0, sdiff = 0, sax = 0, say = 0;
      for (std::size_t k = 0; k < nf; ++k) {
        sdrho += fs.t_rho[k];
        sax -= fs.t_ax[k];
        say -= fs.t_ay[k];
      }
      if (diffuse)
        for (std::size_t k = 0; k < nf; ++k) sdiff -= fs.t_diff[k];
      for (std::size_t k = 0; k < nw; ++k) {
        sdrhow += ws.t_rho[k];
        sax -= ws.t_ax[k];
        say -= ws.t_ay[k];
      }
      f.drho[i] = rhoi * (mf * sdrho + mw * sdrhow);
      if (diffuse) f.drho[i] += diffusion.rate(mf, sdiff);
      f.ax[i] = sax;
      f.ay[i] = say - g;
      amax = std::max(amax, sax * sax + (say - g) * (say - g));
    }
  }
  return std::sqrt(amax);
}

}  // namespace sph
