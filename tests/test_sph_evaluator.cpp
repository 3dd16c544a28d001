// The optimizer's SPH evaluator: a layout the scene cannot hold refused
// without a run, each design's scene run and its filtered peaks read,
// replicas, a feasible design's journal text giving its scene back bit for
// bit, stand-in plates at a coarse dx, and one scene described twice run once.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>
#include "geometry/layout.hpp"
#include "geometry/scene.hpp"
#include "optimize/design_space.hpp"
#include "optimize/evaluations.hpp"
#include "optimize/journal.hpp"
#include "optimize/search.hpp"
#include "optimize/sph_evaluator.hpp"
#include "optimize/study.hpp"
#include "studies/peaks.hpp"
#include "studies/scene_record.hpp"
#include "studies/study_file.hpp"
#include "optimize_support.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace optimize;
using namespace test_support::optimize_support;
using test_support::slurp;

TEST_CASE("optimize: the SPH evaluator refuses a layout the scene cannot hold without calling the solver",
          "[optimize]") {
  ScenePlan plan;
  plan.name = "t";
  plan.base = YAML::Load(R"(
tank: {length: 1.2, height: 0.6}
fluid: {depth: 0.18}
time: {end: 1.0, dt: 5.0e-5}
motion: {type: roll, amplitude_deg: 8, omega: 3.357}
)");
  plan.search_dx = 0.02;  // a 0.024 m plate is thinner than this dx represents
  plan.search_time = YAML::Node(YAML::NodeType::Map);
  plan.excitation_names = {"base"};
  plan.excitation_motion = {YAML::Node(YAML::NodeType::Map)};
  int solver_calls = 0;
  SphEvaluator sph(plan, true, {}, "none", [&](const geometry::Scene&, const studies::RunOptions&) {
    ++solver_calls;
    return studies::RunResult{};
  });
  const YAML::Node baffles = YAML::Load("[{type: vertical, x: 0.6, height: 0.18, thickness: 0.024}]");
  const geometry::Scene fine = geometry::with_baffles(
      geometry::parse_scene(
          studies::merge_documents(plan.document(Fidelity::search, 0), YAML::Load("{resolution: {dx: 0.006}}")), "."),
      geometry::read_baffles(baffles));
  const Layout l = given_layout("vertical", baffles, fine);
  test_support::TempDir dir;
  Journal j(dir / "journal.jsonl", false);
  Evaluations ev(sph, j, one_term(), {}, 1e-6);
  const auto r = ev.evaluate(l, {}, Fidelity::search, "compare");
  CHECK(solver_calls == 0);
  CHECK(r.record->status == Status::invalid);
  CHECK_THAT(r.record->reason.value_or(""), Catch::Contains("thinner than"));
}

namespace {

// A stand-in for the solver: every history a train of one pulse per period
// whose height is set by the scene (roll amplitude, baffle height), plus a
// 40 Hz ripple the filter removes.
studies::RunResult pulse_run(const geometry::Scene& s) {
  studies::RunResult r;
  const double T = studies::excitation_period(s);
  const double hb = s.baffles.empty() ? 0.0 : s.baffles[0].plates[0].y1;
  // An ensemble member's impacts differ a little from its siblings'.
  const double member = s.ensemble.perturbed() ? 1.0 + 0.01 * (s.ensemble.replica - 1) : 1.0;
  const double amp = 1000.0 * s.motion.amplitude_deg * (1.0 - hb) * member;
  studies::History* hs[] = {&r.probes, &r.loads};
  r.probes.names = {"P1"};
  r.loads.names = {"left", "right", "bottom", "top"};
  if (!s.baffles.empty()) r.loads.names.insert(r.loads.names.end(), {"b0_fx", "b0_fy"});
  for (auto* h : hs) h->values.resize(h->names.size());
  for (double t = 0; t <= s.time.end + 1e-9; t += 5e-4)
    for (auto* h : hs) {
      h->t.push_back(t);
      const double phase = std::fmod(t, T) / T;
      const double pulse = amp * std::exp(-std::pow((phase - 0.5) / 0.05, 2));
      for (auto& col : h->values) col.push_back(pulse + 200.0 * std::sin(2 * M_PI * 40 * t));
    }
  const studies::PeakSettings ps = studies::peak_settings(s);
  for (const auto& n : r.probes.names) r.probe_peaks[n] = studies::summarise_peaks(r.probes, n, T, ps);
  for (const auto& n : r.loads.names) r.load_peaks[n] = studies::summarise_peaks(r.loads, n, T, ps);
  r.wall_seconds = 1.0;
  return r;
}

// The evaluator tests' plan: the paper's 30 % tank under resonant roll at
// dx 0.008, one probe, with `extra` base scene keys.
ScenePlan pulse_plan(const std::string& time, const std::string& extra = "") {
  ScenePlan plan;
  plan.name = "t";
  plan.base = YAML::Load(R"(
tank: {length: 1.2, height: 0.6}
fluid: {depth: 0.18}
)" + time + R"(
motion: {type: roll, amplitude_deg: 8, omega: 3.357}
probes: [{name: P1, x: 1.17, y: 0.0}]
)" + extra);
  plan.search_dx = 0.008;
  return plan;
}

}  // namespace

