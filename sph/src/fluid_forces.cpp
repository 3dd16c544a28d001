#include "sph/fluid_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <string_view>
#include "sph/walls.hpp"
// The fused pass is built where neighbours.cpp builds its vector gather, and
// taken where that gather is on (vector_gather_on(): the CPU has AVX-512).
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define SLOSH_FUSED_AVX512 1
#endif

namespace sph {

namespace {

// Monaghan artificial viscosity (eq. 10) as the momentum pair term subtracts
// it from the pressure term: alpha h (c_i + c_j) v_ij.r_ij / ((rho_i + rho_j)
// (r^2 + 0.01 h^2)) for approaching pairs (v_ij.r_ij < 0), none otherwise.
// The case is selected, not branched on, so the pair loop stays on SIMD lanes.
struct MonaghanViscosity {
  double ah, eta2;  // alpha h, 0.01 h^2
  // T: double, or float for the precision study (pair_terms)
  template <class T>
  T operator()(T vr, T ci, T cj, T rhoi, T rhoj, T r2) const {
    const T approach = vr < 0 ? vr : T(0);
    return T(ah) * (ci + cj) * approach / ((rhoi + rhoj) * (r2 + T(eta2)));
  }
};

// Density diffusion between fluid particles: psi_ij . grad W = -2 (rho_j -
// rho_i - rho_ji^H) F, where the hydrostatic part rho_ji^H is what a fluid
// at rest must keep. Fourtakas et al.'s is linear, rho0 g (y_i - y_j) / c0^2
// (spread = curv = 0: the paper-form scenes). The hydrostatic Shepard form
// takes the Tait profile to second order, as its filter does
// (sph/shepard.cpp): dy (G_j - curv dy), G_j = hydro (1 - spread (rho_j /
// rho0 - 1)), spread = gamma - 2, curv = -spread hydro^2 / (2 rho0); the
// linear part alone diffuses the profile's curvature away, a steady sink
// of density. A pair's term is summed over the neighbours, and the sum
// times m scaled by 2 delta h c0. `bulk` (0 at the free surface, else 1)
// takes the free surface's particles out of it, on both sides of a pair:
// at rest their density sits above the profile by what holds them up
// (sph/free_surface.hpp). With all bulk 1 and spread = curv = 0 every
// extra factor is exact, so the paper-form terms keep their bits.
struct DensityDiffusion {
  double hydro, coef;  // rho0 g / c0^2, 2 delta h c0
  double spread = 0.0, curv = 0.0, irho0 = 0.0;
  template <class T>
  T operator()(T rhoi, T rhoj, T irhoj, T dy, T F, T bulkj) const {
    const T G = T(hydro) * (T(1) - T(spread) * (rhoj * T(irho0) - T(1)));
    return irhoj * bulkj * (rhoj - rhoi - dy * (G - T(curv) * dy)) * F;
  }
  double rate(double m, double sum) const { return coef * m * sum; }
};

// The pair terms of continuity and momentum (eqs. 8-10): particle i's own
// fields and the constants they share. pair_terms is built for AVX2 and
// AVX-512 too where the CPU has them (without FMA, -ffp-contract=off:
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
  const double* bulk = nullptr;  // fluid: FluidParticles::bulk, for the diffusion term
};

// The pair loop in Real arithmetic. Real = double is the solver's. Real =
// float is the precision study's (SLOSH_PAIR_PRECISION=float,
// docs/performance.md): each input rounded to float once (the kernel value
// after its lookup in double), the terms evaluated in float and stored back as
// double, the sums in double; the neighbour list is the double one. With
// Real = double every conversion is the identity, so the solver's loop is the
// one it was. kDiffusion: also the density-diffusion term into s.t_diff (one
// loop per case: a branch or masked store inside the loop stops it
// vectorising).
template <class Real, bool kDiffusion>
[[gnu::always_inline]] inline void pair_loop(GaussianKernel::Table F_of, PairSide b, NeighbourScratch& s,
                                             std::size_t n, PairSelf a, PairConst q) {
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
  const double* __restrict bulk = b.bulk;
  double* __restrict t_rho = s.t_rho.data();
  double* __restrict t_diff = s.t_diff.data();
  double* __restrict t_ax = s.t_ax.data();
  double* __restrict t_ay = s.t_ay.data();
  const MonaghanViscosity viscosity = q.viscosity;
  const DensityDiffusion diffusion_term = q.diffusion;
  const Real avx = Real(a.vx), avy = Real(a.vy), arho = Real(a.rho), ac = Real(a.c);
  const Real airho = Real(a.irho), aprho = Real(a.prho), m = Real(q.m);
#pragma omp simd
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t j = idx[k];
    const Real dx = Real(pdx[k]), dy = Real(pdy[k]), r2 = Real(pr2[k]);
    const Real F = Real(F_of(pr2[k]));
    const Real vr = (avx - Real(vx[j])) * dx + (avy - Real(vy[j])) * dy;
    const Real irhoj = Real(irho[j]), rhoj = Real(rho[j]);
    t_rho[k] = irhoj * vr * F;
    if constexpr (kDiffusion) t_diff[k] = diffusion_term(arho, rhoj, irhoj, dy, F, Real(bulk[j]));
    // (P_i + P_j)/(rho_i rho_j) = (P_i/rho_i)(1/rho_j) + (P_j/rho_j)(1/rho_i)
    const Real term = aprho * irhoj + Real(prho[j]) * airho - viscosity(vr, ac, Real(c[j]), arho, rhoj, r2);
    const Real coef = m * term * F;
    t_ax[k] = coef * dx;
    t_ay[k] = coef * dy;
  }
}

