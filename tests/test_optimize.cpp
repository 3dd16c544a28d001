// The baffle design optimizer without SPH: the loop on analytic objectives with
// known constrained optima, constraints checked before any run, the journal as
// cache and record (kill and resume), the mapping of design spaces onto the
// geometry layer, and study-file errors.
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

namespace {

Context tank() {
  Context c;  // the paper's tank at 30% filling
  c.L = 1.2;
  c.H = 0.6;
  c.D = 0.18;
  c.dx = 0.006;
  c.probes = {{"P1", 1.17, 0.0}, {"P3", 1.2, 0.15}};
  return c;
}

ObjectiveSpec one_term() {
  ObjectiveSpec o;
  o.terms = {{"P1", 1.0, ""}};
  o.excitations = {{"base", 1.0}};
  return o;
}

DesignSpace vertical_space() {
  return make_space("vertical", {{"height", 0.3, 1.6, 0.6}, {"x", 0.15, 1.05, 0.8}}, {{"thickness", 0.024}}, "both", {},
                    "design");
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("optimize: every algorithm finds the constrained optimum of an analytic objective", "[optimize]") {
  const Context ctx = tank();
  ConstraintSpec cs;
  cs.material_area = 0.024 * 0.18;  // the paper's case 10: the height is capped at D
  for (const std::string& alg : algorithm_names()) {
    DYNAMIC_SECTION(alg) {
      test_support::TempDir dir;
      Journal j(dir / "journal.jsonl", false);
      Analytic an;
      an.f = bowl;
      Evaluations ev(an, j, one_term(), {}, cs.tolerance);
      ev.reference(Fidelity::search);
      LoopOptions lo;
      lo.algorithm = alg;
      lo.max_evals = algorithm_is_global(alg) ? 300 : 200;
      lo.xtol = 1e-4;
      lo.ftol = 1e-7;
      const SearchOutcome out = search({vertical_space()}, ctx, cs, ev, lo);
      REQUIRE(out.best);
      const EvaluationRecord& b = *out.best;
      INFO(alg << ": " << to_json(b).dump());
      CHECK(b.params.at("height") == Approx(1.0).margin(2e-3));
      CHECK(b.params.at("x") == Approx(0.45).margin(5e-3));
      CHECK(ev.objective_of(b) == Approx(0.29).margin(1e-3));
      CHECK(b.material.area <= cs.material_area * (1 + cs.tolerance));
      CHECK(out.runs <= lo.max_evals);
      CHECK(an.runs == ev.fresh_runs);
    }
  }
}

TEST_CASE("optimize: an active material budget is respected at the optimum and by every run", "[optimize]") {
  // A T whose score falls with height and top width: the best design spends
  // the whole budget, t (H_b - t + w) = A, and is where the trade-off balances
  // (d f/d h = d f/d w on that line: (1 + h)^2 = 5 (1 + 5 w)^2 / 25 ... solved
  // numerically below).
  const Context ctx = tank();
  ConstraintSpec cs;
  cs.material_area = 0.024 * 0.25;
  auto f = [](const Layout& l, Fidelity) {
    const double h = dim(l, "height"), w = dim(l, "top_width");
    return 1.0 / (1.0 + 10 * h) + 1.0 / (1.0 + 5 * w);
  };
  // On the budget line h + w = 0.25 + t: minimise over h.
  const double t = 0.024, sum = 0.25 + t;
  double best_h = 0, best_f = 1e9;
  for (double h = 0.05; h < sum - 0.02; h += 1e-6) {
    const double v = 1.0 / (1.0 + 10 * h) + 1.0 / (1.0 + 5 * (sum - h));
    if (v < best_f) best_f = v, best_h = h;
  }
  const DesignSpace sp = make_space("T", {{"height", 0.3, 1.6, 0.5}, {"top_width", 0.03, 0.4, 0.06}},
                                    {{"x", 0.6}, {"thickness", t}}, "both", {}, "design");
  for (const std::string alg : {"cobyla", "bobyqa", "sbplx", "isres"}) {
    DYNAMIC_SECTION(alg) {
      test_support::TempDir dir;
      Journal j(dir / "journal.jsonl", false);
      Analytic an;
      double worst_area = 0.0;
      an.f = [&](const Layout& l, Fidelity fid) {
        worst_area = std::max(worst_area, material_of(l).area);  // the area of every design that was run
        return f(l, fid);
      };
      Evaluations ev(an, j, one_term(), {}, cs.tolerance);
      ev.reference(Fidelity::search);
      LoopOptions lo;
      lo.algorithm = alg;
      lo.max_evals = 300;
      lo.xtol = 1e-5;
      lo.ftol = 1e-8;
      const SearchOutcome out = search({sp}, ctx, cs, ev, lo);
      REQUIRE(out.best);
      const EvaluationRecord& b = *out.best;
      INFO(alg << ": " << to_json(b).dump() << " " << fmt::format("{}", fmt::join(out.stops, " | ")) << " runs " << out.runs);
      const double area = b.material.area;
      CHECK(area <= cs.material_area * (1 + cs.tolerance));
      CHECK(area >= cs.material_area * (1 - 2e-3));  // active: the optimum spends the budget
      CHECK(b.dims.at("height") == Approx(best_h).margin(3e-3));
      CHECK(ev.objective_of(b) == Approx(best_f).margin(1e-3));
      CHECK(worst_area <= cs.material_area * (1 + cs.tolerance));  // no over-budget design ever ran
      CHECK(ev.invalid + ev.fresh_runs + ev.cache_hits >= out.runs);
    }
  }
}

TEST_CASE("optimize: an invalid design is rejected before any solver call", "[optimize]") {
  const Context ctx = tank();
  ConstraintSpec cs;
  cs.material_area = 0.024 * 0.18;
  cs.wall_clearance = 0.05;
  test_support::TempDir dir;
  Journal j(dir / "journal.jsonl", false);
  Analytic an;
  an.f = bowl;
  Evaluations ev(an, j, one_term(), {}, cs.tolerance);
  ev.reference(Fidelity::search);
  REQUIRE(an.runs == 1);
  const DesignSpace sp = vertical_space();
  SECTION("over the material budget") {
    const Layout l = layout(sp, {1.2, 0.6}, ctx);
    const auto r = ev.evaluate(l, constraints(l, cs, ctx), Fidelity::search, "design");
    CHECK(an.runs == 1);
    CHECK_FALSE(r.ran);
    CHECK(r.record->status == Status::invalid);
    CHECK_THAT(r.record->reason.value_or(""), Catch::Contains("material_area"));
    CHECK(r.value > PenaltySpec{}.infeasible);
  }
  SECTION("against the side wall, inside the clearance") {
    const DesignSpace near = make_space("vertical", {{"height", 0.3, 1.0, 0.6}, {"x", 0.02, 1.05, 0.8}},
                                        {{"thickness", 0.024}}, "both", {}, "design");
    const Layout l = layout(near, {0.8, 0.04}, ctx);
    const auto r = ev.evaluate(l, constraints(l, cs, ctx), Fidelity::search, "design");
    CHECK(an.runs == 1);
    CHECK_THAT(r.record->reason.value_or(""), Catch::Contains("wall_clearance") && Catch::Contains("left wall"));
  }
  SECTION("too thin for the search dx") {
    Context coarse = ctx;
    coarse.dx = 0.02;  // t_min = 0.0538 m
    const Layout l = layout(sp, {0.8, 0.6}, coarse);
    const auto r = ev.evaluate(l, constraints(l, cs, coarse), Fidelity::search, "design");
    CHECK(an.runs == 1);
    CHECK_THAT(r.record->reason.value_or(""), Catch::Contains("min_thickness"));
  }
  SECTION("refused by the evaluator's scene check") {
    an.max_height = 0.17;
    const Layout l = layout(sp, {1.0, 0.6}, ctx);  // 0.18 m: above what this evaluator's scene allows
    const auto cons = constraints(l, cs, ctx);
    REQUIRE_FALSE(worst_violation(cons, cs.tolerance));
    const auto r = ev.evaluate(l, cons, Fidelity::search, "design");
    CHECK(an.runs == 1);
    CHECK(r.record->status == Status::invalid);
    CHECK_THAT(r.record->reason.value_or(""), Catch::Contains("taller"));
  }
  SECTION("a whole search where the start is infeasible runs only valid designs") {
    Analytic an2;
    an2.f = bowl;
    Journal j2(dir / "journal2.jsonl", false);
    Evaluations ev2(an2, j2, one_term(), {}, cs.tolerance);
    ev2.reference(Fidelity::search);
    LoopOptions lo;
    lo.max_evals = 40;
    const DesignSpace bad_start = make_space("vertical", {{"height", 0.3, 1.6, 1.5}, {"x", 0.15, 1.05, 0.8}},
                                             {{"thickness", 0.024}}, "both", {}, "design");
    search({bad_start}, ctx, cs, ev2, lo);
    int invalid = 0;
    for (const auto& e : j2.entries()) {
      if (e.status == Status::invalid) {
        ++invalid;
        CHECK(e.seconds == 0.0);
      } else {
        CHECK(e.material.area <= cs.material_area * (1 + cs.tolerance));
      }
    }
    CHECK(invalid > 0);
    CHECK(an2.runs == static_cast<int>(j2.entries().size()) - invalid);
  }
}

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

TEST_CASE("optimize: the objective scores the bare tank 1 and combines excitations", "[optimize]") {
  ObjectiveSpec o;
  o.terms = {{"P1", 1.0, ""}, {"right", 3.0, ""}, {"baffle_fx", 1.0, "right"}};
  o.excitations = {{"a", 1.0}, {"b", 3.0}};
  const Parts bare = {{"a/P1", 100}, {"a/right", 10}, {"a/baffle_fx", 0}, {"b/P1", 50}, {"b/right", 20}, {"b/baffle_fx", 0}};
  // The baffle load has no bare-tank value (0): it adds to the score without
  // entering the weight sum, so the bare tank still scores exactly 1.
  CHECK(score(o, bare, bare).value == 1.0);
  Parts d = {{"a/P1", 50}, {"a/right", 5}, {"a/baffle_fx", 10}, {"b/P1", 50}, {"b/right", 20}, {"b/baffle_fx", 0}};
  const Score s = score(o, d, bare);
  CHECK(s.per_excitation.at("a") == Approx((0.5 + 3 * 0.5 + 1.0) / 4));
  CHECK(s.per_excitation.at("b") == Approx(1.0));
  CHECK(s.value == Approx((1 * 0.75 + 3 * 1.0) / 4));
  o.combine = "worst";
  CHECK(score(o, d, bare).value == Approx(1.0));
  Parts dry = bare;
  dry["a/P1"] = 0.0;
  CHECK_THROWS_WITH(score(o, d, dry), Catch::Contains("a/P1") && Catch::Contains("cannot normalise"));
}

TEST_CASE("optimize: the journal drops a line cut by a kill and refuses a damaged one", "[optimize]") {
  test_support::TempDir dir;
  const fs::path p = dir / "journal.jsonl";
  {
    Journal j(p, false);
    EvaluationRecord a, b;
    a.key = "a";
    a.seconds = 1.5;
    b.key = "b";
    b.seconds = 0.1 + 0.2;
    j.append(a);
    j.append(b);
  }
  { std::ofstream(p, std::ios::app) << R"({"key": "c", "v": 3)"; }
  Journal j(p, false);
  CHECK(j.loaded() == 2);
  CHECK(j.dropped_partial_line());
  REQUIRE(j.find("b"));
  CHECK(j.find("b")->seconds == 0.1 + 0.2);  // bit for bit
  CHECK_FALSE(j.find("c"));
  EvaluationRecord c;
  c.key = "c";
  j.append(c);
  CHECK(journal_lines(p, false).size() == 3);
  CHECK(journal_lines(p, false)[2]["n"] == 3);
  { std::ofstream(p, std::ios::app) << "not json\n{\"key\": \"d\"}\n"; }
  CHECK_THROWS_WITH(Journal(p, false), Catch::Contains("journal.jsonl:4") && Catch::Contains("damaged"));
}

namespace {

const char* kStudy = R"(
optimization: analytic
base:
  tank: {length: 1.2, height: 0.6}
  fluid: {depth: 0.18}
  time: {end: 10, dt: 5.0e-5}
  motion: {type: roll, amplitude_deg: 8, omega: 3.357}
  output: {snapshot_every: 0.25}
resolution: {dx: 0.008, fine_dx: 0.006, rerun_best: 3}
objective: {terms: {P1: 1}}
design:
  family: vertical
  params: {height: {min: 0.3, max: 1.6, start: 0.6}, x: {min: 0.15, max: 1.05, start: 0.8}}
  fixed: {thickness: 0.024}
constraints: {material_area: case10, wall_clearance: 0.05}
compare: {study: paper.yaml, cases: [case10, case11], fine_cases: [case10]}
optimizer: {algorithm: cobyla, max_evals: 30, starts: 2, xtol: 0.001, ftol: 1.0e-6}
)";

// The analytic objective with a resolution effect: at the fine dx a ripple in
// x reorders nearby designs.
double with_ripple(const Layout& l, Fidelity f) {
  return bowl(l, f) + (f == Fidelity::fine ? 0.02 * std::sin(200.0 * dim(l, "x")) : 0.0);
}

}  // namespace

TEST_CASE("optimize: a study killed mid-way and resumed gives the same journal and optimum", "[optimize]") {
  for (const std::string alg : {"cobyla", "crs2"}) {
    DYNAMIC_SECTION(alg) {
      test_support::TempDir dir;
      dir.write("paper.yaml", kPaper);
      const fs::path file = dir.write("study.yaml", kStudy);
      const std::vector<std::string> sets = {"optimizer.algorithm=" + alg};
      const OptimizationStudy st = load_optimization_study(file, sets);
      auto run = [&](const fs::path& out, Analytic& an) {
        StudyRunOptions o;
        o.out = out;
        o.sync = false;
        o.evaluator = &an;
        return run_study(st, o);
      };
      // Uninterrupted.
      Analytic whole;
      whole.f = with_ripple;
      const json s1 = run(dir / "whole", whole);
      REQUIRE_FALSE(s1["best"].is_null());
      // Killed at its 9th run, a partial line left as a kill mid-write would,
      // then started again.
      std::fflush(nullptr);
      const pid_t pid = ::fork();
      REQUIRE(pid >= 0);
      if (pid == 0) {
        Analytic an;
        an.f = with_ripple;
        an.kill_at = 9;
        run(dir / "killed", an);
        ::_exit(0);  // not reached
      }
      int wstatus = 0;
      ::waitpid(pid, &wstatus, 0);
      REQUIRE(WIFSIGNALED(wstatus));
      REQUIRE(WTERMSIG(wstatus) == SIGKILL);
      const auto before = journal_lines(dir / "killed" / "journal.jsonl", true);
      CHECK(before.size() >= 8);
      CHECK_FALSE(fs::exists(dir / "killed" / "summary.json"));
      { std::ofstream(dir / "killed" / "journal.jsonl", std::ios::app) << R"({"kind": "design", "fidel)"; }
      Analytic resumed;
      resumed.f = with_ripple;
      const json s2 = run(dir / "killed", resumed);
      // Nothing that had finished ran again.
      CHECK(resumed.runs == whole.runs - 8);
      CHECK(journal_lines(dir / "killed" / "journal.jsonl", true) == journal_lines(dir / "whole" / "journal.jsonl", true));
      CHECK(s2["best"] == s1["best"]);
      CHECK(s2["fine"] == s1["fine"]);
      CHECK(slurp(dir / "killed" / "best.yaml") == slurp(dir / "whole" / "best.yaml"));
      CHECK(slurp(dir / "killed" / "summary.csv") == slurp(dir / "whole" / "summary.csv"));
      CHECK(s2["evaluations"]["resumed_with"].get<int>() == static_cast<int>(before.size()));
      // A third start is all cache hits.
      Analytic again;
      again.f = with_ripple;
      const json s3 = run(dir / "killed", again);
      CHECK(again.runs == 0);
      CHECK(s3["best"] == s1["best"]);
    }
  }
}

TEST_CASE("optimize: a study's outputs: best design, comparison with the paper, fine re-runs", "[optimize]") {
  test_support::TempDir dir;
  dir.write("paper.yaml", kPaper);
  const fs::path file = dir.write("study.yaml", kStudy);
  const OptimizationStudy st = load_optimization_study(file, {"optimizer.starts=1"});
  CHECK(st.constraints.material_area == Approx(0.024 * 0.18));
  Analytic an;
  an.f = with_ripple;
  StudyRunOptions o;
  o.out = dir / "out";
  o.sync = false;
  o.evaluator = &an;
  std::vector<std::string> lines;
  o.log = [&](const std::string& l) { lines.push_back(l); };
  const json s = run_study(st, o);
  const json& b = s["best"];
  CHECK(b["params"]["height"].get<double>() == Approx(1.0).margin(2e-3));
  CHECK(b["params"]["x"].get<double>() == Approx(0.45).margin(5e-3));
  // Against the paper's designs of the same family: case 10 is (1.0 D, 0.6 m).
  REQUIRE(b["against_paper_same_family"].size() == 2);
  const json& c10 = b["against_paper_same_family"][0];
  CHECK(c10["case"] == "case10");
  CHECK(c10["case_objective"].get<double>() == Approx(0.0225 / 0.1 + 0.09 + 0.2));
  CHECK(c10["best_minus_case"].get<double>() < -0.2);
  CHECK(c10.contains("fine"));
  // Fine re-runs: three, with the ripple reordering them or not; order_holds
  // says which, from the fine objectives.
  REQUIRE(s["fine"]["reruns"].size() == 3);
  std::vector<double> fv;
  for (const auto& r : s["fine"]["reruns"]) fv.push_back(r["fine"]["objective"].get<double>());
  CHECK(s["fine"]["order_holds"].get<bool>() == (fv[0] <= fv[1] && fv[1] <= fv[2]));
  // best.yaml is a runnable scene of the best design, at the fine dx, with the base's snapshots.
  const geometry::Scene best = geometry::load_scene(dir / "out" / "best.yaml");
  REQUIRE(best.baffles.size() == 1);
  CHECK(best.baffles[0].type == "vertical");
  CHECK(best.dx == 0.006);
  CHECK(best.output.snapshot_every == 0.25);
  CHECK(best.baffles[0].plates[0].y1 == Approx(b["dims"]["height"].get<double>()));
  const std::string csv = slurp(dir / "out" / "summary.csv");
  CHECK(csv.rfind("label,kind,fidelity,family,status,objective,base/P1 ratio,", 0) == 0);
  CHECK_THAT(csv, Catch::Contains("\ncase10,compare,search,vertical,ok,"));
  CHECK_THAT(csv, Catch::Contains("\nbare,reference,fine,bare,ok,1,"));
  for (const char* f : {"journal.jsonl", "best.yaml", "summary.json", "summary.csv", "study.yaml"})
    CHECK(fs::exists(dir / "out" / f));
  // Each journal line has what the issue asks for.
  for (const auto& e : journal_lines(dir / "out" / "journal.jsonl", false))
    for (const char* k : {"params", "objective", "status", "key", "constraints", "seconds", "kind", "fidelity"})
      CHECK(e.contains(k));
  CHECK_THAT(lines.back(), Catch::Contains("fine dx 0.006: the order of the best 3"));
}

TEST_CASE("optimize: study file errors name the field and write nothing", "[optimize]") {
  test_support::TempDir dir;
  dir.write("paper.yaml", kPaper);
  const fs::path file = dir.write("study.yaml", kStudy);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"optimizer.algorithm=cobila", "optimizer.algorithm = 'cobila': unknown algorithm (cobyla, bobyqa, sbplx"},
      {"design.params.height=[1.2, 0.5]", "design.params.height = [1.2, 0.5]: min must be below max"},
      {"design.family=verticle", "design.family = 'verticle': unknown family"},
      {"design.params.heigth=[0.1, 1]", "design.params.heigth: not a parameter of family vertical (height, x, thickness)"},
      {"optimizer.max_eval=3", "unknown key 'optimizer.max_eval'"},
      {"objective.terms.P9=1", "objective.terms.P9: no probe or load of that name"},
      {"constraints.material_area=case12", "constraints.material_area = 'case12': neither a number nor a case"},
      {"resolution.fine_dx=0.01", "resolution.fine_dx = 0.01: not finer than the search dx"},
      {"resolution.dx=0.02", "no feasible design"},
      {"time.dt=0.001", "exceeds the CFL limit"},
      {"design.params.x.start=2", "design.params.x.start = 2: outside [0.15, 1.05]"},
      {"optimizer.xtol=0", "optimizer.xtol = 0: must be in (0, 1]"},
  };
  for (const auto& [set, words] : bad) {
    INFO(set);
    try {
      load_optimization_study(file, {set});
      FAIL("accepted");
    } catch (const StudyError& e) {
      const std::string m = e.what();
      CHECK_THAT(m, Catch::Contains(words));
      CHECK(m.find('\n') == std::string::npos);
    }
  }
  // The command: one line, a non-zero exit, no output folder.
  const fs::path out = dir / "out";
  const std::string cmd = fmt::format("{} optimize {} --out {} --set optimizer.algorithm=cobila >{} 2>{}", SLOSH_BINARY,
                                      file.string(), out.string(), (dir / "o.txt").string(), (dir / "e.txt").string());
  const int rc = std::system(cmd.c_str());
  CHECK(WIFEXITED(rc));
  CHECK(WEXITSTATUS(rc) == 1);
  const std::string err = slurp(dir / "e.txt");
  CHECK_THAT(err, Catch::StartsWith("slosh: error: ") && Catch::Contains("optimizer.algorithm = 'cobila'"));
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("optimize: the shipped studies load and every family's start point is feasible", "[optimize]") {
  for (const char* name : {"single_vertical", "layouts", "quick", "tradeoff_quick", "tradeoff_paper"}) {
    INFO(name);
    const OptimizationStudy st =
        load_optimization_study(fs::path(SLOSH_SOURCE_DIR) / "studies" / "optimize" / (std::string(name) + ".yaml"));
    for (const auto& sp : st.spaces) {
      INFO(sp.family);
      const auto cs = constraints(layout(sp, start_point(sp, 0, st.optimizer.seed, st.context, st.constraints), st.context),
                                  st.constraints, st.context);
      CHECK_FALSE(worst_violation(cs, st.constraints.tolerance));
    }
    for (const auto& c : st.compare) {
      INFO(c.name);
      CHECK_NOTHROW(st.plan.scene(c.layout.baffles, Fidelity::search, 0));
    }
  }
  const OptimizationStudy sv =
      load_optimization_study(fs::path(SLOSH_SOURCE_DIR) / "studies" / "optimize" / "single_vertical.yaml");
  CHECK(sv.constraints.material_area == Approx(0.00432));
  CHECK(sv.compare.size() == 3);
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
