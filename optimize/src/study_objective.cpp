// The study's excitations and its objective.
#include <fmt/format.h>
#include "study_reader.hpp"

namespace optimize::detail {

void read_excitations(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  ScenePlan& plan = st.plan;
  // A trade-off may list its excitations under tradeoff: (the same keys).
  const bool in_tradeoff = root["tradeoff"] && root["tradeoff"].IsMap() && root["tradeoff"]["excitations"];
  if (in_tradeoff && root["excitations"])
    rd.fail("tradeoff.excitations: the excitations are given twice (also as 'excitations'); keep one");
  const std::string key = in_tradeoff ? "tradeoff.excitations" : "excitations";
  if (root["excitations"] || in_tradeoff) {
    const YAML::Node ex = in_tradeoff ? root["tradeoff"]["excitations"] : root["excitations"];
    if (!ex.IsSequence() || ex.size() == 0) rd.fail(fmt::format("{} = {}: expected a non-empty list", key, Reader::show(ex)));
    for (std::size_t i = 0; i < ex.size(); ++i) {
      const std::string where = fmt::format("{}[{}]", key, i);
      rd.keys(ex[i], where, {"name", "weight", "motion"});
      if (!ex[i]["name"]) rd.fail(where + ": missing 'name'");
      const std::string nm = rd.text(ex[i]["name"], where + ".name");
      if (!plain_name(nm) || nm.find('/') != std::string::npos)
        rd.fail(fmt::format("{}.name = '{}': use letters, digits, '_', '-' or '.'", where, nm));
      if (std::find(plan.excitation_names.begin(), plan.excitation_names.end(), nm) != plan.excitation_names.end())
        rd.fail(fmt::format("{}.name = '{}': listed twice", where, nm));
      const double w = ex[i]["weight"] ? rd.number(ex[i]["weight"], where + ".weight") : 1.0;
      rd.positive(w, where + ".weight");
      if (ex[i]["motion"] && !ex[i]["motion"].IsMap())
        rd.fail(fmt::format("{}.motion = {}: expected a map of scene motion keys", where, Reader::show(ex[i]["motion"])));
      plan.excitation_names.push_back(nm);
      plan.excitation_motion.push_back(ex[i]["motion"] ? YAML::Clone(ex[i]["motion"]) : YAML::Node(YAML::NodeType::Map));
      st.objective.excitations.push_back({nm, w});
    }
  } else {
    plan.excitation_names = {"base"};
    plan.excitation_motion = {YAML::Node(YAML::NodeType::Map)};
    st.objective.excitations = {{"base", 1.0}};
  }
}

void read_objective(const Reader& rd, const YAML::Node& root, const geometry::Scene& bare, OptimizationStudy& st) {
  {
    if (!root["objective"]) rd.fail("missing 'objective' (terms: {QUANTITY: weight, ...})");
    const YAML::Node o = root["objective"];
    rd.keys(o, "objective", {"terms", "combine", "peaks"});
    if (o["combine"]) st.objective.combine = rd.word(o["combine"], "objective.combine", {"weighted", "worst"});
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
