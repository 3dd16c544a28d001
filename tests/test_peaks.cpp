#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include "studies/peaks.hpp"

using studies::impact_peaks;
using studies::PeakOptions;

namespace {
const double kT = 2.0;  // excitation period of the synthetic signals
std::vector<double> times(double end, double dt) {
  std::vector<double> t;
  for (double x = 0; x <= end + 1e-12; x += dt) t.push_back(x);
  return t;
}
// a narrow impact pulse of height a at t0
double pulse(double t, double t0, double a, double w) { return a * std::exp(-0.5 * std::pow((t - t0) / w, 2)); }
}  // namespace

TEST_CASE("peaks: one peak per period of a pulse train, at the right times", "[peaks]") {
  const auto t = times(10.0, 1e-3);
  std::vector<double> v(t.size());
  const double heights[] = {3000, 3200, 3100, 3300, 2900};
  for (std::size_t i = 0; i < t.size(); ++i) {
    v[i] = 500;  // hydrostatic floor
    for (int k = 0; k < 5; ++k) v[i] += pulse(t[i], 1.0 + k * kT, heights[k], 0.05);
  }
  PeakOptions o;
  o.period = kT;
  const auto p = impact_peaks(t, v, o);
  REQUIRE(p.size() == 5);
  for (int k = 0; k < 5; ++k) {
    CHECK(p[k].t == Approx(1.0 + k * kT).margin(1e-3));
    CHECK(p[k].value == Approx(500 + heights[k]).epsilon(1e-3));
  }
  CHECK(studies::mean_of(p) == Approx(500 + 3100).epsilon(1e-3));
}

TEST_CASE("peaks: a double-peaked impact counts once, with its larger peak", "[peaks]") {
  const auto t = times(8.0, 1e-3);
  std::vector<double> v(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    v[i] = 0;
    for (int k = 0; k < 4; ++k) {
      v[i] += pulse(t[i], 0.9 + k * kT, 2000, 0.04);   // first (impact) peak
      v[i] += pulse(t[i], 1.25 + k * kT, 1500, 0.08);  // second (run-up collapse) peak
    }
  }
  PeakOptions o;
  o.period = kT;
  const auto p = impact_peaks(t, v, o);
  REQUIRE(p.size() == 4);
  for (int k = 0; k < 4; ++k) CHECK(p[k].t == Approx(0.9 + k * kT).margin(2e-3));
}

TEST_CASE("peaks: the low-pass filter keeps noisy peaks near the clean ones", "[peaks]") {
  const double dt = 5e-4;
  const auto t = times(10.0, dt);
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 300.0);
  std::vector<double> clean(t.size()), noisy(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    clean[i] = 1000 + 1500 * std::max(0.0, std::sin(2 * M_PI * t[i] / kT));
    noisy[i] = clean[i] + noise(rng);
  }
  PeakOptions o;
  o.period = kT;
  o.t_min = 0.25 * kT;
  const auto raw = impact_peaks(t, noisy, o);
  const auto filt = impact_peaks(t, studies::lowpass(noisy, dt, 20.0), o);
  REQUIRE(filt.size() == 5);
  REQUIRE(raw.size() == 5);
  // raw peaks of a noisy record are biased high; filtered ones are not
  CHECK(studies::mean_of(raw) > 2500 + 400);
  CHECK(studies::mean_of(filt) == Approx(2500).epsilon(0.04));
  // zero phase: the filtered peaks are not shifted in time
  for (int k = 0; k < 5; ++k) CHECK(filt[k].t == Approx(0.5 + k * kT).margin(0.05));
}

TEST_CASE("peaks: the start-up window and a record cut mid-impact give no peak", "[peaks]") {
  const auto t = times(5.0, 1e-3);
  std::vector<double> v(t.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    v[i] = pulse(t[i], 0.05, 9000, 0.01) + pulse(t[i], 1.5, 3000, 0.05) + 3000 * std::max(0.0, t[i] - 4.8) / 0.2;
  PeakOptions o;
  o.period = kT;
  o.t_min = 0.25 * kT;
  const auto p = impact_peaks(t, v, o);
  REQUIRE(p.size() == 1);  // not the start-up spike at 0.05 s, not the rising end
  CHECK(p[0].t == Approx(1.5).margin(1e-3));
}
