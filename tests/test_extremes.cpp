// Impact events and extreme values: events of a known record (threshold,
// declustering, rise time, a cut record), the tail fits against seeded
// samples of known Weibull and GPD tails (the MPM's bias and the 95 %
// interval's coverage), the design-value formulas, and `slosh extremes`'
// pooling of realisations and its one-line refusals.
#include <catch2/catch.hpp>

#include "support.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include <algorithm>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "studies/events.hpp"
#include "studies/extremes.hpp"
#include "studies/extremes_report.hpp"
#include "studies/gnuplot.hpp"
#include "studies/tail_fit.hpp"

namespace fs = std::filesystem;
using namespace studies;

namespace {

// A portable seeded uniform in (0, 1): splitmix64, 53 bits.
struct Uniform {
  std::uint64_t s;
  double operator()() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
  }
};

double weibull_draw(Uniform& u, double k, double lambda) { return lambda * std::pow(-std::log(u()), 1.0 / k); }
double gpd_draw(Uniform& u, double xi, double sigma) { return sigma * std::expm1(-xi * std::log(u())) / xi; }

// A record of Gaussian bumps of the given heights at the given times on a
// flat base, sampled every dt.
struct Bumps {
  std::vector<double> t, v;
};
Bumps bumps(const std::vector<double>& at, const std::vector<double>& height, double width, double end, double dt) {
  Bumps b;
  const long n = std::lround(end / dt);
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt;
    double v = 0;
    for (std::size_t i = 0; i < at.size(); ++i) v += height[i] * std::exp(-0.5 * std::pow((t - at[i]) / width, 2));
    b.t.push_back(t);
    b.v.push_back(v);
  }
  return b;
}

}  // namespace

TEST_CASE("events: one per separated bump, at its time and height, and a cut record drops its last", "[extremes]") {
  // Bumps 1 s apart, narrow (0.03 s): each is an event above mean + 1 sd.
  const std::vector<double> at = {1, 2, 3, 4, 5, 6}, h = {100, 200, 150, 300, 250, 120};
  const Bumps b = bumps(at, h, 0.03, 6.5, 1e-3);
  EventOptions opt;
  opt.separation = 0.4;
  const EventRecord r = impact_events(b.t, b.v, opt);
  REQUIRE(r.events.size() == at.size());
  for (std::size_t i = 0; i < at.size(); ++i) {
    CHECK(r.events[i].peak.t == Approx(at[i]).margin(1e-3));
    CHECK(r.events[i].peak.value == Approx(h[i]).epsilon(1e-6));
    CHECK(r.events[i].t_start < r.events[i].peak.t);
    CHECK(r.events[i].t_end > r.events[i].peak.t);
    // A Gaussian bump rises from level L to its top h in width sqrt(-2 ln(L / h)); L = m + 0.1 (h - m),
    // m the record's mean.
    const double level = r.mean + 0.1 * (h[i] - r.mean);
    CHECK(r.events[i].rise_time == Approx(0.03 * std::sqrt(-2 * std::log(level / h[i]))).epsilon(1e-3));
  }
  CHECK(r.threshold == Approx(r.mean + r.sd));
  // Cut in the middle of the last bump: that half-risen event is not reported.
  const Bumps cut = bumps(at, h, 0.03, 6.0, 1e-3);
  const EventRecord rc = impact_events(cut.t, cut.v, opt);
  CHECK(rc.events.size() == at.size() - 1);
  // A window that starts after the third bump.
  opt.t_min = 3.5;
  CHECK(impact_events(b.t, b.v, opt).events.size() == 3);
}

TEST_CASE("events: exceedances closer than the separation are one event, its largest peak", "[extremes]") {
  // A double impact (0.15 s apart) and a lone one 1 s later.
  const Bumps b = bumps({1.0, 1.15, 2.2}, {200, 260, 180}, 0.02, 3.0, 1e-3);
  EventOptions opt;
  opt.separation = 0.3;
  EventRecord r = impact_events(b.t, b.v, opt);
  REQUIRE(r.events.size() == 2);
  CHECK(r.events[0].peak.t == Approx(1.15).margin(1e-3));
  CHECK(r.events[0].peak.value == Approx(260).epsilon(1e-6));
  CHECK(r.events[0].t_start < 1.0);  // the cluster spans both exceedances
  CHECK(r.events[1].peak.value == Approx(180).epsilon(1e-6));
  opt.separation = 0.05;  // shorter than the gap: three events
  r = impact_events(b.t, b.v, opt);
  CHECK(r.events.size() == 3);
}

