#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <stdexcept>
#include "geometry/scene.hpp"
#include "sph/motion.hpp"
#include "studies/linear_roll.hpp"
#include "studies/peaks.hpp"
#include "studies/run.hpp"

namespace {

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

studies::LinearRollInput table2(double theta, double omega, double t_end) {
  studies::LinearRollInput in;  // the paper's tank at 30% filling, rolled about its centre
  in.theta0_deg = theta;
  in.omega = omega;
  in.t_end = t_end;
  return in;
}

std::vector<studies::LinearRollProbe> p3() { return {{"P3", 1.2, 0.15, {}, {}, 0.0, {}, 0.0}}; }

}  // namespace

TEST_CASE("theory: linear roll pressure at rest, quasi-static and at resonance", "[theory]") {
  const double rho = 1000.0, g = 9.81;
  SECTION("no roll: hydrostatic, exactly") {
    const auto r = studies::linear_roll(table2(0.0, 2.0, 3.2), p3());
    for (double p : r.probes[0].p) REQUIRE(p == Approx(rho * g * 0.03).epsilon(1e-12));
  }
  SECTION("a slow roll: the surface stays level, P3 follows the tilt") {
    // omega = 0.2 is 1/17 of omega_1: the dynamic part is (omega/omega_1)^2 ~ 0.4%
    const auto r = studies::linear_roll(table2(8.0, 0.2, 2 * 2 * std::numbers::pi / 0.2), p3());
    const double qs = rho * g * (0.03 + 0.6 * std::sin(8.0 * std::numbers::pi / 180));
    REQUIRE(r.probes[0].quasi_static == Approx(qs));
    REQUIRE(r.probes[0].period_max.size() == 2);
    for (double p : r.probes[0].period_max) CHECK(p == Approx(qs).epsilon(0.03));
  }
  SECTION("at omega_1 the undamped response grows period after period") {
    const double w1 = std::sqrt(g * std::numbers::pi / 1.2 * std::tanh(std::numbers::pi * 0.18 / 1.2));
    const auto r = studies::linear_roll(table2(4.0, w1, 10.0), p3());
    const auto& m = r.probes[0].period_max;
    REQUIRE(m.size() >= 4);
    for (std::size_t k = 1; k < m.size(); ++k) CHECK(m[k] > m[k - 1] * 1.1);
  }
  SECTION("bad input names its field") {
    auto in = table2(4.0, 2.0, 1.0);
    in.depth = 0.7;
    CHECK_THROWS_WITH(studies::linear_roll(in, p3()), Catch::Contains("fluid.depth = 0.7"));
    in = table2(4.0, 0.0, 1.0);
    CHECK_THROWS_WITH(studies::linear_roll(in, p3()), Catch::Contains("motion.omega = 0"));
    CHECK_THROWS_WITH(studies::linear_roll(table2(4.0, 2.0, 1.0), {{"dry", 1.2, 0.3, {}, {}, 0.0, {}, 0.0}}),
                      Catch::Contains("probe dry"));
  }
}

// Off resonance the liquid answers linearly, so the solver's P3 must agree
// with potential-flow theory (docs/paper-reproduction.md sets both beside
// the paper's Table 3, where the paper is 40% above theory at omega = 5).
// Coarse dx for CI; the per-period maxima of the 10 Hz filtered history
// (docs/peaks.md), over whole periods from rest, both sides. Above resonance
// only: three periods of omega = 2 would cost CI 10 s of roll; the full runs
// below resonance are in the docs.
TEST_CASE("theory: off resonance the solver's P3 follows linear potential flow", "[theory][physics][slow]") {
  struct Case { double theta, omega; int periods; };
  // At the paper's step (1.6e-4 s: Courant 0.16) and at 2.9e-4 s, just inside the CFL 0.3 limit (Courant 0.29),
  // the larger step the search fidelity uses (docs/performance.md).
  const double dt = GENERATE(1.6e-4, 2.9e-4);
  for (const Case c : {Case{4.0, 5.0, 3}, Case{8.0, 5.0, 3}}) {
    const double T = 2 * std::numbers::pi / c.omega;
    geometry::Scene s;
    s.fluid.depth = 0.18;
    s.dx = 0.02;
    s.time.dt = dt;
    s.time.cfl = 0.3;
    s.time.end = c.periods * T + 0.01;
    s.motion.type = geometry::MotionKind::roll;
    s.motion.amplitude_deg = c.theta;
    s.motion.omega = c.omega;
    s.probes = {{"P3", 1.2, 0.15}};
    s.gauges.clear();
    studies::RunOptions opt;
    opt.progress = false;
    const auto run = studies::run_scene(s, opt);
    REQUIRE(run.status == studies::RunStatus::completed);
    const auto* p = run.probes.column("P3");
    REQUIRE(p != nullptr);
    const double sample_dt = run.probes.t[1] - run.probes.t[0];
    const auto sph = studies::period_maxima(run.probes.t, studies::lowpass(*p, sample_dt, 10.0), T);
    const auto lin = studies::linear_roll(table2(c.theta, c.omega, s.time.end), p3());
    REQUIRE(sph.size() == static_cast<std::size_t>(c.periods));
    REQUIRE(lin.probes[0].period_max.size() == sph.size());
    // Ten digits: scripts/precision_study.sh compares runs that differ in the sixth.
    INFO("dt " << dt << " theta0 " << c.theta << " omega " << c.omega << ": SPH " << std::setprecision(10)
               << mean(sph) << " Pa, linear theory " << mean(lin.probes[0].period_max) << " Pa");
    CHECK(mean(sph) == Approx(mean(lin.probes[0].period_max)).epsilon(0.10));
  }
}

