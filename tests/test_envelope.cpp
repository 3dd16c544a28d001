// The service envelope (issue 31): conditions (studies/conditions.hpp), a
// study run under each (studies/study_file.hpp) and the table of load ratios
// (studies/envelope.hpp).
#include <catch2/catch.hpp>

#include "support.hpp"
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <nlohmann/json.hpp>

#include "geometry/baffle.hpp"
#include "geometry/scene.hpp"
#include "studies/conditions.hpp"
#include "studies/envelope.hpp"
#include "studies/study_file.hpp"
#include "optimize/design_space.hpp"
#include "optimize/study.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

struct TempDir : test_support::TempDir {
  TempDir() : test_support::TempDir("slosh_envelope_test_") {}
};

[[noreturn]] void raise(const std::string& m) { throw studies::StudyFileError(m); }
const geometry::YamlReader kReader("test", raise, geometry::YamlReader::AllowedKeys::listed);

const std::string kStudy = R"(
study: env
base:
  tank: {length: 1.2, height: 0.6}
  fluid: {depth: 0.18}
  time: {end: 2.0, dt: 5.0e-5}
  motion: {type: roll, amplitude_deg: 8, omega: 3.357}
  probes: [{name: P1, x: 1.17, y: 0.0}, {name: P3, x: 1.2, y: 0.15}]
cases:
  bare: {}
  fin: {baffles: [{type: vertical, x: 0.6, height: 0.144}]}
conditions:
  - {name: low, filling: 0.1, motion: {omega_ratio: 1.0}, weight: 1}
  - {name: mid, depth: 0.18, motion: {omega_ratio: 0.8}, weight: 3}
  - {name: as_is}
)";

}  // namespace

TEST_CASE("conditions: omega_ratio is the linear theory's omega_1 at the condition's own filling", "[envelope]") {
  // Issue 31's values for the paper's tank (1.2 m long, g 9.8): the textbook
  // omega_1 = sqrt(g k tanh(k D)), k = pi / L, at 10/20/30/50/70 % of 0.6 m.
  const double expect[] = {2.00, 2.79, 3.36, 4.10, 4.53};
  const double fill[] = {0.1, 0.2, 0.3, 0.5, 0.7};
  for (int i = 0; i < 5; ++i) CHECK(studies::first_natural_frequency(1.2, fill[i] * 0.6, 9.8) == Approx(expect[i]).margin(0.006));

  const YAML::Node doc = YAML::Load("{tank: {length: 1.2, height: 0.6}, fluid: {depth: 0.18}, physics: {g: 9.8}, "
                                    "motion: {type: roll, amplitude_deg: 8, omega: 3.357}}");
  const auto cs = studies::read_conditions(kReader, YAML::Load("[{name: a, filling: 0.5, motion: {omega_ratio: 1.2}}, "
                                                               "{name: b, motion: {amplitude_deg: 4}}]"),
                                           "conditions");
  REQUIRE(cs.size() == 2);
  const auto a = studies::resolve_condition(kReader, cs[0], doc);
  CHECK(a.depth == Approx(0.3));
  CHECK(a.omega == Approx(1.2 * std::sqrt(9.8 * M_PI / 1.2 * std::tanh(M_PI * 0.3 / 1.2))));
  CHECK(a.keys["fluid"]["depth"].as<double>() == Approx(0.3));
  CHECK(a.keys["motion"]["omega"].as<double>() == Approx(a.omega).epsilon(1e-15));
  CHECK_FALSE(a.keys["motion"]["omega_ratio"]);
  // A condition that changes neither filling nor frequency keeps its motion
  // keys as written and adds no fluid key: the scene of before.
  const auto b = studies::resolve_condition(kReader, cs[1], doc);
  CHECK_FALSE(b.keys["fluid"]);
  CHECK(b.keys["motion"]["amplitude_deg"].as<double>() == 4);
  CHECK(b.depth == Approx(0.18));
  CHECK(b.omega == Approx(3.357));
}

