#include "sph/neighbours.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <string_view>
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define SLOSH_GATHER_AVX512 1
#endif

namespace sph {

CellGrid::CellGrid(double x0, double y0, double x1, double y1, double cell, int ring)
    : cell_(cell), inv_cell_(1.0 / cell), ring_(ring) {
  // `ring` empty cells on each side so that every real cell's neighbour block is valid.
  x0_ = x0 - ring * cell;
  y0_ = y0 - ring * cell;
  nx_ = static_cast<int>(std::ceil((x1 - x0) / cell)) + 2 * ring;
  ny_ = static_cast<int>(std::ceil((y1 - y0) / cell)) + 2 * ring;
  build_stencils();
}

// The columns [lo, hi] of each row that a disc of radius `ring` cells
// centred anywhere in a (1/kBins)^2 sub-square of its own cell can touch,
// worked out once: a lookup per row instead of a square root. Each entry is
// taken over the whole sub-square, so it can only keep a cell, never drop
// one that holds a neighbour; the distance test decides the rest.
void CellGrid::build_stencils() {
  const int rows = 2 * ring_ + 1;
  if (rows > Stencil::kMaxRows) return;  // stencil() then gives whole blocks
  span_.assign(static_cast<std::size_t>(kBins * kBins * rows * 2), 0);
  const double R = ring_ * (1.0 + 1e-9), R2 = R * R;
  for (int j = 0; j < kBins; ++j)
    for (int i = 0; i < kBins; ++i)
      for (int r = -ring_; r <= ring_; ++r) {
        const double uy0 = double(j) / kBins, uy1 = double(j + 1) / kBins;
        const double ux0 = double(i) / kBins, ux1 = double(i + 1) / kBins;
        const double gy = r > 0 ? r - uy1 : (r < 0 ? -r - 1 + uy0 : 0.0);  // nearest gap to the row
        int lo = 1, hi = 0;  // empty
        if (gy < R) {
          const double ex = std::sqrt(R2 - gy * gy);
          lo = std::max(-ring_, static_cast<int>(std::floor(ux0 - ex)));
          hi = std::min(ring_, static_cast<int>(std::floor(ux1 + ex)));
        }
        const std::size_t k = static_cast<std::size_t>(((j * kBins + i) * rows + (r + ring_)) * 2);
        span_[k] = static_cast<std::int8_t>(lo);
        span_[k + 1] = static_cast<std::int8_t>(hi);
      }
}

void CellSort::sort(const std::vector<int>& cells, const std::vector<std::uint32_t>& ids, int ncells) {
  const std::size_t n = cells.size();
  count_.assign(static_cast<std::size_t>(ncells) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++count_[static_cast<std::size_t>(cells[i]) + 1];
  start_.resize(count_.size());
  start_[0] = 0;
  for (std::size_t k = 1; k < count_.size(); ++k) start_[k] = start_[k - 1] + count_[k];
  // Counting sort by cell (stable), then insertion sort by id inside each cell:
  // particles barely move between steps, so cells are nearly sorted and this is
  // linear in practice. The order is then a function of (cell, id) alone.
  perm_.resize(n);
  std::vector<std::uint32_t>& fill = count_;
  for (std::size_t k = 0; k + 1 < start_.size(); ++k) fill[k] = start_[k];
  for (std::size_t i = 0; i < n; ++i) perm_[fill[static_cast<std::size_t>(cells[i])]++] = static_cast<std::uint32_t>(i);
  for (std::size_t k = 0; k + 1 < start_.size(); ++k) {
    const std::uint32_t b = start_[k], e = start_[k + 1];
    for (std::uint32_t i = b + 1; i < e; ++i) {
      const std::uint32_t v = perm_[i];
      std::uint32_t j = i;
      while (j > b && ids[perm_[j - 1]] > ids[v]) {
        perm_[j] = perm_[j - 1];
        --j;
      }
      perm_[j] = v;
    }
  }
}

CellGrid covering_grid(const Problem& prob, double support) {
  double bx0 = prob.domain_lo.x, by0 = prob.domain_lo.y, bx1 = prob.domain_hi.x, by1 = prob.domain_hi.y;
  for (const Vec2& w : prob.wall) {
    bx0 = std::min(bx0, w.x); by0 = std::min(by0, w.y);
    bx1 = std::max(bx1, w.x); by1 = std::max(by1, w.y);
  }
  const double pad = support;
  const double cell = support / kCellsPerSupport;
  if (!prob.motion->moves()) return CellGrid(bx0 - pad, by0 - pad, bx1 + pad, by1 + pad, cell, kCellsPerSupport);
  const Vec2 c = prob.motion->centre();
  double R = 0;
  for (Vec2 q : {Vec2{bx0, by0}, Vec2{bx1, by0}, Vec2{bx0, by1}, Vec2{bx1, by1}}) R = std::max(R, norm(q - c));
  double dx0 = 0, dx1 = 0, dy0 = 0, dy1 = 0;
  const int samples = 4000;
  for (int k = 0; k <= samples; ++k) {
    const RigidState s = prob.motion->state(prob.time.end * k / samples);
    dx0 = std::min(dx0, s.d.x); dx1 = std::max(dx1, s.d.x);
    dy0 = std::min(dy0, s.d.y); dy1 = std::max(dy1, s.d.y);
  }
  return CellGrid(c.x - R + dx0 - pad, c.y - R + dy0 - pad, c.x + R + dx1 + pad, c.y + R + dy1 + pad, cell,
                  kCellsPerSupport);
}

// Cell of every particle of a set into `cells`; points outside the grid go to
// the extra bucket ncells.
void ParticleSort::bin(const CellGrid& grid, const std::vector<double>& x, const std::vector<double>& y,
                       std::vector<int>& cells) {
  const int nc = grid.ncells();
  const std::size_t n = x.size();
  cells.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const int c = grid.cell_of(x[i], y[i]);
    cells[i] = c < 0 ? nc : c;
  }
}

void ParticleSort::sort(const CellGrid& grid, FluidParticles& f, WallParticles& w, bool walls_moved) {
  const int nc = grid.ncells();
  // The fluid and the wall sets are binned and counting-sorted at the same
  // time, one set per thread: each counting sort is serial, and one after the
  // other they were the part of a step two threads did not share (the
  // neighbour phase: 7% of a step at 1 thread, 13% at 2). The order each sort
  // gives depends on its set alone.
  auto sort_fluid = [&] {
    bin(grid, f.x, f.y, cells_);
    fluid_.sort(cells_, f.id, nc + 1);
    permute(f.id, fluid_.perm(), uscratch_);
  };
  auto sort_walls = [&] {
    bin(grid, w.x, w.y, wall_cells_);
    wall_.sort(wall_cells_, w.id, nc + 1);
    permute(w.id, wall_.perm(), wall_uscratch_);
    permute(w.body, wall_.perm(), bscratch_);
  };
  // Not `parallel sections if (walls_moved)`: a region made inactive by its
  // if clause lets bin()'s nested parallel loop start a team of its own, and
  // libgomp (GCC 12) then hung at that loop's barrier (a tank-at-rest test,
  // both threads spinning for minutes).
  if (walls_moved) {
#pragma omp parallel sections
    {
#pragma omp section
      sort_fluid();
#pragma omp section
      sort_walls();
    }
  } else {
    sort_fluid();
  }
  auto& arrays = permute_jobs_;
  arrays.clear();
  for (auto* a : {&f.x, &f.y, &f.vx, &f.vy, &f.rho, &f.ax, &f.ay, &f.drho}) arrays.emplace_back(a, &fluid_.perm());
  if (surface_moves_) arrays.emplace_back(&f.bulk, &fluid_.perm());
  // Velocities, accelerations and normals are set after the sort
  // (wall_kinematics), pressures by compute_wall_pressure: only what the body
  // frame defines, and the positions, move with the particles.
  if (walls_moved)
    for (auto* a : {&w.X, &w.Y, &w.x, &w.y, &w.NX, &w.NY, &w.reach}) arrays.emplace_back(a, &wall_.perm());
  // One array per thread at a time, each with its thread's scratch buffer: a
  // serial permute of two dozen arrays was half of this phase, and the phase
  // was the part of a step that two threads did not share.
  const auto threads = static_cast<std::size_t>(std::max(1, omp_get_max_threads()));
  if (permute_scratch_.size() < threads) permute_scratch_.resize(threads);
  const long na = static_cast<long>(arrays.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long k = 0; k < na; ++k) {
    auto [a, perm] = arrays[static_cast<std::size_t>(k)];
    permute(*a, *perm, permute_scratch_[static_cast<std::size_t>(omp_get_thread_num())]);
  }
}

namespace {

template <bool kFaces>
std::size_t gather_scalar(NeighbourScratch& s, const std::uint32_t* start, const double* x, const double* y,
                          const Stencil& st, double xi, double yi, double s2, FaceTest f) {
  std::size_t n = 0;
  for (int r = 0; r < st.rows; ++r) {
    for (std::uint32_t j = start[st.b[r]], e = start[st.e[r]]; j < e; ++j) {
      const double dx = xi - x[j], dy = yi - y[j];
      const double r2 = dx * dx + dy * dy;
      s.idx[n] = j;
      s.dx[n] = dx;
      s.dy[n] = dy;
      s.r2[n] = r2;
      bool keep = r2 < s2;
      if constexpr (kFaces) keep &= f.keeps(j, dx, dy);
      n += static_cast<std::size_t>(keep);
    }
  }
  return n;
}

#ifdef SLOSH_GATHER_AVX512
// Eight candidates per iteration: the same sub, mul and add as the scalar
// loop and FaceTest::keeps (the build has -ffp-contract=off, so none is
// fused), a mask of those inside the support (and in front of their dummy's
// face), and the kept lanes packed to the front of a register and stored
// whole. The packing is done in registers rather than by a masked compress
// store to memory, which AMD's Zen 4 runs in microcode; the whole-register
// stores write up to 7 slots past the count, which the scratch has room for.
__attribute__((target("avx512f,avx512vl"))) std::size_t gather_avx512(NeighbourScratch& s, const std::uint32_t* start,
                                                                         const double* x, const double* y,
                                                                         const Stencil& st, double xi, double yi,
                                                                         double s2, FaceTest f) {
  const __m512d vxi = _mm512_set1_pd(xi), vyi = _mm512_set1_pd(yi), vs2 = _mm512_set1_pd(s2);
  const __m512d zero = _mm512_setzero_pd();
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  std::uint32_t* idx = s.idx.data();
  double *odx = s.dx.data(), *ody = s.dy.data(), *or2 = s.r2.data();
  std::size_t n = 0;
  for (int r = 0; r < st.rows; ++r) {
    const std::uint32_t e = start[st.e[r]];
    for (std::uint32_t j = start[st.b[r]]; j < e; j += 8) {
      const std::uint32_t left = e - j;
      const __mmask8 live = left >= 8 ? __mmask8(0xFF) : static_cast<__mmask8>((1u << left) - 1u);
      const __m512d dx = _mm512_sub_pd(vxi, _mm512_maskz_loadu_pd(live, x + j));
      const __m512d dy = _mm512_sub_pd(vyi, _mm512_maskz_loadu_pd(live, y + j));
      const __m512d r2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
      __mmask8 keep = _mm512_mask_cmp_pd_mask(live, r2, vs2, _CMP_LT_OQ);
      if (f.nx) {
        const __m512d along = _mm512_add_pd(_mm512_mul_pd(dx, _mm512_maskz_loadu_pd(live, f.nx + j)),
                                            _mm512_mul_pd(dy, _mm512_maskz_loadu_pd(live, f.ny + j)));
        const __m512d back = _mm512_sub_pd(zero, _mm512_maskz_loadu_pd(live, f.reach + j));
        keep = _mm512_mask_cmp_pd_mask(keep, along, back, _CMP_GT_OQ);
      }
      const __m256i J = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(j)), lane);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(idx + n), _mm256_maskz_compress_epi32(keep, J));
      _mm512_storeu_pd(odx + n, _mm512_maskz_compress_pd(keep, dx));
      _mm512_storeu_pd(ody + n, _mm512_maskz_compress_pd(keep, dy));
      _mm512_storeu_pd(or2 + n, _mm512_maskz_compress_pd(keep, r2));
      n += static_cast<std::size_t>(__builtin_popcount(keep));
    }
  }
  return n;
}

