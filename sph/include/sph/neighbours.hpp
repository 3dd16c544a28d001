#pragma once
#include <array>
#include <cstdint>
#include <utility>
#include <vector>
#include "sph/particles.hpp"
#include "sph/problem.hpp"

namespace sph {

// Cells per kernel support: with cells of half the support, the 5x5 block of
// cells visited covers 2.0x the support disc instead of 2.9x for 3x3 cells of
// the full support, so fewer candidate pairs fail the distance test.
constexpr int kCellsPerSupport = 2;

// The cells a support disc can reach around a point, row by row: row r
// (r = 0 .. 2 ring, bottom to top) covers the cell indices [b[r], e[r]).
// Cells of the (2 ring + 1)^2 block that the disc cannot touch are left out,
// which removes 14% of the candidates for ring 2 and changes nothing else:
// the particles of a row's cells stay in storage order.
struct Stencil {
  static constexpr int kMaxRows = 5;
  int c = -1;  // the point's own cell, -1 outside the grid
  int rows = 0;
  std::array<int, kMaxRows> b{}, e{};
};

// Uniform cell grid over a fixed inertial-frame box, cell side >= kernel
// support / ring, so a particle's neighbours lie within `ring` cells of its
// own. A ring of empty cells around the box removes edge tests from the hot
// loops: the cells of one grid row are contiguous, so a neighbour visit is one
// index range per row and particle set.
class CellGrid {
 public:
  CellGrid() = default;
  CellGrid(double x0, double y0, double x1, double y1, double cell, int ring = 1);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int ncells() const { return nx_ * ny_; }
  double cell() const { return cell_; }
  // Cell of a point; -1 when it lies outside the box (an escaped particle).
  int cell_of(double x, double y) const {
    const double fx = (x - x0_) * inv_cell_, fy = (y - y0_) * inv_cell_;
    // NaN fails both comparisons and is reported as outside.
    if (!(fx >= ring_ && fx < nx_ - ring_ && fy >= ring_ && fy < ny_ - ring_)) return -1;
    return static_cast<int>(fy) * nx_ + static_cast<int>(fx);
  }
  // The stencil of a point (c = -1 when it lies outside the box); the support
  // radius is `ring` cells. Requires 2 ring + 1 <= Stencil::kMaxRows.
  Stencil stencil(double x, double y) const;
  // The same, written into st: the interaction sweep's form (a returned
  // Stencil was built in registers and copied to the stack, and the copy's
  // 16-byte loads of four 4-byte stores missed store forwarding: perf).
  void stencil_into(double x, double y, Stencil& st) const;
  // The whole (2 ring + 1)^2 block around a point's cell: no square roots, for
  // a first look at whether anything lies near at all.
  Stencil block(double x, double y) const {
    Stencil st;
    st.c = cell_of(x, y);
    if (st.c < 0) return st;
    st.rows = 2 * ring_ + 1;
    for (int r = 0; r < st.rows; ++r) {
      st.b[r] = st.c + (r - ring_) * nx_ - ring_;
      st.e[r] = st.c + (r - ring_) * nx_ + ring_ + 1;
    }
    return st;
  }
  int cx_of(int c) const { return c % nx_; }
  int cy_of(int c) const { return c / nx_; }

 private:
  static constexpr int kBins = 16;  // sub-squares per cell side for the stencil table
  void build_stencils();
  std::vector<std::int8_t> span_;  // [bin y][bin x][row][lo, hi]
  double x0_ = 0, y0_ = 0, cell_ = 1, inv_cell_ = 1;
  int nx_ = 0, ny_ = 0;  // including the empty ring
  int ring_ = 1;
};

// Inline: it is called once per particle in every sweep (perf: 4.7% of a
// step as an out-of-line call).
inline Stencil CellGrid::stencil(double x, double y) const {
  Stencil st;
  stencil_into(x, y, st);
  return st;
}

inline void CellGrid::stencil_into(double x, double y, Stencil& st) const {
  if (span_.empty()) {
    st = block(x, y);
    return;
  }
  st.c = -1;
  st.rows = 0;
  const double fx = (x - x0_) * inv_cell_, fy = (y - y0_) * inv_cell_;
  if (!(fx >= ring_ && fx < nx_ - ring_ && fy >= ring_ && fy < ny_ - ring_)) return;
  const int cx = static_cast<int>(fx), cy = static_cast<int>(fy);
  st.c = cy * nx_ + cx;
  st.rows = 2 * ring_ + 1;
  const int i = std::min(kBins - 1, static_cast<int>((fx - cx) * kBins));
  const int j = std::min(kBins - 1, static_cast<int>((fy - cy) * kBins));
  const std::int8_t* sp = &span_[static_cast<std::size_t>((j * kBins + i) * st.rows * 2)];
  for (int r = 0; r < st.rows; ++r) {
    const int c0 = st.c + (r - ring_) * nx_;
    st.b[r] = c0 + sp[2 * r];
    st.e[r] = c0 + sp[2 * r + 1] + 1;
  }
}

// Sorting of one particle set into the grid. After sort(), particles of cell k
// occupy [start[k], start[k+1]) and are in increasing id inside a cell; the
// permutation is returned so that every array of the set can follow.
class CellSort {
 public:
  // cells[i] = cell of particle i (all valid). Fills perm (new position ->
  // old index) and start.
  void sort(const std::vector<int>& cells, const std::vector<std::uint32_t>& ids, int ncells);
  const std::vector<std::uint32_t>& perm() const { return perm_; }
  const std::vector<std::uint32_t>& start() const { return start_; }

