// Scene files: parsing, validation and command-line overrides.
//
// Every error is a SceneError whose what() is one line of the form
//   scene: <key path> = <value>: <what is wrong>
// so a user can find the offending line without reading a stack of context.
#include "geometry/scene.hpp"

#include <unistd.h>

#include <yaml-cpp/yaml.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <set>
#include <string_view>
#include <system_error>

#include "geometry/baffle.hpp"
#include "geometry/layout.hpp"
#include "geometry/motion_table.hpp"
#include "geometry/yaml_reader.hpp"

namespace geometry {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void raise_scene_error(const std::string& message) { throw SceneError(message); }

const YamlReader& scene_reader() {
  static const YamlReader reader("scene", raise_scene_error);
  return reader;
}

// The section parsers' names for the shared reader (geometry/yaml_reader.hpp).
[[noreturn]] void fail(std::string msg) { scene_reader().fail(std::move(msg)); }
std::string join(const std::string& path, const std::string& key) { return key_path(path, key); }
std::string item(const std::string& path, std::size_t i) { return item_path(path, i); }
std::string num(double v) { return shown(v); }
std::string show(const YAML::Node& n) { return shown(n); }
[[noreturn]] void bad_type(const std::string& path, const YAML::Node& n, const char* expected) {
  scene_reader().bad_type(path, n, expected);
}
[[noreturn]] void bad_value(const std::string& path, double v, const std::string& why) {
  scene_reader().bad_value(path, v, why);
}
double as_double(const YAML::Node& n, const std::string& path) { return scene_reader().number(n, path); }
std::string as_string(const YAML::Node& n, const std::string& path) { return scene_reader().string(n, path); }
std::string as_name(const YAML::Node& n, const std::string& path) { return scene_reader().name(n, path); }
YAML::Node sequence(const YAML::Node& n, const std::string& path) { return scene_reader().sequence(n, path); }

// A map section of the scene with a closed set of keys.
class Section : public YamlMap {
 public:
  Section(const YAML::Node& node, std::string path, std::initializer_list<const char*> allowed)
      : YamlMap(scene_reader(), node, std::move(path), allowed) {}
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

fs::path resolve(const fs::path& base_dir, const std::string& file) {
  fs::path p(file);
  if (p.is_relative()) p = base_dir / p;
  return fs::absolute(p).lexically_normal();
}

void require_file(const fs::path& p, const std::string& key, const std::string& as_written) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) fail(fmt::format("{} = '{}': file not found ({})", key, as_written, p.string()));
}

// ---- sections ---------------------------------------------------------------

void parse_tank(const YAML::Node& n, TankSpec& tank) {
  Section s(n, "tank", {"length", "height", "wall_layers"});
  s.read("length", tank.length);
  s.read("height", tank.height);
  s.read("wall_layers", tank.wall_layers);
  if (tank.length <= 0) bad_value(s.path("length"), tank.length, "must be > 0");
  if (tank.height <= 0) bad_value(s.path("height"), tank.height, "must be > 0");
  if (tank.wall_layers < 1 || tank.wall_layers > 20)
    bad_value(s.path("wall_layers"), tank.wall_layers, "must be in 1 .. 20");
}

std::array<double, 4> parse_block(const YAML::Node& n, const std::string& path) {
  if (!n.IsSequence() || n.size() != 4) bad_type(path, n, "a list of 4 numbers [x0, y0, x1, y1]");
  std::array<double, 4> b{};
  for (std::size_t i = 0; i < 4; ++i) b[i] = as_double(n[i], item(path, i));
  return b;
}

std::string show_block(const std::array<double, 4>& b) {
  return fmt::format("[{}, {}, {}, {}]", num(b[0]), num(b[1]), num(b[2]), num(b[3]));
}

