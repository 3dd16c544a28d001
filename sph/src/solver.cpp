#include "sph/solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <fmt/format.h>

namespace sph {

namespace {

// Cells per kernel support: with cells of half the support, the 5x5 block of
// cells visited covers 2.0x the support disc instead of 2.9x for 3x3 cells of
// the full support, so fewer candidate pairs fail the distance test.
constexpr int kReach = 2;

// Collect the particles of a stencil's cells that lie within the support of
// (xi, yi) and that `keep(j, dx, dy)` accepts, in storage order, with their
// offsets. Branch-free: every candidate is written and the count advances only
// for the kept ones.
template <class Keep>
inline std::size_t gather(NeighbourScratch& s, const std::vector<std::uint32_t>& start,
                          const std::vector<double>& x, const std::vector<double>& y, const Stencil& st,
                          double xi, double yi, double s2, Keep keep) {
  std::size_t cand = 0;
  for (int r = 0; r < st.rows; ++r) cand += start[st.e[r]] - start[st.b[r]];
  if (s.idx.size() < cand) s.resize(2 * cand);
  std::size_t n = 0;
  for (int r = 0; r < st.rows; ++r) {
    for (std::uint32_t j = start[st.b[r]], e = start[st.e[r]]; j < e; ++j) {
      const double dx = xi - x[j], dy = yi - y[j];
      const double r2 = dx * dx + dy * dy;
      s.idx[n] = j;
      s.dx[n] = dx;
      s.dy[n] = dy;
      s.r2[n] = r2;
      n += static_cast<std::size_t>((r2 < s2) & keep(j, dx, dy));
    }
  }
  return n;
}

// Call fn(j, dx, dy, r2) for every particle j of a set within the support of
// (px, py), in storage order; dx, dy = p - x_j. The loops that are not hot
// enough for gather()'s compaction use this.
template <class Fn>
inline void for_each_within(const std::vector<std::uint32_t>& start, const std::vector<double>& x,
                            const std::vector<double>& y, const Stencil& st, double px, double py, double s2,
                            Fn fn) {
  for (int r = 0; r < st.rows; ++r) {
    for (std::uint32_t j = start[st.b[r]], e = start[st.e[r]]; j < e; ++j) {
      const double dx = px - x[j], dy = py - y[j];
      const double r2 = dx * dx + dy * dy;
      if (r2 < s2) fn(j, dx, dy, r2);
    }
  }
}

// How far (in particle spacings) a fluid particle may lie behind a tank-wall
// dummy and still feel it, where the problem gives no reach of its own.
constexpr double kFaceSlack = 1.5;

// A dummy acts on a fluid particle unless the particle lies further behind the
// dummy (along its face normal) than the dummy's reach (Problem::wall_reach).
// In a plate only a few layers thick the far layers belong to the other face
// and carry the other side's pressure, and must not act through the plate; a
// thin plate's faces get layers of their own instead (the far-side copies of
// geometry::baffle_dummies, whose reach ends at the mid-plane).
// (dx, dy) = fluid - dummy.
inline bool dummy_faces(const WallParticles& w, std::uint32_t j, double dx, double dy) {
  return dx * w.nx[j] + dy * w.ny[j] > -w.reach[j];
}

// The pair terms of continuity and momentum (eqs. 8-10) of particle i with
// the neighbours gathered in s, one independent evaluation per lane; the
// caller adds them up in neighbour order. Built for AVX2 too where the CPU has
// it (without FMA: contracting a*b+c would change the result's bits, and the
// same scene must give the same numbers on any machine of this build).
struct PairSelf {
  double vx, vy, rho, c, irho, prho;
};
struct PairConst {
  double m, ah, eta2, hydro;
};

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(SLOSH_NO_CLONES)
#define SLOSH_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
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
      // psi_ij . grad W = -2 (rho_j - rho_i - rho_ji^H) F; the hydrostatic part
      // rho0 g (y_i - y_j) / c0^2 is what a fluid at rest must keep.
      if constexpr (decltype(with_diffusion)::value) t_diff[k] = irho[j] * (rho[j] - a.rho - q.hydro * dy) * F;
      // (P_i + P_j)/(rho_i rho_j) = (P_i/rho_i)(1/rho_j) + (P_j/rho_j)(1/rho_i);
      // viscosity only for approaching pairs (vr < 0)
      const double approach = vr < 0 ? vr : 0.0;
      const double term = a.prho * irho[j] + prho[j] * a.irho -
                          q.ah * (a.c + c[j]) * approach / ((a.rho + rho[j]) * (r2 + q.eta2));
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

// Scoped wall-clock timer adding into one PhaseTimes field.
struct PhaseTimer {
  double& slot;
  double t0;
  explicit PhaseTimer(double& s) : slot(s), t0(omp_get_wtime()) {}
  ~PhaseTimer() { slot += omp_get_wtime() - t0; }
};

bool finite(double v) { return std::isfinite(v); }

}  // namespace

std::string HealthIssue::message() const {
  return fmt::format("{} (particle {}, tank-frame position ({:.4f}, {:.4f}) m, t = {:.5f} s, step {})",
                     what, particle, X.x, X.y, t, step);
}

Solver::Solver(Problem problem)
    : prob_(std::move(problem)),
      kernel_(prob_.physics.h_factor * prob_.dx),
      eos_(prob_.physics) {
  if (!prob_.motion) throw std::invalid_argument("solver: problem has no motion");
  if (prob_.dx <= 0) throw std::invalid_argument(fmt::format("solver: dx = {}: must be > 0", prob_.dx));
  const double h = kernel_.h();
  if (prob_.time.dt > 0) {
    const double limit = prob_.time.cfl * h / prob_.physics.c0;
    if (prob_.time.dt > limit)
      throw std::invalid_argument(fmt::format(
          "time.dt = {:g}: exceeds the CFL limit cfl*h/c0 = {:.4g} s", prob_.time.dt, limit));
  }
  moving_ = prob_.motion->moves();
  rigid_ = prob_.motion->state(0.0);
  scratch_.resize(static_cast<std::size_t>(std::max(1, omp_get_max_threads())));

  // Fluid: at rest in the inertial frame, placed by the tank's pose at t = 0.
  const std::size_t nf = prob_.fluid.size();
  fluid_.resize(nf);
  fluid_.mass = prob_.physics.rho0 * prob_.dx * prob_.dx;
  for (std::size_t i = 0; i < nf; ++i) {
    const Vec2 x = prob_.motion->to_world(rigid_, prob_.fluid[i]);
    fluid_.x[i] = x.x;
    fluid_.y[i] = x.y;
    fluid_.rho[i] = i < prob_.fluid_rho.size() ? prob_.fluid_rho[i] : prob_.physics.rho0;
    fluid_.id[i] = static_cast<std::uint32_t>(i);
  }
  const std::size_t nw = prob_.wall.size();
  wall_.resize(nw);
  wall_.mass = fluid_.mass;
  for (std::size_t i = 0; i < nw; ++i) {
    wall_.X[i] = prob_.wall[i].x;
    wall_.Y[i] = prob_.wall[i].y;
    wall_.body[i] = i < prob_.wall_body.size() ? prob_.wall_body[i] : 0;
    if (i < prob_.wall_normal.size()) {
      wall_.NX[i] = prob_.wall_normal[i].x;
      wall_.NY[i] = prob_.wall_normal[i].y;
    }
    wall_.reach[i] = i < prob_.wall_reach.size() ? prob_.wall_reach[i] : kFaceSlack * prob_.dx;
    wall_.id[i] = static_cast<std::uint32_t>(i);
    wall_.rho[i] = prob_.physics.rho0;
  }

  // The grid covers every position the tank can take: the disc swept by its
  // bounding box about the roll centre, shifted by the largest translations.
  double bx0 = prob_.domain_lo.x, by0 = prob_.domain_lo.y, bx1 = prob_.domain_hi.x, by1 = prob_.domain_hi.y;
  for (const Vec2& w : prob_.wall) {
    bx0 = std::min(bx0, w.x); by0 = std::min(by0, w.y);
    bx1 = std::max(bx1, w.x); by1 = std::max(by1, w.y);
  }
  const double pad = kernel_.support();
  if (moving_) {
    const Vec2 c = prob_.motion->centre();
    double R = 0;
    for (Vec2 q : {Vec2{bx0, by0}, Vec2{bx1, by0}, Vec2{bx0, by1}, Vec2{bx1, by1}}) R = std::max(R, norm(q - c));
    double dx0 = 0, dx1 = 0, dy0 = 0, dy1 = 0;
    const int samples = 4000;
    for (int k = 0; k <= samples; ++k) {
      const RigidState s = prob_.motion->state(prob_.time.end * k / samples);
      dx0 = std::min(dx0, s.d.x); dx1 = std::max(dx1, s.d.x);
      dy0 = std::min(dy0, s.d.y); dy1 = std::max(dy1, s.d.y);
    }
    grid_ = CellGrid(c.x - R + dx0 - pad, c.y - R + dy0 - pad, c.x + R + dx1 + pad, c.y + R + dy1 + pad,
                     kernel_.support() / kReach, kReach);
  } else {
    grid_ = CellGrid(bx0 - pad, by0 - pad, bx1 + pad, by1 + pad, kernel_.support() / kReach, kReach);
  }

  // First evaluation at t = 0 so that the first half kick has a(0), drho(0).
  place_walls(0.0);
  sort_particles();
  wall_kinematics();
  fluid_.vxs = fluid_.vx;
  fluid_.vys = fluid_.vy;
  fluid_.rhos = fluid_.rho;
  update_eos_from(fluid_.rhos);
  compute_wall_pressure();
  compute_interactions();
  dt_ = next_dt();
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

void Solver::place_walls(double t) {
  PhaseTimer timer(times_.motion);
  rigid_ = prob_.motion->state(t);
  // A tank at rest pays for its wall kinematics once.
  if (!moving_ && step_ > 0) return;
  // cos and sin once per step, not four times per dummy (callgrind: the
  // per-point transforms were 11% of a step's instructions).
  const RigidFrame fr = prob_.motion->frame(rigid_);
  const std::size_t n = wall_.size();
  // Positions only: they decide the cell order. The rest of the kinematics
  // follows the sort (wall_kinematics), so it is never permuted.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 x = fr.to_world({wall_.X[i], wall_.Y[i]});
    wall_.x[i] = x.x; wall_.y[i] = x.y;
  }
}

void Solver::wall_kinematics() {
  PhaseTimer timer(times_.motion);
  if (!moving_ && step_ > 0) return;
  const RigidFrame fr = prob_.motion->frame(rigid_);
  const std::size_t n = wall_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 x{wall_.x[i], wall_.y[i]};
    const Vec2 v = fr.velocity(x), a = fr.acceleration(x);
    const Vec2 nw = fr.rotate({wall_.NX[i], wall_.NY[i]});
    wall_.nx[i] = nw.x; wall_.ny[i] = nw.y;
    wall_.vx[i] = v.x; wall_.vy[i] = v.y;
    wall_.awx[i] = a.x; wall_.awy[i] = a.y;
  }
}

