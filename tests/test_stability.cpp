// The stability suite at CI size: every stiff or extreme case completes with
// its invariants, or is refused or caught with a diagnosis; none writes NaN.
#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include "geometry/layout.hpp"
#include "geometry/scene.hpp"
#include "studies/stability.hpp"
#include "support.hpp"

using Catch::Matchers::Contains;

TEST_CASE("stability: the suite at tiny size completes or catches every case", "[stability][slow]") {
  test_support::TempDir d("slosh_stab_test_");
  studies::StabilityOptions opt;
  opt.study = std::string(SLOSH_SOURCE_DIR) + "/studies/stability/stability.yaml";
  opt.out = d / "stab";
  opt.dx = 0.04;
  opt.end_cap = 0.5;
  opt.progress = false;
  const auto t = studies::run_stability(opt);
  CHECK(t["passed"] == true);
  REQUIRE(t["rows"].size() >= 12);
  for (const auto& r : t["rows"]) {
    INFO(r.dump());
    const std::string name = r["case"];
    if (r["status"] != "refused") CHECK(r["nonfinite_in_output"] == false);
    if (name == "too_large_dt_refused") {
      CHECK(r["status"] == "refused");
      CHECK_THAT(r["diagnosis"].get<std::string>(), Contains("time.dt") && Contains("CFL limit"));
    } else if (name == "too_large_dt_caught") {
      CHECK(r["status"] == "caught");
      CHECK_THAT(r["diagnosis"].get<std::string>(), Contains("particle") && Contains("t ="));
    } else {
      CHECK(r["status"] == "completed");
      CHECK(r["invariants_held"] == true);
    }
  }
  REQUIRE(std::filesystem::exists(opt.out / "stability.md"));
  // Every row of the table has the header's columns (guard moves included).
  std::ifstream md(opt.out / "stability.md");
  std::string line, header;
  int rows = 0;
  while (std::getline(md, line)) {
    if (line.empty() || line[0] != '|') continue;
    if (header.empty()) {
      header = line;
      CHECK_THAT(header, Contains("guard moves"));
    }
    CHECK(std::count(line.begin(), line.end(), '|') == std::count(header.begin(), header.end(), '|'));
    ++rows;
  }
  CHECK(rows == static_cast<int>(t["rows"].size()) + 2);
}

TEST_CASE("stability: a CSV with a non-finite number is detected", "[stability]") {
  test_support::TempDir d("slosh_stab_test_");
  CHECK(!studies::csv_has_nonfinite(d.write("ok.csv", "t,P1\n0,1.5\n0.1,2e3\n")));
  CHECK(studies::csv_has_nonfinite(d.write("nan.csv", "t,P1\n0,1.5\n0.1,nan\n")));
  CHECK(studies::csv_has_nonfinite(d.write("inf.csv", "t,P1\n0,-inf\n")));
}

TEST_CASE("geometry: thickness 'thinnest' is the thinnest plate the resolution represents", "[stability][geometry]") {
  const std::string base =
      "name: t\nfluid: {depth: 0.12}\nresolution: {dx: 0.02}\ntime: {dt: 1.0e-4}\n"
      "baffles: [{type: vertical, x: 0.6, height: 0.08, thickness: ";
  const auto s = geometry::parse_scene(YAML::Load(base + "thinnest}]\n"), ".");
  const double tmin = geometry::min_plate_thickness(0.02, s.physics.h_factor);
  REQUIRE(s.baffles.size() == 1);
  CHECK(s.baffles[0].plates[0].thickness() == Approx(tmin).epsilon(1e-8));
  CHECK(s.baffles[0].plates[0].thickness() >= tmin);
  REQUIRE_THROWS_WITH(geometry::parse_scene(YAML::Load(base + "0.05}]\n"), "."), Contains("thickness"));
}
