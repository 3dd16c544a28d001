// The scene's motion section: the forced roll, sway or motion table, and the
// walls' speed against the speed of sound.
#include "scene_parts.hpp"

#include <yaml-cpp/yaml.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "geometry/motion_table.hpp"

namespace geometry::scene_parts {

namespace {

// The walls' largest speed must stay below the speed of sound c0: a weakly
// compressible model needs flow speeds of about c0/10 (the paper's rule),
// and a wall at Mach 1 is an input error, not a sloshing case.
// `table` is the motion table, already read, for motion type 'table'.
void check_wall_speed(const MotionSpec& m, const TankSpec& tank, double c0, const sph::MotionTable* table) {
  const double L = tank.length, H = tank.height;
  const double cx = m.centre ? (*m.centre)[0] : 0.5 * L, cy = m.centre ? (*m.centre)[1] : 0.5 * H;
  double reach = 0.0;  // the farthest tank corner from the roll centre
  for (const double x : {0.0, L})
    for (const double y : {0.0, H}) reach = std::max(reach, std::hypot(x - cx, y - cy));
  double speed = 0.0;
  if (m.type == MotionKind::roll) speed = std::abs(m.amplitude_deg) * std::numbers::pi / 180.0 * m.omega * reach;
  if (m.type == MotionKind::sway) speed = std::abs(m.amplitude) * m.omega;
  if (table) {
    const sph::MotionTable& t = *table;
    for (std::size_t k = 1; k < t.t.size(); ++k) {
      const double dt = t.t[k] - t.t[k - 1];
      speed = std::max(speed, (std::abs(t.roll[k] - t.roll[k - 1]) * reach +
                               std::hypot(t.sway[k] - t.sway[k - 1], t.heave[k] - t.heave[k - 1])) / dt);
    }
  }
  if (!(speed < c0)) {
    const std::string why = fmt::format("the walls would move at up to {:.3g} m/s, not below the speed of sound "
                                        "physics.c0 = {} m/s",
                                        speed, num(c0));
    if (m.type == MotionKind::table) fail(fmt::format("motion.file = '{}': {}", m.file.string(), why));
    bad_value("motion.omega", m.omega, why);
  }
}

}  // namespace

// Every motion key is accepted whatever the type (so `--set motion.type=none`
// works on a rolling scene); only the keys the type uses are range-checked.
// The wall speed check needs the tank and c0, so tank and physics come first.
void parse_motion(const YAML::Node& n, const fs::path& base_dir, const TankSpec& tank, double c0, MotionSpec& m) {
  Section s(n, "motion", {"type", "amplitude_deg", "amplitude", "omega", "phase_deg", "ramp", "centre", "file"});
  std::string type = to_string(m.type);
  s.read("type", type);
  s.read("amplitude_deg", m.amplitude_deg);
  s.read("amplitude", m.amplitude);
  s.read("omega", m.omega);
  s.read("phase_deg", m.phase_deg);
  s.read("ramp", m.ramp);
  if (s.has("centre")) {
    const YAML::Node c = s.get("centre");
    if (!c.IsSequence() || c.size() != 2) bad_type(s.path("centre"), c, "a list of 2 numbers [x, y]");
    m.centre = std::array<double, 2>{as_double(c[0], item(s.path("centre"), 0)),
                                     as_double(c[1], item(s.path("centre"), 1))};
  }
  std::string file;
  if (s.has("file")) {
    file = as_string(s.get("file"), s.path("file"));
    if (file.empty()) fail("motion.file = '': must not be empty");
    m.file = resolve(base_dir, file);
  }

  const auto kind = parse_motion_kind(type);
  if (!kind) fail(fmt::format("motion.type = '{}': unknown (none, roll, sway or table)", type));
  m.type = *kind;
  if (m.type == MotionKind::none) return;
  if (m.ramp < 0) bad_value(s.path("ramp"), m.ramp, "must be >= 0 (periods; 0 = the impulsive start)");
  if (m.ramp > 0 && m.type == MotionKind::table)
    bad_value(s.path("ramp"), m.ramp, "applies to roll and sway; a motion table carries its own start");
  if (m.type == MotionKind::roll) {
    if (m.omega <= 0) bad_value(s.path("omega"), m.omega, "must be > 0 for motion type 'roll'");
    if (m.amplitude_deg <= -90 || m.amplitude_deg >= 90)
      bad_value(s.path("amplitude_deg"), m.amplitude_deg, "must be in (-90, 90)");
  } else if (m.type == MotionKind::sway) {
    if (m.omega <= 0) bad_value(s.path("omega"), m.omega, "must be > 0 for motion type 'sway'");
  } else {
    if (!s.has("file")) fail("motion.file: required for motion type 'table'");
    require_file(m.file, s.path("file"), file);
    sph::MotionTable table;
    try {
      table = load_motion_table(m.file);  // catch a bad table now, not after the run has started
    } catch (const SceneError& e) {
      fail(fmt::format("motion.file: {}", e.what()));
    }
    check_wall_speed(m, tank, c0, &table);
    return;
  }
  check_wall_speed(m, tank, c0, nullptr);
}

}  // namespace geometry::scene_parts
