// Ensembles (studies/ensemble.hpp, docs/ensembles.md): the seeded jitter of
// a member, the interval statistics, the expansion of a study into members,
// and an ensemble run through the CLI, extended and resumed.
#include <catch2/catch.hpp>

#include "support.hpp"

#include <cmath>
#include <random>
#include <set>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "geometry/build.hpp"
#include "geometry/scene.hpp"
#include "studies/ensemble.hpp"
#include "studies/scene_record.hpp"
#include "studies/study_file.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

using test_support::scene_error;
using test_support::scene_of;

TEST_CASE("ensemble: Student t quantiles match the tables, past 30 degrees of freedom too", "[ensemble]") {
  // t_{0.975} from the standard tables (e.g. NIST/SEMATECH e-Handbook 1.3.6.7.2).
  const std::vector<std::pair<int, double>> table = {{1, 12.706}, {2, 4.303}, {5, 2.571}, {10, 2.228},
                                                     {30, 2.042}, {40, 2.021}, {60, 2.000}, {100, 1.984},
                                                     {120, 1.980}};
  for (const auto& [dof, t] : table) {
    CAPTURE(dof);
    CHECK(studies::student_t975(dof) == Approx(t).margin(6e-4));
  }
  // Falls with dof towards the normal quantile, never below it.
  for (int d = 1; d < 500; ++d) {
    REQUIRE(studies::student_t975(d + 1) < studies::student_t975(d));
    REQUIRE(studies::student_t975(d) > 1.959964);
  }
  CHECK_THROWS(studies::student_t975(0));
}

TEST_CASE("ensemble: the 95 % interval of a mean covers the true mean 95 % of the time", "[ensemble]") {
  const studies::Spread s = studies::spread({1, 2, 3, 4});
  CHECK(s.n == 4);
  CHECK(s.mean == Approx(2.5));
  CHECK(s.sd == Approx(std::sqrt(5.0 / 3.0)));
  CHECK(s.ci95 == Approx(3.182446 * std::sqrt(5.0 / 3.0) / 2.0));
  const studies::Spread one = studies::spread({7.0});
  CHECK(one.mean == 7.0);
  CHECK(std::isnan(one.ci95));
  CHECK(studies::combined_uncertainty(3.0, 4.0) == Approx(5.0));
  CHECK(studies::combined_uncertainty(3.0, one.ci95) == Approx(3.0));
  // Coverage with 5 and with 8 samples of a normal: 4000 trials each, so
  // the observed rate has a standard error of 0.34 %.
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> normal(100.0, 15.0);
  for (int n : {5, 8}) {
    int covered = 0;
    const int trials = 4000;
    for (int k = 0; k < trials; ++k) {
      std::vector<double> v(static_cast<std::size_t>(n));
      for (double& x : v) x = normal(rng);
      const studies::Spread sp = studies::spread(v);
      covered += std::abs(sp.mean - 100.0) <= sp.ci95;
    }
    CAPTURE(n, covered);
    CHECK(covered / double(trials) == Approx(0.95).margin(0.012));
  }
}

TEST_CASE("ensemble: a member's fluid is jittered by at most jitter x dx, reproducibly, and nothing else moves",
          "[ensemble][geometry]") {
  const std::string text = test_support::kSmallRollingScene;
  const sph::Problem base = geometry::build_problem(scene_of(text));
  const sph::Problem m1 = geometry::build_problem(scene_of(text, {"ensemble.replicas=4", "ensemble.replica=1"}));
  const sph::Problem m1b = geometry::build_problem(scene_of(text, {"ensemble.replicas=4", "ensemble.replica=1"}));
  const sph::Problem m2 = geometry::build_problem(scene_of(text, {"ensemble.replicas=4", "ensemble.replica=2"}));
  const sph::Problem s2 =
      geometry::build_problem(scene_of(text, {"ensemble.replicas=4", "ensemble.replica=1", "ensemble.seed=2"}));
  const sph::Problem big = geometry::build_problem(
      scene_of(text, {"ensemble.replicas=4", "ensemble.replica=1", "ensemble.jitter=0.01"}));
  // The ensemble's size alone perturbs nothing.
  const sph::Problem sized = geometry::build_problem(scene_of(text, {"ensemble.replicas=4"}));
  REQUIRE(m1.fluid.size() == base.fluid.size());
  const double a = 1e-4 * 0.03;
  double largest = 0, mean_abs = 0;
  std::size_t differ2 = 0, differ_seed = 0;
  for (std::size_t i = 0; i < base.fluid.size(); ++i) {
    const double dx = m1.fluid[i].x - base.fluid[i].x, dy = m1.fluid[i].y - base.fluid[i].y;
    largest = std::max({largest, std::abs(dx), std::abs(dy)});
    mean_abs += (std::abs(dx) + std::abs(dy)) / (2.0 * base.fluid.size());
    REQUIRE(m1.fluid[i].x == m1b.fluid[i].x);
    REQUIRE(m1.fluid[i].y == m1b.fluid[i].y);
    REQUIRE(m1.fluid_rho[i] == base.fluid_rho[i]);
    REQUIRE(sized.fluid[i].x == base.fluid[i].x);
    differ2 += m2.fluid[i].x != m1.fluid[i].x;
    differ_seed += s2.fluid[i].x != m1.fluid[i].x;
    // The jitter scales with its key (the same unit draw, 100 times larger).
    REQUIRE(big.fluid[i].x - base.fluid[i].x == Approx(100.0 * dx).epsilon(1e-6).margin(1e-15));
  }
  CHECK(largest <= a);
  CHECK(largest > 0.9 * a);
  // A uniform draw on [-a, a]: mean |d| = a/2.
  CHECK(mean_abs == Approx(a / 2).epsilon(0.1));
  CHECK(differ2 == base.fluid.size());
  CHECK(differ_seed == base.fluid.size());
  REQUIRE(m1.wall.size() == base.wall.size());
  for (std::size_t i = 0; i < base.wall.size(); ++i) REQUIRE(m1.wall[i].x == base.wall[i].x);
}