TEST_CASE("optimize: the SPH evaluator runs each design's scene and reads its filtered mean peaks", "[optimize]") {
  ScenePlan plan = pulse_plan("time: {end: 10.0, dt: 5.0e-5}");
  plan.search_time = YAML::Load("{end: 4.0}");
  plan.excitation_names = {"res8", "res4"};
  plan.excitation_motion = {YAML::Load("{amplitude_deg: 8}"), YAML::Load("{amplitude_deg: 4}")};
  std::vector<std::string> seen;
  auto fake = [&](const geometry::Scene& s, const studies::RunOptions&) {
    seen.push_back(studies::scene_hash(s));
    return pulse_run(s);
  };
  SphEvaluator sph(plan, true, {}, "none", fake);
  const DesignSpace sp = vertical_space();
  Context ctx = tank();
  ctx.dx = 0.008;
  const Layout a = layout(sp, {0.5, 0.6}, ctx), b = layout(sp, {0.9, 0.6}, ctx);
  CHECK(sph.resolve(a, Fidelity::search) != sph.resolve(b, Fidelity::search));
  CHECK(sph.resolve(a, Fidelity::search) == sph.resolve(layout(sp, {0.5, 0.6}, ctx), Fidelity::search));
  const Outcome oa = sph.evaluate(a, Fidelity::search);
  REQUIRE(oa.status == Status::ok);
  CHECK(seen.size() == 2);
  CHECK(oa.seconds == 2.0);
  // Filtered mean peaks: the 40 Hz ripple is gone, the pulse height stays.
  const double ha = 0.5 * 0.18;
  CHECK(oa.parts.at("res8/P1") == Approx(8000.0 * (1 - ha)).epsilon(0.03));
  CHECK(oa.parts.at("res4/right") == Approx(4000.0 * (1 - ha)).epsilon(0.03));
  CHECK(oa.parts.at("res8/baffle_fx") > 0.0);
  // The scene the evaluator ran is the one ScenePlan writes (best.yaml).
  const geometry::Scene sa = plan.scene(a.baffles, Fidelity::search, 0);
  CHECK(studies::scene_hash(sa) == oa.scene_hashes[0]);
  CHECK(sa.dx == 0.008);
  CHECK(sa.time.end == 4.0);
  REQUIRE(sa.baffles.size() == 1);
  CHECK(sa.baffles[0].plates[0].y1 == Approx(ha));
}