void parse_fluid(const YAML::Node* n, const TankSpec& tank, double dx, FluidSpec& fluid) {
  if (!n) fail("fluid: missing; give exactly one of 'depth' or 'blocks'");
  Section s(*n, "fluid", {"depth", "blocks"});
  if (s.has("depth") == s.has("blocks")) fail("fluid: give exactly one of 'depth' or 'blocks'");
  if (s.has("depth")) {
    const double d = as_double(s.get("depth"), s.path("depth"));
    if (d <= 0 || d >= tank.height)
      bad_value(s.path("depth"), d, fmt::format("must be in (0, tank height {})", num(tank.height)));
    if (d < dx) bad_value(s.path("depth"), d, fmt::format("is less than one particle spacing dx = {}", num(dx)));
    fluid.depth = d;
    return;
  }
  const YAML::Node list = sequence(s.get("blocks"), s.path("blocks"));
  if (list.size() == 0) fail("fluid.blocks = []: give at least one block [x0, y0, x1, y1]");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = item(s.path("blocks"), i);
    const auto b = parse_block(list[i], path);
    const std::string shown = show_block(b);
    if (b[2] <= b[0]) fail(fmt::format("{} = {}: needs x1 > x0", path, shown));
    if (b[3] <= b[1]) fail(fmt::format("{} = {}: needs y1 > y0", path, shown));
    if (b[0] < 0 || b[2] > tank.length || b[1] < 0 || b[3] > tank.height)
      fail(fmt::format("{} = {}: outside the tank (0 .. {}, 0 .. {})", path, shown, num(tank.length), num(tank.height)));
    if (b[2] - b[0] < dx || b[3] - b[1] < dx)
      fail(fmt::format("{} = {}: smaller than one particle spacing dx = {}", path, shown, num(dx)));
    for (std::size_t j = 0; j < fluid.blocks.size(); ++j) {
      const auto& o = fluid.blocks[j];
      const bool overlap = b[0] < o[2] && o[0] < b[2] && b[1] < o[3] && o[1] < b[3];
      if (overlap)
        fail(fmt::format("{} = {}: overlaps {} = {}", path, shown, item(s.path("blocks"), j), show_block(o)));
    }
    fluid.blocks.push_back(b);
  }
}

void parse_resolution(const YAML::Node& n, const TankSpec& tank, double& dx) {
  Section s(n, "resolution", {"dx"});
  s.read("dx", dx);
  if (dx <= 0) bad_value(s.path("dx"), dx, "must be > 0");
  const double limit = std::min(tank.length, tank.height) / 4.0;
  if (dx > limit)
    bad_value(s.path("dx"), dx, fmt::format("must be <= min(tank length, height)/4 = {}", num(limit)));
}

void parse_time(const YAML::Node& n, sph::TimeControl& time) {
  Section s(n, "time", {"end", "dt", "cfl", "force_cfl", "viscous_cfl"});
  s.read("end", time.end);
  if (s.has("dt")) {
    const YAML::Node dt = s.get("dt");
    if (dt.IsScalar() && dt.Scalar() == "adaptive") {
      time.dt = 0.0;
    } else {
      if (!dt.IsScalar()) bad_type(s.path("dt"), dt, "a number or 'adaptive'");
      try {
        time.dt = as_double(dt, s.path("dt"));
      } catch (const SceneError&) {
        bad_type(s.path("dt"), dt, "a number or 'adaptive'");
      }
    }
  }
  s.read("cfl", time.cfl);
  s.read("force_cfl", time.force_cfl);
  s.read("viscous_cfl", time.viscous_cfl);
  if (time.end <= 0) bad_value(s.path("end"), time.end, "must be > 0");
  if (time.dt < 0) bad_value(s.path("dt"), time.dt, "must be >= 0 (0 or 'adaptive' selects the adaptive step)");
  if (time.cfl <= 0 || time.cfl > 1) bad_value(s.path("cfl"), time.cfl, "must be in (0, 1]");
  if (time.force_cfl <= 0 || time.force_cfl > 1) bad_value(s.path("force_cfl"), time.force_cfl, "must be in (0, 1]");
  if (time.viscous_cfl <= 0 || time.viscous_cfl > 1)
    bad_value(s.path("viscous_cfl"), time.viscous_cfl, "must be in (0, 1]");
}

