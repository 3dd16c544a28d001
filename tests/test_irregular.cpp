// Irregular motion: the target spectra, the seeded synthesis against its
// target (Welch), reproducibility, the realised record written and replayed,
// and the scene keys' one-line errors.
#include <catch2/catch.hpp>

#include "support.hpp"
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <numbers>
#include <string>
#include <vector>

#include "geometry/build.hpp"
#include "geometry/motion_table.hpp"
#include "geometry/scene.hpp"
#include "geometry/sea_state.hpp"
#include "studies/motion_record.hpp"
#include "studies/scene_record.hpp"
#include "studies/spectrum.hpp"

namespace fs = std::filesystem;
using geometry::SceneError;

namespace {

constexpr double kPi = std::numbers::pi;

geometry::Scene parse(const std::string& yaml) { return geometry::parse_scene(YAML::Load(yaml), fs::temp_directory_path()); }

// The paper's tank at 30 % filling, an hour long: the record, not the run, is tested here.
std::string irregular_scene(const std::string& motion, double end = 3600.0) {
  return "tank: {length: 1.2, height: 0.6}\nfluid: {depth: 0.18}\nresolution: {dx: 0.02}\ntime: {end: " +
         std::to_string(end) + "}\nmotion: " + motion + "\n";
}

const char* kRollSpectrum = "{type: irregular, dof: roll, spectrum: {significant_amplitude: 4, peak_period: 1.8717}}";
// A ship in a full-scale sea at scale 1:40: Hs 3 m, Tp 11 s; natural roll period 11.8 s, 5 % damping.
const char* kSeaState =
    "{type: irregular, sea: {hs: 3.0, tp: 11.0}, ship: {roll_period: 11.8, damping: 0.05}, scale: 40}";

// The record of a scene's motion sampled every dt over [0, end].
std::vector<double> record(const geometry::Scene& s, double dt) {
  const auto motion = geometry::make_motion(s);
  std::vector<double> x;
  const long n = static_cast<long>(s.time.end / dt);
  x.reserve(static_cast<std::size_t>(n) + 1);
  for (long k = 0; k <= n; ++k) {
    const sph::RigidState st = motion->state(static_cast<double>(k) * dt);
    x.push_back(s.motion.irregular.dof == sph::MotionDof::roll ? st.theta : st.d.x);
  }
  return x;
}

void expect_error(const std::string& yaml, std::initializer_list<std::string> fragments) {
  INFO("scene:\n" << yaml);
  try {
    parse(yaml);
    FAIL("no SceneError thrown");
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    INFO("message: " << msg);
    CHECK(msg.find('\n') == std::string::npos);
    for (const auto& f : fragments) {
      INFO("fragment: " << f);
      CHECK(msg.find(f) != std::string::npos);
    }
  }
}

}  // namespace

TEST_CASE("irregular: the JONSWAP and roll-response targets have their stated moments and peaks",
          "[irregular][fast]") {
  SECTION("the motion spectrum: m0 = (significant amplitude / 2)^2, the peak at 2 pi / Tp") {
    const geometry::Scene s = parse(irregular_scene(kRollSpectrum));
    const geometry::sea::Spectrum S = geometry::sea::target_spectrum(s.motion, s.physics.g);
    const double a = 4.0 * kPi / 180.0;
    CHECK(S.m0() == Approx(a * a / 4.0).epsilon(1e-9));
    CHECK(S.peak_omega() == Approx(2.0 * kPi / 1.8717).epsilon(1e-3));
    // gamma = 1 is the Pierson-Moskowitz shape: at equal m0 the enhancement
    // raises the peak (by about 1.9 at gamma 3.3).
    const geometry::Scene pm = parse(irregular_scene(
        "{type: irregular, spectrum: {significant_amplitude: 4, peak_period: 1.8717, gamma: 1}}"));
    const geometry::sea::Spectrum P = geometry::sea::target_spectrum(pm.motion, pm.physics.g);
    double peak_j = 0, peak_p = 0;
    for (double d : S.density) peak_j = std::max(peak_j, d);
    for (double d : P.density) peak_p = std::max(peak_p, d);
    CHECK(peak_j > 1.5 * peak_p);
  }
  SECTION("the roll response: |H| is the static wave slope far below resonance and peaks at the natural period") {
    const double g = 9.8, Tn = 11.8, zeta = 0.05, wn = 2 * kPi / Tn;
    const double w = 0.05 * wn;
    CHECK(geometry::sea::roll_rao(w, Tn, zeta, g) == Approx(w * w / g).epsilon(0.01));
    // At resonance the dynamic amplification is 1 / (2 zeta).
    CHECK(geometry::sea::roll_rao(wn, Tn, zeta, g) == Approx(wn * wn / g / (2 * zeta)).epsilon(1e-12));
  }
  SECTION("the sea-state target is the wave spectrum times |H|^2") {
    const geometry::Scene s = parse(irregular_scene(kSeaState));
    const geometry::sea::Spectrum S = geometry::sea::target_spectrum(s.motion, s.physics.g);
    const std::size_t i = S.omega.size() / 2;
    const double h = geometry::sea::roll_rao(S.omega[i], 11.8, 0.05, s.physics.g);
    const double wp = 2 * kPi / 11.0;
    // The JONSWAP's own normalisation: m0 = Hs^2 / 16 over the same grid.
    std::vector<double> shape(S.omega.size());
    double integral = 0;
    for (std::size_t k = 0; k < S.omega.size(); ++k) shape[k] = geometry::sea::jonswap_shape(S.omega[k], wp, 3.3);
    for (std::size_t k = 1; k < S.omega.size(); ++k)
      integral += 0.5 * (S.omega[k] - S.omega[k - 1]) * (shape[k] + shape[k - 1]);
    CHECK(S.density[i] == Approx(shape[i] * (9.0 / 16.0) / integral * h * h).epsilon(1e-9));
  }
}

