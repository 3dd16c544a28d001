// Study files: a base scene and named variations (studies/study_file.hpp).
#include <catch2/catch.hpp>

#include "support.hpp"
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "geometry/layout.hpp"
#include "geometry/scene.hpp"
#include "studies/study_file.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

struct TempDir : test_support::TempDir {
  TempDir() : test_support::TempDir("slosh_study_test_") {}
};

const std::string kStudy = R"(
study: demo
description: a small study
base:
  tank: {length: 1.2, height: 0.6}
  fluid: {depth: 0.18}
  time: {end: 2.0, dt: 5.0e-5}
  motion: {type: roll, amplitude_deg: 8, omega: 3.357}
  probes: [{name: P1, x: 1.17, y: 0.0}, {name: P3, x: 1.2, y: 0.15}]
  gauges: [{name: G1, x: 0.05}]
cases:
  plain: {}
  slow: {motion: {omega: 2.0}}
  deep: {fluid: {depth: 0.3}, probes: [{name: Q, x: 0.6, y: 0.0}]}
  still: {motion: {type: none}, gauges: ~}
  fin: {baffles: [{type: vertical, x: 0.6, height: 0.144}]}
)";

const fs::path kPaper = fs::path(SLOSH_SOURCE_DIR) / "studies/paper";

}  // namespace

TEST_CASE("study: a case is deep-merged onto the base", "[study]") {
  TempDir dir;
  const fs::path f = dir.write("demo.yaml", kStudy);
  const studies::Study st = studies::load_study(f);
  CHECK(st.name == "demo");
  CHECK(st.description == "a small study");
  CHECK(st.case_names == std::vector<std::string>{"plain", "slow", "deep", "still", "fin"});

  // maps merge key by key: omega changes, amplitude and type stay
  const geometry::Scene slow = studies::load_study_case(f, "slow");
  CHECK(slow.name == "slow");
  CHECK(slow.motion.type == geometry::MotionKind::roll);
  CHECK(slow.motion.amplitude_deg == 8);
  CHECK(slow.motion.omega == 2.0);
  CHECK(slow.time.end == 2.0);

  // lists replace; the sibling keys of a changed map stay
  const geometry::Scene deep = studies::load_study_case(f, "deep");
  REQUIRE(deep.fluid.depth);
  CHECK(*deep.fluid.depth == 0.3);
  REQUIRE(deep.probes.size() == 1);
  CHECK(deep.probes[0].name == "Q");
  CHECK(deep.gauges.size() == 1);
  CHECK(deep.tank.length == 1.2);

  // ~ removes a key
  const geometry::Scene still = studies::load_study_case(f, "still");
  CHECK(still.motion.type == geometry::MotionKind::none);
  CHECK(still.gauges.empty());

  // {} is the base as it is, named after the case
  const geometry::Scene plain = studies::load_study_case(f, "plain");
  CHECK(plain.name == "plain");
  CHECK(plain.motion.omega == 3.357);
  CHECK(plain.baffles.empty());
  const geometry::Scene fin = studies::load_study_case(f, "fin");
  REQUIRE(fin.baffles.size() == 1);
  CHECK(fin.baffles[0].plates[0].y1 == Approx(0.144));

  // merging does not change the inputs
  const YAML::Node base = YAML::Load("{a: {b: 1, c: [1, 2]}, d: 3}");
  const YAML::Node over = YAML::Load("{a: {c: [9], e: 5}, d: ~}");
  const YAML::Node m = studies::merge_documents(base, over);
  CHECK(m["a"]["b"].as<int>() == 1);
  CHECK(m["a"]["c"].size() == 1);
  CHECK(m["a"]["e"].as<int>() == 5);
  CHECK_FALSE(m["d"]);
  CHECK(base["a"]["c"].size() == 2);
  CHECK(base["d"].as<int>() == 3);
  CHECK_FALSE(base["a"]["e"]);
}

TEST_CASE("study: overrides apply after the merge", "[study]") {
  TempDir dir;
  const fs::path f = dir.write("demo.yaml", kStudy);
  const geometry::Scene s = studies::load_study_case(f, "deep", {"fluid.depth=0.25", "motion.omega=4.1"});
  CHECK(*s.fluid.depth == 0.25);
  CHECK(s.motion.omega == 4.1);
  CHECK(s.motion.amplitude_deg == 8);
  const geometry::Scene b = studies::load_study_case(f, "fin", {"resolution.dx=0.008"});
  CHECK(b.dx == 0.008);
  CHECK(b.baffles.size() == 1);
  // an override can break a case: the error names the file and the case
  CHECK_THROWS_WITH(studies::load_study_case(f, "fin", {"resolution.dx=0.01"}),
                    Contains("demo.yaml [case fin]: scene: baffles[0] (b0).thickness = 0.024") &&
                        Contains("finer dx"));
}

TEST_CASE("study: an unknown case, a bad study and a scene are told apart", "[study]") {
  TempDir dir;
  const fs::path f = dir.write("demo.yaml", kStudy);
  try {
    (void)studies::load_study_case(f, "case99");
    FAIL("no error for an unknown case");
  } catch (const studies::StudyFileError& e) {
    const std::string msg = e.what();
    CHECK(msg.find('\n') == std::string::npos);
    CHECK_THAT(msg, Contains("no case 'case99'") && Contains("cases: plain, slow, deep, still, fin"));
  }
  CHECK(studies::is_study_file(f));
  CHECK_FALSE(studies::is_study_file(kPaper / "case01.yaml"));
  CHECK_FALSE(studies::is_study_file(dir.path / "missing.yaml"));
  CHECK_FALSE(studies::is_study_file(dir.write("broken.yaml", "study: [unclosed\n")));

  CHECK_THROWS_WITH(studies::load_study(dir.write("a.yaml", "study: x\nbase: {}\n")), Contains("missing 'cases'"));
  CHECK_THROWS_WITH(studies::load_study(dir.write("b.yaml", "study: x\nbase: {}\ncases: {a: 3}\n")),
                    Contains("case 'a' must be a map"));
  CHECK_THROWS_WITH(studies::load_study(dir.write("c.yaml", "study: x\nbase: {}\ncases: {a: {}}\nextra: 1\n")),
                    Contains("unknown key 'extra'"));
  // a case's scene error says which case
  const fs::path bad = dir.write("bad.yaml", "study: x\nbase: {fluid: {depth: 0.18}}\ncases: {c1: {tank: {lenght: 1}}}\n");
  CHECK_THROWS_WITH(studies::load_study_case(bad, "c1"), Contains("[case c1]") && Contains("unknown key 'tank.lenght'"));
}