void parse_physics(const YAML::Node& n, sph::Physics& ph) {
  Section s(n, "physics", {"rho0", "c0", "gamma", "alpha", "shepard_every", "g", "h_factor",
                           "clamp_wall_pressure", "wall_pressure_min", "shepard_walls", "shepard_form",
                           "shepard_surface", "wall_tension", "delta", "plate_no_penetration"});
  s.read("rho0", ph.rho0);
  s.read("c0", ph.c0);
  s.read("gamma", ph.gamma);
  s.read("alpha", ph.alpha);
  s.read("shepard_every", ph.shepard_every);
  s.read("g", ph.g);
  s.read("h_factor", ph.h_factor);
  s.read("clamp_wall_pressure", ph.clamp_wall_pressure);
  s.read("wall_pressure_min", ph.wall_pressure_min);
  s.read("shepard_walls", ph.shepard_walls);
  std::string form = sph::to_string(ph.shepard_form);
  s.read("shepard_form", form);
  const auto shepard_form = sph::parse_shepard_form(form);
  if (!shepard_form) fail(fmt::format("physics.shepard_form = '{}': unknown (hydrostatic or paper)", form));
  ph.shepard_form = *shepard_form;
  s.read("shepard_surface", ph.shepard_surface);
  if (ph.shepard_surface < 0 || ph.shepard_surface >= 1)
    bad_value(s.path("shepard_surface"), ph.shepard_surface, "must be in [0, 1) (0 = no free-surface particles)");
  s.read("wall_tension", ph.wall_tension);
  s.read("delta", ph.delta);
  s.read("plate_no_penetration", ph.plate_no_penetration);
  if (ph.delta < 0 || ph.delta > 1) bad_value(s.path("delta"), ph.delta, "must be in [0, 1] (0 = no density diffusion)");
  if (ph.rho0 <= 0) bad_value(s.path("rho0"), ph.rho0, "must be > 0");
  if (ph.c0 <= 0) bad_value(s.path("c0"), ph.c0, "must be > 0");
  if (ph.gamma <= 1) bad_value(s.path("gamma"), ph.gamma, "must be > 1");
  if (ph.alpha < 0) bad_value(s.path("alpha"), ph.alpha, "must be >= 0");
  if (ph.shepard_every < 0) bad_value(s.path("shepard_every"), ph.shepard_every, "must be >= 0 (0 = never)");
  if (ph.g < 0) bad_value(s.path("g"), ph.g, "must be >= 0 (gravity magnitude)");
  if (ph.h_factor <= 0.5 || ph.h_factor > 3) bad_value(s.path("h_factor"), ph.h_factor, "must be in (0.5, 3]");
}

// What one particle may take (docs/performance.md keeps it under 1 KB).
constexpr double kBytesPerParticle = 1024.0;
// More steps than this is a run of years, or a clock that no longer moves
// (t + dt == t in double precision once end/dt nears 1e16).
constexpr double kMaxSteps = 1e12;

double machine_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

std::string gigabytes(double bytes) { return fmt::format("{:.3g} GB", bytes / 1e9); }