// The pair terms of the neighbours gathered in s, one independent
// evaluation per lane; the caller adds them up in neighbour order. With
// `diffusion`, also the density-diffusion term; there is none across a wall
// (dummies, eqs. 14-16). `in_float`: the precision study's float terms.
SLOSH_SIMD_CLONES
void pair_terms(GaussianKernel::Table F_of, PairSide b, bool diffusion, bool in_float, NeighbourScratch& s,
                std::size_t n, PairSelf a, PairConst q) {
  if (in_float) {
    if (diffusion)
      pair_loop<float, true>(F_of, b, s, n, a, q);
    else
      pair_loop<float, false>(F_of, b, s, n, a, q);
  } else if (diffusion) {
    pair_loop<double, true>(F_of, b, s, n, a, q);
  } else {
    pair_loop<double, false>(F_of, b, s, n, a, q);
  }
}

// SLOSH_PAIR_PRECISION=float in the environment: the pair terms in float
// (pair_loop), on the scalar gather's path, for the precision study of
// docs/performance.md. Not a scene key: it exists to measure what float
// would cost in accuracy, and the solver's results are the double ones.
bool float_pairs_wanted() {
  const char* e = std::getenv("SLOSH_PAIR_PRECISION");
  return e && std::string_view(e) == "float";
}

std::atomic<bool> g_float_pairs{float_pairs_wanted()};

#ifdef SLOSH_FUSED_AVX512
// The neighbour set as the fused sweep reads it: positions and the pair
// fields, all in cell order, and the set's cell starts.
struct FusedSide {
  const std::uint32_t* start;
  const double *x, *y;
  PairSide f;
  FaceTest faces;
};

// t[2k] + frac t[2k+1] on eight lanes. Each lane's pair (t[2k], t[2k+1]) is
// one 16-byte load; two permutes split the pairs into the two operands. The
// hardware gather (vgatherdpd, two per block) was half of the sweep's time on
// this AMD EPYC (perf), the loads and permutes are cheaper.
__attribute__((target("avx512f,avx512vl"))) inline __m512d table_lookup(const double* t, __m256i k, __m512d frac) {
  alignas(32) std::int32_t kk[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(kk), k);
  // 16-byte loads as four floats: _mm512_insertf32x4 is AVX-512F, the
  // double form needs DQ; the bits are moved, not converted.
  auto pair = [t](std::int32_t i) { return _mm_castpd_ps(_mm_loadu_pd(t + 2 * i)); };
  __m512 a = _mm512_castps128_ps512(pair(kk[0]));
  a = _mm512_insertf32x4(a, pair(kk[1]), 1);
  a = _mm512_insertf32x4(a, pair(kk[2]), 2);
  a = _mm512_insertf32x4(a, pair(kk[3]), 3);
  __m512 b = _mm512_castps128_ps512(pair(kk[4]));
  b = _mm512_insertf32x4(b, pair(kk[5]), 1);
  b = _mm512_insertf32x4(b, pair(kk[6]), 2);
  b = _mm512_insertf32x4(b, pair(kk[7]), 3);
  const __m512i even = _mm512_setr_epi64(0, 2, 4, 6, 8, 10, 12, 14), odd = _mm512_setr_epi64(1, 3, 5, 7, 9, 11, 13, 15);
  const __m512d A = _mm512_castps_pd(a), B = _mm512_castps_pd(b);
  const __m512d t0 = _mm512_permutex2var_pd(A, even, B), t1 = _mm512_permutex2var_pd(A, odd, B);
  return _mm512_add_pd(t0, _mm512_mul_pd(frac, t1));
}