// Cell of every particle of a set into cells_scratch_; points outside the grid
// go to the extra bucket ncells.
void Solver::bin(const std::vector<double>& x, const std::vector<double>& y) {
  const int nc = grid_.ncells();
  const std::size_t n = x.size();
  cells_scratch_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const int c = grid_.cell_of(x[i], y[i]);
    cells_scratch_[i] = c < 0 ? nc : c;
  }
}

void Solver::sort_particles() {
  PhaseTimer timer(times_.neighbours);
  const int nc = grid_.ncells();
  // Fluid: escaped or non-finite particles go to an extra bucket past the last
  // cell; they interact with nothing and the health check reports them.
  bin(fluid_.x, fluid_.y);
  fluid_sort_.sort(cells_scratch_, fluid_.id, nc + 1);
  auto& arrays = permute_jobs_;
  arrays.clear();
  for (auto* a : {&fluid_.x, &fluid_.y, &fluid_.vx, &fluid_.vy, &fluid_.rho, &fluid_.ax, &fluid_.ay, &fluid_.drho})
    arrays.emplace_back(a, &fluid_sort_.perm());
  permute(fluid_.id, fluid_sort_.perm(), uscratch_);
  // Walls move rigidly; a static tank keeps its first order.
  if (moving_ || step_ == 0) {
    bin(wall_.x, wall_.y);
    wall_sort_.sort(cells_scratch_, wall_.id, nc + 1);
    // Velocities, accelerations and normals are set after the sort
    // (wall_kinematics), pressures by compute_wall_pressure: only what the
    // body frame defines, and the positions, move with the particles.
    for (auto* a : {&wall_.X, &wall_.Y, &wall_.x, &wall_.y, &wall_.NX, &wall_.NY, &wall_.reach})
      arrays.emplace_back(a, &wall_sort_.perm());
    permute(wall_.id, wall_sort_.perm(), uscratch_);
    permute(wall_.body, wall_sort_.perm(), bscratch_);
  }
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

void Solver::update_eos_from(const std::vector<double>& rho) {
  const std::size_t n = fluid_.size();
  double cmax = 0;
#pragma omp parallel for schedule(static) reduction(max : cmax)
  for (std::size_t i = 0; i < n; ++i) {
    fluid_.p[i] = eos_.pressure(rho[i]);
    fluid_.c[i] = eos_.sound_speed(rho[i]);
    fluid_.irho[i] = 1.0 / rho[i];
    fluid_.prho[i] = fluid_.p[i] / rho[i];
    cmax = std::max(cmax, fluid_.c[i]);
  }
  max_sound_ = cmax;
}

// Dummy-particle pressure (eqs. 14-16, Adami form with the wall's own
// acceleration): a kernel-weighted average of the fluid neighbours' pressure,
// each carried to the wall particle through the local hydrostatic and
// inertial gradient rho (g - a_w) . (x_w - x_j).
void Solver::compute_wall_pressure() {
  PhaseTimer timer(times_.wall_pressure);
  const std::size_t n = wall_.size();
  const auto& start = fluid_sort_.start();
  const double s2 = kernel_.support2();
  const double gy = -prob_.physics.g;
  const bool clamp = prob_.physics.clamp_wall_pressure;
  const double pmin = prob_.physics.wall_pressure_min;
  const double rho0 = prob_.physics.rho0;
  const FluidParticles& f = fluid_;
  const double p_dry = clamp ? std::max(0.0, pmin) : 0.0;
  const double c_dry = eos_.sound_speed(rho0), irho_dry = 1.0 / rho0;
  // Dynamic chunks: the dummies with fluid nearby are bunched where the liquid
  // lies (the bottom rows), so equal static halves leave one thread idle.
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t w = 0; w < n; ++w) {
    const double xw = wall_.x[w], yw = wall_.y[w];
    // The whole block, not the trimmed stencil: half the dummies have no fluid
    // near (the roof, dry walls), and for them the trimming costs more than
    // it saves (callgrind).
    const Stencil st = grid_.block(xw, yw);
    double num = 0, den = 0;
    if (st.c >= 0) {
      const double gax = -wall_.awx[w], gay = gy - wall_.awy[w];
      const double nwx = wall_.nx[w], nwy = wall_.ny[w];
      // Fluid behind the dummy is not extrapolated from; nor, for a plate's
      // far-side layer (negative reach), fluid behind the plate's mid-plane.
      const double behind = std::min(0.0, wall_.reach[w]);
      for_each_within(start, f.x, f.y, st, xw, yw, s2, [&](std::uint32_t j, double dx, double dy, double r2) {
        if (dx * nwx + dy * nwy > behind) return;  // fluid behind this particle's face
        const double wk = kernel_.W_inside(r2);
        num += wk * (f.p[j] + f.rhos[j] * (gax * dx + gay * dy));
        den += wk;
      });
    }
    if (den == 0.0) {
      // No fluid in reach (a dry wall, the roof): no fluid particle can feel
      // this dummy either, so it takes the resting state without an EOS call.
      wall_.p[w] = p_dry;
      wall_.rho[w] = rho0;
      wall_.c[w] = c_dry;
      wall_.irho[w] = irho_dry;
      wall_.prho[w] = p_dry * irho_dry;
      continue;
    }
    double p = num / den;
    if (clamp) p = std::max(p, pmin);
    wall_.p[w] = p;
    wall_.rho[w] = eos_.density(p);
    wall_.c[w] = eos_.sound_speed(wall_.rho[w]);
    wall_.irho[w] = 1.0 / wall_.rho[w];
    wall_.prho[w] = p * wall_.irho[w];
  }
}

