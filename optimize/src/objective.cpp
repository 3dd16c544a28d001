#include "optimize/objective.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <fmt/format.h>

namespace optimize {

Score score(const ObjectiveSpec& spec, const Parts& design, const Parts& bare) {
  Score s;
  double wsum_e = 0.0, total = 0.0, worst = -INFINITY, largest = -INFINITY;
  for (const Excitation& e : spec.excitations) {
    double wsum = 0.0, sum = 0.0;
    for (const Term& t : spec.terms) {
      const std::string key = e.name + "/" + t.quantity;
      const std::string nkey = e.name + "/" + (t.normaliser.empty() ? t.quantity : t.normaliser);
      const auto d = design.find(key);
      if (d == design.end()) throw std::runtime_error(fmt::format("objective: the evaluation has no quantity '{}'", key));
      const auto b = bare.find(nkey);
      if (b == bare.end()) throw std::runtime_error(fmt::format("objective: the bare tank has no quantity '{}'", nkey));
      if (!(b->second > 0))
        throw std::runtime_error(fmt::format(
            "objective: the bare tank's '{}' is {}: it cannot normalise term '{}' (no impact on that quantity "
            "without baffles; drop the term or change the excitation)",
            nkey, b->second, t.quantity));
      const double r = d->second / b->second;
      s.ratios[key] = r;
      sum += t.weight * r;
      // A term scaled by another quantity (a baffle load, zero without
      // baffles) is a cost on top; only terms the bare tank has are in the
      // weight sum, so the bare tank scores exactly 1 whatever the weights.
      if (t.normaliser.empty() || t.normaliser == t.quantity) {
        wsum += t.weight;
        if (t.weight > 0) largest = std::max(largest, r);
      }
    }
    const double se = wsum > 0 ? sum / wsum : 0.0;
    s.per_excitation[e.name] = se;
    total += e.weight * se;
    wsum_e += e.weight;
    worst = std::max(worst, se);
  }
  // design: the design value, the largest single load ratio over every
  // excitation (docs/envelope.md).
  s.value = spec.combine == "worst" ? worst : spec.combine == "design" ? largest : (wsum_e > 0 ? total / wsum_e : 0.0);
  return s;
}

std::vector<std::string> design_parts(const ObjectiveSpec& spec) {
  std::vector<std::string> out;
  for (const auto& e : spec.excitations)
    for (const auto& t : spec.terms) out.push_back(e.name + "/" + t.quantity);
  return out;
}

std::vector<std::string> bare_parts(const ObjectiveSpec& spec) {
  std::vector<std::string> out;
  for (const auto& e : spec.excitations)
    for (const auto& t : spec.terms) out.push_back(e.name + "/" + (t.normaliser.empty() ? t.quantity : t.normaliser));
  return out;
}

}  // namespace optimize