TEST_CASE("conditions: bad input is one line naming the key", "[envelope]") {
  const YAML::Node doc = YAML::Load("{fluid: {depth: 0.18}, motion: {type: irregular}}");
  auto read = [](const char* text) { return studies::read_conditions(kReader, YAML::Load(text), "conditions"); };
  CHECK_THROWS_WITH(read("[{name: a, filling: 1.2}]"), Contains("conditions[0].filling = 1.2"));
  CHECK_THROWS_WITH(read("[{name: a, filling: 0.2, depth: 0.1}]"), Contains("either 'filling'"));
  CHECK_THROWS_WITH(read("[{name: a}, {name: a}]"), Contains("conditions[1].name = 'a': listed twice"));
  CHECK_THROWS_WITH(read("[{name: a, weight: 0}]"), Contains("conditions[0].weight"));
  CHECK_THROWS_WITH(read("[{name: a, sea: 3}]"), Contains("sea"));
  CHECK_THROWS_WITH(read("[]"), Contains("conditions"));
  const auto irregular = read("[{name: a, motion: {omega_ratio: 1}}]");
  CHECK_THROWS_WITH(studies::resolve_condition(kReader, irregular[0], doc),
                    Contains("conditions[0].motion.omega_ratio = 1: a ratio to omega_1 needs a regular roll or sway"));
  const auto both = read("[{name: a, motion: {type: roll, omega: 2, omega_ratio: 1}}]");
  CHECK_THROWS_WITH(studies::resolve_condition(kReader, both[0], doc), Contains("either 'omega' or 'omega_ratio'"));
  const auto deep = read("[{name: a, depth: 0.7}]");
  CHECK_THROWS_WITH(studies::resolve_condition(kReader, deep[0], doc), Contains("conditions[0].depth = 0.7"));
}

TEST_CASE("study: every case runs under every condition, and a --case name selects its conditions", "[envelope]") {
  TempDir dir;
  const fs::path f = dir.write("env.yaml", kStudy);
  const studies::Study st = studies::load_study(f);
  CHECK(st.designs == std::vector<std::string>{"bare", "fin"});
  CHECK(st.case_names == std::vector<std::string>{"bare@low", "bare@mid", "bare@as_is", "fin@low", "fin@mid", "fin@as_is"});
  CHECK(studies::cases_of(st, "fin") == std::vector<std::string>{"fin@low", "fin@mid", "fin@as_is"});
  CHECK(studies::cases_of(st, "fin@mid") == std::vector<std::string>{"fin@mid"});

  const geometry::Scene low = studies::load_study_case(st, "fin@low");
  REQUIRE(low.fluid.depth);
  CHECK(*low.fluid.depth == Approx(0.06));
  CHECK(low.motion.omega == Approx(studies::first_natural_frequency(1.2, 0.06, 9.8)));
  CHECK(low.motion.amplitude_deg == 8);
  // The same steel at every filling: the plate is 0.144 m high at 0.06 m and at 0.18 m.
  REQUIRE(low.baffles.size() == 1);
  CHECK(low.baffles[0].plates[0].y1 == Approx(0.144));
  const geometry::Scene mid = studies::load_study_case(st, "fin@mid");
  CHECK(mid.motion.omega == Approx(0.8 * studies::first_natural_frequency(1.2, 0.18, 9.8)));
  CHECK(mid.baffles[0].plates[0].y1 == Approx(0.144));
  // A condition with nothing of its own is the case as written, under its own name.
  const geometry::Scene as_is = studies::load_study_case(st, "fin@as_is");
  CHECK(as_is.motion.omega == 3.357);
  CHECK(*as_is.fluid.depth == 0.18);
  CHECK(as_is.name == "fin@as_is");
  CHECK_THROWS_WITH(studies::load_study_case(st, "fin"), Contains("each as <case>@<condition>"));
}

TEST_CASE("study: a baffle left to the filling depth is refused when the conditions vary the filling", "[envelope]") {
  TempDir dir;
  std::string text = kStudy;
  text.replace(text.find("height: 0.144"), 13, "thickness: 0.024");
  CHECK_THROWS_WITH(studies::load_study(dir.write("env.yaml", text)),
                    Contains("case 'fin': baffles[0].height: not given, so it is the filling depth"));
  // The same baffle under conditions that keep the filling is fine.
  std::string same = text.substr(0, text.find("conditions:")) + "conditions:\n  - {name: a, motion: {omega_ratio: 1.0}}\n";
  CHECK_NOTHROW(studies::load_study(dir.write("same.yaml", same)));
  // depth_keys names each type's depth-relative key.
  geometry::BaffleSpec shelf;
  shelf.type = geometry::BaffleType::horizontal;
  CHECK(geometry::depth_keys(shelf) == std::vector<std::string>{"y"});
  shelf.y = 0.1;
  CHECK(geometry::depth_keys(shelf).empty());
  geometry::BaffleSpec hang;
  hang.type = geometry::BaffleType::hanging;
  CHECK(geometry::depth_keys(hang) == std::vector<std::string>{"length"});
}