// Absurd sizes refused before anything is allocated: a dx that needs more
// memory than the machine has, or a step that would take over kMaxSteps
// steps (its acoustic bound; the adaptive step is never larger).
void check_run_size(const Scene& sc) {
  double fluid_area = sc.fluid.depth ? *sc.fluid.depth * sc.tank.length : 0.0;
  for (const auto& b : sc.fluid.blocks) fluid_area += (b[2] - b[0]) * (b[3] - b[1]);
  const double wall_layers = 4.0;  // the dummy layers round the tank, at most
  const double particles =
      fluid_area / (sc.dx * sc.dx) + wall_layers * 2.0 * (sc.tank.length + sc.tank.height) / sc.dx;
  const double memory = machine_memory_bytes();
  if (memory > 0 && particles * kBytesPerParticle > memory)
    bad_value("resolution.dx", sc.dx,
              fmt::format("about {:.3g} particles, {} at 1 KB each: more than this machine's memory ({})", particles,
                          gigabytes(particles * kBytesPerParticle), gigabytes(memory)));
  const bool fixed = sc.time.dt > 0;
  const double dt = planned_dt(sc);
  const double steps = sc.time.end / dt;
  if (steps > kMaxSteps)
    bad_value(fixed ? "time.dt" : "time.end", fixed ? sc.time.dt : sc.time.end,
              fmt::format("{:.3g} steps of {:.3g} s to time.end = {} s: over the {:.0e} steps a run may take", steps,
                          dt, num(sc.time.end), kMaxSteps));
}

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

void parse_probes(const YAML::Node& n, const TankSpec& tank, std::vector<ProbeDef>& probes) {
  const YAML::Node list = sequence(n, "probes");
  probes.clear();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = item("probes", i);
    Section s(list[i], path, {"name", "x", "y", "diameter", "rate_hz"});
    for (const char* k : {"name", "x", "y"})
      if (!s.has(k)) fail(fmt::format("{}: missing '{}'", path, k));
    ProbeDef p;
    p.name = as_name(s.get("name"), s.path("name"));
    p.x = as_double(s.get("x"), s.path("x"));
    p.y = as_double(s.get("y"), s.path("y"));
    if (p.x < 0 || p.x > tank.length)
      bad_value(s.path("x"), p.x, fmt::format("outside the tank (0 .. {})", num(tank.length)));
    if (p.y < 0 || p.y > tank.height)
      bad_value(s.path("y"), p.y, fmt::format("outside the tank (0 .. {})", num(tank.height)));
    s.read("diameter", p.diameter);
    s.read("rate_hz", p.rate_hz);
    if (s.has("diameter")) {
      const auto nrm = probe_wall_normal(p.x, p.y, tank);
      const bool horizontal = nrm[1] != 0.0;  // on the bottom or the roof
      const bool on_wall = horizontal || nrm[0] != 0.0;
      if (!(p.diameter >= 0)) bad_value(s.path("diameter"), p.diameter, "must be >= 0 (m; 0 = a point)");
      if (p.diameter > 0 && !on_wall)
        bad_value(s.path("diameter"), p.diameter, "a sensing face needs a probe on a wall (x or y on the tank's edge)");
      const double along = horizontal ? tank.length : tank.height;
      const double at = horizontal ? p.x : p.y;
      if (p.diameter > 0 && (at - p.diameter / 2 < 0 || at + p.diameter / 2 > along))
        bad_value(s.path("diameter"), p.diameter, "the sensing face runs past the end of its wall");
    }
    if (s.has("rate_hz") && !(p.rate_hz > 0))
      bad_value(s.path("rate_hz"), p.rate_hz, "must be > 0 (Hz; leave it out for instantaneous samples)");
    probes.push_back(p);
  }
}

void parse_gauges(const YAML::Node& n, const TankSpec& tank, std::vector<GaugeDef>& gauges) {
  const YAML::Node list = sequence(n, "gauges");
  gauges.clear();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = item("gauges", i);
    Section s(list[i], path, {"name", "x"});
    for (const char* k : {"name", "x"})
      if (!s.has(k)) fail(fmt::format("{}: missing '{}'", path, k));
    GaugeDef g;
    g.name = as_name(s.get("name"), s.path("name"));
    g.x = as_double(s.get("x"), s.path("x"));
    if (g.x < 0 || g.x > tank.length)
      bad_value(s.path("x"), g.x, fmt::format("outside the tank (0 .. {})", num(tank.length)));
    gauges.push_back(g);
  }
}