// Continuity (eq. 8) and momentum with Monaghan viscosity (eqs. 9-10) for every
// fluid particle, gathering over fluid and dummy neighbours. Each particle sums
// its own neighbours in a fixed order, so results do not depend on threads.
void Solver::compute_interactions() {
  PhaseTimer timer(times_.fluid_forces);
  const std::size_t n = fluid_.size();
  const auto& fstart = fluid_sort_.start();
  const auto& wstart = wall_sort_.start();
  const double s2 = kernel_.support2();
  const double h = kernel_.h();
  const double eta2 = 0.01 * h * h;
  const double ah = prob_.physics.alpha * h;
  const double g = prob_.physics.g;
  const double mf = fluid_.mass, mw = wall_.mass;
  const bool no_tension = !prob_.physics.wall_tension;
  const double diff = 2.0 * prob_.physics.delta * h * prob_.physics.c0;
  const double hydro = prob_.physics.rho0 * g / (prob_.physics.c0 * prob_.physics.c0);
  FluidParticles& f = fluid_;
  const WallParticles& wl = wall_;
  const GaussianKernel::Table F_of = kernel_.F_view();
  const PairSide fluid_side{f.vxs.data(), f.vys.data(), f.rhos.data(), f.irho.data(), f.prho.data(), f.c.data()};
  const PairSide wall_side{wl.vx.data(), wl.vy.data(), wl.rho.data(), wl.irho.data(), wl.prho.data(), wl.c.data()};
  double amax = 0;
  const auto threads = static_cast<std::size_t>(std::max(1, omp_get_max_threads()));
  if (scratch_.size() < threads) scratch_.resize(threads);
#pragma omp parallel reduction(max : amax)
  {
    // Two passes per particle: gather the candidates inside the support into
    // a compact list (branch-free), then evaluate the pair terms over the list
    // with no distance test; the order of the sum is unchanged.
    NeighbourScratch& fs = scratch_[static_cast<std::size_t>(omp_get_thread_num())].fluid;
    NeighbourScratch& ws = scratch_[static_cast<std::size_t>(omp_get_thread_num())].wall;
    // Dynamic chunks: particles at the free surface have half the neighbours
    // of those below, and static halves of the cell-ordered list split the
    // liquid into a bottom and a top part.
#pragma omp for schedule(dynamic, 128)
    for (std::size_t i = 0; i < n; ++i) {
      const Stencil st = grid_.stencil(f.x[i], f.y[i]);
      if (st.c < 0) {  // escaped: no neighbours, the health check reports it
        f.ax[i] = 0; f.ay[i] = -g; f.drho[i] = 0;
        continue;
      }
      const double xi = f.x[i], yi = f.y[i], vxi = f.vxs[i], vyi = f.vys[i];
      const double rhoi = f.rhos[i], ci = f.c[i], irhoi = f.irho[i], prhoi = f.prho[i];
      // physics.wall_tension = false: a fluid particle's own tension does not
      // act against a wall, (P_i + P_w) with P_i < 0 would pull it towards the dummies.
      const double prhoi_wall = no_tension ? std::max(prhoi, 0.0) : prhoi;
      const std::size_t nf = gather(fs, fstart, f.x, f.y, st, xi, yi, s2,
                                    [](std::uint32_t, double, double) { return true; });
      const std::size_t nw = gather(ws, wstart, wl.x, wl.y, st, xi, yi, s2, [&](std::uint32_t j, double dx, double dy) {
        return dummy_faces(wl, j, dx, dy);
      });
      // Pair terms first, in a loop with no reduction so that it runs on SIMD
      // lanes (and with no branch: the viscous term is selected, not jumped
      // over), then the sums in neighbour order, exactly as a sequential loop
      // would add them: the result does not depend on the vector width.
      pair_terms(F_of, fluid_side, true, fs, nf, {vxi, vyi, rhoi, ci, irhoi, prhoi}, {mf, ah, eta2, hydro});
      pair_terms(F_of, wall_side, false, ws, nw, {vxi, vyi, rhoi, ci, irhoi, prhoi_wall}, {mw, ah, eta2, hydro});
      double sdrho = 0, sdrhow = 0, sdiff = 0, sax = 0, say = 0;
      for (std::size_t k = 0; k < nf; ++k) {
        sdrho += fs.t_rho[k];
        sdiff -= fs.t_diff[k];
        sax -= fs.t_ax[k];
        say -= fs.t_ay[k];
      }
      for (std::size_t k = 0; k < nw; ++k) {
        sdrhow += ws.t_rho[k];
        sax -= ws.t_ax[k];
        say -= ws.t_ay[k];
      }
      f.drho[i] = rhoi * (mf * sdrho + mw * sdrhow) + diff * mf * sdiff;
      f.ax[i] = sax;
      f.ay[i] = say - g;
      amax = std::max(amax, sax * sax + (say - g) * (say - g));
    }
  }
  max_accel_ = std::sqrt(amax);
}