bool cpu_has_avx512() { return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl"); }
#else
bool cpu_has_avx512() { return false; }
#endif

// SLOSH_VECTOR_GATHER=0 in the environment takes the scalar path on an
// AVX-512 machine: how the same-bits claim is checked end to end there
// (docs/performance.md).
bool vector_gather_wanted() {
  const char* e = std::getenv("SLOSH_VECTOR_GATHER");
  return cpu_has_avx512() && !(e && std::string_view(e) == "0");
}

std::atomic<bool> g_vector_gather{vector_gather_wanted()};

}  // namespace

bool vector_gather_available() { return cpu_has_avx512(); }
void set_vector_gather(bool on) { g_vector_gather = on && cpu_has_avx512(); }
bool vector_gather_on() { return g_vector_gather.load(std::memory_order_relaxed); }

std::size_t gather(NeighbourScratch& s, const std::vector<std::uint32_t>& start, const std::vector<double>& x,
                   const std::vector<double>& y, const Stencil& st, double xi, double yi, double s2, FaceTest faces) {
  s.reserve_for(st, start);
#ifdef SLOSH_GATHER_AVX512
  if (g_vector_gather.load(std::memory_order_relaxed))
    return gather_avx512(s, start.data(), x.data(), y.data(), st, xi, yi, s2, faces);
#endif
  return faces.nx ? gather_scalar<true>(s, start.data(), x.data(), y.data(), st, xi, yi, s2, faces)
                  : gather_scalar<false>(s, start.data(), x.data(), y.data(), st, xi, yi, s2, faces);
}

void NeighbourScratch::resize(std::size_t n) {
  idx.resize(n);
  dx.resize(n);
  dy.resize(n);
  r2.resize(n);
  t_rho.resize(n);
  t_diff.resize(n);
  t_ax.resize(n);
  t_ay.resize(n);
}

}  // namespace sph
