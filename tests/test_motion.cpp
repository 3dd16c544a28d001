#include <catch2/catch.hpp>

#include <cmath>
#include "sph/motion.hpp"

using sph::Vec2;

namespace {
// Finite-difference velocity and acceleration of a tank-fixed point.
void fd_check(const sph::Motion& m, Vec2 X, double t) {
  const double e = 1e-5;
  const Vec2 xm = m.to_world(m.state(t - e), X), x0 = m.to_world(m.state(t), X), xp = m.to_world(m.state(t + e), X);
  const Vec2 v = m.velocity(m.state(t), x0), a = m.acceleration(m.state(t), x0);
  CHECK(v.x == Approx((xp.x - xm.x) / (2 * e)).margin(1e-6));
  CHECK(v.y == Approx((xp.y - xm.y) / (2 * e)).margin(1e-6));
  CHECK(a.x == Approx((xp.x - 2 * x0.x + xm.x) / (e * e)).margin(2e-3));
  CHECK(a.y == Approx((xp.y - 2 * x0.y + xm.y) / (e * e)).margin(2e-3));
}
}  // namespace

TEST_CASE("motion: roll kinematics are consistent with position", "[motion]") {
  auto roll = sph::make_roll(10 * M_PI / 180, 2.79, 0.0, {0.6, 0.3});
  for (double t : {0.1, 0.77, 2.0}) {
    fd_check(*roll, {1.2, 0.0}, t);
    fd_check(*roll, {0.0, 0.6}, t);
  }
  // to_tank inverts to_world
  const auto s = roll->state(0.4);
  const Vec2 X{1.17, 0.01};
  const Vec2 back = roll->to_tank(s, roll->to_world(s, X));
  CHECK(back.x == Approx(X.x).margin(1e-14));
  CHECK(back.y == Approx(X.y).margin(1e-14));
  // the centre does not move
  const Vec2 c = roll->to_world(s, {0.6, 0.3});
  CHECK(c.x == Approx(0.6));
  CHECK(c.y == Approx(0.3));
}

TEST_CASE("motion: sway and table kinematics", "[motion]") {
  auto sway = sph::make_sway(0.05, 3.0, 0.0, {0.6, 0.3});
  fd_check(*sway, {0.3, 0.1}, 0.5);
  sph::MotionTable tab;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.05 * k;
    tab.t.push_back(t);
    tab.roll.push_back(0.1 * std::sin(2.0 * t));
    tab.sway.push_back(0.02 * std::sin(3.0 * t));
    tab.heave.push_back(0.01 * std::cos(1.5 * t));
  }
  auto table = sph::make_table_motion(tab, {0.6, 0.3});
  fd_check(*table, {1.2, 0.0}, 3.3);
  // the spline reproduces the underlying motion closely
  const auto s = table->state(4.321);
  CHECK(s.theta == Approx(0.1 * std::sin(2.0 * 4.321)).margin(2e-6));
  CHECK(s.omega == Approx(0.2 * std::cos(2.0 * 4.321)).margin(2e-4));
  CHECK(s.d.x == Approx(0.02 * std::sin(3.0 * 4.321)).margin(2e-6));
  CHECK(s.d.y == Approx(0.01 * std::cos(1.5 * 4.321)).margin(2e-6));
}

TEST_CASE("motion: spline interpolates its knots and holds its ends", "[motion]") {
  sph::CubicSpline sp({0.0, 1.0, 2.5, 3.0}, {0.0, 2.0, -1.0, 0.5});
  double f, df, d2;
  sp.eval(2.5, f, df, d2);
  CHECK(f == Approx(-1.0));
  sp.eval(-1.0, f, df, d2);
  CHECK(f == 0.0);
  CHECK(df == 0.0);
  sp.eval(5.0, f, df, d2);
  CHECK(f == 0.5);
  CHECK_THROWS(sph::CubicSpline({0.0, 0.0}, {1.0, 2.0}));
}

TEST_CASE("motion: the start-up ramp builds the amplitude up with no jump in velocity or acceleration", "[motion]") {
  const double T = 3.0;
  const sph::Ramp ramp{T};
  // r, r' and r'' against finite differences of r and r', and their ends.
  for (double t : {0.2, 0.9, 1.5, 2.4, 2.9}) {
    const double e = 1e-6;
    const auto [r, dr, d2r] = ramp.at(t);
    CHECK(dr == Approx((ramp.at(t + e)[0] - ramp.at(t - e)[0]) / (2 * e)).margin(1e-8));
    CHECK(d2r == Approx((ramp.at(t + e)[1] - ramp.at(t - e)[1]) / (2 * e)).margin(1e-6));
    CHECK(r > 0);
    CHECK(r < 1);
  }
  for (double t : {0.0, T}) {
    CHECK(ramp.at(t)[1] == Approx(0).margin(1e-15));
    CHECK(ramp.at(t)[2] == Approx(0).margin(1e-12));
  }
  CHECK(ramp.at(0.0)[0] == 0.0);
  CHECK(ramp.at(T)[0] == 1.0);
  CHECK(ramp.at(0.5 * T)[0] == Approx(0.5));

  const double a = 10 * M_PI / 180, w = 2.79;
  auto ramped = sph::make_roll(a, w, 0.0, {0.6, 0.3}, T);
  auto impulsive = sph::make_roll(a, w, 0.0, {0.6, 0.3});
  // From rest: no angle, rate or acceleration at t = 0 (the impulsive start
  // has the full rate a w there), and consistent kinematics inside the ramp.
  const auto s0 = ramped->state(0.0);
  CHECK(s0.theta == 0.0);
  CHECK(s0.omega == 0.0);
  CHECK(s0.alpha == 0.0);
  CHECK(impulsive->state(0.0).omega == Approx(a * w));
  for (double t : {0.3, 1.7, 2.99}) {
    fd_check(*ramped, {1.2, 0.0}, t);
    fd_check(*ramped, {0.0, 0.6}, t);
  }
  // Continuous across the ramp's end, and the plain roll after it, bit for bit.
  const auto before = ramped->state(T - 1e-9), after = ramped->state(T + 1e-9);
  CHECK(before.omega == Approx(after.omega).margin(1e-7));
  CHECK(before.alpha == Approx(after.alpha).margin(1e-6));
  for (double t : {T, 4.0, 7.5}) {
    const auto r = ramped->state(t), p = impulsive->state(t);
    CHECK(r.theta == p.theta);
    CHECK(r.omega == p.omega);
    CHECK(r.alpha == p.alpha);
  }
  // Sway the same way.
  auto sway = sph::make_sway(0.05, 3.0, 0.0, {0.6, 0.3}, 2.0);
  fd_check(*sway, {0.3, 0.1}, 0.7);
  CHECK(sway->state(0.0).dv.x == 0.0);
  CHECK(sway->state(2.5).d.x == sph::make_sway(0.05, 3.0, 0.0, {0.6, 0.3})->state(2.5).d.x);
}
