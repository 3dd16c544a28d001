#pragma once
#include <cstdint>
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>
#include "geometry/input_error.hpp"
#include "sph/config.hpp"
#include "sph/motion.hpp"

namespace YAML { class Node; }

namespace geometry {

// A scene file that cannot be used. what() is one line naming the key path and
// the offending value, e.g. "scene: resolution.dx = -0.01: must be > 0".
class SceneError : public InputError {
 public:
  using InputError::InputError;
};

struct TankSpec {
  double length = 1.2, height = 0.6;
  int wall_layers = 4;
};

// Fluid: either a filling depth or explicit rectangles [x0, y0, x1, y1] (tank frame).
struct FluidSpec {
  std::optional<double> depth;
  std::vector<std::array<double, 4>> blocks;
};

enum class MotionKind { none, roll, sway, table, irregular };
const char* to_string(MotionKind kind);
std::optional<MotionKind> parse_motion_kind(const std::string& text);

// The peak window's default start, in periods of the excitation: a quarter
// period, so that the first crest counts (docs/peaks.md).
inline constexpr double kDefaultPeakSkipPeriods = 0.25;

// An ensemble: replicas of one scene that differ only by a seeded jitter of
// the initial fluid positions, far below any physical scale, so that the
// spread of chaotic impact peaks can be measured (docs/ensembles.md).
// `replica` picks one member; a scene without it is the unperturbed run.
struct EnsembleSpec {
  int replicas = 1;                      // ensemble.replicas: members a study or run expands the scene into
  std::uint64_t seed = 1;                // ensemble.seed
  double jitter = 1.0e-4;                // ensemble.jitter: largest displacement, in dx, per coordinate
  int replica = -1;                      // ensemble.replica: this member (0 .. replicas-1); -1 = not perturbed
  bool perturbed() const { return replica >= 0; }
};

// An irregular motion (motion.type: irregular; docs/scenes.md, "Irregular
// motion"): a seeded synthesis of a JONSWAP motion spectrum, or of a JONSWAP
// sea through the ship's linear roll response. Inputs are at the scale
// `scale` states (Froude lambda; 1 = model scale); the run is at model scale.
enum class IrregularForm { motion_spectrum, sea_state };
struct IrregularSpec {
  sph::MotionDof dof = sph::MotionDof::roll;  // motion.dof
  IrregularForm form = IrregularForm::motion_spectrum;
  double significant_amplitude = 0.0;  // motion.spectrum.significant_amplitude = 2 sqrt(m0): roll deg, sway m
  double peak_period = 0.0;            // motion.spectrum.peak_period, or motion.sea.tp: s
  double gamma = 3.3;                  // motion.spectrum.gamma or motion.sea.gamma: JONSWAP peak enhancement
  double hs = 0.0;                     // motion.sea.hs: significant wave height, m
  double roll_period = 0.0;            // motion.ship.roll_period: the ship's natural roll period, s
  double damping = 0.0;                // motion.ship.damping: roll damping, fraction of critical
  std::uint64_t seed = 1;              // motion.seed
  int components = 400;                // motion.components
  double scale = 1.0;                  // motion.scale: Froude scale lambda
};

struct MotionSpec {
  MotionKind type = MotionKind::none;
  double amplitude_deg = 0.0;            // roll
  double amplitude = 0.0;                // sway, m
  double omega = 0.0;                    // rad/s
  double phase_deg = 0.0;
  double ramp = 0.0;                     // roll, sway: periods over which the amplitude builds up; 0 = none
  std::optional<std::array<double, 2>> centre;  // roll centre, tank frame; default tank centre
  std::filesystem::path file;            // table: CSV t, roll_deg, sway, heave (absolute after loading)
  IrregularSpec irregular;               // type irregular; ramp is then in peak periods
};

struct ProbeDef {
  std::string name;
  double x = 0.0, y = 0.0;
  double diameter = 0.0;   // probes[].diameter: sensing face, m (0: a point; docs/peaks.md, "Sensors")
  double rate_hz = 0.0;    // probes[].rate_hz: sampling rate of an integrating sensor (0: instantaneous samples)
};

struct GaugeDef {
  std::string name;
  double x = 0.0;
};

struct OutputSpec {
  double snapshot_every = 0.0;           // s; 0 = no snapshots
  std::vector<std::string> formats = {"vtp"};   // snapshot formats: vtp, csv
  double probe_every = 5.0e-4;           // s between probe/gauge/load samples
};

// Reference data for one probe: peak values (one per excitation period) and/or a
// time series CSV (t, value).
struct ReferenceSpec {
  std::vector<double> peaks;
  std::filesystem::path series;
};

// One plate of a baffle: an axis-aligned solid rectangle in the tank frame (m).
// Its surfaces sit at these nominal coordinates at any dx; the dummy particles
// fill it half a spacing inside (geometry/layout.hpp).
struct Plate {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  bool upright = true;                      // long axis vertical: the thickness is the x extent
  std::string role = "plate";               // "vertical", "top", "horizontal", "hanging", ... (messages, drawings)
  std::string thickness_key = "thickness";  // the baffle parameter that sets the thickness (messages)
  std::string length_key = "height";        // ... and the one that sets the length

  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
  double thickness() const { return upright ? width() : height(); }
  double length() const { return upright ? height() : width(); }
};

// A baffle: one rigid body of one or more plates moving with the tank, with one
// load (`<name>_fx`, `<name>_fy` in loads.csv). Plates of one baffle may touch or
// overlap: they are joined. docs/geometry.md lists the types and their parameters.
struct Baffle {
  std::string name;   // "b<index>" unless given
  std::string type;   // vertical, T, horizontal, hanging, double_T, vertical_horizontal,
                      // double_vertical_horizontal, triple_vertical, plate, plates
  std::vector<Plate> plates;
  // The numeric parameters as used, defaults filled in (for reports and drawings).
  std::vector<std::pair<std::string, double>> params;
};

// One scene struct holds every physical constant and scene parameter.
struct Scene {
  std::string name;                      // from the file name or the study case
  TankSpec tank;
  FluidSpec fluid;
  double dx = 0.006;
  sph::TimeControl time;
  sph::Physics physics;
  MotionSpec motion;
  std::vector<ProbeDef> probes = {{"P1", 1.17, 0.0}, {"P3", 1.2, 0.15}};
  std::vector<GaugeDef> gauges;
  OutputSpec output;
  std::map<std::string, ReferenceSpec> reference;
  double probe_min_support = 0.1;
  double peak_filter_hz = 10.0;          // measurement.peak_filter_hz: low-pass cut-off for filtered peaks (0 = none)
  double peak_min_rise = 0.25;           // measurement.peak_min_rise (docs/peaks.md)
  double peak_skip_periods = kDefaultPeakSkipPeriods;  // measurement.peak_skip_periods: no peak before this many periods
  double peak_from = 0.0;                // measurement.peak_from: nor before this time, s
  // Irregular records (docs/peaks.md, "Impact events"; docs/extremes.md).
  double event_threshold = 1.0;          // measurement.event_threshold: events above the record mean + this x its sd
  double event_separation = 0.0;         // measurement.event_separation: s below the threshold that part two events; 0 = half the first natural period
  double exposure_hours = 3.0;           // measurement.exposure_hours: the design values' exposure, h (full scale where motion.scale is set)
  double design_probability = 0.1;       // measurement.design_probability: the design level is exceeded with this probability in the exposure
  int health_every = 20;
  bool guard_solids = true;              // health.guard_solids: put fluid found inside a solid back (docs/solver.md)
  double leak_tolerance = 1.0;           // health.leak_tolerance: dx beyond a wall surface that counts as a leak (docs/solver.md)
  double density_band = 0.2;             // health.density_band: |rho/rho0 - 1| that stops the run
  EnsembleSpec ensemble;
  std::vector<Baffle> baffles;           // body i + 1 of the built problem (the tank is body 0)
};

// What a scene allows but an engineer should hear about, one line each (an
// irregular run too short for its statistics). Empty for most scenes.
std::vector<std::string> scene_warnings(const Scene& scene);

// Parse a YAML scene. Unknown keys, missing required keys, wrong types and
// impossible or inconsistent values throw SceneError naming the key path and
// value. base_dir resolves relative file paths (motion table, reference series).
Scene parse_scene(const YAML::Node& root, const std::filesystem::path& base_dir);

// Apply "key.path=value" overrides (value parsed as YAML) to a document.
void apply_overrides(YAML::Node& root, const std::vector<std::string>& overrides);

// A scene file's document with overrides applied, unparsed: what load_scene
// parses, and what rank 0 sends a worker to parse (studies/cluster.hpp).
YAML::Node load_scene_document(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

// Load a scene file, apply overrides, parse and validate.
Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

// The step a run plans with: time.dt, or for an adaptive step its acoustic
// limit cfl h / c0 (the largest it takes). What run-size checks and cost
// estimates count steps by.
double planned_dt(const Scene& s);

// The inward normal of the tank wall a probe at (x, y) sits on (within
// 1e-9 m of it), {0, 0} for a probe inside the liquid. One rule for the
// probe's reading side (build.cpp) and for where a sensing face fits.
std::array<double, 2> probe_wall_normal(double x, double y, const TankSpec& tank);

}  // namespace geometry
