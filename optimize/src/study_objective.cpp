// The study's excitations and its objective.
#include <cmath>
#include <fmt/format.h>
#include "studies/conditions.hpp"
#include "studies/envelope.hpp"
#include "study_reader.hpp"

namespace optimize::detail {

void read_excitations(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  ScenePlan& plan = st.plan;
  // The conditions (or, as before them, the excitations) at the top level or,
  // in a trade-off, under tradeoff: (the same keys). One list only.
  std::vector<std::string> given;
  for (const char* k : {"conditions", "excitations"}) {
    if (root[k]) given.push_back(k);
    if (root["tradeoff"] && root["tradeoff"].IsMap() && root["tradeoff"][k]) given.push_back(std::string("tradeoff.") + k);
  }
  if (given.size() > 1)
    rd.fail(fmt::format("{}: the conditions are given twice (also as '{}'); keep one", given[1], given[0]));
  if (given.empty()) {
    plan.excitation_names = {"base"};
    plan.excitation_motion = {YAML::Node(YAML::NodeType::Map)};
    plan.excitation_fluid = {YAML::Node(YAML::NodeType::Map)};
    plan.excitation_depth = {plan.base["fluid"] && plan.base["fluid"]["depth"] ? plan.base["fluid"]["depth"].as<double>() : 0.0};
    st.objective.excitations = {{"base", 1.0}};
    return;
  }
  const std::string& key = given[0];
  const YAML::Node list = key.rfind("tradeoff.", 0) == 0 ? root["tradeoff"][key.substr(9)] : root[key];
  for (const studies::Condition& c : studies::read_conditions(rd.yaml(), list, key)) {
    // Resolved against the base scene: omega_ratio against omega_1 at the
    // condition's own depth. An excitation without filling or ratio keeps
    // its motion map as written, so its scenes are those of before.
    const studies::ResolvedCondition r = studies::resolve_condition(rd.yaml(), c, plan.base);
    plan.excitation_names.push_back(c.name);
    plan.excitation_motion.push_back(r.keys["motion"] ? r.keys["motion"] : YAML::Node(YAML::NodeType::Map));
    plan.excitation_fluid.push_back(r.keys["fluid"] ? r.keys["fluid"] : YAML::Node(YAML::NodeType::Map));
    plan.excitation_depth.push_back(r.depth);
    st.objective.excitations.push_back({c.name, c.weight});
  }
}

void screen_conditions(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  if (!root["screen"]) return;
  const YAML::Node sc = root["screen"];
  rd.keys(sc, "screen", {"below", "damping"});
  if (!sc["below"]) rd.fail("screen: missing 'below' (a fraction of the largest linear wall force)");
  const double below = rd.number(sc["below"], "screen.below");
  if (!(below >= 0 && below < 1)) rd.fail(fmt::format("screen.below = {}: must be in [0, 1)", geometry::shown(below)));
  const double damping = sc["damping"] ? rd.number(sc["damping"], "screen.damping") : 0.05;
  if (!(damping > 0 && damping < 1)) rd.fail(fmt::format("screen.damping = {}: must be in (0, 1)", geometry::shown(damping)));
  ScenePlan& plan = st.plan;
  std::vector<double> force(plan.excitation_names.size(), NAN);
  double largest = 0;
  for (std::size_t e = 0; e < force.size(); ++e) {
    try {
      force[e] = studies::linear_look(plan.scene({}, Fidelity::search, e), damping).wall_force;
    } catch (const geometry::SceneError& err) {
      rd.fail(fmt::format("screen: condition {}: {}", plan.excitation_names[e], err.what()));
    }
    if (std::isfinite(force[e])) largest = std::max(largest, force[e]);
  }
  std::vector<std::string> dropped;
  std::vector<std::size_t> keep;
  for (std::size_t e = 0; e < force.size(); ++e) {
    const double fraction = std::isfinite(force[e]) && largest > 0 ? force[e] / largest : 1.0;
    if (fraction < below) dropped.push_back(fmt::format("{} ({:.2g})", plan.excitation_names[e], fraction));
    else keep.push_back(e);
  }
  // Every per-excitation list keeps the same entries.
  auto pick = [&](auto& v) {
    std::remove_reference_t<decltype(v)> out;
    for (std::size_t e : keep) out.push_back(v[e]);
    v = std::move(out);
  };
  pick(plan.excitation_names);
  pick(plan.excitation_motion);
  pick(plan.excitation_fluid);
  pick(plan.excitation_depth);
  pick(st.objective.excitations);
  st.screen_note = fmt::format("screen: {} of {} condition(s) run; below {} of the largest linear wall force: {}",
                               keep.size(), force.size(), geometry::shown(below),
                               dropped.empty() ? std::string("none") : fmt::format("{}", fmt::join(dropped, ", ")));
}

void check_fillings(const Reader& rd, const OptimizationStudy& st) {
  const ScenePlan& plan = st.plan;
  const auto [lo, hi] = std::minmax_element(plan.excitation_depth.begin(), plan.excitation_depth.end());
  if (lo == plan.excitation_depth.end() || *hi - *lo <= 1e-12) return;
  const std::string range = fmt::format("{} to {} m", geometry::shown(*lo), geometry::shown(*hi));
  for (std::size_t i = 0; i < st.spaces.size(); ++i) {
    const DesignSpace& s = st.spaces[i];
    const bool relative = std::any_of(s.defs.begin(), s.defs.end(), [](const ParamDef& d) { return d.depth_fraction; });
    if (relative && s.heights == VerticalUnit::depth)
      rd.fail(fmt::format("{}.heights = depth: the conditions vary the filling ({}), so a height in fractions of D is "
                          "a different plate at each; give heights: metres (or tank)",
                          st.spaces.size() > 1 ? fmt::format("design[{}]", i) : std::string("design"), range));
  }
  for (const CompareCase& c : st.compare)
    for (const auto& b : c.layout.baffles)
      for (const std::string& k : geometry::depth_keys(b))
        rd.fail(fmt::format("compare.cases: {}: its {} is not given, so it is the filling depth, which the conditions "
                            "vary ({}); state it in metres",
                            c.name, k, range));
}

void read_objective(const Reader& rd, const YAML::Node& root, const geometry::Scene& bare, OptimizationStudy& st) {
  {
    if (!root["objective"]) rd.fail("missing 'objective' (terms: {QUANTITY: weight, ...})");
    const YAML::Node o = root["objective"];
    rd.keys(o, "objective", {"terms", "combine", "peaks"});
    if (o["combine"]) st.objective.combine = rd.word(o["combine"], "objective.combine", {"weighted", "worst", "design"});
    if (o["peaks"]) st.peaks = rd.word(o["peaks"], "objective.peaks", {"filtered", "raw"});
    if (!o["terms"] || !o["terms"].IsMap() || o["terms"].size() == 0)
      rd.fail("objective.terms: expected a map QUANTITY: weight (probe names, left, right, bottom, top, baffle_fx, baffle_fy)");
    std::vector<std::string> known;
    for (const auto& p : bare.probes) known.push_back(p.name);
    for (const char* w : {"left", "right", "bottom", "top", "baffle_fx", "baffle_fy"}) known.push_back(w);
    double wsum = 0.0;
    for (const auto& kv : o["terms"]) {
      const std::string q = kv.first.Scalar();
      const std::string key = "objective.terms." + q;
      if (std::find(known.begin(), known.end(), q) == known.end())
        rd.fail(fmt::format("{}: no probe or load of that name ({})", key, fmt::join(known, ", ")));
      const double w = rd.number(kv.second, key);
      rd.positive(w, key, true);
      // A probe above the still water of some condition may see no impact in
      // the bare tank, which then cannot normalise it.
      // Only conditions that set their own filling are checked, so a study
      // of before reads as it did.
      for (const auto& p : bare.probes)
        if (p.name == q && p.y > 0)
          for (std::size_t e = 0; e < st.plan.excitation_depth.size(); ++e)
            if (e < st.plan.excitation_fluid.size() && st.plan.excitation_fluid[e].size() > 0)
              if (const std::string why = studies::dry_probe_problem(key, p.y, st.plan.excitation_names[e],
                                                                     st.plan.excitation_depth[e]);
                  !why.empty())
                rd.fail(why);
      if (q != "baffle_fx" && q != "baffle_fy") wsum += w;
      // A baffle load has no bare-tank value; it is scaled by the wall load
      // of the same direction.
      const std::string norm = q == "baffle_fx" ? "right" : q == "baffle_fy" ? "bottom" : "";
      st.objective.terms.push_back({q, w, norm});
    }
    if (!(wsum > 0)) rd.fail("objective.terms: the weights of the terms the bare tank has (all but baffle_fx, baffle_fy) sum to 0");
  }
}

}  // namespace optimize::detail