TEST_CASE("optimize: with replicas the SPH evaluator runs every member and scores their mean", "[optimize][ensemble]") {
  ScenePlan plan = pulse_plan("time: {end: 4.0, dt: 5.0e-5}", "ensemble: {replicas: 3}\n");
  plan.excitation_names = {"res8"};
  plan.excitation_motion = {YAML::Node()};
  std::vector<int> replicas;
  auto fake = [&](const geometry::Scene& s, const studies::RunOptions&) {
    replicas.push_back(s.ensemble.replica);
    return pulse_run(s);
  };
  SphEvaluator sph(plan, true, {}, "none", fake);
  const DesignSpace sp = vertical_space();
  Context ctx = tank();
  ctx.dx = 0.008;
  const Layout a = layout(sp, {0.5, 0.6}, ctx);
  const Outcome o = sph.evaluate(a, Fidelity::search);
  REQUIRE(o.status == Status::ok);
  CHECK(replicas == std::vector<int>{0, 1, 2});
  CHECK(o.scene_hashes.size() == 3);
  CHECK(o.seconds == 3.0);
  // Members at 0.99, 1.00 and 1.01 of the pulse: the mean is the pulse, the
  // interval t(0.975, 2) x 0.01 / sqrt(3) of it.
  const double ha = 0.5 * 0.18, p = 8000.0 * (1 - ha);
  CHECK(o.parts.at("res8/P1") == Approx(p).epsilon(0.03));
  CHECK(o.parts.at("res8/P1_ci95") / o.parts.at("res8/P1") == Approx(4.302653 * 0.01 / std::sqrt(3.0)).epsilon(0.02));
  // Each member's own parts go to the journal (the objective's own interval
  // is computed from them), and come back from its text.
  REQUIRE(o.member_parts.size() == 3);
  CHECK(o.member_parts[0].at("res8/P1") == Approx(0.99 * o.parts.at("res8/P1")).epsilon(0.003));
  CHECK(o.member_parts[2].at("res8/P1") == Approx(1.01 * o.parts.at("res8/P1")).epsilon(0.003));
  EvaluationRecord rec;
  rec.key = "k";
  rec.members = o.member_parts;
  rec.objective_ci95 = 0.0125;
  const EvaluationRecord back = record_from_json(to_json(rec));
  REQUIRE(back.members);
  CHECK(*back.members == o.member_parts);
  CHECK(back.objective_ci95 == 0.0125);
  // The identity of the evaluation is its members: 3 replicas are not 2.
  ScenePlan two = plan;
  two.base["ensemble"]["replicas"] = 2;
  SphEvaluator sph2(two, true, {}, "none", fake);
  CHECK(sph2.resolve(a, Fidelity::search) != sph.resolve(a, Fidelity::search));
}

TEST_CASE("optimize: a feasible design is a valid scene, and its journal text gives that scene back bit for bit",
          "[optimize]") {
  const YAML::Node base = YAML::Load(R"(
tank: {length: 1.2, height: 0.6}
fluid: {depth: 0.18}
resolution: {dx: 0.006}
probes: [{name: P1, x: 1.17, y: 0.0}, {name: P3, x: 1.2, y: 0.15}]
)");
  const geometry::Scene bare = geometry::parse_scene(base, ".");
  const Context ctx = tank();
  ConstraintSpec cs;
  cs.material_area = 0.016;
  cs.wall_clearance = 0.03;
  cs.plate_clearance = 0.03;
  std::vector<DesignSpace> spaces = {
      make_space("vertical", {{"height", 0.2, 2.5, 1}, {"x", 0.0, 1.2, 0.6}, {"thickness", 0.01, 0.05, 0.024}}, {}, "both", {}, "d"),
      make_space("T", {{"height", 0.2, 2.5, 1}, {"x", 0.0, 1.2, 0.6}, {"top_width", 0.01, 0.5, 0.2}}, {}, "both", {}, "d"),
      make_space("horizontal", {{"height", 0.1, 3.0, 1}, {"length", 0.01, 0.7, 0.15}}, {}, "both", {}, "d"),
      make_space("horizontal", {{"height", 0.1, 3.0, 1}, {"length", 0.01, 1.1, 0.15}}, {}, "right", {}, "d"),
      make_space("double_T", {{"height", 0.2, 2.5, 1}, {"spacing", 0.05, 1.0, 0.4}, {"centre", 0.3, 0.9, 0.6},
                              {"top_width", 0.01, 0.4, 0.2}}, {}, "both", {}, "d"),
      make_space("vertical_horizontal", {{"height", 0.2, 2.0, 1}, {"x", 0.1, 1.1, 0.6}, {"horizontal_height", 0.3, 2.5, 1},
                                         {"horizontal_length", 0.02, 0.6, 0.15}}, {}, "both", {}, "d"),
      make_space("double_vertical_horizontal", {{"height", 0.2, 2.0, 1}, {"spacing", 0.05, 1.0, 0.4},
                                                {"horizontal_height", 0.3, 2.5, 1}, {"horizontal_length", 0.02, 0.5, 0.15}},
                 {{"centre", 0.6}}, "left", {}, "d"),
      make_space("triple_vertical", {{"height", 0.2, 2.5, 1}, {"spacing", 0.02, 0.6, 0.3}, {"centre", 0.2, 1.0, 0.6}}, {}, "both", {}, "d"),
      make_space("plates", {{"p0_x", 0.0, 1.2, 0.3}, {"p0_y", 0.0, 2.0, 0.0}, {"p0_length", 0.05, 2.0, 0.5},
                            {"p1_x", 0.0, 1.1, 0.7}, {"p1_y", 0.1, 3.0, 1.2}, {"p1_length", 0.02, 0.5, 0.2}},
                 {}, "both", {"vertical", "horizontal"}, "d")};
  std::uint64_t s = 12345;
  auto rnd = [&]() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) * 0x1.0p-53;
  };
  for (const auto& sp : spaces) {
    int feasible = 0, parsed = 0;
    for (int k = 0; k < 300; ++k) {
      std::vector<double> u(sp.size());
      for (double& v : u) v = rnd();
      const Layout l = layout(sp, sp.to_params(u), ctx);
      const bool ok = !worst_violation(constraints(l, cs, ctx), cs.tolerance);
      geometry::Scene sc;
      bool valid = true;
      std::string why;
      try {
        sc = geometry::with_baffles(bare, l.baffles);
      } catch (const geometry::SceneError& e) {
        valid = false;
        why = e.what();
      }
      INFO(sp.family << " " << l.text() << ": " << why);
      if (ok) {
        ++feasible;
        CHECK(valid);  // what the constraints pass, the geometry layer accepts
      }
      if (!valid) continue;
      ++parsed;
      // The constraints measure the scene's plates.
      REQUIRE(sc.baffles.size() == l.bodies.size());
      for (std::size_t b = 0; b < l.bodies.size(); ++b) {
        REQUIRE(sc.baffles[b].plates.size() == l.bodies[b].size());
        for (std::size_t p = 0; p < l.bodies[b].size(); ++p) {
          const auto &x = sc.baffles[b].plates[p], &y = l.bodies[b][p];
          CHECK(x.x0 == y.x0);
          CHECK(x.x1 == y.x1);
          CHECK(x.y0 == y.y0);
          CHECK(x.y1 == y.y1);
        }
      }
      // The journal's YAML (and best.yaml's) read back is the same scene.
      YAML::Node doc = YAML::Clone(base);
      doc["baffles"] = YAML::Load(baffles_text(l));
      CHECK(studies::scene_hash(geometry::parse_scene(doc, ".")) == studies::scene_hash(sc));
      CHECK(geometry::material(sc).area == Approx(material_of(l).area).epsilon(1e-12));
    }
    INFO(sp.family);
    CHECK(feasible > 5);
    CHECK(parsed >= feasible);
  }
}