namespace {

// A finished run's summary.json with given filtered mean peaks.
void fake_run(const fs::path& dir, const std::string& name, double p1, double right, const char* status = "completed") {
  fs::create_directories(dir / name);
  nlohmann::json j;
  j["status"] = status;
  j["probes"]["P1"]["filtered"]["mean_peak"] = p1;
  j["loads"]["right"]["filtered"]["mean_peak"] = right;
  std::ofstream(dir / name / "summary.json") << j.dump();
}

}  // namespace

TEST_CASE("envelope: each design's peaks over the bare tank's under the same condition, combined by weight", "[envelope]") {
  TempDir dir;
  std::string text = kStudy + "envelope: {bare: bare, terms: {P1: 1, right: 3}}\n";
  const studies::Study st = studies::load_study(dir.write("env.yaml", text));
  const auto spec = studies::read_envelope(st);
  REQUIRE(spec);
  const fs::path out = dir / "out";
  fake_run(out, "bare@low", 100, 10);
  fake_run(out, "bare@mid", 200, 20);
  fake_run(out, "bare@as_is", 300, 30);
  fake_run(out, "fin@low", 50, 12);    // P1 0.5, right 1.2: (0.5 + 3 * 1.2) / 4 = 1.025
  fake_run(out, "fin@mid", 100, 10);   // 0.5 and 0.5: 0.5
  // fin@as_is: two replicas, their means averaged first: P1 (150 + 90) / 2 = 120 -> 0.4; right 15 -> 0.5
  fake_run(out, "fin@as_is.r00", 150, 10);
  fake_run(out, "fin@as_is.r01", 90, 20);
  const studies::EnvelopeTable t = studies::envelope_table(st, *spec, out);
  REQUIRE(t.designs.size() == 1);
  const auto& d = t.designs[0];
  REQUIRE(d.cells.size() == 3);
  CHECK(*d.cells[0].score == Approx(1.025));
  CHECK(*d.cells[1].score == Approx(0.5));
  CHECK(*d.cells[2].score == Approx((0.4 + 3 * 0.5) / 4));
  CHECK(d.cells[2].samples == 2);
  CHECK(*d.weighted == Approx((1.025 * 1 + 0.5 * 3 + 0.475 * 1) / 5));
  CHECK(*d.worst == Approx(1.025));
  CHECK(d.worst_condition == "low");
  CHECK(d.above_bare);  // worse than the bare tank at the low filling
  CHECK(t.conditions[0].depth == Approx(0.06));
  CHECK(t.conditions[0].filling == Approx(0.1));
  CHECK(t.best == std::vector<std::string>{"fin", "fin", "fin"});

  studies::write_envelope(t, out);
  const auto j = nlohmann::json::parse(std::ifstream(out / "envelope.json"));
  CHECK(j["designs"][0]["worst_condition"] == "low");
  CHECK(j["conditions"][1]["omega_ratio"].get<double>() == Approx(0.8));
  CHECK(fs::exists(out / "envelope.csv"));

  // The page: the ranking, the best design per condition and one heat map
  // per design, its cells coloured by the score and the worst one red.
  std::ofstream(out / "summary.csv") << "case,status\nbare@low,completed\n";
  const std::string cmd = std::string(SLOSH_BINARY) + " report " + out.string() + " --html > " + (dir / "log").string() + " 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string html = test_support::slurp(out / "report" / "index.html");
  CHECK_THAT(html, Contains("Service envelope"));
  CHECK_THAT(html, Contains("<table id=\"heat-fin\">"));
  CHECK_THAT(html, Contains("data-condition=\"low\">1.02</td>"));
  CHECK_THAT(html, Contains("style=\"background:#fff7f7\" title=\"low"));   // 1.025: a pale red
  CHECK_THAT(html, Contains("style=\"background:#9edc9e\" title=\"mid"));   // 0.5: a mid green
  CHECK_THAT(html, Contains("<td>fin 0.5</td>"));

  // A run that went unstable leaves its cell unscored, and the design without a combined score.
  fake_run(out, "fin@mid", 100, 10, "unstable");
  const studies::EnvelopeTable u = studies::envelope_table(st, *spec, out);
  CHECK_FALSE(u.designs[0].cells[1].score);
  CHECK_THAT(u.designs[0].cells[1].missing, Contains("fin@mid: unstable"));
  CHECK_FALSE(u.designs[0].weighted);
}