// Probe and gauge names share one namespace: both become output columns.
void check_unique_names(const Scene& sc) {
  std::map<std::string, std::string> seen;  // name -> key path of its first use
  auto add = [&](const std::string& name, const std::string& path) {
    auto [it, fresh] = seen.emplace(name, path);
    if (!fresh) fail(fmt::format("{}.name = '{}': duplicate name (also {})", path, name, it->second));
  };
  for (std::size_t i = 0; i < sc.probes.size(); ++i) add(sc.probes[i].name, item("probes", i));
  for (std::size_t i = 0; i < sc.gauges.size(); ++i) add(sc.gauges[i].name, item("gauges", i));
}

void parse_output(const YAML::Node& n, OutputSpec& out) {
  Section s(n, "output", {"snapshot_every", "formats", "probe_every"});
  s.read("snapshot_every", out.snapshot_every);
  s.read("probe_every", out.probe_every);
  if (s.has("formats")) {
    const YAML::Node list = sequence(s.get("formats"), s.path("formats"));
    out.formats.clear();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = item(s.path("formats"), i);
      const std::string f = as_string(list[i], path);
      if (f != "vtp" && f != "csv") fail(fmt::format("{} = '{}': unknown snapshot format (vtp or csv)", path, f));
      if (std::find(out.formats.begin(), out.formats.end(), f) != out.formats.end())
        fail(fmt::format("{} = '{}': listed twice", path, f));
      out.formats.push_back(f);
    }
  }
  if (out.snapshot_every < 0) bad_value(s.path("snapshot_every"), out.snapshot_every, "must be >= 0 (0 = no snapshots)");
  if (out.probe_every <= 0) bad_value(s.path("probe_every"), out.probe_every, "must be > 0");
  if (out.snapshot_every > 0 && out.formats.empty())
    fail(fmt::format("output.formats = []: snapshot_every = {} needs at least one format", num(out.snapshot_every)));
}

void parse_reference(const YAML::Node& n, const fs::path& base_dir, const std::vector<ProbeDef>& probes,
                     std::map<std::string, ReferenceSpec>& refs) {
  if (!n.IsMap()) bad_type("reference", n, "a map of probe name -> {peaks, series}");
  refs.clear();
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) fail(fmt::format("reference: keys must be probe names, got {}", show(kv.first)));
    const std::string name = kv.first.Scalar();
    const std::string path = join("reference", name);
    if (refs.count(name)) fail(fmt::format("duplicate key '{}'", path));
    const bool known = std::any_of(probes.begin(), probes.end(), [&](const ProbeDef& p) { return p.name == name; });
    if (!known) fail(fmt::format("{}: no probe named '{}'", path, name));
    Section s(kv.second, path, {"peaks", "series"});
    if (!s.has("peaks") && !s.has("series")) fail(fmt::format("{}: give 'peaks' and/or 'series'", path));
    ReferenceSpec r;
    if (s.has("peaks")) {
      const YAML::Node list = sequence(s.get("peaks"), s.path("peaks"));
      if (list.size() == 0) fail(fmt::format("{} = []: must not be empty", s.path("peaks")));
      for (std::size_t i = 0; i < list.size(); ++i) r.peaks.push_back(as_double(list[i], item(s.path("peaks"), i)));
    }
    if (s.has("series")) {
      const std::string file = as_string(s.get("series"), s.path("series"));
      if (file.empty()) fail(fmt::format("{} = '': must not be empty", s.path("series")));
      r.series = resolve(base_dir, file);
      require_file(r.series, s.path("series"), file);
    }
    refs.emplace(name, std::move(r));
  }
}

