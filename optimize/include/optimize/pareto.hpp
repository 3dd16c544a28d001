#pragma once
#include <cstddef>
#include <vector>

// The trade-off's front: designs that no other design beats on both material
// and score. Both are minimised.
namespace optimize {

struct TradeoffPoint {
  double material = 0.0;  // m^2/m
  double score = 0.0;     // the objective (the bare tank scores 1)
};

// Indices of the non-dominated points, by ascending material. A point is
// dominated when another has no more material and no higher score, and is
// strictly better in one of the two. Of exact duplicates the first is kept.
std::vector<std::size_t> non_dominated(const std::vector<TradeoffPoint>& points);

// Whether point a dominates point b.
bool dominates(const TradeoffPoint& a, const TradeoffPoint& b);

}  // namespace optimize