TEST_CASE("study: the paper's tables load, every case valid", "[study]") {
  const studies::Study t2 = studies::load_study(kPaper / "table2.yaml");
  CHECK(t2.case_names == std::vector<std::string>{"case02", "case03", "case04", "case05", "case06", "case07", "case08",
                                                  "case09"});
  struct Row { const char* name; double theta, omega, depth; };
  for (const Row& r : {Row{"case02", 4, 2, 0.18}, Row{"case03", 4, 3.357, 0.18}, Row{"case04", 4, 5, 0.18},
                       Row{"case05", 8, 2, 0.18}, Row{"case06", 8, 3.357, 0.18}, Row{"case07", 8, 5, 0.18},
                       Row{"case08", 8, 4.1, 0.30}, Row{"case09", 8, 4.53, 0.42}}) {
    const geometry::Scene s = studies::load_study_case(t2, r.name);
    INFO(r.name);
    CHECK(s.motion.amplitude_deg == r.theta);
    CHECK(s.motion.omega == r.omega);
    CHECK(*s.fluid.depth == r.depth);
    CHECK(s.dx == 0.006);
    CHECK(s.time.dt == 5e-5);
    CHECK(s.time.end == 10.0);
    CHECK(s.physics.c0 == 25);
    CHECK(s.baffles.empty());
    REQUIRE(s.probes.size() == 2);
    CHECK(s.probes[1].y == 0.15);
  }

  const studies::Study t4 = studies::load_study(kPaper / "table4.yaml");
  REQUIRE(t4.case_names.size() == 14);
  CHECK(t4.case_names.front() == "case06");
  const double D = 0.18, t = 0.024;
  struct Case4 { const char* name; const char* type; double hb; std::size_t plates; };
  for (const Case4& c : {Case4{"case10", "vertical", D, 1}, Case4{"case11", "vertical", 0.8 * D, 1},
                         Case4{"case12", "vertical", 0.6 * D, 1}, Case4{"case13", "T", D, 2},
                         Case4{"case14", "T", 0.8 * D, 2}, Case4{"case15", "T", 0.6 * D, 2},
                         Case4{"case16", "horizontal", D, 2}, Case4{"case17", "horizontal", 0.8 * D, 2},
                         Case4{"case18", "horizontal", 0.6 * D, 2}, Case4{"case19", "double_T", 0.8 * D, 4},
                         Case4{"case20", "vertical_horizontal", 0.8 * D, 3},
                         Case4{"case21", "double_vertical_horizontal", 0.8 * D, 4},
                         Case4{"case22", "triple_vertical", 0.8 * D, 3}}) {
    INFO(c.name);
    const geometry::Scene s = studies::load_study_case(t4, c.name);
    CHECK(s.motion.amplitude_deg == 8);
    CHECK(s.motion.omega == 3.357);
    CHECK(*s.fluid.depth == D);
    REQUIRE(s.baffles.size() == 1);
    CHECK(s.baffles[0].type == c.type);
    CHECK(s.baffles[0].plates.size() == c.plates);
    double top = 0;
    for (const auto& p : s.baffles[0].plates) {
      top = std::max(top, p.y1);
      CHECK(p.thickness() == Approx(t));
    }
    CHECK(top == Approx(c.hb));  // H_b is the baffle's highest surface
  }
  CHECK(studies::load_study_case(t4, "case06").baffles.empty());
}

TEST_CASE("study: slosh run takes a study file with --case", "[study][cli]") {
  TempDir dir;
  const std::string bin = SLOSH_BINARY;
  const fs::path log = dir.path / "log";
  auto run = [&](const std::string& args) {
    return std::system((bin + " run " + args + " > " + log.string() + " 2>&1").c_str());
  };
  auto text = [&] {
    std::ifstream f(log);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  };
  const std::string t4 = (kPaper / "table4.yaml").string();
  CHECK(run(t4 + " --out " + (dir.path / "x").string()) != 0);
  CHECK_THAT(text(), Contains("is a study file") && Contains("give --case NAME") && Contains("case06, case10"));
  CHECK(run(t4 + " --case case99 --out " + (dir.path / "x").string()) != 0);
  CHECK_THAT(text(), Contains("no case 'case99'"));
  CHECK(run((kPaper / "case01.yaml").string() + " --case case10 --out " + (dir.path / "x").string()) != 0);
  CHECK_THAT(text(), Contains("not a study file"));

  // a few steps of case 19: the baffle's load is in loads.csv
  const fs::path out = dir.path / "case19";
  REQUIRE(run(t4 + " --case case19 --set time.end=0.002 --set output.snapshot_every=0 --no-progress --out " +
              out.string()) == 0);
  std::ifstream loads(out / "loads.csv");
  std::string header;
  std::getline(loads, header);
  CHECK_THAT(header, Contains("b0_fx") && Contains("b0_fy"));
}