TEST_CASE("optimize: stand-in plates at a coarse dx keep the design's surfaces, and its material", "[optimize]") {
  ScenePlan plan;
  plan.name = "t";
  plan.base = YAML::Load(R"(
tank: {length: 1.2, height: 0.6}
fluid: {depth: 0.18}
time: {dt: 5.0e-5}
motion: {type: roll, amplitude_deg: 8, omega: 3.357}
)");
  plan.search_dx = 0.012;
  plan.fine_dx = 0.006;
  plan.min_layers = 4;
  plan.search_time = YAML::Node(YAML::NodeType::Map);
  plan.fine_time = YAML::Node(YAML::NodeType::Map);
  plan.excitation_names = {"base"};
  plan.excitation_motion = {YAML::Node(YAML::NodeType::Map)};
  Context ctx = tank();
  ctx.dx = 0.012;
  ctx.min_layers = 4;
  const DesignSpace sp = make_space("T", {{"height", 0.3, 1.6, 1.0}, {"x", 0.3, 0.9, 0.6}}, {{"thickness", 0.024}}, "both", {}, "d");
  const Layout l = layout(sp, {1.0, 0.5}, ctx);
  const geometry::Scene coarse = plan.scene(l.baffles, Fidelity::search, 0);
  const geometry::Scene fine = plan.scene(l.baffles, Fidelity::fine, 0);
  const auto& cv = coarse.baffles[0].plates;
  const auto& fv = fine.baffles[0].plates;
  // 0.024 m is 2 spacings at 0.012: run as 0.048, about the centre line, top surface kept.
  CHECK(cv[0].width() == Approx(0.048));
  CHECK(0.5 * (cv[0].x0 + cv[0].x1) == Approx(0.5));
  CHECK(cv[1].y1 == Approx(0.18));
  CHECK(cv[1].height() == Approx(0.048));
  // At 0.006 the plate is 4 spacings already: as designed.
  CHECK(fv[0].width() == Approx(0.024));
  CHECK(fv[1].y1 == Approx(0.18));
  // The material and the thinnest-plate constraint are the design's.
  CHECK(material_of(l).area == Approx(0.024 * (0.18 - 0.024) + 0.2 * 0.024));
  ConstraintSpec cs;
  cs.min_thickness = 0.01;
  for (const auto& c : constraints(l, cs, ctx))
    if (c.name == "min_thickness") CHECK(c.value < 0);
}

