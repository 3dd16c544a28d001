// What a scene measures and against what: probes, gauges (one namespace of
// names), the reference data and the measurement section (peaks, filters).
#include "scene_parts.hpp"

#include <yaml-cpp/yaml.h>
#include <fmt/format.h>

#include <algorithm>

namespace geometry::scene_parts {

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
            {"probe_min_support", "peak_filter_hz", "peak_min_rise", "peak_skip_periods", "peak_from", "event_threshold",
             "event_separation", "exposure_hours", "design_probability"});
  double& min_support = sc.probe_min_support;
  s.read("probe_min_support", min_support);
  s.read("peak_filter_hz", sc.peak_filter_hz);
  s.read("peak_min_rise", sc.peak_min_rise);
  s.read("peak_skip_periods", sc.peak_skip_periods);
  s.read("peak_from", sc.peak_from);
  s.read("event_threshold", sc.event_threshold);
  s.read("event_separation", sc.event_separation);
  s.read("exposure_hours", sc.exposure_hours);
  s.read("design_probability", sc.design_probability);
  if (!(sc.event_threshold >= 0 && sc.event_threshold <= 10))
    bad_value(s.path("event_threshold"), sc.event_threshold, "must be in [0, 10] (standard deviations above the mean)");
  if (!(sc.event_separation >= 0 && sc.event_separation < sc.time.end))
    bad_value(s.path("event_separation"), sc.event_separation,
              fmt::format("must be in [0, time.end = {} s) (0 = half the first natural period)", num(sc.time.end)));
  if (!(sc.exposure_hours > 0 && sc.exposure_hours <= 1e6))
    bad_value(s.path("exposure_hours"), sc.exposure_hours, "must be in (0, 1e6] (hours)");
  if (!(sc.design_probability > 0 && sc.design_probability < 1))
    bad_value(s.path("design_probability"), sc.design_probability, "must be in (0, 1)");
  if (sc.peak_skip_periods < 0)
    bad_value(s.path("peak_skip_periods"), sc.peak_skip_periods, "must be >= 0 (periods of the excitation)");
  if (sc.peak_from < 0) bad_value(s.path("peak_from"), sc.peak_from, "must be >= 0 (s)");
  if (sc.peak_from >= sc.time.end)
    bad_value(s.path("peak_from"), sc.peak_from, fmt::format("must be before time.end = {} s", num(sc.time.end)));
  if (min_support <= 0 || min_support >= 1) bad_value(s.path("probe_min_support"), min_support, "must be in (0, 1)");
  if (sc.peak_filter_hz < 0) bad_value(s.path("peak_filter_hz"), sc.peak_filter_hz, "must be >= 0 (0 = no filter)");
  if (sc.peak_min_rise <= 0 || sc.peak_min_rise >= 1) bad_value(s.path("peak_min_rise"), sc.peak_min_rise, "must be in (0, 1)");
}

}  // namespace geometry::scene_parts