TEST_CASE("envelope: a probe above some condition's still water cannot be a term", "[envelope]") {
  TempDir dir;
  const studies::Study st = studies::load_study(dir.write("env.yaml", kStudy + "envelope: {bare: bare, terms: {P3: 1}}\n"));
  CHECK_THROWS_WITH(studies::read_envelope(st),
                    Contains("envelope.terms.P3: the probe at y = 0.15 m is above the still water of condition low (depth 0.06 m)"));
  const studies::Study b = studies::load_study(dir.write("b.yaml", kStudy + "envelope: {bare: fin, terms: {right: 1}}\n"));
  CHECK_THROWS_WITH(studies::read_envelope(b), Contains("the reference must have no baffles"));
  CHECK_THROWS_WITH(studies::load_study(dir.write("c.yaml", kStudy.substr(0, kStudy.find("conditions:")) +
                                                                 "envelope: {bare: bare, terms: {right: 1}}\n")),
                    Contains("envelope: needs 'conditions'"));
}

namespace {

const char* kEnvelopeOptimization = R"(
optimization: envelope
base:
  tank: {length: 1.2, height: 0.6}
  fluid: {depth: 0.18}
  time: {end: 10, dt: 5.0e-5}
  motion: {type: roll, amplitude_deg: 8, omega: 3.357}
  probes: [{name: P1, x: 1.17, y: 0.0}, {name: P3, x: 1.2, y: 0.15}]
resolution: {dx: 0.008}
conditions:
  - {name: f20, filling: 0.2, motion: {omega_ratio: 1.0}, weight: 1}
  - {name: f30, filling: 0.3, motion: {omega_ratio: 1.0}, weight: 2}
objective: {terms: {P1: 1, right: 1}}
design:
  family: vertical
  heights: metres
  params: {height: {min: 0.05, max: 0.3, start: 0.144}, x: {min: 0.15, max: 1.05, start: 0.6}}
  fixed: {thickness: 0.024}
optimizer: {algorithm: cobyla, max_evals: 4}
)";

}  // namespace

TEST_CASE("optimize: conditions set each run's filling and frequency; heights in metres are one plate at every filling",
          "[envelope]") {
  TempDir dir;
  const fs::path f = dir.write("study.yaml", kEnvelopeOptimization);
  const optimize::OptimizationStudy st = optimize::load_optimization_study(f, {});
  REQUIRE(st.plan.excitation_names == std::vector<std::string>{"f20", "f30"});
  REQUIRE(st.objective.excitations.size() == 2);
  CHECK(st.objective.excitations[1].weight == 2);
  for (std::size_t e = 0; e < 2; ++e) {
    const double depth = e == 0 ? 0.12 : 0.18;
    const geometry::Scene s = st.plan.scene({}, optimize::Fidelity::search, e);
    REQUIRE(s.fluid.depth);
    CHECK(*s.fluid.depth == Approx(depth));
    CHECK(s.motion.omega == Approx(studies::first_natural_frequency(1.2, depth, 9.8)));
    CHECK(st.plan.excitation_depth[e] == Approx(depth));
  }
  // The design's height is metres, whatever the filling of the context.
  optimize::Context shallow = st.context, deep = st.context;
  shallow.D = 0.06;
  deep.D = 0.42;
  const auto a = optimize::layout(st.spaces[0], {0.15, 0.6}, shallow);
  const auto b = optimize::layout(st.spaces[0], {0.15, 0.6}, deep);
  CHECK(a.text() == b.text());
  CHECK(a.bodies[0][0].y1 == Approx(0.15));

  auto refused = [&](const std::vector<std::string>& set, const std::string& words) {
    INFO(words);
    try {
      optimize::load_optimization_study(f, set);
      FAIL("accepted");
    } catch (const optimize::StudyError& e) {
      CHECK_THAT(std::string(e.what()), Contains(words));
      CHECK(std::string(e.what()).find('\n') == std::string::npos);
    }
  };
  // Fractions of D under conditions that vary D: a different plate at each.
  refused({"design.heights=depth", "design.params.height={min: 0.3, max: 1.6, start: 0.8}"},
          "design.heights = depth: the conditions vary the filling (0.12 to 0.18 m)");
  refused({"design.heights=~", "design.params.height={min: 0.3, max: 1.6, start: 0.8}"}, "design.heights = depth");
  // Steel has its own height: the depth default does not apply.
  refused({"design.params.height=~", "design.fixed.height=~"}, "design.fixed.height: needed with heights: metres");
  // P3 is dry at 20 % filling at rest.
  refused({"objective.terms.P3=1"}, "objective.terms.P3: the probe at y = 0.15 m is above the still water of condition f20");
  refused({"conditions=[{name: a, motion: {omega: 2, omega_ratio: 1}}]"}, "either 'omega' or 'omega_ratio'");
  // An irregular sea is a condition too: scored by its design loads (no period needed).
  const optimize::OptimizationStudy sea = optimize::load_optimization_study(
      f, {"conditions=[{name: sea, filling: 0.3, motion: {type: irregular, dof: roll, amplitude_deg: ~, omega: ~, "
          "spectrum: {significant_amplitude: 4, peak_period: 1.87}}}, {name: f20, filling: 0.2, motion: {omega_ratio: 1.0}}]",
          "objective.combine=design"});
  CHECK(sea.plan.scene({}, optimize::Fidelity::search, 0).motion.type == geometry::MotionKind::irregular);
  CHECK(sea.objective.combine == "design");
  // The linear screen drops the 20 % condition: its linear wall force is 0.8 of the 30 % one's.
  const optimize::OptimizationStudy screened = optimize::load_optimization_study(f, {"screen={below: 0.9}"});
  CHECK(screened.plan.excitation_names == std::vector<std::string>{"f30"});
  REQUIRE(screened.objective.excitations.size() == 1);
  CHECK(screened.objective.excitations[0].name == "f30");
  CHECK_THAT(screened.screen_note, Contains("screen: 1 of 2 condition(s) run") && Contains("f20 (0.8)"));
  CHECK(optimize::load_optimization_study(f, {"screen={below: 0.5}"}).plan.excitation_names.size() == 2);
  refused({"screen={below: 1.5}"}, "screen.below = 1.5: must be in [0, 1)");
  // The same study without conditions is the base's one excitation, as before.
  const optimize::OptimizationStudy plain = optimize::load_optimization_study(f, {"conditions=~"});
  CHECK(plain.plan.excitation_names == std::vector<std::string>{"base"});
  CHECK(plain.plan.scene({}, optimize::Fidelity::search, 0).motion.omega == 3.357);
}

