#include "sph/neighbours.hpp"

#include <algorithm>
#include <cmath>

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

Stencil CellGrid::stencil(double x, double y) const {
  if (span_.empty()) return block(x, y);
  Stencil st;
  const double fx = (x - x0_) * inv_cell_, fy = (y - y0_) * inv_cell_;
  if (!(fx >= ring_ && fx < nx_ - ring_ && fy >= ring_ && fy < ny_ - ring_)) return st;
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
  return st;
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
