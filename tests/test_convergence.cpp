// Resolution studies, reference data and the adaptive step (issue: error against run time).
#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include "geometry/scene.hpp"
#include "studies/convergence.hpp"
#include "studies/reference.hpp"
#include "studies/run.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

struct TempDir : test_support::TempDir {
  TempDir() : test_support::TempDir("slosh_conv_test_") {}
};

const std::string kScene = test_support::kSmallRollingScene;

}  // namespace

TEST_CASE("convergence: observed order recovers the exponent of f0 + C h^p", "[convergence]") {
  for (double p : {0.8, 1.0, 1.5, 2.0, 3.0}) {
    auto f = [&](double h) { return 3.0 - 7.0 * std::pow(h, p); };
    const double h1 = 0.005, h2 = 0.006, h3 = 0.008;  // unequal ratios, as the paper's spacings
    CHECK(studies::observed_order(h1, h2, h3, f(h1), f(h2), f(h3)) == Approx(p).epsilon(1e-6));
  }
  // Oscillating results are not in the asymptotic range: no order.
  CHECK(std::isnan(studies::observed_order(0.005, 0.006, 0.008, 1.0, 1.1, 1.05)));
}

TEST_CASE("convergence: error against a reference series and against reference peaks", "[convergence][reference]") {
  studies::ReferenceSeries ref;
  for (int k = 0; k <= 100; ++k) {
    ref.t.push_back(0.01 * k);
    ref.v.push_back(std::sin(0.01 * k * 6.0));
  }
  std::vector<double> t, v;
  for (int k = 0; k <= 1000; ++k) {
    t.push_back(0.001 * k);
    v.push_back(std::sin(0.001 * k * 6.0) + 0.1);  // offset by 0.1
  }
  const auto e = studies::compare_series(t, v, ref);
  CHECK(e.samples == 101);
  CHECK(e.bias == Approx(0.1).epsilon(1e-3));
  CHECK(e.rms == Approx(0.1).epsilon(1e-3));
  CHECK(e.nrms == Approx(0.1 / 1.0).epsilon(2e-3));

  const nlohmann::json peaks = nlohmann::json::parse(R"([{"t": 1, "value": 110}, {"t": 2, "value": 90}])");
  const auto c = studies::compare_peaks(peaks, {100, 100, 100});
  CHECK(c["compared"] == 2);
  CHECK(c["mean_abs_error_pct"].get<double>() == Approx(10.0));
  CHECK(c["mean_peak_error_pct"].get<double>() == Approx(0.0).margin(1e-12));
  CHECK(!c["peaks"][2].contains("value"));
}

TEST_CASE("convergence: a malformed reference series is refused naming file and line", "[convergence][reference]") {
  TempDir d;
  const auto bad = d.write("ref.csv", "t,p\n0.0,1\n0.1,2\n0.1,3\n");
  REQUIRE_THROWS_WITH(studies::read_reference_series(bad), Contains("line 4") && Contains("does not increase"));
  const auto text = d.write("ref2.csv", "t,p\n0.0,1\n0.1,abc\n");
  REQUIRE_THROWS_WITH(studies::read_reference_series(text), Contains("line 3") && Contains("two numbers"));
}

TEST_CASE("convergence: table over spacings, reused runs, and the adaptive row", "[convergence][slow]") {
  TempDir d;
  // A reference series (a flat 500 Pa) and reference peaks for P1.
  {
    std::ofstream f(d / "p1_ref.csv");
    f << "t,p\n";
    for (int k = 0; k <= 300; ++k) f << 0.01 * k << ",500\n";
  }
  const auto scene_file = d.write("small.yaml", kScene + "reference:\n  P1: {peaks: [900, 900], series: p1_ref.csv}\n");
  studies::ConvergenceOptions opt;
  opt.dx = {0.04, 0.05, 0.06};
  opt.adaptive_dx = 0.05;
  opt.out = d / "conv";
  opt.progress = false;
  const auto loader = [&](const std::vector<std::string>& extra) { return geometry::load_scene(scene_file, extra); };
  const auto table = studies::run_convergence(loader, opt);
  REQUIRE(table["rows"].size() == 4);
  // coarse to fine, the adaptive run after the fixed run of its spacing
  CHECK(table["rows"][0]["dx"] == 0.06);
  CHECK(table["rows"][1]["dx"] == 0.05);
  CHECK(table["rows"][2]["dt"] == "adaptive");
  CHECK(table["rows"][3]["dx"] == 0.04);
  // the fixed step scales with dx (same Courant number as the scene)
  CHECK(table["rows"][0]["dt"].get<double>() == Approx(2.5e-4 * 0.06 / 0.03));
  for (const auto& r : table["rows"]) {
    CHECK(r["status"] == "completed");
    const auto& p = r["probes"]["P1"];
    INFO(p.dump());
    REQUIRE(p["peaks"].size() >= 1);
    REQUIRE(p.contains("error_vs_reference_pct"));
    REQUIRE(p.contains("series_nrms"));
    CHECK(p["series_nrms"].get<double>() > 0.0);
  }
  REQUIRE(table["rows"][3]["probes"]["P1"].contains("mean_vs_finest_pct"));
  CHECK(table["rows"][3]["probes"]["P1"]["mean_vs_finest_pct"].get<double>() == Approx(0.0).margin(1e-12));
  CHECK(table["order"].contains("P1"));
  for (const char* f : {"convergence.csv", "convergence.md", "convergence.json"}) CHECK(fs::exists(opt.out / f));
  std::ifstream csv(opt.out / "convergence.csv");
  std::string header;
  std::getline(csv, header);
  CHECK_THAT(header, Contains("P1_error_vs_reference_pct") && Contains("wall_seconds"));

  // A second call reuses every finished run: no summary is rewritten.
  const auto stamp = fs::last_write_time(opt.out / "dx0.04" / "summary.json");
  const auto again = studies::run_convergence(loader, opt);
  CHECK(fs::last_write_time(opt.out / "dx0.04" / "summary.json") == stamp);
  CHECK(again["rows"].dump() == table["rows"].dump());
}

TEST_CASE("convergence: a spacing the scene cannot take fails before any run", "[convergence]") {
  TempDir d;
  const auto scene_file = d.write(
      "baffle.yaml", kScene + "baffles: [{type: vertical, x: 0.3, height: 0.06, thickness: 0.09}]\n");
  studies::ConvergenceOptions opt;
  opt.dx = {0.03, 0.04};  // 0.09 m is too thin for dx = 0.04 (3h - dx = 0.108 m)
  opt.out = d / "conv";
  opt.progress = false;
  const auto loader = [&](const std::vector<std::string>& extra) { return geometry::load_scene(scene_file, extra); };
  REQUIRE_THROWS_WITH(studies::run_convergence(loader, opt), Contains("thickness"));
  CHECK(!fs::exists(opt.out));
}