TEST_CASE("envelope: the linear screen runs the conditions that excite mode 1 and says which it left out", "[envelope]") {
  // Far below resonance the run-up is the quasi-static tilt of the surface,
  // theta0 L / 2 at the wall; at resonance it is larger by the damping's
  // amplification.
  geometry::Scene s;
  s.tank.length = 1.2;
  s.tank.height = 0.6;
  s.fluid.depth = 0.18;
  s.motion.type = geometry::MotionKind::roll;
  s.motion.amplitude_deg = 4;
  s.motion.omega = 0.1;
  // The wall force of that tilt: the hydrostatic force of depth D + eta less
  // that of D, to first order rho g D eta.
  const double tilt = 4 * M_PI / 180 * 0.6;
  const auto slow = studies::linear_look(s, 0.05);
  CHECK(slow.run_up == Approx(tilt).epsilon(0.02));
  CHECK(slow.wall_force == Approx(1000 * s.physics.g * 0.18 * tilt).epsilon(0.05));
  s.motion.omega = studies::first_natural_frequency(1.2, 0.18, s.physics.g);
  const auto res = studies::linear_look(s, 0.05);
  CHECK(res.run_up > 5 * tilt);
  CHECK(res.wall_force > 3 * slow.wall_force);
  s.motion.type = geometry::MotionKind::sway;
  CHECK(std::isnan(studies::linear_look(s, 0.05).wall_force));

  TempDir dir;
  std::string text = kStudy;
  text.replace(text.find("  - {name: as_is}"), 17, "  - {name: far, motion: {omega_ratio: 3.0}}");
  text += "envelope: {bare: bare, terms: {P1: 1, right: 1}, screen: {below: 0.5}}\n";
  const studies::Study st = studies::load_study(dir.write("env.yaml", text));
  const auto spec = studies::read_envelope(st);
  REQUIRE(spec);
  REQUIRE(spec->screen.size() == 3);
  CHECK(spec->kept("low"));
  CHECK(spec->kept("mid"));
  CHECK_FALSE(spec->kept("far"));
  const fs::path out = dir / "out";
  for (const char* c : {"bare@low", "bare@mid", "fin@low", "fin@mid"}) fake_run(out, c, 100, 10);
  const studies::EnvelopeTable t = studies::envelope_table(st, *spec, out);
  CHECK_THAT(t.designs[0].cells[2].missing, Contains("screened out: linear roll force on the right wall"));
  REQUIRE(t.designs[0].weighted);  // a screened-out condition is left out, not missing
  CHECK(*t.designs[0].weighted == Approx(1.0));
  CHECK_FALSE(t.conditions[2].kept);
  // The command runs only what the screen keeps.
  const std::string cmd = std::string(SLOSH_BINARY) + " study " + (dir / "env.yaml").string() + " --dry-run --out " +
                          (dir / "dry").string() + " > " + (dir / "log").string() + " 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string log = test_support::slurp(dir / "log");
  CHECK_THAT(log, Contains("screen: 2 of 3 condition(s) run") && Contains("far ("));
  CHECK_THAT(log, Contains("fin@mid: would run"));
  CHECK(log.find("fin@far") == std::string::npos);
}