TEST_CASE("irregular: an hour's record has its target's m0 and peak period within 3 %, in both forms",
          "[irregular][fast]") {
  // Model scale, sampled at 50 Hz (the probes' 2 kHz would change nothing but
  // the time); Welch over ~82-s Hann segments, half overlapping. Five seeds
  // each, so that one lucky realisation cannot pass the test.
  for (const char* motion : {kRollSpectrum, kSeaState}) {
    for (int seed : {1, 2, 3, 4, 5}) {
      std::string m(motion);
      m.insert(m.size() - 1, ", seed: " + std::to_string(seed));
      const geometry::Scene s = parse(irregular_scene(m));
      const double dt = 0.02;
      const std::vector<double> x = record(s, dt);
      const studies::SpectrumEstimate est = studies::welch(x, dt, 100.0);
      const double m0 = geometry::sea::target_spectrum(s.motion, s.physics.g).m0();
      const double tp = geometry::sea::model_peak_period(s.motion, s.physics.g);
      INFO(m << ": m0 " << est.m0() << " against " << m0 << ", Tp " << 2 * kPi / est.peak_omega() << " s against "
             << tp << " s, " << est.segments << " segments");
      CHECK(est.m0() == Approx(m0).epsilon(0.03));
      CHECK(2 * kPi / est.peak_omega() == Approx(tp).epsilon(0.03));
    }
  }
}

TEST_CASE("irregular: the same seed gives the same record bit for bit; another seed or member another",
          "[irregular][fast]") {
  const geometry::Scene a = parse(irregular_scene(kRollSpectrum, 60));
  const geometry::Scene b = parse(irregular_scene(kRollSpectrum, 60));
  std::string other(kRollSpectrum);
  other.insert(other.size() - 1, ", seed: 2");
  const geometry::Scene c = parse(irregular_scene(other, 60));
  geometry::Scene member = a;
  member.ensemble.replica = 0;
  const auto xa = record(a, 0.01), xb = record(b, 0.01), xc = record(c, 0.01), xm = record(member, 0.01);
  REQUIRE(xa.size() == xb.size());
  bool same = true;
  for (std::size_t k = 0; k < xa.size(); ++k) same = same && xa[k] == xb[k];
  CHECK(same);
  double dc = 0, dm = 0;
  for (std::size_t k = 0; k < xa.size(); ++k) {
    dc = std::max(dc, std::abs(xa[k] - xc[k]));
    dm = std::max(dm, std::abs(xa[k] - xm[k]));
  }
  // Independent realisations differ by the order of the record itself (significant amplitude 4 deg).
  CHECK(dc > 0.02);
  CHECK(dm > 0.02);
  // The seed is part of the scene: a finished run is not reused for another realisation.
  CHECK(studies::scene_hash(a) == studies::scene_hash(b));
  CHECK(studies::scene_hash(a) != studies::scene_hash(c));
}

TEST_CASE("irregular: the rate and acceleration are the record's derivatives, the ramp included", "[irregular][fast]") {
  std::string m(kRollSpectrum);
  m.insert(m.size() - 1, ", ramp: 3");
  const geometry::Scene s = parse(irregular_scene(m, 60));
  const auto motion = geometry::make_motion(s);
  const double h = 1e-5;
  for (double t : {0.7, 2.9, 5.3, 11.0, 30.0}) {  // inside the ramp (3 x 1.87 s) and after it
    const auto sm = motion->state(t - h), s0 = motion->state(t), sp = motion->state(t + h);
    INFO("t = " << t);
    CHECK(s0.omega == Approx((sp.theta - sm.theta) / (2 * h)).epsilon(1e-6));
    CHECK(s0.alpha == Approx((sp.omega - sm.omega) / (2 * h)).epsilon(1e-5));
  }
  CHECK(motion->state(0.0).theta == 0.0);
  CHECK(motion->state(0.0).omega == 0.0);
}

