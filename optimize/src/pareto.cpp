#include "optimize/pareto.hpp"

#include <algorithm>
#include <numeric>

namespace optimize {

bool dominates(const TradeoffPoint& a, const TradeoffPoint& b) {
  return a.material <= b.material && a.score <= b.score && (a.material < b.material || a.score < b.score);
}

std::vector<std::size_t> non_dominated(const std::vector<TradeoffPoint>& points) {
  // Sorted by material, then score, then index: a point is on the front when
  // its score is below every score of less or equal material before it.
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    if (points[i].material != points[j].material) return points[i].material < points[j].material;
    return points[i].score < points[j].score;
  });
  std::vector<std::size_t> front;
  for (std::size_t i : order)
    if (front.empty() || points[i].score < points[front.back()].score) front.push_back(i);
  return front;
}

}  // namespace optimize
