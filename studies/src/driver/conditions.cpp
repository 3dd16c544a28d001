#include "studies/conditions.hpp"

#include <cmath>
#include <fmt/format.h>
#include "geometry/scene.hpp"

namespace studies {
namespace {

// A number of the document at a.b, or the scene's default.
double doc_number(const geometry::YamlReader& rd, const YAML::Node& doc, const char* a, const char* b, double dflt) {
  if (!doc[a] || !doc[a].IsMap() || !doc[a][b]) return dflt;
  return rd.number(doc[a][b], fmt::format("{}.{}", a, b));
}

// A key with a value (~ removes a key when merged, so it is not a value).
bool given(const YAML::Node& n) { return n && !n.IsNull(); }

}  // namespace

std::string dry_probe_problem(const std::string& key, double y, const std::string& condition, double depth) {
  if (!(y > 0 && depth > 0 && y > depth)) return "";
  return fmt::format("{}: the probe at y = {} m is above the still water of condition {} (depth {} m), so the bare tank "
                     "may not load it; use a wall load or a lower probe",
                     key, geometry::shown(y), condition, geometry::shown(depth));
}

double first_natural_frequency(double length, double depth, double g) {
  const double k = M_PI / length;
  return std::sqrt(g * k * std::tanh(k * depth));
}

std::vector<Condition> read_conditions(const geometry::YamlReader& rd, const YAML::Node& list, const std::string& key,
                                       std::initializer_list<const char*> allowed) {
  if (!list.IsSequence() || list.size() == 0) rd.bad_type(key, list, "a non-empty list of conditions");
  std::vector<Condition> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    Condition c;
    c.where = geometry::item_path(key, i);
    const YAML::Node n = list[i];
    if (!n.IsMap()) rd.bad_type(c.where, n, "a map (name, filling or depth, motion, weight)");
    rd.check_keys(n, c.where, allowed);
    if (!n["name"]) rd.fail(c.where + ": missing 'name'");
    c.name = rd.name(n["name"], c.where + ".name");
    if (!geometry::plain_name(c.name))
      rd.fail(fmt::format("{}.name = '{}': use letters, digits, '_', '-' or '.'", c.where, c.name));
    for (const Condition& o : out)
      if (o.name == c.name) rd.fail(fmt::format("{}.name = '{}': listed twice", c.where, c.name));
    if (n["weight"]) {
      c.weight = rd.number(n["weight"], c.where + ".weight");
      rd.positive(c.where + ".weight", c.weight);
    }
    if (n["filling"] && n["depth"])
      rd.fail(fmt::format("{}: give either 'filling' (fraction of the tank height) or 'depth' (m), not both", c.where));
    if (n["filling"]) {
      const double f = rd.number(n["filling"], c.where + ".filling");
      if (!(f > 0 && f < 1)) rd.bad_value(c.where + ".filling", f, "must be a fraction of the tank height in (0, 1)");
      c.filling = f;
    }
    if (n["depth"]) {
      const double d = rd.number(n["depth"], c.where + ".depth");
      rd.positive(c.where + ".depth", d);
      c.depth = d;
    }
    if (n["motion"] && !n["motion"].IsMap())
      rd.bad_type(c.where + ".motion", n["motion"], "a map of scene motion keys");
    c.motion = n["motion"] ? YAML::Clone(n["motion"]) : YAML::Node(YAML::NodeType::Map);
    out.push_back(std::move(c));
  }
  return out;
}

ResolvedCondition resolve_condition(const geometry::YamlReader& rd, const Condition& c, const YAML::Node& doc) {
  const geometry::Scene defaults;
  const double L = doc_number(rd, doc, "tank", "length", defaults.tank.length);
  const double H = doc_number(rd, doc, "tank", "height", defaults.tank.height);
  const double g = doc_number(rd, doc, "physics", "g", defaults.physics.g);
  ResolvedCondition r;
  if (c.filling) {
    r.depth = *c.filling * H;
  } else if (c.depth) {
    r.depth = *c.depth;
    if (!(r.depth < H))
      rd.bad_value(c.where + ".depth", r.depth, fmt::format("must be below the tank height {}", geometry::shown(H)));
  } else {
    r.depth = doc_number(rd, doc, "fluid", "depth", 0.0);
  }
  r.filling = r.depth / H;
  if (r.depth > 0) r.omega_1 = first_natural_frequency(L, r.depth, g);
  r.keys = YAML::Node(YAML::NodeType::Map);
  if (c.changes_filling()) r.keys["fluid"]["depth"] = fmt::format("{}", r.depth);

  YAML::Node motion = YAML::Clone(c.motion);
  const YAML::Node base_motion = doc["motion"];
  if (motion["type"]) r.motion_type = rd.name(motion["type"], c.where + ".motion.type");
  else if (base_motion && base_motion.IsMap() && base_motion["type"]) r.motion_type = base_motion["type"].Scalar();
  else r.motion_type = "none";
  if (motion["omega_ratio"]) {
    const std::string key = c.where + ".motion.omega_ratio";
    const double ratio = rd.number(motion["omega_ratio"], key);
    rd.positive(key, ratio);
    if (given(motion["omega"])) rd.fail(fmt::format("{}: give either 'omega' or 'omega_ratio', not both", c.where + ".motion"));
    if (r.motion_type != "roll" && r.motion_type != "sway")
      rd.fail(fmt::format("{} = {}: a ratio to omega_1 needs a regular roll or sway (motion.type is '{}')", key,
                          geometry::shown(ratio), r.motion_type));
    if (!(r.depth > 0)) rd.fail(fmt::format("{}: needs the filling depth (fluid.depth, or the condition's filling)", key));
    r.omega = ratio * r.omega_1;
    motion.remove("omega_ratio");
    motion["omega"] = fmt::format("{}", r.omega);
  } else if (motion["omega"]) {
    // ~ removes the base's omega (an irregular sea has none).
    r.omega = given(motion["omega"]) ? rd.number(motion["omega"], c.where + ".motion.omega") : 0.0;
  } else if (base_motion && base_motion.IsMap() && base_motion["omega"] &&
             (r.motion_type == "roll" || r.motion_type == "sway")) {
    r.omega = rd.number(base_motion["omega"], "motion.omega");
  }
  if (motion.size() > 0) r.keys["motion"] = motion;
  return r;
}

}  // namespace studies