// gather() and pair_terms() in one pass over the stencil's candidates, eight
// at a time, where the CPU has AVX-512 (F and VL). A row's candidates are
// consecutive in storage, so every field is a contiguous load; the pair
// terms are evaluated on all eight lanes, and only the terms of the lanes
// inside the support (and in front of a dummy's face) are packed to the
// front of a register and stored, in storage order. That is the list
// pair_terms() fills from gather()'s, term for term: the same operations in
// the same order on the same values (no FMA: -ffp-contract=off), so the sums
// the caller forms from it are bit for bit the scalar path's. What it saves
// is the pair loop's indexed loads of six fields per neighbour (perf: the
// pair terms were a third of a step, most of it those loads) and the gather's
// stores of index, offset and distance. Lanes outside the support look up
// the kernel table at r^2 = 0, so the table is never read past its end.
// The whole-register stores run up to 7 slots past the count: the scratch
// has 8 slots of room.
__attribute__((target("avx512f,avx512vl"))) std::size_t fused_terms_avx512(
    GaussianKernel::Table F_of, const FusedSide& b, const Stencil& st, double xi, double yi, double s2, bool diffusion,
    NeighbourScratch& s, PairSelf a, PairConst q) {
  const __m512d vxi = _mm512_set1_pd(xi), vyi = _mm512_set1_pd(yi), vs2 = _mm512_set1_pd(s2);
  const __m512d zero = _mm512_setzero_pd();
  const __m512d avx = _mm512_set1_pd(a.vx), avy = _mm512_set1_pd(a.vy), arho = _mm512_set1_pd(a.rho);
  const __m512d ac = _mm512_set1_pd(a.c), airho = _mm512_set1_pd(a.irho), aprho = _mm512_set1_pd(a.prho);
  const __m512d m = _mm512_set1_pd(q.m), ah = _mm512_set1_pd(q.viscosity.ah), eta2 = _mm512_set1_pd(q.viscosity.eta2);
  const __m512d hydro = _mm512_set1_pd(q.diffusion.hydro), scale = _mm512_set1_pd(F_of.scale);
  const __m512d one = _mm512_set1_pd(1.0), spread = _mm512_set1_pd(q.diffusion.spread);
  const __m512d curv = _mm512_set1_pd(q.diffusion.curv), irho0 = _mm512_set1_pd(q.diffusion.irho0);
  double *t_rho = s.t_rho.data(), *t_diff = s.t_diff.data(), *t_ax = s.t_ax.data(), *t_ay = s.t_ay.data();
  const PairSide& f = b.f;
  std::size_t n = 0;
  for (int r = 0; r < st.rows; ++r) {
    const std::uint32_t e = b.start[st.e[r]];
    for (std::uint32_t j = b.start[st.b[r]]; j < e; j += 8) {
      const std::uint32_t left = e - j;
      const __mmask8 live = left >= 8 ? __mmask8(0xFF) : static_cast<__mmask8>((1u << left) - 1u);
      // gather(): dx, dy = x_i - x_j, r^2, the support and face tests
      const __m512d dx = _mm512_sub_pd(vxi, _mm512_maskz_loadu_pd(live, b.x + j));
      const __m512d dy = _mm512_sub_pd(vyi, _mm512_maskz_loadu_pd(live, b.y + j));
      const __m512d r2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
      __mmask8 keep = _mm512_mask_cmp_pd_mask(live, r2, vs2, _CMP_LT_OQ);
      if (b.faces.nx) {
        const __m512d along = _mm512_add_pd(_mm512_mul_pd(dx, _mm512_maskz_loadu_pd(live, b.faces.nx + j)),
                                            _mm512_mul_pd(dy, _mm512_maskz_loadu_pd(live, b.faces.ny + j)));
        const __m512d back = _mm512_sub_pd(zero, _mm512_maskz_loadu_pd(live, b.faces.reach + j));
        keep = _mm512_mask_cmp_pd_mask(keep, along, back, _CMP_GT_OQ);
      }
      if (!keep) continue;  // no store, no count: the list is the same without this block
      // GaussianKernel::Table: u = r^2 scale, k = (int) u, F = t[2k] + (u - k) t[2k+1]
      const __m512d u = _mm512_mul_pd(_mm512_maskz_mov_pd(keep, r2), scale);
      // (the zero-masked forms: the plain ones pass an undefined vector that
      // GCC 12 warns of)
      const __m256i k = _mm512_maskz_cvttpd_epi32(0xFF, u);
      const __m512d frac = _mm512_sub_pd(u, _mm512_maskz_cvtepi32_pd(0xFF, k));
      const __m512d F = table_lookup(F_of.t, k, frac);
      // pair_terms()
      const __m512d irho = _mm512_maskz_loadu_pd(live, f.irho + j);
      const __m512d rho = _mm512_maskz_loadu_pd(live, f.rho + j);
      const __m512d vr = _mm512_add_pd(_mm512_mul_pd(_mm512_sub_pd(avx, _mm512_maskz_loadu_pd(live, f.vx + j)), dx),
                                       _mm512_mul_pd(_mm512_sub_pd(avy, _mm512_maskz_loadu_pd(live, f.vy + j)), dy));
      const __m512d trho = _mm512_mul_pd(_mm512_mul_pd(irho, vr), F);
      // MonaghanViscosity: ah (c_i + c_j) min(vr, 0) / ((rho_i + rho_j) (r^2 + eta^2)), vr < 0 selected
      const __m512d approach = _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(vr, zero, _CMP_LT_OQ), vr);
      const __m512d visc =
          _mm512_div_pd(_mm512_mul_pd(_mm512_mul_pd(ah, _mm512_add_pd(ac, _mm512_maskz_loadu_pd(live, f.c + j))),
                                      approach),
                        _mm512_mul_pd(_mm512_add_pd(arho, rho), _mm512_add_pd(r2, eta2)));
      const __m512d term = _mm512_sub_pd(
          _mm512_add_pd(_mm512_mul_pd(aprho, irho), _mm512_mul_pd(_mm512_maskz_loadu_pd(live, f.prho + j), airho)),
          visc);
      const __m512d coef = _mm512_mul_pd(_mm512_mul_pd(m, term), F);
      _mm512_storeu_pd(t_rho + n, _mm512_maskz_compress_pd(keep, trho));
      _mm512_storeu_pd(t_ax + n, _mm512_maskz_compress_pd(keep, _mm512_mul_pd(coef, dx)));
      _mm512_storeu_pd(t_ay + n, _mm512_maskz_compress_pd(keep, _mm512_mul_pd(coef, dy)));
      if (diffusion) {  // DensityDiffusion: (1/rho_j) bulk_j (rho_j - rho_i - dy (G_j - curv dy)) F
        const __m512d G = _mm512_mul_pd(
            hydro, _mm512_sub_pd(one, _mm512_mul_pd(spread, _mm512_sub_pd(_mm512_mul_pd(rho, irho0), one))));
        const __m512d bulk = _mm512_maskz_loadu_pd(live, f.bulk + j);
        const __m512d hyd = _mm512_mul_pd(dy, _mm512_sub_pd(G, _mm512_mul_pd(curv, dy)));
        const __m512d d = _mm512_mul_pd(
            _mm512_mul_pd(_mm512_mul_pd(irho, bulk), _mm512_sub_pd(_mm512_sub_pd(rho, arho), hyd)), F);
        _mm512_storeu_pd(t_diff + n, _mm512_maskz_compress_pd(keep, d));
      }
      n += static_cast<std::size_t>(__builtin_popcount(keep));
    }
  }
  return n;
}