// Shepard re-initialisation (eq. 13): rho_i = sum m W / sum (m/rho) W.
// Over fluid alone, a particle next to a wall averages a one-sided
// neighbourhood and loses the hydrostatic density gradient: every filter
// lowers the density at the bottom, and a tank at rest drifts ~8% below
// rho g D in 2 s (dx = 0.015). Including the dummy particles, whose density
// continues the hydrostatic field into the wall, removes that bias
// (physics.shepard_walls, default on; docs/solver.md).
void Solver::shepard_filter() {
  PhaseTimer timer(times_.shepard);
  const std::size_t n = fluid_.size();
  const auto& start = fluid_sort_.start();
  const double s2 = kernel_.support2();
  const FluidParticles& f = fluid_;
  const WallParticles& wl = wall_;
  const auto& wstart = wall_sort_.start();
  const bool with_walls = prob_.physics.shepard_walls;
  dscratch_.resize(n);
  std::vector<double>& out = dscratch_;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Stencil st = grid_.stencil(f.x[i], f.y[i]);
    if (st.c < 0) { out[i] = f.rho[i]; continue; }
    double num = 0, den = 0;
    for (int row = 0; row < st.rows; ++row) {
      for (std::uint32_t j = start[st.b[row]], e = start[st.e[row]]; j < e; ++j) {
        const double dx = f.x[i] - f.x[j], dy = f.y[i] - f.y[j];
        const double r2 = dx * dx + dy * dy;
        if (r2 >= s2) continue;
        const double w = kernel_.W_inside(r2);
        num += w;                 // m W with m common to all fluid particles
        den += w / f.rho[j];
      }
      if (with_walls) {
        for (std::uint32_t j = wstart[st.b[row]], e = wstart[st.e[row]]; j < e; ++j) {
          const double dx = f.x[i] - wl.x[j], dy = f.y[i] - wl.y[j];
          const double r2 = dx * dx + dy * dy;
          if (r2 >= s2 || !dummy_faces(wl, j, dx, dy)) continue;
          const double w = kernel_.W_inside(r2);
          num += w;               // dummy particles carry the same mass
          den += w / wl.rho[j];
        }
      }
    }
    out[i] = num / den;
  }
  fluid_.rho.swap(dscratch_);
}