TEST_CASE("ensemble: a member is its own scene hash, and the ensemble's size is in no hash", "[ensemble]") {
  const std::string text = test_support::kSmallRollingScene;
  const std::string h0 = studies::scene_hash(scene_of(text));
  CHECK(studies::scene_hash(scene_of(text, {"ensemble.replicas=8"})) == h0);
  const std::string m3of5 = studies::scene_hash(scene_of(text, {"ensemble.replicas=5", "ensemble.replica=3"}));
  const std::string m3of8 = studies::scene_hash(scene_of(text, {"ensemble.replicas=8", "ensemble.replica=3"}));
  const std::string m2of8 = studies::scene_hash(scene_of(text, {"ensemble.replicas=8", "ensemble.replica=2"}));
  const std::string seed = studies::scene_hash(scene_of(text, {"ensemble.replicas=8", "ensemble.replica=3", "ensemble.seed=9"}));
  CHECK(m3of5 == m3of8);
  CHECK(m3of8 != h0);
  CHECK(m2of8 != m3of8);
  CHECK(seed != m3of8);
}

TEST_CASE("ensemble: bad ensemble keys are one line naming the key and value", "[ensemble][scene]") {
  const std::string text = test_support::kSmallRollingScene;
  CHECK_THAT(scene_error(text, {"ensemble.replicas=0"}), Contains("ensemble.replicas = 0") && Contains("[1, 1000]"));
  CHECK_THAT(scene_error(text, {"ensemble.replicas=3", "ensemble.replica=3"}),
             Contains("ensemble.replica = 3") && Contains("replicas - 1 = 2"));
  CHECK_THAT(scene_error(text, {"ensemble.jitter=0.5"}), Contains("ensemble.jitter = 0.5"));
  CHECK_THAT(scene_error(text, {"ensemble.seed=-1"}), Contains("ensemble.seed = -1"));
  CHECK_THAT(scene_error(text, {"ensemble.replica_count=2"}), Contains("ensemble.replica_count"));
  for (const auto& o : {"ensemble.replicas=0", "ensemble.jitter=0.5"})
    CHECK(scene_error(text, {o}).find('\n') == std::string::npos);
}

TEST_CASE("ensemble: a study's cases that ask for replicas become their members, the selection too", "[ensemble][study]") {
  test_support::TempDir tmp;
  const fs::path file = tmp.write("tiny.yaml", std::string(test_support::kTinyStudy) +
                                                   "  d: {ensemble: {replicas: 3, seed: 4}}\n");
  const studies::Study st = studies::load_study(file);
  const studies::ExpandedStudy ex = studies::expand_replicas(st, {"a", "d"}, {});
  CHECK(ex.has_ensembles);
  CHECK(ex.study.case_names == std::vector<std::string>{"a", "b", "c", "d.r00", "d.r01", "d.r02"});
  CHECK(ex.selection == std::vector<std::string>{"a", "d.r00", "d.r01", "d.r02"});
  const geometry::Scene m = studies::load_study_case(ex.study, "d.r02");
  CHECK(m.ensemble.replica == 2);
  CHECK(m.ensemble.seed == 4);
  // --replicas N is an override of every case.
  const studies::ExpandedStudy all = studies::expand_replicas(st, {}, {"ensemble.replicas=2"});
  CHECK(all.study.case_names.size() == 4 * 2);
  CHECK(all.study.case_names[1] == "a.r01");
  CHECK(studies::member_name("x", 7, 120) == "x.r007");
  // Without replicas the study is as it was.
  const studies::ExpandedStudy none = studies::expand_replicas(st, {}, {"ensemble.replicas=1"});
  CHECK_FALSE(none.has_ensembles);
  CHECK(none.study.case_names == std::vector<std::string>{"a", "b", "c", "d"});
}