#endif

}  // namespace

void set_float_pairs(bool on) { g_float_pairs = on; }
bool float_pairs_on() { return g_float_pairs.load(std::memory_order_relaxed); }

double compute_interactions(const CellGrid& grid, const ParticleSort& sorted, const GaussianKernel& kernel,
                            const Physics& ph, const WallParticles& wl, FluidParticles& f,
                            std::vector<ForceScratch>& scratch) {
  const std::size_t n = f.size();
  const auto& fstart = sorted.fluid_start();
  const auto& wstart = sorted.wall_start();
  const double s2 = kernel.support2();
  const double h = kernel.h();
  const MonaghanViscosity viscosity{ph.alpha * h, 0.01 * h * h};
  DensityDiffusion diffusion{ph.rho0 * ph.g / (ph.c0 * ph.c0), 2.0 * ph.delta * h * ph.c0};
  if (ph.shepard_form == ShepardForm::hydrostatic) {
    diffusion.spread = ph.gamma - 2.0;
    diffusion.curv = -0.5 * diffusion.spread * diffusion.hydro * diffusion.hydro / ph.rho0;
  }
  diffusion.irho0 = 1.0 / ph.rho0;
  const double g = ph.g;
  const double mf = f.mass, mw = wl.mass;
  const GaussianKernel::Table F_of = kernel.F_view();
  const PairSide fluid_side{f.vxs.data(), f.vys.data(), f.rhos.data(), f.irho.data(), f.prho.data(), f.c.data(),
                            f.bulk.data()};
  const PairSide wall_side{wl.vx.data(), wl.vy.data(), wl.rho.data(), wl.irho.data(), wl.prho.data(), wl.c.data()};
  // The paper's model has no density diffusion (delta = 0): its pair term and
  // sum are then not evaluated at all.
  const bool diffuse = ph.delta != 0.0;
  const FaceTest faces = dummy_face_test(wl);
  const bool in_float = float_pairs_on();
#ifdef SLOSH_FUSED_AVX512
  // The fused sweep goes with the vector gather, which is on only where the
  // CPU has AVX-512 (SLOSH_VECTOR_GATHER=0 or set_vector_gather(false) switch
  // both off): same lists, same bits.
  const bool fused = vector_gather_on() && !in_float;
  const FusedSide fluid_fused{fstart.data(), f.x.data(), f.y.data(), fluid_side, {}};
  const FusedSide wall_fused{wstart.data(), wl.x.data(), wl.y.data(), wall_side, faces};
#endif
  double amax = 0;
  const auto threads = static_cast<std::size_t>(std::max(1, omp_get_max_threads()));
  if (scratch.size() < threads) scratch.resize(threads);
#pragma omp parallel reduction(max : amax)
  {
    // Per particle: the pair terms of the neighbours inside the support, in
    // storage order (the fused pass on AVX-512; elsewhere a branch-free
    // gather into a compact list, then the pair terms over the list), then
    // their sums in that order.
    NeighbourScratch& fs = scratch[static_cast<std::size_t>(omp_get_thread_num())].fluid;
    NeighbourScratch& ws = scratch[static_cast<std::size_t>(omp_get_thread_num())].wall;
    Stencil st;
    // Dynamic chunks: particles at the free surface have half the neighbours
    // of those below, and static halves of the cell-ordered list split the
    // liquid into a bottom and a top part.
#pragma omp for schedule(dynamic, 128)
    for (std::size_t i = 0; i < n; ++i) {
      grid.stencil_into(f.x[i], f.y[i], st);
      if (st.c < 0) {  // escaped: no neighbours, the health check reports it
        f.ax[i] = 0; f.ay[i] = -g; f.drho[i] = 0;
        continue;
      }
      const double xi = f.x[i], yi = f.y[i], vxi = f.vxs[i], vyi = f.vys[i];
      const double rhoi = f.rhos[i], ci = f.c[i], irhoi = f.irho[i], prhoi = f.prho[i];
      const double prhoi_wall = wall_pair_prho(prhoi, ph.wall_tension);
      const PairSelf self_f{vxi, vyi, rhoi, ci, irhoi, prhoi}, self_w{vxi, vyi, rhoi, ci, irhoi, prhoi_wall};
      const PairConst qf{mf, viscosity, diffusion}, qw{mw, viscosity, diffusion};
      std::size_t nf, nw;
#ifdef SLOSH_FUSED_AVX512
      if (fused) {
        fs.reserve_for(st, fstart);
        ws.reserve_for(st, wstart);
        nf = fused_terms_avx512(F_of, fluid_fused, st, xi, yi, s2, diffuse, fs, self_f, qf);
        nw = fused_terms_avx512(F_of, wall_fused, st, xi, yi, s2, false, ws, self_w, qw);
      } else
#endif
      {
        nf = gather(fs, fstart, f.x, f.y, st, xi, yi, s2);
        nw = gather(ws, wstart, wl.x, wl.y, st, xi, yi, s2, faces);
        // Pair terms first, in a loop with no reduction so that it runs on
        // SIMD lanes (and with no branch: the viscous term is selected, not
        // jumped over), then the sums in neighbour order, exactly as a
        // sequential loop would add them: the result does not depend on the
        // vector width.
        pair_terms(F_of, fluid_side, diffuse, in_float, fs, nf, self_f, qf);
        pair_terms(F_of, wall_side, false, in_float, ws, nw, self_w, qw);
      }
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
      if (diffuse) f.drho[i] += diffusion.rate(mf, sdiff) * f.bulk[i];
      f.ax[i] = sax;
      f.ay[i] = say - g;
      amax = std::max(amax, sax * sax + (say - g) * (say - g));
    }
  }
  return std::sqrt(amax);
}

}  // namespace sph