double Solver::adaptive_dt(int* limiter) const {
  const double h = kernel_.h();
  const double inf = std::numeric_limits<double>::infinity();
  const double dt_c = prob_.time.cfl * h / (max_sound_ + max_speed_);
  const double dt_f = max_accel_ > 0 ? prob_.time.force_cfl * std::sqrt(h / max_accel_) : inf;
  // Monaghan's term diffuses momentum like nu = alpha h c / 8 (2D); the
  // explicit diffusion limit dt <= 0.125 h^2 / nu then reads h / (alpha c).
  // With the paper's alpha = 0.03 it is ~40x looser than the CFL step, but a
  // scene with strong viscosity is held by it.
  const double nu = prob_.physics.alpha * h * max_sound_ / 8.0;
  const double dt_v = nu > 0 ? prob_.time.viscous_cfl * h * h / nu : inf;
  const double dts[3] = {dt_c, dt_f, dt_v};
  int k = 0;
  for (int j = 1; j < 3; ++j)
    if (dts[j] < dts[k]) k = j;
  if (limiter) *limiter = k;
  return dts[k];
}

double Solver::next_dt() const { return prob_.time.dt > 0 ? prob_.time.dt : adaptive_dt(); }

void Solver::step() {
  int limiter = -1;
  const double dt = prob_.time.dt > 0 ? prob_.time.dt : adaptive_dt(&limiter);
  if (limiter >= 0) ++step_stats_.limited_by[limiter];
  step_stats_.dt_min = step_ == 0 ? dt : std::min(step_stats_.dt_min, dt);
  step_stats_.dt_max = std::max(step_stats_.dt_max, dt);
  const double hdt = 0.5 * dt;
  FluidParticles& f = fluid_;
  const std::size_t n = f.size();
  {
    PhaseTimer timer(times_.integration);
    // half kick + drift
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      f.vx[i] += hdt * f.ax[i];
      f.vy[i] += hdt * f.ay[i];
      f.rho[i] += hdt * f.drho[i];
      f.x[i] += dt * f.vx[i];
      f.y[i] += dt * f.vy[i];
    }
  }
  t_ += dt;
  ++step_;
  dt_ = dt;
  place_walls(t_);
  sort_particles();
  wall_kinematics();
  {
    PhaseTimer timer(times_.integration);
    // Predicted velocity and density at the end of the step, for the
    // velocity- and density-dependent terms of the sums.
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      f.vxs[i] = f.vx[i] + hdt * f.ax[i];
      f.vys[i] = f.vy[i] + hdt * f.ay[i];
      f.rhos[i] = f.rho[i] + hdt * f.drho[i];
    }
    update_eos_from(f.rhos);
  }
  compute_wall_pressure();
  compute_interactions();
  {
    PhaseTimer timer(times_.integration);
    double vmax = 0;
#pragma omp parallel for schedule(static) reduction(max : vmax)
    for (std::size_t i = 0; i < n; ++i) {
      f.vx[i] += hdt * f.ax[i];
      f.vy[i] += hdt * f.ay[i];
      f.rho[i] += hdt * f.drho[i];
      vmax = std::max(vmax, f.vx[i] * f.vx[i] + f.vy[i] * f.vy[i]);
    }
    max_speed_ = std::sqrt(vmax);
  }
  if (prob_.physics.shepard_every > 0 && step_ % prob_.physics.shepard_every == 0) shepard_filter();
  max_courant_ = std::max(max_courant_, max_sound_ * dt / kernel_.h());
}

