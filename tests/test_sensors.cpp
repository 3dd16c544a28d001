// Probes that model a pressure transducer (sph::probe_pressure,
// sph::SensorAverage, docs/peaks.md "Sensors"): a sensing face averaged
// over the wall it covers, and an integrating sampling window.
#include <catch2/catch.hpp>

#include "support.hpp"

#include <cmath>
#include <yaml-cpp/yaml.h>

#include "geometry/scene.hpp"
#include "studies/run.hpp"
#include "studies/scene_record.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

using test_support::scene_error;
using test_support::scene_of;

const std::string kStill = R"(
name: still
tank: {length: 0.6, height: 0.4}
fluid: {depth: 0.15}
resolution: {dx: 0.015}
time: {end: 0.6, dt: 1.0e-4}
probes:
  - {name: B, x: 0.3, y: 0.0}
  - {name: B40, x: 0.3, y: 0.0, diameter: 0.04}
  - {name: L, x: 0.0, y: 0.05}
  - {name: L40, x: 0.0, y: 0.05, diameter: 0.04}
  - {name: L40w, x: 0.0, y: 0.05, diameter: 0.04, rate_hz: 200}
output: {snapshot_every: 0, probe_every: 0.005}
)";

double mean_after(const studies::History& h, const std::string& col, double t0) {
  const auto* v = h.column(col);
  double s = 0;
  int n = 0;
  for (std::size_t i = 0; i < h.t.size(); ++i)
    if (h.t[i] >= t0) {
      s += (*v)[i];
      ++n;
    }
  return s / n;
}

}  // namespace

TEST_CASE("sensors: a sensing face on still water reads the hydrostatic pressure at its centre",
          "[sensors][physics]") {
  studies::RunOptions o;
  o.progress = false;
  const studies::RunResult r = studies::run_scene(scene_of(kStill), o);
  REQUIRE(r.status == studies::RunStatus::completed);
  const double rho_g = 1000.0 * 9.81;
  // The bottom is at one pressure along its face; on the side wall the
  // pressure is linear in depth, so a face's mean is its centre's value.
  // The point probes' own error against rho g (D - y) bounds the check.
  const double b = mean_after(r.probes, "B", 0.3), b40 = mean_after(r.probes, "B40", 0.3);
  const double l = mean_after(r.probes, "L", 0.3), l40 = mean_after(r.probes, "L40", 0.3);
  const double lw = mean_after(r.probes, "L40w", 0.3);
  CHECK(b == Approx(rho_g * 0.15).epsilon(0.05));
  CHECK(l == Approx(rho_g * 0.10).epsilon(0.05));
  CHECK(b40 == Approx(b).epsilon(0.01));
  CHECK(l40 == Approx(l).epsilon(0.01));
  CHECK(lw == Approx(l40).epsilon(0.01));
}

TEST_CASE("sensors: an integrating sensor's sample is the mean of the readings of the steps in its window",
          "[sensors]") {
  // Sampled every step, a face read as a point (P) and the same face with a
  // window of 10.5 steps (W): the window keeps the last 11 steps (dropping
  // the oldest only while the rest still cover it), so W at step i is the
  // mean of P over steps i-10 .. i.
  const double dt = 2.5e-4;
  const std::string text = R"(
name: win
tank: {length: 0.6, height: 0.4}
fluid: {depth: 0.12}
resolution: {dx: 0.03}
time: {end: 0.4, dt: 2.5e-4}
motion: {type: roll, amplitude_deg: 8, omega: 8.0}
probes:
  - {name: P, x: 0.6, y: 0.06, diameter: 0.02}
  - {name: W, x: 0.6, y: 0.06, diameter: 0.02, rate_hz: 380.95238095238096}
output: {snapshot_every: 0, probe_every: 2.5e-4}
)";
  studies::RunOptions o;
  o.progress = false;
  const studies::RunResult r = studies::run_scene(scene_of(text), o);
  REQUIRE(r.status == studies::RunStatus::completed);
  const auto& p = *r.probes.column("P");
  const auto& w = *r.probes.column("W");
  REQUIRE(p.size() == w.size());
  REQUIRE(p.size() > 1000);
  CHECK(w[0] == p[0]);  // before any step: the reading itself
  double largest = 0, scale = 0;
  int compared = 0;
  for (std::size_t i = 12; i < p.size(); ++i) {
    REQUIRE(r.probes.t[i] - r.probes.t[i - 1] == Approx(dt));
    double m = 0;
    for (std::size_t k = i - 10; k <= i; ++k) m += p[k];
    m /= 11.0;
    largest = std::max(largest, std::abs(w[i] - m));
    scale = std::max(scale, std::abs(p[i]));
    ++compared;
  }
  CHECK(compared > 1000);
  CHECK(scale > 100.0);  // the record has a signal to average
  CHECK(largest <= 1e-9 * scale);
  // And the window smooths: the high-frequency part of W, the RMS of its
  // second differences, is well under P's. (The largest first difference,
  // the measure this used, was set by one acoustic spike of the impulsive
  // start under the paper's Shepard form: 1108 Pa against W's 284. The
  // hydrostatic form has no such spike, 328 Pa against 243, while W's second
  // differences stay a quarter of P's: 4.6 against 18.1 Pa.)
  auto rms_curvature = [](const std::vector<double>& v) {
    double s = 0;
    std::size_t n = 0;
    for (std::size_t i = 12; i + 1 < v.size(); ++i, ++n) s += std::pow(v[i + 1] - 2 * v[i] + v[i - 1], 2);
    return std::sqrt(s / static_cast<double>(n));
  };
  INFO("RMS second difference: point " << rms_curvature(p) << " Pa, window " << rms_curvature(w) << " Pa");
  CHECK(rms_curvature(w) < 0.5 * rms_curvature(p));
}

TEST_CASE("sensors: bad sensor keys are one line naming the key and value; a point probe keeps its hash",
          "[sensors][scene]") {
  const std::string head = R"(
tank: {length: 1.2, height: 0.6}
fluid: {depth: 0.18}
probes: [)";
  CHECK_THAT(scene_error(head + "{name: A, x: 0.6, y: 0.3, diameter: 0.01}]"),
             Contains("probes[0].diameter = 0.01") && Contains("needs a probe on a wall"));
  CHECK_THAT(scene_error(head + "{name: A, x: 1.195, y: 0.0, diameter: 0.02}]"),
             Contains("probes[0].diameter = 0.02") && Contains("past the end of its wall"));
  CHECK_THAT(scene_error(head + "{name: A, x: 1.2, y: 0.1, rate_hz: 0}]"), Contains("probes[0].rate_hz = 0"));
  CHECK_THAT(scene_error(head + "{name: A, x: 1.2, y: 0.1, diameter: -1}]"), Contains("probes[0].diameter = -1"));
  CHECK(scene_error(head + "{name: A, x: 1.2, y: 0.1, diameter: 0.01, rate_hz: 1000}]").empty());
  const std::string point = studies::scene_hash(scene_of(head + "{name: A, x: 1.2, y: 0.1}]"));
  CHECK(studies::scene_hash(scene_of(head + "{name: A, x: 1.2, y: 0.1, diameter: 0}]")) == point);
  CHECK(studies::scene_hash(scene_of(head + "{name: A, x: 1.2, y: 0.1, diameter: 0.01}]")) != point);
  CHECK(studies::scene_hash(scene_of(head + "{name: A, x: 1.2, y: 0.1, rate_hz: 1000}]")) != point);
}