void parse_measurement(const YAML::Node& n, Scene& sc) {
  Section s(n, "measurement",
            {"probe_min_support", "peak_filter_hz", "peak_min_rise", "peak_skip_periods", "peak_from"});
  double& min_support = sc.probe_min_support;
  s.read("probe_min_support", min_support);
  s.read("peak_filter_hz", sc.peak_filter_hz);
  s.read("peak_min_rise", sc.peak_min_rise);
  s.read("peak_skip_periods", sc.peak_skip_periods);
  s.read("peak_from", sc.peak_from);
  if (sc.peak_skip_periods < 0)
    bad_value(s.path("peak_skip_periods"), sc.peak_skip_periods, "must be >= 0 (periods of the excitation)");
  if (sc.peak_from < 0) bad_value(s.path("peak_from"), sc.peak_from, "must be >= 0 (s)");
  if (sc.peak_from >= sc.time.end)
    bad_value(s.path("peak_from"), sc.peak_from, fmt::format("must be before time.end = {} s", num(sc.time.end)));
  if (min_support <= 0 || min_support >= 1) bad_value(s.path("probe_min_support"), min_support, "must be in (0, 1)");
  if (sc.peak_filter_hz < 0) bad_value(s.path("peak_filter_hz"), sc.peak_filter_hz, "must be >= 0 (0 = no filter)");
  if (sc.peak_min_rise <= 0 || sc.peak_min_rise >= 1) bad_value(s.path("peak_min_rise"), sc.peak_min_rise, "must be in (0, 1)");
}

void parse_ensemble(const YAML::Node& n, Scene& sc) {
  Section s(n, "ensemble", {"replicas", "seed", "jitter", "replica"});
  EnsembleSpec& e = sc.ensemble;
  s.read("replicas", e.replicas);
  int seed = static_cast<int>(e.seed);
  s.read("seed", seed);
  s.read("jitter", e.jitter);
  s.read("replica", e.replica);
  if (e.replicas < 1 || e.replicas > 1000) bad_value(s.path("replicas"), e.replicas, "must be in [1, 1000]");
  if (seed < 0) bad_value(s.path("seed"), seed, "must be >= 0");
  e.seed = static_cast<std::uint64_t>(seed);
  // Below 1e-8 dx the jitter is lost in the round-off of a position; above
  // 0.1 dx it is no longer far below the lattice it perturbs.
  if (!(e.jitter >= 1e-8 && e.jitter <= 0.1)) bad_value(s.path("jitter"), e.jitter, "must be in [1e-8, 0.1] (particle spacings)");
  if (s.has("replica") && (e.replica < 0 || e.replica >= e.replicas))
    bad_value(s.path("replica"), e.replica, fmt::format("must be in [0, replicas - 1 = {}]", e.replicas - 1));
}

void parse_health(const YAML::Node& n, Scene& sc) {
  Section s(n, "health", {"every", "leak_tolerance", "density_band", "guard_solids"});
  s.read("every", sc.health_every);
  s.read("guard_solids", sc.guard_solids);
  s.read("leak_tolerance", sc.leak_tolerance);
  s.read("density_band", sc.density_band);
  if (sc.health_every < 1) bad_value(s.path("every"), sc.health_every, "must be >= 1");
  if (sc.leak_tolerance < 0 || sc.leak_tolerance > 4) bad_value(s.path("leak_tolerance"), sc.leak_tolerance, "must be in [0, 4] (particle spacings)");
  if (sc.density_band <= 0 || sc.density_band >= 1) bad_value(s.path("density_band"), sc.density_band, "must be in (0, 1)");
}

// ---- baffles -------------------------------------------------------------------
//
// Each baffle is a map with a 'type' and that type's parameters. Here its keys
// and value types are read into a BaffleSpec; lay_out (baffle.cpp) fills in
// the defaults, checks the values and lays out the plates, and check_layout
// (layout.cpp) then checks the whole layout.