double Solver::surface_pressure(Vec2 X, Vec2 n) const {
  const Motion& m = *prob_.motion;
  const Vec2 xs = m.to_world(rigid_, X);
  const Vec2 nw = Motion::rotate(rigid_, n);
  const Vec2 a = m.acceleration(rigid_, xs);
  const double gax = -a.x, gay = -prob_.physics.g - a.y;
  const Stencil st = grid_.stencil(xs.x, xs.y);
  if (st.c < 0) return 0.0;
  const auto& start = fluid_sort_.start();
  const double s2 = kernel_.support2();
  const bool sided = n.x != 0.0 || n.y != 0.0;
  double num = 0, den = 0, vol = 0;
  for_each_within(start, fluid_.x, fluid_.y, st, xs.x, xs.y, s2, [&](std::uint32_t j, double dx, double dy, double r2) {
    if (sided && (-dx * nw.x - dy * nw.y) <= 0.0) return;  // only fluid on the probe's side
    const double w = kernel_.W_inside(r2);
    const double rho = fluid_.rho[j];
    num += w * (eos_.pressure(rho) + rho * (gax * dx + gay * dy));
    den += w;
    vol += w * fluid_.mass / rho;
  });
  if (den <= 0 || vol < prob_.probe_min_support) return 0.0;  // dry
  double p = num / den;
  if (prob_.physics.clamp_wall_pressure) p = std::max(p, prob_.physics.wall_pressure_min);
  return p;
}

std::vector<double> Solver::probe_pressures() const {
  std::vector<double> out;
  out.reserve(prob_.probes.size());
  for (const auto& p : prob_.probes) out.push_back(surface_pressure(p.X, p.n));
  return out;
}

