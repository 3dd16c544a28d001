#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace sph {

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

}  // namespace sph
