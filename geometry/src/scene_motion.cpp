// The scene's motion section: the forced roll, sway, motion table or
// irregular motion, and the walls' speed against the speed of sound.
#include "scene_parts.hpp"

#include <yaml-cpp/yaml.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "geometry/build.hpp"
#include "geometry/motion_table.hpp"
#include "geometry/sea_state.hpp"

namespace geometry::scene_parts {

namespace {

// The farthest tank corner from the roll centre: what turns a roll rate into the walls' largest speed.
double corner_reach(const MotionSpec& m, const TankSpec& tank) {
  const double L = tank.length, H = tank.height;
  const double cx = m.centre ? (*m.centre)[0] : 0.5 * L, cy = m.centre ? (*m.centre)[1] : 0.5 * H;
  double reach = 0.0;
  for (const double x : {0.0, L})
    for (const double y : {0.0, H}) reach = std::max(reach, std::hypot(x - cx, y - cy));
  return reach;
}

// The walls' largest speed must stay below the speed of sound c0: a weakly
// compressible model needs flow speeds of about c0/10 (the paper's rule),
// and a wall at Mach 1 is an input error, not a sloshing case.
// `table` is the motion table, already read, for motion type 'table'.
void check_wall_speed(const MotionSpec& m, const TankSpec& tank, double c0, const sph::MotionTable* table) {
  const double reach = corner_reach(m, tank);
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

// motion.type irregular: the spectrum (motion.spectrum) or the sea and the
// ship (motion.sea, motion.ship), each key range-checked where it is read.
void parse_irregular(const Section& s, IrregularSpec& irr) {
  std::string dof = irr.dof == sph::MotionDof::roll ? "roll" : "sway";
  s.read("dof", dof);
  if (dof != "roll" && dof != "sway") fail(fmt::format("motion.dof = '{}': unknown (roll or sway)", dof));
  irr.dof = dof == "roll" ? sph::MotionDof::roll : sph::MotionDof::sway;
  if (s.has("spectrum") == s.has("sea"))
    fail(s.has("sea") ? "motion.spectrum, motion.sea: give one of the two forms, not both"
                      : "motion.spectrum: required for motion type 'irregular' (or motion.sea with motion.ship)");
  auto gamma_ok = [](const std::string& path, double g) {
    if (!(g >= 1.0)) bad_value(path, g, "must be >= 1 (1 is the Pierson-Moskowitz shape; 3.3 the mean JONSWAP)");
  };
  if (s.has("spectrum")) {
    if (s.has("ship")) fail("motion.ship: belongs to the sea-state form (motion.sea); the spectrum form states the motion");
    irr.form = IrregularForm::motion_spectrum;
    Section sp(s.get("spectrum"), "motion.spectrum", {"significant_amplitude", "peak_period", "gamma"});
    irr.significant_amplitude = as_double(sp.required("significant_amplitude"), sp.path("significant_amplitude"));
    irr.peak_period = as_double(sp.required("peak_period"), sp.path("peak_period"));
    sp.read("gamma", irr.gamma);
    if (!(irr.significant_amplitude > 0))
      bad_value(sp.path("significant_amplitude"), irr.significant_amplitude,
                irr.dof == sph::MotionDof::roll ? "must be > 0 (degrees, 2 sqrt(m0))" : "must be > 0 (m, 2 sqrt(m0))");
    if (irr.dof == sph::MotionDof::roll && !(irr.significant_amplitude < 45))
      bad_value(sp.path("significant_amplitude"), irr.significant_amplitude,
                "must be below 45 degrees (a record's largest roll is about twice its significant amplitude)");
    if (!(irr.peak_period > 0)) bad_value(sp.path("peak_period"), irr.peak_period, "must be > 0 s");
    gamma_ok(sp.path("gamma"), irr.gamma);
  } else {
    if (irr.dof != sph::MotionDof::roll)
      fail("motion.dof = 'sway': the sea-state form drives roll (a linear roll oscillator); state a sway motion "
           "with motion.spectrum");
    if (!s.has("ship")) fail("motion.ship: required with motion.sea (the ship's roll_period and damping)");
    irr.form = IrregularForm::sea_state;
    Section sea(s.get("sea"), "motion.sea", {"hs", "tp", "gamma"});
    irr.hs = as_double(sea.required("hs"), sea.path("hs"));
    irr.peak_period = as_double(sea.required("tp"), sea.path("tp"));
    sea.read("gamma", irr.gamma);
    if (!(irr.hs > 0)) bad_value(sea.path("hs"), irr.hs, "must be > 0 m");
    if (!(irr.peak_period > 0)) bad_value(sea.path("tp"), irr.peak_period, "must be > 0 s");
    gamma_ok(sea.path("gamma"), irr.gamma);
    Section ship(s.get("ship"), "motion.ship", {"roll_period", "damping"});
    irr.roll_period = as_double(ship.required("roll_period"), ship.path("roll_period"));
    irr.damping = as_double(ship.required("damping"), ship.path("damping"));
    if (!(irr.roll_period > 0)) bad_value(ship.path("roll_period"), irr.roll_period, "must be > 0 s");
    if (!(irr.damping > 0 && irr.damping < 1))
      bad_value(ship.path("damping"), irr.damping, "must be in (0, 1) (a fraction of critical damping)");
  }
  if (s.has("seed")) {
    const double seed = as_double(s.get("seed"), s.path("seed"));
    if (!(seed >= 0 && seed < 0x1.0p53 && seed == std::floor(seed)))
      bad_value(s.path("seed"), seed, "must be a whole number >= 0");
    irr.seed = static_cast<std::uint64_t>(seed);
  }
  s.read("components", irr.components);
  if (irr.components < 10 || irr.components > 100000)
    bad_value(s.path("components"), irr.components, "must be in [10, 100000]");
  s.read("scale", irr.scale);
  if (!(irr.scale > 0)) bad_value(s.path("scale"), irr.scale, "must be > 0 (the Froude scale lambda; 1 = model scale)");
}

// The key an irregular record's size is stated by, and its value.
const char* s_key(const IrregularSpec& irr) {
  return irr.form == IrregularForm::motion_spectrum ? "motion.spectrum.significant_amplitude" : "motion.sea.hs";
}
double s_val(const IrregularSpec& irr) {
  return irr.form == IrregularForm::motion_spectrum ? irr.significant_amplitude : irr.hs;
}

}  // namespace

// The realised record of an irregular scene against the run: the peak period
// against the probe interval, and the record's largest roll and wall speed
// over the run, for the realisation this scene runs (its ensemble member).
void check_irregular(const Scene& sc) {
  const MotionSpec& m = sc.motion;
  if (m.type != MotionKind::irregular) return;
  const IrregularSpec& irr = m.irregular;
  const char* tp_key = irr.form == IrregularForm::motion_spectrum ? "motion.spectrum.peak_period" : "motion.sea.tp";
  const double tp = sea::model_peak_period(m, sc.physics.g);
  if (!(tp >= 4.0 * sc.output.probe_every))
    bad_value(tp_key, irr.peak_period,
              fmt::format("the model-scale peak period {:.4g} s is shorter than 4 output intervals (output.probe_every "
                          "= {} s)",
                          tp, num(sc.output.probe_every)));
  // Bounds first: |sum a sin| <= sum |a|, and the ramp's envelope adds at
  // most r' sum |a| to the rate. Only a scene that fails them is scanned.
  const std::vector<sph::MotionComponent> parts = sea::realised_components(m, sc.physics.g, sc.ensemble.replica);
  double f_max = 0.0, df_max = 0.0, w_max = 0.0;
  for (const auto& c : parts) {
    f_max += std::abs(c.amplitude);
    df_max += std::abs(c.amplitude * c.omega);
    w_max = std::max(w_max, c.omega);
  }
  if (m.ramp > 0) df_max += 2.0 / (m.ramp * tp) * f_max;
  const double reach = corner_reach(m, sc.tank);
  const bool roll = irr.dof == sph::MotionDof::roll;
  if ((roll && !(f_max < 0.5 * std::numbers::pi)) || !((roll ? reach : 1.0) * df_max < sc.physics.c0)) {
    // The record itself, as the run will see it (ramp included): 20 samples
    // in the fastest component's period find its maxima to within 1.3 %, and
    // never finer than the run's own step, which samples it no finer either.
    const auto motion = make_motion(sc);
    const double step = std::max(2.0 * std::numbers::pi / (20.0 * w_max), planned_dt(sc));
    const double work = sc.time.end / step * static_cast<double>(parts.size());
    if (work > 1e9)  // seconds of checking at most, for a record that its bound already puts near 90 deg or c0
      bad_value(s_key(irr), s_val(irr),
                fmt::format("the record's bound (roll {:.3g} deg, wall speed {:.3g} m/s) is too close to 90 deg or "
                            "physics.c0 = {} m/s to accept unchecked, and {:.3g} samples x components are too many "
                            "to check",
                            f_max * 180.0 / std::numbers::pi, (roll ? reach : 1.0) * df_max, num(sc.physics.c0), work));
    f_max = df_max = 0.0;
    const long n = static_cast<long>(sc.time.end / step);
    for (long k = 0; k <= n; ++k) {
      const sph::RigidState st = motion->state(static_cast<double>(k) * step);
      f_max = std::max(f_max, std::abs(roll ? st.theta : st.d.x));
      df_max = std::max(df_max, std::abs(roll ? st.omega : st.dv.x));
    }
  }
  const char* a_key = s_key(irr);
  const double a_val = s_val(irr);
  if (roll && !(f_max < 0.5 * std::numbers::pi))
    bad_value(a_key, a_val, fmt::format("the realised record rolls to {:.3g} deg, not below 90", f_max * 180.0 / std::numbers::pi));
  const double speed = roll ? df_max * reach : df_max;
  if (!(speed < sc.physics.c0))
    bad_value(a_key, a_val,
              fmt::format("the realised record moves the walls at up to {:.3g} m/s, not below the speed of sound "
                          "physics.c0 = {} m/s",
                          speed, num(sc.physics.c0)));
}

// Every motion key is accepted whatever the type (so `--set motion.type=none`
// works on a rolling scene); only the keys the type uses are range-checked.
// The wall speed check needs the tank and c0, so tank and physics come first.
void parse_motion(const YAML::Node& n, const fs::path& base_dir, const TankSpec& tank, double c0, MotionSpec& m) {
  Section s(n, "motion", {"type", "amplitude_deg", "amplitude", "omega", "phase_deg", "ramp", "centre", "file", "dof",
                          "spectrum", "sea", "ship", "seed", "components", "scale"});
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
  if (!kind) fail(fmt::format("motion.type = '{}': unknown (none, roll, sway, table or irregular)", type));
  m.type = *kind;
  if (m.type == MotionKind::none) return;
  if (m.ramp < 0) bad_value(s.path("ramp"), m.ramp, "must be >= 0 (periods; 0 = the impulsive start)");
  if (m.type == MotionKind::irregular) {
    parse_irregular(s, m.irregular);  // the record's roll and wall speed: check_irregular, once the run is known
    return;
  }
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

namespace geometry {

std::vector<std::string> scene_warnings(const Scene& sc) {
  std::vector<std::string> w;
  if (sc.motion.type == MotionKind::irregular) {
    // 20 peak periods hold some 20-40 impact events: fewer and a tail fit has little to rest on.
    const double tp = sea::model_peak_period(sc.motion, sc.physics.g);
    const double periods = sc.time.end / tp;
    if (periods < 20)
      w.push_back(fmt::format("time.end = {} s: {:.3g} peak periods of the irregular motion (under 20), so its "
                              "statistics rest on few events",
                              scene_parts::num(sc.time.end), periods));
  }
  return w;
}

}  // namespace geometry