std::vector<double> Solver::gauge_levels() const {
  std::vector<double> out;
  const Motion& m = *prob_.motion;
  const auto& start = fluid_sort_.start();
  const double s2 = kernel_.support2();
  auto support_at = [&](double X, double Y) {
    const Vec2 xs = m.to_world(rigid_, {X, Y});
    const Stencil st = grid_.stencil(xs.x, xs.y);
    if (st.c < 0) return 0.0;
    double vol = 0;
    for_each_within(start, fluid_.x, fluid_.y, st, xs.x, xs.y, s2, [&](std::uint32_t j, double, double, double r2) {
      vol += kernel_.W_inside(r2) * fluid_.mass / fluid_.rho[j];
    });
    return vol;
  };
  // The free surface is where the fluid kernel sum crosses one half, searched
  // from the top so that the first crossing met is the highest one.
  for (const auto& gdef : prob_.gauges) {
    const double step = 0.5 * prob_.dx;
    double level = gdef.y0;
    double prev_y = gdef.y1, prev_v = support_at(gdef.x, gdef.y1);
    if (prev_v >= 0.5) {
      level = gdef.y1;
    } else {
      for (double y = gdef.y1 - step; y >= gdef.y0 - 1e-12; y -= step) {
        const double v = support_at(gdef.x, y);
        if (v >= 0.5) {
          level = y + (prev_y - y) * (v - 0.5) / (v - prev_v);
          break;
        }
        prev_y = y;
        prev_v = v;
      }
    }
    out.push_back(level);
  }
  return out;
}

std::vector<std::string> Solver::load_columns() const {
  std::vector<std::string> cols;
  for (const auto& g : prob_.loads) {
    if (g.normal_only) {
      cols.push_back(g.name);
    } else {
      cols.push_back(g.name + "_fx");
      cols.push_back(g.name + "_fy");
    }
  }
  return cols;
}

std::vector<double> Solver::loads() const {
  std::vector<double> out;
  for (const auto& g : prob_.loads) {
    double fn = 0, fx = 0, fy = 0;
    for (const auto& sp : g.points) {
      const double p = surface_pressure(sp.X, sp.n);
      fn += p * sp.dl;
      fx -= p * sp.dl * sp.n.x;  // the fluid pushes the solid along -n
      fy -= p * sp.dl * sp.n.y;
    }
    if (g.normal_only) {
      out.push_back(fn);
    } else {
      out.push_back(fx);
      out.push_back(fy);
    }
  }
  return out;
}

double Solver::total_fluid_mass() const {
  // Particles carry equal, constant mass: the total is count x mass, counted
  // over particles still inside the grid.
  const auto& start = fluid_sort_.start();
  const std::size_t inside = start[static_cast<std::size_t>(grid_.ncells())];
  return static_cast<double>(inside) * fluid_.mass;
}

std::array<double, 2> Solver::density_range() const {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double r : fluid_.rho) { lo = std::min(lo, r); hi = std::max(hi, r); }
  return {lo / prob_.physics.rho0, hi / prob_.physics.rho0};
}

namespace {

// A tank-frame point deeper than tol inside a solid box along both axes: the
// health check's leak, and what the solid guard moves.
bool deep_inside(const SolidBox& b, Vec2 X, double tol) {
  return X.x > b.lo.x + tol && X.x < b.hi.x - tol && X.y > b.lo.y + tol && X.y < b.hi.y - tol;
}

}  // namespace

// Where a run would stop because a fluid particle is inside a solid, the
// guard puts it back instead. Under impacts near the free surface, fluid with
// negative pressure is drawn into the ends and tops of baffle plates only
// four layers thick (each face of such a plate has two layers of its own);
// eight of the paper's thirteen baffle cases stopped so at its dx = 0.006 m
// (docs/geometry.md). The guard uses the health check's own test, at its
// cadence, so it moves nothing in a run that check would not have stopped.
std::size_t Solver::guard_solids() {
  if (!prob_.guard_solids || prob_.solids.empty()) return 0;
  PhaseTimer timer(times_.health);
  const RigidFrame fr = prob_.motion->frame(rigid_);
  const double tol = prob_.leak_tolerance * prob_.dx;
  // A hair short of tol, so that the health check, after the round trip
  // through the tank frame, never finds the particle still inside.
  const double back = (1.0 - 1e-7) * tol;
  const auto& solids = prob_.solids;
  // A face is covered where another solid lies just outside it (a joined
  // plate, the tank wall a plate stands on).
  const double eps = 0.25 * prob_.dx;
  auto covered = [&](std::size_t self, Vec2 O) {
    for (std::size_t k = 0; k < solids.size(); ++k) {
      const SolidBox& b = solids[k];
      if (k != self && O.x > b.lo.x && O.x < b.hi.x && O.y > b.lo.y && O.y < b.hi.y) return true;
    }
    return false;
  };
  FluidParticles& f = fluid_;
  const std::size_t n = f.size();
  std::size_t moved = 0;
  double deepest = 0;
#pragma omp parallel for schedule(static) reduction(+ : moved) reduction(max : deepest)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 X = fr.to_tank({f.x[i], f.y[i]});
    for (std::size_t k = 0; k < solids.size(); ++k) {
      const SolidBox& b = solids[k];
      if (!deep_inside(b, X, tol)) continue;
      // The four ways out, each onto the tol plane under one face (outward
      // normal N): the shortest through a face no other solid covers.
      const Vec2 target[4] = {{b.lo.x + back, X.y}, {b.hi.x - back, X.y}, {X.x, b.lo.y + back}, {X.x, b.hi.y - back}};
      const Vec2 outside[4] = {{b.lo.x - eps, X.y}, {b.hi.x + eps, X.y}, {X.x, b.lo.y - eps}, {X.x, b.hi.y + eps}};
      const Vec2 N[4] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
      const double depth[4] = {X.x - b.lo.x, b.hi.x - X.x, X.y - b.lo.y, b.hi.y - X.y};
      int best = -1, any = 0;
      for (int q = 1; q < 4; ++q)
        if (depth[q] < depth[any]) any = q;
      for (int q = 0; q < 4; ++q)
        if (!covered(k, outside[q]) && (best < 0 || depth[q] < depth[best])) best = q;
      if (best < 0) best = any;
      deepest = std::max(deepest, depth[best]);
      const Vec2 x = fr.to_world(target[best]);
      const Vec2 nw = fr.rotate(N[best]);
      const Vec2 vw = fr.velocity(x);
      f.x[i] = x.x;
      f.y[i] = x.y;
      const double vn = (f.vx[i] - vw.x) * nw.x + (f.vy[i] - vw.y) * nw.y;
      if (vn < 0) {
        f.vx[i] -= vn * nw.x;
        f.vy[i] -= vn * nw.y;
      }
      ++moved;
      break;
    }
  }
  guarded_ += moved;
  max_guarded_depth_ = std::max(max_guarded_depth_, deepest);
  return moved;
}

