// A trade-off study's own section (docs/tradeoff.md): its material budgets
// and which designs are re-run at the fine dx. Its driver is tradeoff.cpp.
#include <fmt/format.h>
#include "study_reader.hpp"

namespace optimize::detail {

// The trade-off's material budgets: numbers (m^2/m) or compared cases'
// names, as a list or as {from, to, points} (evenly spaced). The study's
// feasibility check then runs under the largest budget.
void read_tradeoff(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  if (!root["tradeoff"]) return;
  const YAML::Node t = root["tradeoff"];
  if (!t.IsMap()) rd.fail(fmt::format("tradeoff = {}: expected a map (material, conditions, fine)", Reader::show(t)));
  rd.keys(t, "tradeoff", {"material", "excitations", "conditions", "fine"});
  if (root["constraints"] && root["constraints"]["material_area"])
    rd.fail("constraints.material_area: a trade-off sweeps the material budget (tradeoff.material); remove it");
  TradeoffSpec spec;
  auto budget = [&](const YAML::Node& v, const std::string& key) -> Budget {
    if (v.IsScalar() && !v.Scalar().empty() && std::isalpha(static_cast<unsigned char>(v.Scalar()[0]))) {
      for (const auto& cc : st.compare)
        if (cc.name == v.Scalar()) return {cc.name, material_of(cc.layout).area};
      rd.fail(fmt::format("{} = '{}': neither a number (m^2/m) nor a case of compare.cases", key, v.Scalar()));
    }
    const double x = rd.number(v, key);
    rd.positive(x, key);
    return {fmt::format("{:.4g}", x), x};
  };
  const YAML::Node m = t["material"];
  if (!m) rd.fail("tradeoff.material: missing (a list of budgets in m^2/m or case names, or {from, to, points})");
  if (m.IsSequence()) {
    if (m.size() == 0) rd.fail("tradeoff.material = []: give at least one budget");
    for (std::size_t i = 0; i < m.size(); ++i) spec.budgets.push_back(budget(m[i], fmt::format("tradeoff.material[{}]", i)));
  } else if (m.IsMap()) {
    rd.keys(m, "tradeoff.material", {"from", "to", "points"});
    if (!m["from"] || !m["to"] || !m["points"]) rd.fail("tradeoff.material: a range needs from, to and points");
    const Budget a = budget(m["from"], "tradeoff.material.from"), b = budget(m["to"], "tradeoff.material.to");
    const int n = rd.integer(m["points"], "tradeoff.material.points");
    if (n < 2 || n > 50) rd.fail(fmt::format("tradeoff.material.points = {}: must be in [2, 50]", n));
    if (!(b.area > a.area))
      rd.fail(fmt::format("tradeoff.material: to ({} = {:.5g}) must be above from ({} = {:.5g})", b.label, b.area, a.label, a.area));
    for (int i = 0; i < n; ++i) {
      if (i == 0) spec.budgets.push_back(a);
      else if (i == n - 1) spec.budgets.push_back(b);
      else {
        const double x = a.area + (b.area - a.area) * i / (n - 1);
        spec.budgets.push_back({fmt::format("{:.4g}", x), x});
      }
    }
  } else {
    rd.fail(fmt::format("tradeoff.material = {}: expected a list or {{from, to, points}}", Reader::show(m)));
  }
  std::sort(spec.budgets.begin(), spec.budgets.end(), [](const Budget& x, const Budget& y) { return x.area < y.area; });
  for (std::size_t i = 1; i < spec.budgets.size(); ++i)
    if (spec.budgets[i].area <= spec.budgets[i - 1].area * (1 + 1e-9))
      rd.fail(fmt::format("tradeoff.material: budgets {} and {} are the same ({:.5g} m^2/m)", spec.budgets[i - 1].label,
                          spec.budgets[i].label, spec.budgets[i].area));
  if (t["fine"]) spec.fine = rd.word(t["fine"], "tradeoff.fine", {"budgets", "front", "none"});
  if (st.plan.fine_dx == 0.0) spec.fine = "none";
  st.constraints.material_area = spec.budgets.back().area;
  st.tradeoff = spec;
}

}  // namespace optimize::detail
