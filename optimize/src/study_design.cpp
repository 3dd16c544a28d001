// The study's design spaces and constraints, and the check that every space
// has a feasible point.
#include <algorithm>
#include <cmath>
#include <map>
#include <fmt/format.h>
#include "study_reader.hpp"

namespace optimize::detail {

namespace {

void read_space(const Reader& rd, const YAML::Node& n, const std::string& where, OptimizationStudy& st) {
  rd.keys(n, where, {"family", "params", "fixed", "wall", "plates", "heights"});
  if (!n["family"]) rd.fail(fmt::format("{}: missing 'family' ({})", where, fmt::join(family_names(), ", ")));
  const std::string family = rd.text(n["family"], where + ".family");
  std::vector<std::string> plates;
  if (n["plates"]) {
    if (!n["plates"].IsSequence()) rd.fail(fmt::format("{}.plates = {}: expected a list of vertical/horizontal", where, Reader::show(n["plates"])));
    for (std::size_t k = 0; k < n["plates"].size(); ++k)
      plates.push_back(rd.text(n["plates"][k], fmt::format("{}.plates[{}]", where, k)));
  }
  const std::string wall = n["wall"] ? rd.text(n["wall"], where + ".wall") : "both";
  std::vector<Param> free;
  if (!n["params"]) rd.fail(fmt::format("{}: missing 'params' (the free parameters, name: [min, max])", where));
  if (!n["params"].IsMap()) rd.fail(fmt::format("{}.params = {}: expected a map name: [min, max]", where, Reader::show(n["params"])));
  for (const auto& kv : n["params"]) {
    const std::string name = kv.first.Scalar();
    const std::string key = fmt::format("{}.params.{}", where, name);
    const YAML::Node v = kv.second;
    Param p;
    p.name = name;
    if (v.IsSequence()) {
      if (v.size() != 2) rd.fail(fmt::format("{} = {}: expected [min, max]", key, Reader::show(v)));
      p.lo = rd.number(v[0], key + "[0]");
      p.hi = rd.number(v[1], key + "[1]");
      p.start = 0.5 * (p.lo + p.hi);
    } else if (v.IsMap()) {
      rd.keys(v, key, {"min", "max", "start"});
      if (!v["min"] || !v["max"]) rd.fail(fmt::format("{}: needs min and max", key));
      p.lo = rd.number(v["min"], key + ".min");
      p.hi = rd.number(v["max"], key + ".max");
      p.start = v["start"] ? rd.number(v["start"], key + ".start") : 0.5 * (p.lo + p.hi);
    } else {
      rd.fail(fmt::format("{} = {}: expected [min, max] or {{min, max, start}}", key, Reader::show(v)));
    }
    free.push_back(p);
  }
  std::map<std::string, double> fixed;
  if (n["fixed"]) {
    if (!n["fixed"].IsMap()) rd.fail(fmt::format("{}.fixed = {}: expected a map name: value", where, Reader::show(n["fixed"])));
    for (const auto& kv : n["fixed"])
      fixed[kv.first.Scalar()] = rd.number(kv.second, fmt::format("{}.fixed.{}", where, kv.first.Scalar()));
  }
  try {
    st.spaces.push_back(make_space(family, std::move(free), std::move(fixed), wall, plates, where));
  } catch (const StudyError& e) {
    rd.fail(e.what());
  }
  if (n["heights"]) {
    const std::string u = rd.word(n["heights"], where + ".heights", {"depth", "metres", "tank"});
    DesignSpace& sp = st.spaces.back();
    sp.heights = u == "metres" ? VerticalUnit::metres : u == "tank" ? VerticalUnit::tank : VerticalUnit::depth;
    // Defaults of vertical dimensions are the filling depth: steel in the
    // tank has its own. (A shelf's level defaults to the plate's height.)
    if (sp.heights != VerticalUnit::depth)
      for (const ParamDef& d : sp.defs) {
        if (!d.depth_fraction || d.name == "horizontal_height") continue;
        const bool given = sp.fixed.count(d.name) ||
                           std::any_of(sp.free.begin(), sp.free.end(), [&](const Param& p) { return p.name == d.name; });
        if (!given)
          rd.fail(fmt::format("{}.fixed.{}: needed with heights: {} (its default is the filling depth)", where, d.name, u));
      }
  }
}

}  // namespace

void read_design(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  if (!root["design"]) rd.fail("missing 'design' (family, params, fixed)");
  if (root["design"].IsSequence()) {
    if (root["design"].size() == 0) rd.fail("design = []: give at least one family");
    for (std::size_t i = 0; i < root["design"].size(); ++i) read_space(rd, root["design"][i], fmt::format("design[{}]", i), st);
  } else {
    read_space(rd, root["design"], "design", st);
  }
}


void read_constraints(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  if (root["constraints"]) {
    const YAML::Node c = root["constraints"];
    rd.keys(c, "constraints", {"material_area", "material_length", "wall_clearance", "roof_clearance",
                               "bottom_clearance", "plate_clearance", "probe_clearance", "min_thickness",
                               "min_length", "tolerance"});
    auto budget = [&](const char* k, bool area) -> double {
      const YAML::Node v = c[k];
      if (!v || v.IsNull()) return 0.0;
      const std::string key = std::string("constraints.") + k;
      if (v.IsScalar()) {
        // A compared case's name: "the same material as the paper's case 10".
        for (const auto& cc : st.compare)
          if (cc.name == v.Scalar()) {
            const MaterialUse m = material_of(cc.layout);
            return area ? m.area : m.length;
          }
      }
      if (v.IsScalar() && !v.Scalar().empty() && std::isalpha(static_cast<unsigned char>(v.Scalar()[0])))
        rd.fail(fmt::format("{} = '{}': neither a number nor a case of compare.cases", key, v.Scalar()));
      const double x = rd.number(v, key);
      rd.positive(x, key);
      return x;
    };
    st.constraints.material_area = budget("material_area", true);
    st.constraints.material_length = budget("material_length", false);
    auto length = [&](const char* k, double& out) {
      if (!c[k]) return;
      out = rd.number(c[k], std::string("constraints.") + k);
      rd.positive(out, std::string("constraints.") + k, true);
    };
    length("wall_clearance", st.constraints.wall_clearance);
    length("roof_clearance", st.constraints.roof_clearance);
    length("bottom_clearance", st.constraints.bottom_clearance);
    length("plate_clearance", st.constraints.plate_clearance);
    length("probe_clearance", st.constraints.probe_clearance);
    length("min_thickness", st.constraints.min_thickness);
    length("min_length", st.constraints.min_length);
    length("tolerance", st.constraints.tolerance);
  }
}

void check_feasible(const Reader& rd, const OptimizationStudy& st) {
  // A design space with no feasible point is a study that cannot work (a
  // fixed thickness below what the search dx represents, bounds that put every
  // plate through the roof): refuse it before the bare tank costs a run.
  for (std::size_t i = 0; i < st.spaces.size(); ++i) {
    const DesignSpace& sp = st.spaces[i];
    if (const auto w0 = no_feasible_start(sp, st.optimizer.seed, st.context, st.constraints)) {
      const std::string where = st.spaces.size() > 1 ? fmt::format("design[{}]", i) : "design";
      rd.fail(fmt::format("{} ({}): no feasible design among the start point and 200 random points at dx = {}; "
                          "the start point fails {} = {:.3g}: {}",
                          where, sp.family, st.context.dx, w0->name, w0->value, w0->detail));
    }
  }
}

}  // namespace optimize::detail