TEST_CASE("optimize: one scene described twice (a design and the paper's case) is run once", "[optimize]") {
  ScenePlan plan;
  plan.name = "t";
  plan.base = YAML::Load(R"(
tank: {length: 1.2, height: 0.6}
fluid: {depth: 0.18}
time: {end: 4.0, dt: 5.0e-5}
motion: {type: roll, amplitude_deg: 8, omega: 3.357}
probes: [{name: P1, x: 1.17, y: 0.0}]
)");
  plan.search_dx = 0.008;
  plan.search_time = YAML::Node(YAML::NodeType::Map);
  plan.excitation_names = {"base"};
  plan.excitation_motion = {YAML::Node(YAML::NodeType::Map)};
  int calls = 0;
  SphEvaluator sph(plan, true, {}, "none", [&](const geometry::Scene& sc, const studies::RunOptions&) {
    ++calls;
    return pulse_run(sc);
  });
  test_support::TempDir dir;
  Journal j(dir / "journal.jsonl", false);
  Evaluations ev(sph, j, one_term(), {}, 1e-6);
  ev.reference(Fidelity::search);
  Context ctx = tank();
  ctx.dx = 0.008;
  const Layout design = layout(vertical_space(), {1.0, 0.6}, ctx);
  const auto a = ev.evaluate(design, constraints(design, {}, ctx), Fidelity::search, "design");
  const YAML::Node baffles = YAML::Load("[{type: vertical, x: 0.6, height: 0.18, thickness: 0.024}]");
  const Layout paper = given_layout("vertical", baffles, plan.scene(geometry::read_baffles(baffles), Fidelity::search, 0));
  REQUIRE(paper.text() != design.text());
  RecordExtras extra;
  extra.label = "case10";
  const auto b = ev.evaluate(paper, {}, Fidelity::search, "compare", extra);
  CHECK(calls == 2);  // the bare tank and the design
  CHECK(b.cache_hit);
  CHECK(b.record->same_run_as == a.record->n);
  CHECK(b.record->kind == "compare");
  CHECK(b.record->parts == a.record->parts);
  CHECK(ev.objective_of(*b.record) == ev.objective_of(*a.record));
}

TEST_CASE("optimize: an irregular condition is scored by its runs' extreme-value design loads", "[optimize][envelope]") {
  ScenePlan plan = pulse_plan("time: {end: 60.0, dt: 5.0e-5}");
  plan.excitation_names = {"sea"};
  plan.excitation_motion = {YAML::Load(
      "{type: irregular, dof: roll, spectrum: {significant_amplitude: 4, peak_period: 1.87}, amplitude_deg: ~, omega: ~}")};
  // The stand-in run: its GPD MPM of each column is 10 x the baffle height's complement.
  auto fake = [&](const geometry::Scene& s, const studies::RunOptions&) {
    studies::RunResult r;
    const double hb = s.baffles.empty() ? 0.0 : s.baffles[0].plates[0].y1;
    for (const char* c : {"P1", "left", "right", "bottom"})
      r.summary["extremes"]["columns"][c]["gpd"]["mpm"]["value"] = 10000.0 * (1.0 - hb);
    r.summary["extremes"]["columns"]["top"]["max_observed"] = 3.0;  // no fit: its largest stands in
    r.wall_seconds = 1.0;
    return r;
  };
  SphEvaluator sph(plan, true, {}, "none", fake);
  Context ctx = tank();
  ctx.dx = 0.008;
  const Layout a = layout(vertical_space(), {0.5, 0.6}, ctx);
  const Outcome o = sph.evaluate(a, Fidelity::search);
  REQUIRE(o.status == Status::ok);
  CHECK(o.parts.at("sea/P1") == Approx(10000.0 * (1 - 0.09)));
  CHECK(o.parts.at("sea/right") == Approx(10000.0 * (1 - 0.09)));
  CHECK(o.parts.at("sea/top") == 3.0);
  CHECK(o.parts.at("sea/baffle_fx") == 0.0);
  CHECK(std::any_of(o.notes.begin(), o.notes.end(), [](const std::string& n) { return n.find("sea/top: no extreme-value fit") != std::string::npos; }));
}
