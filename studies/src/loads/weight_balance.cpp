// The pressure loads against the fluid's weight (studies/weight_balance.hpp).
#include "studies/weight_balance.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sph/motion.hpp"
#include "studies/run.hpp"

namespace studies {

namespace {

// The tank-frame force on the solids of every load group at sample k: a
// normal-only group's reading is the normal force along its (single) inward
// normal n, the fluid pushing the solid along -n; the others give fx, fy.
struct Column {
  const std::vector<double>* a = nullptr;
  const std::vector<double>* b = nullptr;  // fy of a two-column group
  sph::Vec2 n;                              // a normal-only group's normal
};

}  // namespace

std::optional<WeightBalance> weight_balance(const sph::Problem& problem, const History& loads, double fluid_mass,
                                            double window_min) {
  if (loads.t.size() < 2 || fluid_mass <= 0.0) return std::nullopt;
  std::vector<Column> cols;
  for (const auto& g : problem.loads) {
    Column c;
    if (g.normal_only) {
      if (g.points.empty()) continue;
      c.n = g.points.front().n;
      // A group whose normal turns (none of today's) has no one direction.
      for (const auto& p : g.points)
        if (std::abs(p.n.x - c.n.x) > 1e-12 || std::abs(p.n.y - c.n.y) > 1e-12) return std::nullopt;
      c.a = loads.column(g.name);
    } else {
      c.a = loads.column(g.name + "_fx");
      c.b = loads.column(g.name + "_fy");
      if (!c.b) return std::nullopt;
    }
    if (!c.a) return std::nullopt;
    cols.push_back(c);
  }
  const double t0 = loads.t.front(), span = loads.t.back() - t0;
  const double window = std::max(window_min, span / 10.0);
  const auto windows = static_cast<long>(std::floor(span / window));
  if (windows < 3) return std::nullopt;
  // Samples of the first window and of the last full one, each weighted by
  // its share of time, so a record sampled unevenly reads the same.
  auto mean_over = [&](double from, double to) {
    double sum = 0.0, w = 0.0;
    for (std::size_t k = 0; k + 1 < loads.t.size(); ++k) {
      if (loads.t[k] < from || loads.t[k] >= to) continue;
      const double dt = loads.t[k + 1] - loads.t[k];
      double fx = 0.0, fy = 0.0;
      for (const auto& c : cols) {
        if (c.b) {
          fx += (*c.a)[k];
          fy += (*c.b)[k];
        } else {
          fx -= (*c.a)[k] * c.n.x;
          fy -= (*c.a)[k] * c.n.y;
        }
      }
      // World vertical of the tank-frame force; the solids carry the weight downwards.
      sum += -sph::Motion::rotate(problem.motion->state(loads.t[k]), {fx, fy}).y * dt;
      w += dt;
    }
    return w > 0.0 ? sum / w : 0.0;
  };
  const double weight = fluid_mass * problem.physics.g;
  WeightBalance b;
  b.window = window;
  b.first = mean_over(t0, t0 + window) / weight;
  b.last = mean_over(t0 + (windows - 1) * window, t0 + windows * window) / weight;
  if (!(b.first > 0.0)) return std::nullopt;
  return b;
}

}  // namespace studies
