// How a run is recorded, guarded and repeated: output, health and ensemble
// sections.
#include "scene_parts.hpp"

#include <yaml-cpp/yaml.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>

namespace geometry::scene_parts {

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

}  // namespace geometry::scene_parts