std::optional<HealthIssue> Solver::check_health() const {
  PhaseTimer timer(const_cast<PhaseTimes&>(times_).health);
  // The same transform as the solid guard's, so the two agree on every particle.
  const RigidFrame fr = prob_.motion->frame(rigid_);
  const double tol = prob_.leak_tolerance * prob_.dx;
  const double band = prob_.density_band;
  const double rho0 = prob_.physics.rho0;
  const std::size_t n = fluid_.size();
  auto issue = [&](std::string what, std::size_t i) {
    HealthIssue hi;
    hi.what = std::move(what);
    hi.particle = fluid_.id[i];
    hi.t = t_;
    hi.step = step_;
    hi.X = fr.to_tank({fluid_.x[i], fluid_.y[i]});
    return hi;
  };
  // Scan in storage order; the first offender by id is reported so the message
  // does not depend on threads.
  std::optional<HealthIssue> found;
  std::uint32_t best = std::numeric_limits<std::uint32_t>::max();
  for (std::size_t i = 0; i < n; ++i) {
    std::string what;
    if (!finite(fluid_.x[i]) || !finite(fluid_.y[i])) what = "non-finite position";
    else if (!finite(fluid_.vx[i]) || !finite(fluid_.vy[i])) what = "non-finite velocity";
    else if (!finite(fluid_.rho[i])) what = "non-finite density";
    else {
      const Vec2 X = fr.to_tank({fluid_.x[i], fluid_.y[i]});
      const double pen = std::max({prob_.domain_lo.x - X.x, X.x - prob_.domain_hi.x, prob_.domain_lo.y - X.y,
                                   X.y - prob_.domain_hi.y, 0.0});
      max_penetration_ = std::max(max_penetration_, pen);
      if (X.x < prob_.domain_lo.x - tol || X.x > prob_.domain_hi.x + tol || X.y < prob_.domain_lo.y - tol ||
          X.y > prob_.domain_hi.y + tol) {
        what = "fluid particle outside the tank";
      } else {
        for (const auto& s : prob_.solids) {
          if (deep_inside(s, X, tol)) {
            what = fmt::format("fluid particle inside solid '{}'",
                               s.body < prob_.body_names.size() ? prob_.body_names[s.body] : "?");
            break;
          }
        }
        if (what.empty()) {
          const double r = fluid_.rho[i] / rho0;
          if (r < 1.0 - band || r > 1.0 + band)
            what = fmt::format("density {:.4g} rho0 outside the weakly compressible band 1 +- {:g}", r, band);
        }
      }
    }
    if (!what.empty() && fluid_.id[i] < best) {
      best = fluid_.id[i];
      found = issue(what, i);
    }
  }
  if (found) return found;
  // Particles carry constant equal masses, so the fluid mass is conserved
  // exactly as long as every particle is still binned in the grid; one that
  // left it would silently stop interacting.
  const auto inside = fluid_sort_.start()[static_cast<std::size_t>(grid_.ncells())];
  if (inside != n) {
    HealthIssue hi;
    hi.what = fmt::format("fluid mass not conserved: {} of {} particles left the neighbour grid", n - inside, n);
    hi.t = t_;
    hi.step = step_;
    return hi;
  }
  const double courant = max_sound_ * dt_ / kernel_.h();
  if (dt_ > 0 && courant > 2.0 * prob_.time.cfl) {
    HealthIssue hi;
    hi.what = fmt::format("Courant number c dt / h = {:.3g} exceeds twice the CFL number {:g}", courant,
                          prob_.time.cfl);
    hi.t = t_;
    hi.step = step_;
    return hi;
  }
  return std::nullopt;
}

}  // namespace sph