TEST_CASE("ensemble: the rows are replica means and intervals of the completed members only", "[ensemble]") {
  using ojson = nlohmann::ordered_json;
  std::vector<ojson> rows;
  const std::vector<double> p1 = {3000, 3200, 3100, 9999};
  for (int k = 0; k < 4; ++k) {
    ojson r;
    r["case"] = studies::member_name("c", k, 4);
    r["status"] = k == 3 ? "unstable" : "completed";
    r["dx"] = 0.006;
    r["wall_seconds"] = 10.0;
    r["P1_filtered_mean_peak"] = p1[static_cast<std::size_t>(k)];
    r["P1_filtered_peaks"] = 4;
    r["ensemble"] = "c";
    r["replica"] = k;
    rows.push_back(r);
  }
  ojson other;
  other["case"] = "plain";
  other["status"] = "completed";
  rows.insert(rows.begin(), other);
  const auto e = studies::ensemble_rows(rows);
  REQUIRE(e.size() == 1);
  CHECK(e[0]["case"] == "c");
  CHECK(e[0]["status"] == "unstable");
  CHECK(e[0]["replicas"] == 4);
  CHECK(e[0]["finished"] == 4);
  CHECK(e[0]["unstable"] == 1);
  CHECK(e[0]["wall_seconds"].get<double>() == Approx(40.0));
  CHECK(e[0]["P1_filtered_mean_peak"].get<double>() == Approx(3100.0));
  CHECK(e[0]["P1_filtered_mean_peak_sd"].get<double>() == Approx(100.0));
  CHECK(e[0]["P1_filtered_mean_peak_ci95"].get<double>() == Approx(4.302653 * 100.0 / std::sqrt(3.0)));
  CHECK(e[0]["P1_filtered_mean_peak_n"] == 3);
  CHECK_FALSE(e[0].contains("P1_filtered_peaks_sd"));
}

TEST_CASE("ensemble: slosh run --replicas runs the members, and a larger ensemble reruns only the new ones",
          "[ensemble][cli][slow]") {
  test_support::TempDir tmp;
  const fs::path scene = tmp.write("small.yaml", test_support::kSmallRollingScene);
  const fs::path out = tmp / "ens";
  const std::string base = "--threads 1 run " + scene.string() + " --out " + out.string() + " --quiet";
  const auto r3 = test_support::slosh_cli(base + " --replicas 3", tmp.path);
  INFO(r3.out << r3.err);
  REQUIRE(r3.code == 0);
  CHECK_THAT(r3.out, Contains("3 ran, 0 skipped"));
  CHECK_THAT(r3.out, Contains("P1 filtered peaks [Pa], replica mean"));
  const auto r4 = test_support::slosh_cli(base + " --replicas 4", tmp.path);
  REQUIRE(r4.code == 0);
  CHECK_THAT(r4.out, Contains("1 ran, 3 skipped"));
  std::ifstream f(out / "ensemble.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  const auto& e = j["ensembles"][0];
  CHECK(e["case"] == "small");
  CHECK(e["replicas"] == 4);
  CHECK(e["P1_filtered_mean_peak_n"] == 4);
  // The perturbation acts (the members' peaks differ) and stays below the
  // physics (a spread of a few per cent, not of the load itself).
  std::set<double> values;
  std::vector<double> v;
  for (int k = 0; k < 4; ++k) {
    std::ifstream s(out / studies::member_name("small", k, 4) / "summary.json");
    const double mp = nlohmann::json::parse(s)["probes"]["P1"]["filtered"]["mean_peak"];
    values.insert(mp);
    v.push_back(mp);
  }
  CHECK(values.size() == 4);
  const studies::Spread sp = studies::spread(v);
  CHECK(sp.mean == Approx(e["P1_filtered_mean_peak"].get<double>()));
  CHECK(sp.sd / sp.mean < 0.1);
  CHECK(sp.sd / sp.mean > 1e-6);
  const auto& by = e["peaks_by_index"]["P1"]["filtered"];
  REQUIRE(by.size() >= 2);
  CHECK(by[0]["n"] == 4);
}