Point read_point(const YAML::Node& n, const std::string& path) {
  if (!n.IsSequence() || n.size() != 2) bad_type(path, n, "a list of 2 numbers [x, y]");
  return {as_double(n[0], item(path, 0)), as_double(n[1], item(path, 1))};
}

std::optional<double> read_number(const Section& s, const char* k) {
  if (!s.has(k)) return std::nullopt;
  return as_double(s.get(k), s.path(k));
}

std::optional<Point> read_point(const Section& s, const char* k) {
  if (!s.has(k)) return std::nullopt;
  return read_point(s.get(k), s.path(k));
}

// A length, or 'thinnest' (the thinnest plate the scene's dx represents).
std::optional<Thickness> read_thickness(const Section& s, const char* k) {
  if (!s.has(k)) return std::nullopt;
  const YAML::Node v = s.get(k);
  if (v.IsScalar() && v.Scalar() == "thinnest") return Thickness{0.0, true};
  return Thickness{as_double(v, s.path(k)), false};
}

std::optional<Wall> read_wall(const Section& s, BaffleType type) {
  if (!s.has("wall")) return std::nullopt;
  const std::string text = as_string(s.get("wall"), s.path("wall"));
  const auto allowed = allowed_walls(type, s.has("span"));
  const auto wall = parse_wall(text);
  if (!wall || std::find(allowed.begin(), allowed.end(), *wall) == allowed.end()) {
    std::vector<const char*> names;
    for (Wall w : allowed) names.push_back(to_string(w));
    fail(fmt::format("{} = '{}': expected one of {}", s.path("wall"), text, fmt::join(names, ", ")));
  }
  return wall;
}

// 'x' of a type with several vertical plates: a list of their positions.
std::optional<std::vector<double>> read_positions(const Section& s, std::size_t count) {
  if (!s.has("x")) return std::nullopt;
  const YAML::Node list = s.get("x");
  if (!list.IsSequence() || list.size() != count)
    bad_type(s.path("x"), list, fmt::format("a list of {} numbers", count).c_str());
  std::vector<double> xs;
  for (std::size_t k = 0; k < count; ++k) xs.push_back(as_double(list[k], item(s.path("x"), k)));
  return xs;
}

std::optional<std::vector<LinePlate>> read_line_plates(const Section& s) {
  if (!s.has("plates")) return std::nullopt;
  const YAML::Node list = sequence(s.get("plates"), s.path("plates"));
  std::vector<LinePlate> plates;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string path = item(s.path("plates"), k);
    Section ps(list[k], path, {"from", "to", "thickness"});
    for (const char* key : {"from", "to"})
      if (!ps.has(key)) fail(fmt::format("{}: missing '{}'", path, key));
    plates.push_back({read_point(ps.get("from"), ps.path("from")), read_point(ps.get("to"), ps.path("to")),
                      read_number(ps, "thickness")});
  }
  return plates;
}

std::size_t position_count(BaffleType type) {
  switch (type) {
    case BaffleType::double_T:
    case BaffleType::double_vertical_horizontal: return 2;
    case BaffleType::triple_vertical: return 3;
    default: return 0;
  }
}

// The name and type of baffle i; the label messages name it by.
BaffleType read_type(const YAML::Node& n, std::size_t i, BaffleSpec& b, std::string& label) {
  const std::string path = item("baffles", i);
  if (!n.IsMap()) bad_type(path, n, "a map with a 'type' and its parameters");
  if (n["name"]) b.name = as_name(n["name"], path + ".name");
  label = fmt::format("{} ({})", path, b.name.empty() ? fmt::format("b{}", i) : b.name);
  if (!n["type"]) fail(fmt::format("{}: missing 'type' ({})", label, baffle_type_list()));
  const std::string text = as_string(n["type"], label + ".type");
  const auto type = parse_baffle_type(text);
  if (!type) fail(fmt::format("{}.type = '{}': unknown baffle type ({})", label, text, baffle_type_list()));
  return *type;
}

