#include "studies/scene_record.hpp"

#include <cstdint>
#include <fstream>
#include <iterator>
#include <fmt/format.h>

namespace studies {

std::string fnv1a_hex(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

namespace {

std::string file_hash(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) return "missing";
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return fnv1a_hex(bytes);
}

}  // namespace

nlohmann::json scene_record(const geometry::Scene& s) {
  using nlohmann::json;
  // nlohmann::json objects keep keys sorted, so the text is canonical.
  json r;
  r["name"] = s.name;
  r["tank"] = {{"length", s.tank.length}, {"height", s.tank.height}, {"wall_layers", s.tank.wall_layers}};
  json fluid;
  fluid["depth"] = s.fluid.depth ? json(*s.fluid.depth) : json(nullptr);
  fluid["blocks"] = s.fluid.blocks;
  r["fluid"] = fluid;
  r["dx"] = s.dx;
  r["time"] = {{"end", s.time.end}, {"dt", s.time.dt}, {"cfl", s.time.cfl}, {"force_cfl", s.time.force_cfl}};
  // The viscous criterion acts only on an adaptive step; a fixed-step scene's
  // hash does not depend on it.
  if (s.time.dt <= 0) r["time"]["viscous_cfl"] = s.time.viscous_cfl;
  const auto& p = s.physics;
  r["physics"] = {{"rho0", p.rho0},
                  {"c0", p.c0},
                  {"gamma", p.gamma},
                  {"alpha", p.alpha},
                  {"g", p.g},
                  {"h_factor", p.h_factor},
                  {"shepard_every", p.shepard_every},
                  {"shepard_walls", p.shepard_walls},
                  {"wall_tension", p.wall_tension},
                  {"delta", p.delta},
                  {"clamp_wall_pressure", p.clamp_wall_pressure},
                  {"wall_pressure_min", p.wall_pressure_min}};
  json m = {{"type", geometry::to_string(s.motion.type)},
            {"amplitude_deg", s.motion.amplitude_deg},
            {"amplitude", s.motion.amplitude},
            {"omega", s.motion.omega},
            {"phase_deg", s.motion.phase_deg}};
  // Only when set: scenes of the paper's model keep the hashes of their finished runs.
  if (p.plate_no_penetration) r["physics"]["plate_no_penetration"] = true;
  // Only the new default is recorded: runs finished with the paper's filter
  // keep their hashes under shepard_form: paper, and are rerun under the
  // default, whose results differ (docs/solver.md, "Shepard filter").
  if (p.shepard_form != sph::ShepardForm::paper) {
    r["physics"]["shepard_form"] = sph::to_string(p.shepard_form);
    r["physics"]["shepard_surface"] = p.shepard_surface;
  }
  m["centre"] = s.motion.centre ? json(*s.motion.centre) : json(nullptr);
  // Only when set: the scenes without a ramp keep the hashes of their finished runs.
  if (s.motion.ramp > 0) m["ramp"] = s.motion.ramp;
  if (s.motion.type == geometry::MotionKind::table) m["table_hash"] = file_hash(s.motion.file);
  r["motion"] = m;
  json probes = json::array();
  for (const auto& q : s.probes) {
    json e = {{"name", q.name}, {"x", q.x}, {"y", q.y}};
    // Only when set: point probes keep the hashes of their finished runs.
    if (q.diameter > 0) e["diameter"] = q.diameter;
    if (q.rate_hz > 0) e["rate_hz"] = q.rate_hz;
    probes.push_back(e);
  }
  r["probes"] = probes;
  json gauges = json::array();
  for (const auto& g : s.gauges) gauges.push_back({{"name", g.name}, {"x", g.x}});
  r["gauges"] = gauges;
  r["output"] = {{"snapshot_every", s.output.snapshot_every},
                 {"formats", s.output.formats},
                 {"probe_every", s.output.probe_every}};
  json ref = json::object();
  for (const auto& [name, rs] : s.reference) {
    json e = {{"peaks", rs.peaks}};
    if (!rs.series.empty()) e["series_hash"] = file_hash(rs.series);
    ref[name] = e;
  }
  r["reference"] = ref;
  r["measurement"] = {{"probe_min_support", s.probe_min_support},
                      {"peak_filter_hz", s.peak_filter_hz},
                      {"peak_min_rise", s.peak_min_rise}};
  // Only when set: the scenes with the default window keep their hashes.
  if (s.peak_skip_periods != geometry::kDefaultPeakSkipPeriods) r["measurement"]["peak_skip_periods"] = s.peak_skip_periods;
  if (s.peak_from > 0) r["measurement"]["peak_from"] = s.peak_from;
  r["health"] = {{"every", s.health_every}, {"leak_tolerance", s.leak_tolerance}, {"density_band", s.density_band}};
  // The guard moves nothing in a run the health check would not have stopped,
  // so a completed run is the same with it as without: only turning it off
  // (where runs then stop) enters the hash, and hashes from before the guard
  // stay valid for completed runs.
  if (!s.guard_solids) r["health"]["guard_solids"] = false;
  // A member of an ensemble is its own run; the ensemble's size is not part
  // of it (member k of 5 is member k of 8), and an unperturbed scene keeps
  // the hash it had before ensembles.
  if (s.ensemble.perturbed())
    r["ensemble"] = {{"seed", s.ensemble.seed}, {"jitter", s.ensemble.jitter}, {"replica", s.ensemble.replica}};
  json baffles = json::array();
  for (const auto& b : s.baffles) {
    json plates = json::array();
    for (const auto& pl : b.plates) plates.push_back({pl.x0, pl.y0, pl.x1, pl.y1});
    baffles.push_back({{"name", b.name}, {"type", b.type}, {"plates", plates}});
  }
  r["baffles"] = baffles;
  return r;
}

std::string scene_hash(const geometry::Scene& scene) { return fnv1a_hex(scene_record(scene).dump()); }

}  // namespace studies
