#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include "studies/peaks.hpp"
#include "studies/run.hpp"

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

// ------------------------------------------------------------ impact structure

namespace {
// A record of four impacts, one per period: an impact spike of height a1 at
// t0 + k T, and (from the second impact on, as at resonance in the paper) a
// broader maximum of height a2 at t0 + lag + k T, over a floor of 300.
std::vector<double> impact_train(const std::vector<double>& t, double a1, double a2, double lag) {
  std::vector<double> v(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    v[i] = 300;
    for (int k = 0; k < 4; ++k) {
      v[i] += pulse(t[i], 0.9 + k * kT, a1, 0.03);
      if (k > 0) v[i] += pulse(t[i], 0.9 + lag + k * kT, a2, 0.08);
    }
  }
  return v;
}
PeakOptions period_opts() {
  PeakOptions o;
  o.period = kT;
  o.t_min = 0.25 * kT;
  return o;
}
}  // namespace

TEST_CASE("peaks: single impacts have no second maximum", "[peaks]") {
  const auto t = times(8.0, 1e-3);
  const auto v = impact_train(t, 2500, 0.0, 0.35);
  const auto o = period_opts();
  const auto peaks = impact_peaks(t, v, o);
  REQUIRE(peaks.size() == 4);
  const auto s = studies::impact_structure(t, v, peaks, o);
  REQUIRE(s.size() == 4);
  for (const auto& im : s) {
    CHECK_FALSE(im.is_double);
    // the window: the period centred on the peak
    CHECK(im.t_start == Approx(std::max(0.0, im.peak.t - 0.5 * kT)).margin(2e-3));
    CHECK(im.t_end == Approx(std::min(8.0, im.peak.t + 0.5 * kT)).margin(2e-3));
  }
}

TEST_CASE("peaks: a double impact reports its second maximum, time and value", "[peaks]") {
  const auto t = times(8.0, 1e-3);
  const auto v = impact_train(t, 2000, 1500, 0.35);
  const auto o = period_opts();
  const auto peaks = impact_peaks(t, v, o);
  REQUIRE(peaks.size() == 4);
  const auto s = studies::impact_structure(t, v, peaks, o);
  REQUIRE(s.size() == 4);
  CHECK_FALSE(s[0].is_double);  // the first impact is a single spike
  for (int k = 1; k < 4; ++k) {
    INFO("impact " << k);
    CHECK(s[k].peak.t == Approx(0.9 + k * kT).margin(2e-3));
    REQUIRE(s[k].is_double);
    CHECK(s[k].secondary.t == Approx(1.25 + k * kT).margin(5e-3));
    CHECK(s[k].secondary.value == Approx(300 + 1500).epsilon(0.02));
    CHECK(s[k].dip < s[k].secondary.value - 0.2 * (s[k].peak.value - 300));
    CHECK(s[k].peak.t < s[k].secondary.t);
  }

  // A spike three times the run-up peak, with a dip to 75% of the run-up
  // peak between them, does not hide it (the dip is measured on the lower peak).
  std::vector<double> tall(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    tall[i] = 300;
    for (int k = 0; k < 4; ++k)
      tall[i] += pulse(t[i], 0.9 + k * kT, 4500, 0.03) + (t[i] > 0.9 + k * kT && t[i] < 1.6 + k * kT ? 1100 : 0) +
                 pulse(t[i], 1.3 + k * kT, 400, 0.05);
  }
  const auto pt = impact_peaks(t, tall, o);
  REQUIRE(pt.size() == 4);
  for (const auto& im : studies::impact_structure(t, tall, pt, o)) {
    REQUIRE(im.is_double);
    CHECK(im.secondary.t == Approx(im.peak.t + 0.4).margin(5e-3));
    CHECK(im.secondary.value == Approx(1800).epsilon(0.01));
  }

  // The second maximum may be the larger: then it is the impact peak and the
  // spike is reported as the secondary, before it.
  const auto w = impact_train(t, 1500, 2000, 0.35);
  const auto pw = impact_peaks(t, w, o);
  REQUIRE(pw.size() == 4);
  const auto sw = studies::impact_structure(t, w, pw, o);
  for (int k = 1; k < 4; ++k) {
    REQUIRE(sw[k].is_double);
    CHECK(sw[k].peak.t == Approx(1.25 + k * kT).margin(5e-3));
    CHECK(sw[k].secondary.t == Approx(0.9 + k * kT).margin(2e-3));
  }
}

TEST_CASE("peaks: a shallow notch or a jagged crest is not a second peak", "[peaks]") {
  const auto t = times(8.0, 1e-3);
  const auto o = period_opts();
  // Two broad maxima so close that the dip between them is under 20% of the height.
  std::vector<double> v(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    v[i] = 300;
    for (int k = 0; k < 4; ++k) v[i] += pulse(t[i], 0.9 + k * kT, 2000, 0.08) + pulse(t[i], 1.05 + k * kT, 1900, 0.08);
  }
  const auto peaks = impact_peaks(t, v, o);
  REQUIRE(peaks.size() == 4);
  for (const auto& im : studies::impact_structure(t, v, peaks, o)) CHECK_FALSE(im.is_double);
  // Ripple on a single crest: deep enough, but within min_gap (0.05 T) of the peak.
  std::vector<double> r(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    r[i] = 300;
    for (int k = 0; k < 4; ++k) r[i] += pulse(t[i], 0.9 + k * kT, 2000, 0.05) + pulse(t[i], 0.96 + k * kT, 900, 0.008);
  }
  const auto pr = impact_peaks(t, r, o);
  REQUIRE(pr.size() == 4);
  for (const auto& im : studies::impact_structure(t, r, pr, o)) CHECK_FALSE(im.is_double);
}