TEST_CASE("envelope: irregular runs are measured by their design loads, and 'design' ranks by the largest ratio",
          "[envelope]") {
  TempDir dir;
  std::string text = kStudy;
  text.replace(text.find("  - {name: as_is}"), 17, "  - {name: sea, motion: {type: irregular}}");
  text += "envelope: {bare: bare, terms: {P1: 1, right: 1}, combine: design}\n";
  // Only the structure is read here: the irregular condition's scene is not resolved.
  const studies::Study st = studies::load_study(dir.write("env.yaml", text));
  const auto spec = studies::read_envelope(st);
  REQUIRE(spec);
  const fs::path out = dir / "out";
  fake_run(out, "bare@low", 100, 10);
  fake_run(out, "bare@mid", 100, 10);
  fake_run(out, "fin@low", 50, 5);     // 0.5, 0.5
  fake_run(out, "fin@mid", 60, 9);     // 0.6, 0.9: the largest single ratio of the regular ones
  // The irregular pair: mean peaks that would say 0.1, MPMs that say 0.7 and 0.95.
  auto irregular = [&](const std::string& name, double p1_mpm, double right_mpm) {
    fake_run(out, name, name.rfind("fin", 0) == 0 ? 10 : 100, name.rfind("fin", 0) == 0 ? 1 : 10);
    auto j = nlohmann::json::parse(std::ifstream(out / name / "summary.json"));
    j["extremes"]["columns"]["P1"]["gpd"]["mpm"]["value"] = p1_mpm;
    j["extremes"]["columns"]["right"]["gpd"]["mpm"]["value"] = right_mpm;
    std::ofstream(out / name / "summary.json") << j.dump();
  };
  irregular("bare@sea", 1000, 200);
  irregular("fin@sea", 700, 190);
  const studies::EnvelopeTable t = studies::envelope_table(st, *spec, out);
  const auto& d = t.designs[0];
  REQUIRE(d.cells[2].score);
  CHECK(d.cells[2].extreme);
  CHECK_FALSE(d.cells[1].extreme);
  CHECK(*d.cells[2].score == Approx((0.7 + 0.95) / 2));
  REQUIRE(d.design_value);
  CHECK(*d.design_value == Approx(0.95));
  CHECK(d.design_value_at == "sea/right");
  const auto j = studies::envelope_json(t);
  CHECK(j["designs"][0]["score"].get<double>() == Approx(0.95));
  CHECK(j["designs"][0]["cells"][2]["measure"] == "gpd_mpm");
}

TEST_CASE("study: a condition's ~ removes a base key even under a case with its own motion", "[envelope]") {
  TempDir dir;
  std::string text = kStudy;
  text.replace(text.find("fin: {baffles"), 13, "fin: {motion: {amplitude_deg: 4}, baffles");
  text.replace(text.find("  - {name: as_is}"), 17,
               "  - {name: sea, motion: {type: irregular, dof: roll, amplitude_deg: ~, omega: ~, "
               "spectrum: {significant_amplitude: 4, peak_period: 1.87}}}");
  const studies::Study st = studies::load_study(dir.write("env.yaml", text));
  for (const char* c : {"bare@sea", "fin@sea"}) {
    INFO(c);
    const geometry::Scene s = studies::load_study_case(st, c);
    CHECK(s.motion.type == geometry::MotionKind::irregular);
  }
  CHECK(studies::load_study_case(st, "fin@low").motion.amplitude_deg == 4);
}
