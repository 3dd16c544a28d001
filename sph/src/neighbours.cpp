#include "sph/neighbours.hpp"

#include <cmath>

namespace sph {

CellGrid::CellGrid(double x0, double y0, double x1, double y1, double cell, int ring)
    : cell_(cell), inv_cell_(1.0 / cell), ring_(ring) {
  // `ring` empty cells on each side so that every real cell's neighbour block is valid.
  x0_ = x0 - ring * cell;
  y0_ = y0 - ring * cell;
  nx_ = static_cast<int>(std::ceil((x1 - x0) / cell)) + 2 * ring;
  ny_ = static_cast<int>(std::ceil((y1 - y0) / cell)) + 2 * ring;
}

int CellGrid::cell_of(double x, double y) const {
  const double fx = (x - x0_) * inv_cell_, fy = (y - y0_) * inv_cell_;
  // NaN fails both comparisons and is reported as outside.
  if (!(fx >= ring_ && fx < nx_ - ring_ && fy >= ring_ && fy < ny_ - ring_)) return -1;
  return static_cast<int>(fy) * nx_ + static_cast<int>(fx);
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

}  // namespace sph