TEST_CASE("peaks: with noise, the filtered record keeps the double structure and no false doubles", "[peaks]") {
  const double dt = 5e-4;
  const auto t = times(8.0, dt);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 150.0);
  auto noisy = [&](std::vector<double> v) {
    for (auto& x : v) x += noise(rng);
    return v;
  };
  const auto o = period_opts();
  const auto dbl = studies::lowpass(noisy(impact_train(t, 2000, 1500, 0.35)), dt, 10.0);
  const auto pd = impact_peaks(t, dbl, o);
  REQUIRE(pd.size() == 4);
  const auto sd = studies::impact_structure(t, dbl, pd, o);
  CHECK_FALSE(sd[0].is_double);
  for (int k = 1; k < 4; ++k) {
    REQUIRE(sd[k].is_double);
    CHECK(sd[k].secondary.t == Approx(1.25 + k * kT).margin(0.03));
  }
  const auto one = studies::lowpass(noisy(impact_train(t, 2500, 0.0, 0.35)), dt, 10.0);
  const auto p1 = impact_peaks(t, one, o);
  REQUIRE(p1.size() == 4);
  for (const auto& im : studies::impact_structure(t, one, p1, o)) CHECK_FALSE(im.is_double);
}

TEST_CASE("peaks: peak_summary adds the structure and keeps its keys", "[peaks]") {
  const auto t = times(8.0, 1e-3);
  const auto v = impact_train(t, 2000, 1500, 0.35);
  studies::PeakSettings ps;
  ps.filter_hz = 10.0;
  const auto j = studies::peak_summary(t, v, kT, ps);
  for (const char* k : {"peaks", "mean_peak", "max_peak", "impacts", "double_peaks", "mean_secondary", "filtered"})
    CHECK(j.contains(k));
  CHECK(j["peaks"].size() == 4);
  REQUIRE(j["impacts"].size() == 4);
  CHECK(j["double_peaks"] == 3);
  CHECK(j["impacts"][0]["double"] == false);
  CHECK(j["impacts"][0]["secondary"].is_null());
  CHECK(j["impacts"][1]["secondary"]["t"].get<double>() == Approx(1.25 + kT).margin(5e-3));
  CHECK(j["mean_secondary"].get<double>() == Approx(1800).epsilon(0.02));
  CHECK(j["filtered"].contains("double_peaks"));
}

TEST_CASE("peaks: the window starts at measurement.peak_skip_periods or peak_from, whichever is later", "[peaks]") {
  const auto t = times(10.0, 1e-3);
  std::vector<double> v(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    v[i] = 500;
    for (int k = 0; k < 5; ++k) v[i] += pulse(t[i], 1.0 + k * kT, 3000 + 100 * k, 0.05);
  }
  studies::PeakSettings ps;
  ps.filter_hz = 0;
  auto first = [&](const studies::PeakSummary& s) { return s.raw.peaks.empty() ? -1.0 : s.raw.peaks.front().t; };
  // Default: a quarter period, so the first impact (t = 1) counts.
  CHECK(studies::summarise_peaks(t, v, kT, ps).raw.peaks.size() == 5);
  ps.skip_periods = 2.0;  // from t = 4: the impacts at 5, 7 and 9
  const auto skipped = studies::summarise_peaks(t, v, kT, ps);
  CHECK(skipped.window_start == 4.0);
  CHECK(skipped.raw.peaks.size() == 3);
  CHECK(first(skipped) == Approx(5.0).margin(1e-3));
  CHECK(skipped.raw.mean_peak == Approx(3300 + 500).margin(1));  // impacts 2-4 of heights 3200-3400
  ps.from = 6.0;  // later than 2 periods: it wins
  CHECK(studies::summarise_peaks(t, v, kT, ps).raw.peaks.size() == 2);
  ps.from = 1.0;  // earlier: the periods win
  CHECK(studies::summarise_peaks(t, v, kT, ps).window_start == 4.0);
}

TEST_CASE("peaks: the steady-state indicator tells a build-up from a periodic state", "[peaks]") {
  // Sample times k dt, not a running sum: the record must end on 24 s exactly.
  std::vector<double> t(24001);
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = 1e-3 * static_cast<double>(k);
  std::vector<double> periodic(t.size()), growing(t.size()), settled(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double s = std::sin(2 * M_PI * t[i] / kT);
    periodic[i] = 1000 * s;
    growing[i] = 1000 * (t[i] / 24.0) * s;                        // still building up at the end
    settled[i] = 1000 * (1 - std::exp(-t[i] / 2.0)) * s;          // settled after ~10 time constants
  }
  const auto p = studies::steady_state(t, periodic, kT);
  REQUIRE(p.period_max.size() == 12);
  CHECK(p.period_max[5] == Approx(1000).epsilon(1e-4));
  REQUIRE(p.change);
  CHECK(*p.change < 1e-6);
  CHECK(p.steady());
  // Growing linearly: the last periods' maxima differ by ~1/11 of their mean.
  const auto g = studies::steady_state(t, growing, kT);
  REQUIRE(g.change);
  // Maxima near (2k + 0.5)/24 of 1000 in periods k = 8..11: steps of 2/24 over a mean of 19.5/24.
  CHECK(*g.change == Approx(2.0 / 19.5).epsilon(0.02));
  CHECK_FALSE(g.steady());
  const auto e = studies::steady_state(t, settled, kT);
  CHECK(e.steady());
  // Fewer whole periods than the indicator needs: no verdict.
  const std::vector<double> short_t(t.begin(), t.begin() + 7001);
  const std::vector<double> short_v(periodic.begin(), periodic.begin() + 7001);
  const auto s = studies::steady_state(short_t, short_v, kT);
  CHECK(s.period_max.size() == 3);
  CHECK_FALSE(s.change);
  CHECK_FALSE(s.steady());
}
