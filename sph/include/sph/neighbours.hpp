#pragma once
#include <cstdint>
#include <vector>

namespace sph {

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
  int cell_of(double x, double y) const;
  int cx_of(int c) const { return c % nx_; }
  int cy_of(int c) const { return c / nx_; }

 private:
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
