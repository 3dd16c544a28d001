// The pressure loads against the fluid's weight (studies/weight_balance.hpp):
// the tank-frame loads taken to the world frame with the roll, a baffle's
// upward force taken off, a drift read as its change, too short a record
// refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sph/motion.hpp"
#include "sph/problem.hpp"
#include "studies/run.hpp"
#include "studies/weight_balance.hpp"

namespace {

sph::LoadGroup wall(const std::string& name, sph::Vec2 n) {
  sph::LoadGroup g;
  g.name = name;
  g.points = {{{0.0, 0.0}, n, 0.5}, {{0.0, 0.0}, n, 0.5}};
  return g;
}

// A tank held at a roll of theta (a motion table that does not move), its
// four walls and one baffle with two columns.
sph::Problem tilted(double theta) {
  sph::Problem p;
  p.physics.g = 9.8;
  sph::MotionTable table;
  table.t = {0.0, 50.0, 100.0};
  table.roll = {theta, theta, theta};
  table.sway = table.heave = {0.0, 0.0, 0.0};
  p.motion = sph::make_table_motion(table, {0.6, 0.3});
  p.loads = {wall("left", {1.0, 0.0}), wall("right", {-1.0, 0.0}), wall("bottom", {0.0, 1.0}), wall("top", {0.0, -1.0})};
  sph::LoadGroup b;
  b.name = "b0";
  b.normal_only = false;
  p.loads.push_back(b);
  return p;
}

// Loads that hold up a weight W at the roll theta in the tank frame, the
// weight (-W sin, -W cos) there: the left wall takes the along-tank part,
// the bottom 1.1 of the rest and the baffle is pushed up by the 0.1 over;
// `scale(t)` multiplies every load.
studies::History balanced(double theta, double W, double t_end, double (*scale)(double)) {
  studies::History h;
  h.names = {"left", "right", "bottom", "top", "b0_fx", "b0_fy"};
  h.values.assign(h.names.size(), {});
  for (int k = 0; k * 0.01 <= t_end + 1e-9; ++k) {
    const double t = k * 0.01, f = scale(t);
    h.t.push_back(t);
    const double row[] = {W * std::sin(theta) * f, 0.0, 1.1 * W * std::cos(theta) * f, 0.0, 0.0,
                          0.1 * W * std::cos(theta) * f};
    for (std::size_t c = 0; c < h.names.size(); ++c) h.values[c].push_back(row[c]);
  }
  return h;
}

double steady(double) { return 1.0; }
double drop_after_half(double t) { return t < 50.0 ? 1.0 : 0.95; }

}  // namespace

TEST_CASE("weight balance: tilted loads that hold up the weight read 1, in the world frame", "[weight][loads]") {
  const double theta = 0.3, mass = 200.0, W = mass * 9.8;
  const auto p = tilted(theta);
  const auto wb = studies::weight_balance(p, balanced(theta, W, 100.0, steady), mass, 0.0);
  REQUIRE(wb.has_value());
  // A tenth of the record.
  CHECK(wb->window == Approx(10.0));
  // Without the roll the reading would be cos 0.3 = 0.955; with the baffle's
  // upward force added rather than taken off, 1.1 cos + 0.1 cos.
  CHECK(wb->first == Approx(1.0).epsilon(1e-12));
  CHECK(wb->last == Approx(1.0).epsilon(1e-12));
  CHECK(std::abs(wb->change()) < 1e-12);
}

TEST_CASE("weight balance: a level that falls reads as the change between the first and last windows", "[weight][loads]") {
  const double theta = -0.1, mass = 150.0;
  const auto p = tilted(theta);
  const auto wb = studies::weight_balance(p, balanced(theta, mass * 9.8, 100.0, drop_after_half), mass, 0.0);
  REQUIRE(wb.has_value());
  CHECK(wb->first == Approx(1.0).epsilon(1e-12));
  CHECK(wb->last == Approx(0.95).epsilon(1e-12));
  CHECK(wb->change() == Approx(-0.05).epsilon(1e-9));
  CHECK(std::abs(wb->change()) > studies::kWeightDriftLimit);
}

TEST_CASE("weight balance: too short a record, or loads without a column the problem names, give none",
          "[weight][loads]") {
  const double mass = 100.0;
  const auto p = tilted(0.0);
  // Three windows of five 2-s periods need 30 s.
  CHECK_FALSE(studies::weight_balance(p, balanced(0.0, mass * 9.8, 29.0, steady), mass, 10.0).has_value());
  CHECK(studies::weight_balance(p, balanced(0.0, mass * 9.8, 30.5, steady), mass, 10.0).has_value());
  auto h = balanced(0.0, mass * 9.8, 100.0, steady);
  h.names[5] = "b0_fz";
  CHECK_FALSE(studies::weight_balance(p, h, mass, 0.0).has_value());
}
