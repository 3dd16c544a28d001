// The baffle design optimizer's loop without SPH: every algorithm on analytic
// objectives with known constrained optima, the material budget, invalid
// designs rejected before any run, and the objective's combination of
// excitations.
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
      // The surrogate search models every run: its budget is an SPH search's, not a pattern search's.
      lo.max_evals = alg == "gp" ? 40 : algorithm_is_global(alg) ? 300 : 200;
      lo.xtol = 1e-4;
      lo.ftol = 1e-7;
      const SearchOutcome out = search({vertical_space()}, ctx, cs, ev, lo);
      REQUIRE(out.best);
      const EvaluationRecord& b = *out.best;
      INFO(alg << ": " << to_json(b).dump() << "; " << fmt::format("{}", fmt::join(out.stops, "; ")));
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
  // The design value: the largest single load ratio over every excitation
  // (the baffle's own load, a cost scaled by the wall's, is not a ratio).
  o.combine = "design";
  Parts e = d;
  e["b/right"] = 26;  // 1.3 at b
  CHECK(score(o, e, bare).value == Approx(1.3));
  CHECK(score(o, bare, bare).value == Approx(1.0));
  Parts dry = bare;
  dry["a/P1"] = 0.0;
  CHECK_THROWS_WITH(score(o, d, dry), Catch::Contains("a/P1") && Catch::Contains("cannot normalise"));
}