TEST_CASE("irregular: the realised record replays as a motion table", "[irregular][fast]") {
  test_support::TempDir dir("slosh_irregular_test_");
  const geometry::Scene s = parse(irregular_scene(kSeaState, 30));
  const auto motion = geometry::make_motion(s);
  const fs::path file = dir.path / "motion.csv";
  studies::write_motion_record(file, *motion, 5e-3, 30.0);
  const sph::MotionTable table = geometry::load_motion_table(file);
  REQUIRE(table.t.size() == 6001);
  CHECK(table.t.back() == Approx(30.0));
  const auto replay = sph::make_table_motion(table, motion->centre());
  double rms = 0, err = 0;
  int n = 0;
  for (double t = 1.0; t < 29.0; t += 0.0737) {
    const double a = motion->state(t).theta, b = replay->state(t).theta;
    rms += a * a;
    err = std::max(err, std::abs(a - b));
    ++n;
  }
  rms = std::sqrt(rms / n);
  // The spline through 5-ms samples of a record whose fastest component has a
  // period of ~0.5 s is exact to far below the record's size.
  CHECK(err < 1e-5 * rms);
}

TEST_CASE("irregular: bad keys are one line naming the key", "[irregular][fast]") {
  expect_error(irregular_scene("{type: irregular, spectrum: {significant_amplitude: 0, peak_period: 2}}"),
               {"motion.spectrum.significant_amplitude = 0", "must be > 0"});
  expect_error(irregular_scene("{type: irregular, sea: {hs: -1, tp: 9}, ship: {roll_period: 10, damping: 0.1}}"),
               {"motion.sea.hs = -1", "must be > 0"});
  expect_error(irregular_scene("{type: irregular, spectrum: {significant_amplitude: 2, peak_period: 0.0015}}"),
               {"motion.spectrum.peak_period = 0.0015", "4 output intervals"});
  expect_error(irregular_scene("{type: irregular, spectrum: {significant_amplitude: 2, peak_period: 2, gamma: 0.5}}"),
               {"motion.spectrum.gamma = 0.5", ">= 1"});
  expect_error(irregular_scene("{type: irregular, sea: {hs: 2, tp: 9}, ship: {roll_period: 10, damping: 1}}"),
               {"motion.ship.damping = 1", "(0, 1)"});
  expect_error(irregular_scene("{type: irregular, sea: {hs: 2, tp: 9}, ship: {roll_period: 10, damping: 0}}"),
               {"motion.ship.damping = 0", "(0, 1)"});
  expect_error(irregular_scene("{type: irregular, spectrum: {significant_amplitude: 2, peak_period: 2}, scale: 0}"),
               {"motion.scale = 0", "must be > 0"});
  expect_error(irregular_scene("{type: irregular, spectrum: {significant_amplitude: 2, peak_period: 2}, "
                               "sea: {hs: 2, tp: 9}}"),
               {"motion.spectrum, motion.sea", "not both"});
  expect_error(irregular_scene("{type: irregular}"), {"motion.spectrum: required"});
  expect_error(irregular_scene("{type: irregular, dof: sway, sea: {hs: 2, tp: 9}, ship: {roll_period: 10, damping: 0.1}}"),
               {"motion.dof = 'sway'", "motion.spectrum"});
  expect_error(irregular_scene("{type: irregular, dof: heave, spectrum: {significant_amplitude: 2, peak_period: 2}}"),
               {"motion.dof = 'heave'", "roll or sway"});
  expect_error(irregular_scene("{type: irregular, sea: {hs: 2, tp: 9}}"), {"motion.ship: required"});
  expect_error(irregular_scene("{type: irregular, spectrum: {significant_amplitude: 2, peak_period: 2, hs: 1}}"),
               {"motion.spectrum", "hs"});
  // A 3-m significant sway at a 0.2-s peak period moves the walls at some 100 m/s.
  expect_error(irregular_scene("{type: irregular, dof: sway, spectrum: {significant_amplitude: 3, peak_period: 0.2}}", 10),
               {"motion.spectrum.significant_amplitude = 3", "speed of sound"});
}

TEST_CASE("irregular: a run under 20 peak periods is allowed with a one-line warning; the seed is in the scene",
          "[irregular][fast]") {
  const geometry::Scene short_run = parse(irregular_scene(kRollSpectrum, 30));
  const std::vector<std::string> w = geometry::scene_warnings(short_run);
  REQUIRE(w.size() == 1);
  CHECK(w[0].find("time.end = 30") != std::string::npos);
  CHECK(w[0].find("under 20") != std::string::npos);
  CHECK(geometry::scene_warnings(parse(irregular_scene(kRollSpectrum, 60))).empty());
  CHECK(geometry::scene_warnings(parse("fluid: {depth: 0.12}\ntime: {end: 1}\n")).empty());
}
