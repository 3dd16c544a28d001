// Scene files: the whole document parsed section by section, and loaded with
// its command-line overrides. Each section's parser lives in its own file
// (scene_parts.hpp lists them); every error is one line naming the key.
#include "geometry/scene.hpp"

#include <yaml-cpp/yaml.h>
#include <fmt/format.h>

#include <cmath>

#include "scene_parts.hpp"

namespace geometry {

using namespace scene_parts;

const char* to_string(MotionKind kind) {
  switch (kind) {
    case MotionKind::none: return "none";
    case MotionKind::roll: return "roll";
    case MotionKind::sway: return "sway";
    case MotionKind::table: return "table";
    case MotionKind::irregular: return "irregular";
  }
  return "?";
}

std::optional<MotionKind> parse_motion_kind(const std::string& text) {
  for (MotionKind k : {MotionKind::none, MotionKind::roll, MotionKind::sway, MotionKind::table, MotionKind::irregular})
    if (text == to_string(k)) return k;
  return std::nullopt;
}

Scene parse_scene(const YAML::Node& root, const std::filesystem::path& base_dir) {
  if (!root || root.IsNull()) fail("the document is empty; expected a map of scene keys (at least 'fluid')");
  Section top(root, "", {"name", "tank", "fluid", "resolution", "time", "physics", "motion", "probes", "gauges",
                         "output", "reference", "measurement", "health",
                         "ensemble", "baffles"});
  Scene sc;
  if (top.has("name")) {
    sc.name = as_name(top.get("name"), "name");
    if (sc.name.find('/') != std::string::npos || sc.name.find('\\') != std::string::npos)
      fail(fmt::format("name = '{}': must not contain a path separator", sc.name));
  }
  // Order matters: later checks use earlier values (tank size, dx, probe names).
  if (top.has("tank")) parse_tank(top.get("tank"), sc.tank);
  if (top.has("resolution")) parse_resolution(top.get("resolution"), sc.tank, sc.dx);
  else parse_resolution(YAML::Node(YAML::NodeType::Map), sc.tank, sc.dx);  // default dx against this tank
  {
    const YAML::Node fluid = top.get("fluid");
    parse_fluid(top.has("fluid") ? &fluid : nullptr, sc.tank, sc.dx, sc.fluid);
  }
  if (top.has("time")) parse_time(top.get("time"), sc.time);
  if (top.has("physics")) parse_physics(top.get("physics"), sc.physics);
  check_time_step(sc, top.has("time") ? top.get("time") : YAML::Node());
  if (top.has("motion")) parse_motion(top.get("motion"), base_dir, sc.tank, sc.physics.c0, sc.motion);
  check_run_size(sc);
  if (top.has("probes")) parse_probes(top.get("probes"), sc.tank, sc.probes);
  if (top.has("gauges")) parse_gauges(top.get("gauges"), sc.tank, sc.gauges);
  check_unique_names(sc);
  if (top.has("output")) parse_output(top.get("output"), sc.output);
  if (top.has("reference")) parse_reference(top.get("reference"), base_dir, sc.probes, sc.reference);
  if (top.has("measurement")) parse_measurement(top.get("measurement"), sc);
  if (top.has("health")) parse_health(top.get("health"), sc);
  if (top.has("ensemble")) parse_ensemble(top.get("ensemble"), sc);
  check_irregular(sc);
  // Last: baffle defaults and checks use the tank, fluid, dx, h and probes.
  return with_baffles(std::move(sc), top.has("baffles") ? read_baffles(top.get("baffles")) : std::vector<BaffleSpec>{});
}

std::vector<BaffleSpec> read_baffles(const YAML::Node& n) {
  const YAML::Node list = sequence(n, "baffles");
  std::vector<BaffleSpec> specs;
  for (std::size_t i = 0; i < list.size(); ++i) specs.push_back(read_baffle(list[i], i));
  return specs;
}

void apply_overrides(YAML::Node& root, const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides) {
    const std::size_t eq = o.find('=');
    if (eq == std::string::npos) fail(fmt::format("override '{}': expected key.path=value", o));
    const std::string key(trim(std::string_view(o).substr(0, eq)));
    const std::string text(trim(std::string_view(o).substr(eq + 1)));
    if (key.empty()) fail(fmt::format("override '{}': empty key (expected key.path=value)", o));
    if (text.empty()) fail(fmt::format("override '{}': empty value (use ~ to remove the key)", o));
    const auto parts = split_key(key, o);
    YAML::Node value;
    try {
      value = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      fail(fmt::format("override '{}': value is not valid YAML: {}", o, e.msg));
    }
    if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    if (!root.IsMap()) fail(fmt::format("override '{}': the document is not a map", o));
    set_path(root, parts, 0, value, o);
  }
}

double planned_dt(const Scene& s) {
  return s.time.dt > 0 ? s.time.dt : s.time.cfl * s.physics.h_factor * s.dx / s.physics.c0;
}

std::array<double, 2> probe_wall_normal(double x, double y, const TankSpec& tank) {
  constexpr double eps = 1e-9;
  if (std::abs(y) < eps) return {0.0, 1.0};
  if (std::abs(y - tank.height) < eps) return {0.0, -1.0};
  if (std::abs(x) < eps) return {1.0, 0.0};
  if (std::abs(x - tank.length) < eps) return {-1.0, 0.0};
  return {0.0, 0.0};
}

YAML::Node load_scene_document(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  YAML::Node root = scene_reader().load_file(file);
  apply_overrides(root, overrides);
  return root;
}

Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  YAML::Node root = load_scene_document(file, overrides);
  Scene sc = parse_scene(root, fs::absolute(file).parent_path());
  if (sc.name.empty()) sc.name = file.stem().string();
  return sc;
}

}  // namespace geometry