TEST_CASE("theory: with damping the response from rest settles to the steady periodic solution", "[theory]") {
  const double rho = 1000.0, g = 9.81;
  // Off resonance (omega = 5, omega_1 = 3.37): two independent computations,
  // the time integration from rest and the phasor of the particular solution,
  // agree once zeta = 0.05 has damped the free modes (e^{-zeta omega_1 t} ~ 1e-3
  // at 40 s).
  auto in = table2(4.0, 5.0, 40.0);
  in.damping = 0.05;
  const auto r = studies::linear_roll(in, p3());
  const auto& p = r.probes[0];
  REQUIRE(p.p.size() == r.t.size());
  REQUIRE(p.p_steady.size() == r.t.size());
  double dyn = 0, late = 0, early = 0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const double d = std::abs(p.p[k] - p.p_steady[k]);
    if (r.t[k] > 40.0 - r.period) {
      late = std::max(late, d);
      dyn = std::max(dyn, std::abs(p.p_steady[k] - rho * g * 0.03));
    }
    if (r.t[k] < 2.0) early = std::max(early, d);
  }
  INFO("dynamic amplitude " << dyn << " Pa, from rest against steady: " << early << " Pa early, " << late << " Pa late");
  CHECK(early > 0.1 * dyn);     // the start-up transient is there at first
  CHECK(late < 0.01 * dyn);     // and gone at the end
  CHECK(p.steady_max == Approx(*std::max_element(p.p_steady.end() - 4000, p.p_steady.end())).epsilon(1e-3));
  // Undamped, the from-rest response keeps its free modes: it never settles.
  in.damping = 0.0;
  const auto u = studies::linear_roll(in, p3());
  double undamped_late = 0;
  for (std::size_t k = 0; k < u.t.size(); ++k)
    if (u.t[k] > 40.0 - u.period) undamped_late = std::max(undamped_late, std::abs(u.probes[0].p[k] - u.probes[0].p_steady[k]));
  CHECK(undamped_late > 0.1 * dyn);
  // A slow roll: the steady state is the quasi-static tilt.
  const auto slow = studies::linear_roll(table2(8.0, 0.2, 2 * 2 * std::numbers::pi / 0.2), p3());
  CHECK(slow.probes[0].steady_max == Approx(slow.probes[0].quasi_static).epsilon(0.01));
  in.damping = 1.5;
  CHECK_THROWS_WITH(studies::linear_roll(in, p3()), Catch::Contains("damping = 1.5"));
}

TEST_CASE("theory: any roll motion, integrated in time: the sine again, a damped ramp settling to the steady state, "
          "an undamped ramp's free mode", "[theory]") {
  const double w = 5.0, th0 = 4.0 * std::numbers::pi / 180.0;
  const sph::Vec2 centre{0.6, 0.3};
  // The motion's own sine, unramped, is the sine path to round-off.
  auto sine = table2(4.0, w, 6.0);
  auto moved = sine;
  moved.motion = sph::make_roll(th0, w, 0.0, centre, 0.0);
  const auto a = studies::linear_roll(sine, p3());
  const auto b = studies::linear_roll(moved, p3());
  REQUIRE(a.t.size() == b.t.size());
  double worst = 0;
  for (std::size_t k = 0; k < a.t.size(); ++k) worst = std::max(worst, std::abs(a.probes[0].p[k] - b.probes[0].p[k]));
  CHECK(worst < 1e-6);

  // Ramped over 3 periods with 5 % modal damping: after 60 s the free mode has
  // decayed by e^{-zeta omega_1 t} ~ 4e-5 and the response is the steady one.
  const double T = 2 * std::numbers::pi / w;
  auto damped = table2(4.0, w, 60.0);
  damped.damping = 0.05;
  damped.motion = sph::make_roll(th0, w, 0.0, centre, 3 * T);
  const auto d = studies::linear_roll(damped, p3());
  const auto& pd = d.probes[0];
  CHECK(pd.period_max.back() == Approx(pd.steady_max).epsilon(0.002));
  // Undamped, the ramp's free first mode stays: case 4's P3 (the SPH run's 390 Pa
  // over the last periods, docs/paper-reproduction.md) lies far above the steady 298.
  auto undamped = table2(4.0, w, 30.0);
  undamped.motion = sph::make_roll(th0, w, 0.0, centre, 3 * T);
  const auto u = studies::linear_roll(undamped, p3());
  std::vector<double> late;
  for (std::size_t k = 0; k < u.probes[0].period_max.size(); ++k)
    if ((k + 1) * T > 18.0) late.push_back(u.probes[0].period_max[k]);
  INFO("ramped, undamped: mean of the per-period maxima from 18 s " << mean(late) << " Pa, steady " << u.probes[0].steady_max);
  CHECK(mean(late) > 1.2 * u.probes[0].steady_max);
  // A motion that sways is refused, naming it.
  auto sway = table2(0.0, 0.0, 1.0);
  sway.motion = sph::make_sway(0.01, 3.0, 0.0, centre, 0.0);
  CHECK_THROWS_WITH(studies::linear_roll(sway, p3()), Catch::Contains("roll alone"));
}