 private:
  std::vector<std::uint32_t> perm_, start_, count_;
};

// Apply a permutation (new -> old) to an array using a scratch buffer.
template <class T>
void permute(std::vector<T>& a, const std::vector<std::uint32_t>& perm, std::vector<T>& scratch) {
  scratch.resize(a.size());
  for (std::size_t i = 0; i < perm.size(); ++i) scratch[i] = a[perm[i]];
  a.swap(scratch);
}

// The grid over every position the tank can take: the disc swept by its
// bounding box about the roll centre, shifted by the largest translations,
// padded by one support; cells of support / kCellsPerSupport.
CellGrid covering_grid(const Problem& prob, double support);

// Both particle sets in cell order: after sort(), fluid (and wall) particles
// of cell k are [start[k], start[k+1]) and every per-particle array of the
// set has followed the permutation. Fluid outside the grid (escaped or
// non-finite) goes to one extra bucket past the last cell, where it meets
// nothing and the health check finds it.
class ParticleSort {
 public:
  // The walls only when `walls_moved`: a static tank keeps its first order.
  void sort(const CellGrid& grid, FluidParticles& fluid, WallParticles& wall, bool walls_moved);
  // The fluid's free-surface marks (FluidParticles::bulk) follow the
  // particles only where something detects the surface.
  void carry_surface_marks(bool on) { surface_moves_ = on; }
  const std::vector<std::uint32_t>& fluid_start() const { return fluid_.start(); }
  const std::vector<std::uint32_t>& wall_start() const { return wall_.start(); }
  // Fluid particles binned inside the grid.
  std::size_t fluid_inside(const CellGrid& grid) const {
    return fluid_.start()[static_cast<std::size_t>(grid.ncells())];
  }

 private:
  void bin(const CellGrid& grid, const std::vector<double>& x, const std::vector<double>& y, std::vector<int>& cells);
  CellSort fluid_, wall_;
  std::vector<int> cells_, wall_cells_;
  std::vector<std::vector<double>> permute_scratch_;  // one per thread
  std::vector<std::pair<std::vector<double>*, const std::vector<std::uint32_t>*>> permute_jobs_;
  std::vector<std::uint32_t> uscratch_, wall_uscratch_;
  std::vector<std::uint16_t> bscratch_;
  bool surface_moves_ = false;
};

// Per-thread buffers of one particle's neighbours (index, offset, squared
// distance), and the per-pair terms of the interaction sums, evaluated
// lane-parallel and then added in neighbour order (compute_interactions).
struct NeighbourScratch {
  std::vector<std::uint32_t> idx;
  std::vector<double> dx, dy, r2;
  std::vector<double> t_rho, t_diff, t_ax, t_ay;
  void resize(std::size_t n);
  // Room for every candidate of a stencil, and the 8 slots past the count
  // that the vector paths' whole-register stores write.
  void reserve_for(const Stencil& st, const std::vector<std::uint32_t>& start) {
    std::size_t cand = 0;
    for (int r = 0; r < st.rows; ++r) cand += start[st.e[r]] - start[st.b[r]];
    if (idx.size() < cand + 8) resize(2 * cand + 8);
  }
};

// The dummy particles' face test (walls.hpp, dummy_face_test): keep a dummy j
// only when dx nx_j + dy ny_j > -reach_j. In a gather, null arrays keep all;
// gather's vector path evaluates keeps() eight lanes at a time.
struct FaceTest {
  const double* nx = nullptr;
  const double* ny = nullptr;
  const double* reach = nullptr;
  bool keeps(std::uint32_t j, double dx, double dy) const { return dx * nx[j] + dy * ny[j] > -reach[j]; }
};

// Collect the particles of a stencil's cells that lie within the support of
// (xi, yi) and pass `faces`, in storage order, with their offsets (dx, dy =
// (xi, yi) - x_j) and squared distances; returns their count. Branch-free:
// every candidate is tested and only the count depends on the outcome. Where
// the CPU has AVX-512 the candidates go eight at a time through a compress
// store (neighbours.cpp); the arithmetic is the same (sub, mul, add; no FMA),
// so both paths give the same neighbours, bit for bit, in the same order.
std::size_t gather(NeighbourScratch& s, const std::vector<std::uint32_t>& start, const std::vector<double>& x,
                   const std::vector<double>& y, const Stencil& st, double xi, double yi, double s2,
                   FaceTest faces = {});

// Which path gather() takes: the vector one only where the CPU has AVX-512
// (F and VL) and it is not switched off (set_vector_gather(false), for the
// test that compares the two).
bool vector_gather_available();
void set_vector_gather(bool on);
bool vector_gather_on();

// Call fn(j, dx, dy, r2) for every particle j of a set in row r of a stencil
// within the support of (px, py), in storage order; dx, dy = p - x_j. For
// sums that take two sets row by row (the Shepard filter).
template <class Fn>
inline void for_each_within_row(const std::vector<std::uint32_t>& start, const std::vector<double>& x,
                                const std::vector<double>& y, const Stencil& st, int r, double px, double py,
                                double s2, Fn&& fn) {
  for (std::uint32_t j = start[st.b[r]], e = start[st.e[r]]; j < e; ++j) {
    const double dx = px - x[j], dy = py - y[j];
    const double r2 = dx * dx + dy * dy;
    if (r2 < s2) fn(j, dx, dy, r2);
  }
}

// The same over the whole stencil: the loops that are not hot enough for
// gather()'s compaction use this.
template <class Fn>
inline void for_each_within(const std::vector<std::uint32_t>& start, const std::vector<double>& x,
                            const std::vector<double>& y, const Stencil& st, double px, double py, double s2,
                            Fn&& fn) {
  for (int r = 0; r < st.rows; ++r) for_each_within_row(start, x, y, st, r, px, py, s2, fn);
}

}  // namespace sph