BaffleSpec read_baffle(const YAML::Node& n, std::size_t i) {
  BaffleSpec b;
  std::string label;
  b.type = read_type(n, i, b, label);
  const Section s(n, label, baffle_keys(b.type));
  if (const std::size_t count = position_count(b.type)) b.xs = read_positions(s, count);
  else b.x = read_number(s, "x");
  b.spacing = read_number(s, "spacing");
  b.centre = read_number(s, "centre");
  b.y = read_number(s, "y");
  b.height = read_number(s, "height");
  b.length = read_number(s, "length");
  b.top_width = read_number(s, "top_width");
  b.horizontal_y = read_number(s, "horizontal_y");
  b.horizontal_length = read_number(s, "horizontal_length");
  b.thickness = read_thickness(s, "thickness");
  b.top_thickness = read_thickness(s, "top_thickness");
  b.wall = read_wall(s, b.type);
  b.span = read_point(s, "span");
  b.from = read_point(s, "from");
  b.to = read_point(s, "to");
  b.plates = read_line_plates(s);
  return b;
}

// ---- overrides ----------------------------------------------------------------

std::vector<std::string> split_key(const std::string& key, const std::string& override_text) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part(trim(std::string_view(key).substr(start, dot == std::string::npos ? std::string::npos : dot - start)));
    if (part.empty()) fail(fmt::format("override '{}': empty key component (expected key.path=value)", override_text));
    parts.push_back(part);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

// Walks (creating maps where setting) to the parent of the last key. Nodes are
// passed by value: yaml-cpp's Node::operator= would overwrite the referenced
// node instead of rebinding, so recursion keeps each level's handle separate.
void set_path(YAML::Node node, const std::vector<std::string>& parts, std::size_t i, const YAML::Node& value,
              const std::string& override_text) {
  const std::string& key = parts[i];
  const std::string so_far = fmt::format("{}", fmt::join(parts.begin(), parts.begin() + static_cast<std::ptrdiff_t>(i) + 1, "."));
  if (i + 1 == parts.size()) {
    if (value.IsNull()) {
      node.remove(key);
    } else {
      node[key] = value;
    }
    return;
  }
  const YAML::Node& cnode = node;  // const lookup: no placeholder entry for a missing key
  const YAML::Node existing = cnode[key];
  if (!existing || existing.IsNull()) {
    if (value.IsNull()) return;  // removing below a missing map: nothing to do
    node[key] = YAML::Node(YAML::NodeType::Map);
  } else if (!existing.IsMap()) {
    fail(fmt::format("override '{}': '{}' is not a map", override_text, so_far));
  }
  set_path(node[key], parts, i + 1, value, override_text);
}

}  // namespace

const char* to_string(MotionKind kind) {
  switch (kind) {
    case MotionKind::none: return "none";
    case MotionKind::roll: return "roll";
    case MotionKind::sway: return "sway";
    case MotionKind::table: return "table";
  }
  return "?";
}

std::optional<MotionKind> parse_motion_kind(const std::string& text) {
  for (MotionKind k : {MotionKind::none, MotionKind::roll, MotionKind::sway, MotionKind::table})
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
  if (sc.time.dt > 0) {
    const double h = sc.physics.h_factor * sc.dx;
    const double limit = sc.time.cfl * h / sc.physics.c0;
    if (sc.time.dt > limit) {
      // The default dt suits the default c0 and dx; say so when another c0 or dx breaks it.
      const YAML::Node time_node = top.get("time");
      const bool dt_given = top.has("time") && time_node["dt"];
      fail(fmt::format("time.dt = {}: exceeds the CFL limit cfl*h/c0 = {:.4g} s (h = {}*dx){}", num(sc.time.dt), limit,
                       num(sc.physics.h_factor),
                       dt_given ? "" : "; this is the default dt: set time.dt smaller or to 'adaptive'"));
    }
  }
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