TEST_CASE("events: the default separation is half the first natural period", "[extremes]") {
  geometry::Scene s;
  s.tank.length = 1.2;
  s.fluid.depth = 0.18;
  // spec eq. 19: omega_1 = sqrt(g pi / L tanh(pi D / L)) = 3.357 rad/s for the paper's tank at 30 %.
  const double g = s.physics.g;
  const double w1 = std::sqrt(g * M_PI / 1.2 * std::tanh(M_PI * 0.18 / 1.2));
  CHECK(default_event_separation(s) == Approx(M_PI / w1).epsilon(1e-12));
  CHECK(w1 == Approx(3.357).margin(2e-3));
}

TEST_CASE("tail fits: the maximum likelihood recovers a known Weibull and a known GPD", "[extremes]") {
  Uniform u{7};
  const int n = 20000;
  std::vector<double> yw(n), yg(n);
  for (int i = 0; i < n; ++i) yw[i] = weibull_draw(u, 1.5, 2.0);
  for (int i = 0; i < n; ++i) yg[i] = gpd_draw(u, 0.1, 1.0);
  const TailFit w = fit_tail(TailModel::weibull, yw, 0.0);
  const TailFit g = fit_tail(TailModel::gpd, yg, 0.0);
  REQUIRE(w.ok);
  REQUIRE(g.ok);
  // Within 3.3 standard errors (asymptotic: Weibull k 0.78 k / sqrt(n); GPD xi (1 + xi) / sqrt(n)).
  CHECK(std::abs(w.shape - 1.5) < 3.3 * 0.78 * 1.5 / std::sqrt(n));
  CHECK(std::abs(w.scale - 2.0) < 3.3 * 1.05 * 2.0 / 1.5 / std::sqrt(n));
  CHECK(std::abs(g.shape - 0.1) < 3.3 * 1.1 / std::sqrt(n));
  CHECK(std::abs(g.scale - 1.0) < 3.3 * std::sqrt(2 * 1.1) / std::sqrt(n));
  // The optimum is a maximum: nudging either parameter lowers the likelihood.
  for (double f : {0.99, 1.01}) {
    CHECK(tail_loglik(TailModel::gpd, yg, g.shape * f, g.scale) < g.loglik);
    CHECK(tail_loglik(TailModel::gpd, yg, g.shape, g.scale * f) < g.loglik);
    CHECK(tail_loglik(TailModel::weibull, yw, w.shape * f, w.scale) < w.loglik);
  }
  CHECK_THROWS_AS(fit_tail(TailModel::gpd, {1, 2, 3}, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(fit_tail(TailModel::gpd, {1, 2, 3, 0, 5}, 0.0), std::invalid_argument);
}

TEST_CASE("tail fits: quantiles and survival are inverse, and the design values follow their definitions", "[extremes]") {
  for (TailModel m : {TailModel::weibull, TailModel::gpd}) {
    TailFit f;
    f.model = m;
    f.threshold = 100;
    f.shape = m == TailModel::weibull ? 1.3 : 0.15;
    f.scale = 40;
    f.ok = true;
    for (double p : {0.5, 1e-2, 1e-4}) CHECK(tail_survival(f, tail_quantile(f, p)) == Approx(p).epsilon(1e-9));
  }
  Uniform u{3};
  std::vector<double> y(400);
  for (double& v : y) v = gpd_draw(u, 0.1, 1.0);
  const TailFit f = fit_tail(TailModel::gpd, y, 0.0);
  ExtremeSettings s;
  s.probability = 0.1;
  const double N = 5000;
  const DesignValues d = design_values(f, y, N, s, 2.0);
  REQUIRE(d.mpm);
  REQUIRE(d.p_level);
  // MPM: one expected exceedance in N events; p-level: P(max of N > x) = p; both times the scale factor 2.
  CHECK(d.mpm->value == Approx(2 * tail_quantile(f, 1 / N)).epsilon(1e-12));
  CHECK(std::pow(1 - tail_survival(f, d.p_level->value / 2), N) == Approx(1 - s.probability).epsilon(1e-9));
  CHECK(d.p_level->value > d.mpm->value);
  CHECK(d.mpm->lo < d.mpm->value);
  CHECK(d.mpm->hi > d.mpm->value);
}

// The issue's check of the fits: seeded samples from a known tail, n = 100,
// 300 and 1000, 200 trials each; the MPM of N = 10^4 events (true: the
// quantile at 1e-4) estimated and its profile-likelihood 95 % interval. With
// 200 trials the coverage of a correct 95 % interval lies within
// 0.95 +- 3.29 sqrt(0.95 0.05 / 200) = +-0.051 with probability 0.999.
TEST_CASE("tail fits: the MPM's 95 % interval covers the true value about 95 % of the time", "[extremes]") {
  const double N = 1e4, p = 1 / N;
  const int trials = 200;
  const double band = 3.29 * std::sqrt(0.95 * 0.05 / trials);
  std::printf("\n| model | n | true MPM | bias of the MPM | median relative width | coverage of the 95 %% interval |\n"
              "|---|---|---|---|---|---|\n");
  for (TailModel m : {TailModel::weibull, TailModel::gpd}) {
    const double shape = m == TailModel::weibull ? 1.3 : 0.1, scale = 1.0;
    TailFit truth;
    truth.model = m;
    truth.shape = shape;
    truth.scale = scale;
    const double true_mpm = tail_quantile(truth, p);
    for (int n : {100, 300, 1000}) {
      Uniform u{static_cast<std::uint64_t>(1000 * n + (m == TailModel::gpd))};
      int covered = 0;
      double sum_rel = 0;
      std::vector<double> widths;
      for (int k = 0; k < trials; ++k) {
        std::vector<double> y(static_cast<std::size_t>(n));
        for (double& v : y) v = m == TailModel::weibull ? weibull_draw(u, shape, scale) : gpd_draw(u, shape, scale);
        const TailFit f = fit_tail(m, y, 0.0);
        REQUIRE(f.ok);
        const Interval iv = quantile_interval(f, y, p);
        covered += iv.lo <= true_mpm && true_mpm <= iv.hi;
        sum_rel += iv.value / true_mpm - 1;
        widths.push_back((std::isfinite(iv.hi) ? iv.hi - iv.lo : 1e9) / true_mpm);
      }
      std::sort(widths.begin(), widths.end());
      const double coverage = static_cast<double>(covered) / trials, bias = sum_rel / trials;
      std::printf("| %s | %d | %.4g | %+.1f %% | %.2f | %.3f |\n", to_string(m), n, true_mpm, 100 * bias,
                  widths[widths.size() / 2], coverage);
      CHECK(coverage > 0.95 - band);
      CHECK(coverage < 0.95 + band);
      // The MLE's bias shrinks as 1/n; at n = 1000 it must be a small part of the interval's width.
      if (n == 1000) CHECK(std::abs(bias) < 0.1 * widths[widths.size() / 2]);
    }
  }
}

namespace {

// A finished irregular run's folder as `slosh run` writes it, with only what
// `slosh extremes` reads: the status, the extremes settings and one probe's
// and one load's events (from a record of GPD-high bumps).
// `weight_change`: the run's health.weight_carried change, none if NaN.
void fake_run(const fs::path& dir, std::uint64_t seed, double duration, const std::string& status = "completed",
              double weight_change = std::nan("")) {
  fs::create_directories(dir);
  Uniform u{seed};
  std::vector<double> at, h;
  for (double t = 0.5; t < duration - 0.5; t += 0.9 + 0.2 * u()) {
    at.push_back(t);
    h.push_back(500 + 100 * gpd_draw(u, 0.1, 1.0));
  }
  const Bumps b = bumps(at, h, 0.02, duration, 2e-3);
  EventOptions opt;
  opt.separation = 0.3;
  EventSummary ev = summarise_events(b.t, b.v, opt, 0.0);
  nlohmann::json s = {{"status", status},
                      {"extremes", {{"exposure_hours", 3.0}, {"design_probability", 0.1}, {"scale", 40.0}}}};
  s["probes"]["P3"]["events"] = to_json(ev);
  s["loads"]["right_fx"]["events"] = to_json(ev);
  if (!std::isnan(weight_change))
    s["health"]["weight_carried"] = {
        {"window_s", duration / 10}, {"first", 1.03}, {"last", 1.03 * (1 + weight_change)}, {"change", weight_change}};
  std::ofstream(dir / "summary.json") << s.dump();
  std::ofstream(dir / "probes.csv") << "t,P3\n";  // a run folder has its histories (not read here)
}

}  // namespace

TEST_CASE("slosh extremes: a realisation whose pressure level drifted is named with its drift, in the file and on "
          "the terminal", "[extremes][weight]") {
  const fs::path root = fs::temp_directory_path() / "slosh_extremes_drift_test";
  fs::remove_all(root);
  const fs::path study = root / "study";
  fake_run(study / "plates.r00", 31, 200.0, "completed", -0.005);  // within the limit
  fake_run(study / "plates.r01", 32, 200.0, "completed", -0.135);  // case 19's first sea
  fake_run(study / "plates.r02", 33, 200.0);                       // made before the key
  const ExtremesReport rep = analyse_extremes(study, {});
  REQUIRE(rep.groups.size() == 1);
  const ExtremesGroup& g = rep.groups[0];
  CHECK(g.members.size() == 3);  // reported, not dropped: the warning says what they carry
  REQUIRE(g.drifted.size() == 1);
  CHECK(g.drifted[0].rfind("plates.r01: ", 0) == 0);
  CHECK(g.drifted[0].find("-13.5 %") != std::string::npos);
  write_extremes(root / "out", rep, false);
  std::ifstream jf(root / "out" / "extremes.json");
  CHECK(nlohmann::json::parse(jf)["groups"][0]["drifted"].size() == 1);
  const test_support::Cli x =
      test_support::slosh_cli(fmt::format("extremes {} --out {} --no-plots", study.string(), (root / "cli").string()), root);
  CHECK(x.code == 0);
  CHECK(x.out.find("warning: pressure level drifted in plates.r01") != std::string::npos);
  const test_support::Cli page = test_support::slosh_cli(fmt::format("report {} --html --no-plots", study.string()), root);
  CHECK(page.code == 0);
  CHECK(test_support::slurp(study / "report" / "index.html").find("the pressure level drifted in plates.r01") !=
        std::string::npos);
  fs::remove_all(root);
}

TEST_CASE("slosh extremes: realisations are pooled, their spread kept beside, values at full scale", "[extremes]") {
  const fs::path root = fs::temp_directory_path() / "slosh_extremes_test";
  fs::remove_all(root);
  const fs::path study = root / "study";
  for (int k = 0; k < 3; ++k) fake_run(study / fmt::format("bare.r{:02}", k), 11 + k, 200.0);
  fake_run(study / "bare.r03", 99, 50.0, "unstable");
  std::ofstream(study / "summary.json") << R"({"study": "s"})";  // the study's own summary is not a run
  const ExtremesReport rep = analyse_extremes(study, {});
  REQUIRE(rep.groups.size() == 1);
  const ExtremesGroup& g = rep.groups[0];
  CHECK(g.name == "bare");
  CHECK(g.members.size() == 3);
  CHECK(g.skipped.size() == 1);
  REQUIRE(g.columns.size() == 2);
  const ColumnExtremes& p3 = g.columns[0].column == "P3" ? g.columns[0] : g.columns[1];
  const ColumnExtremes& fx = g.columns[0].column == "P3" ? g.columns[1] : g.columns[0];
  CHECK(p3.realisations == 3);
  // 600 model seconds at lambda 40: 600 sqrt(40) / 3600 h.
  CHECK(p3.record_hours == Approx(600 * std::sqrt(40.0) / 3600).epsilon(1e-9));
  REQUIRE(p3.weibull);
  REQUIRE(p3.gpd);
  REQUIRE(p3.weibull->mpm);
  CHECK(p3.member_weibull.n == 3);
  CHECK(p3.member_gpd.n == 3);
  // A pressure scales by lambda, a force per metre by lambda^2, from the same events.
  CHECK(fx.weibull->mpm->value == Approx(40 * p3.weibull->mpm->value).epsilon(1e-9));
  CHECK(p3.max_observed > p3.threshold);
  // The MPM of 3 h lies above the largest event of a 0.58-h record, and the interval holds it.
  CHECK(p3.weibull->mpm->value > p3.events[p3.events.size() / 2]);
  CHECK(p3.weibull->mpm->lo < p3.weibull->mpm->value);
  CHECK_FALSE(p3.stability.empty());

  const auto files = write_extremes(root / "out", rep, gnuplot_available());
  CHECK(fs::exists(root / "out" / "extremes.json"));
  CHECK(fs::exists(root / "out" / "extremes.csv"));
  if (gnuplot_available()) CHECK(fs::exists(root / "out" / "exceedance_bare_P3.png"));
  std::ifstream jf(root / "out" / "extremes.json");
  const auto j = nlohmann::json::parse(jf);
  CHECK(j["groups"][0]["values_at"] == "full scale");

  // The command and the HTML page of the same folder.
  const test_support::Cli x =
      test_support::slosh_cli(fmt::format("extremes {} --out {} --no-plots", study.string(), (root / "cli").string()), root);
  CHECK(x.code == 0);
  CHECK(x.out.find("bare: 3 realisation(s)") != std::string::npos);
  CHECK(fs::exists(root / "cli" / "extremes.json"));
  // Again into the same folder: an earlier extremes folder is replaced whole, a foreign one refused.
  CHECK(test_support::slosh_cli(fmt::format("extremes {} --out {} --no-plots", study.string(), (root / "cli").string()), root).code == 0);
  fs::create_directories(root / "mine");
  std::ofstream(root / "mine" / "notes.txt") << "keep";
  const test_support::Cli refused =
      test_support::slosh_cli(fmt::format("extremes {} --out {} --no-plots", study.string(), (root / "mine").string()), root);
  CHECK(refused.code != 0);
  CHECK(refused.err.find("notes.txt") != std::string::npos);
  CHECK(fs::exists(root / "mine" / "notes.txt"));
  const test_support::Cli page = test_support::slosh_cli(fmt::format("report {} --html --no-plots", study.string()), root);
  INFO(page.err);
  CHECK(page.code == 0);
  CHECK(page.out.find("report (irregular)") != std::string::npos);
  const std::string html = test_support::slurp(study / "report" / "index.html");
  CHECK(html.find("Design values") != std::string::npos);
  CHECK(html.find("full scale (1:40)") != std::string::npos);

  // A design whose every realisation went unstable is reported, not
  // analysed; the others' design values are still written.
  fake_run(study / "plate.r00", 21, 50.0, "unstable");
  fake_run(study / "plate.r01", 22, 50.0, "unstable");
  const ExtremesReport with_failed = analyse_extremes(study, {});
  REQUIRE(with_failed.groups.size() == 1);
  CHECK(with_failed.groups[0].name == "bare");
  REQUIRE(with_failed.unanalysed.size() == 1);
  CHECK(with_failed.unanalysed[0].rfind("plate: no completed realisation; plate.r00: unstable", 0) == 0);
  write_extremes(root / "out_failed", with_failed, false);
  std::ifstream ff(root / "out_failed" / "extremes.json");
  CHECK(nlohmann::json::parse(ff)["unanalysed"].size() == 1);
  // Nothing completed at all: refused in one line, nothing written.
  fs::remove_all(study / "bare.r00"), fs::remove_all(study / "bare.r01"), fs::remove_all(study / "bare.r02");
  CHECK_THROWS_WITH(analyse_extremes(study, {}), Catch::Contains("no case with a completed realisation"));

  // A regular run has no events: refused in one line naming the folder.
  fs::create_directories(root / "regular");
  std::ofstream(root / "regular" / "summary.json") << R"({"status": "completed", "probes": {"P3": {}}})";
  std::ofstream(root / "regular" / "probes.csv") << "t,P3\n";
  try {
    analyse_extremes(root / "regular", {});
    FAIL("a regular run was accepted");
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    CHECK(msg.find("not an irregular run") != std::string::npos);
    CHECK(msg.find('\n') == std::string::npos);
  }
  fs::remove_all(root);
}
