// A tank at rest must stay at rest (issue 28; docs/solver.md, "Shepard
// filter"): the Shepard filter's form, one application on a hydrostatic
// field, a long run at rest and a gentle roll against linear theory.
#include <catch2/catch.hpp>

#include <algorithm>
#include <sstream>
#include <string>
#include <cmath>
#include <iomanip>
#include <numbers>
#include "geometry/build.hpp"
#include "geometry/scene.hpp"
#include "sph/free_surface.hpp"
#include "sph/solver.hpp"
#include "studies/linear_roll.hpp"
#include "studies/run.hpp"

namespace {

// The paper's tank at 30% filling (D = 0.18 m), at rest, dx = 0.02, stepped
// at 0.9 of the CFL limit.
geometry::Scene rest_scene(sph::ShepardForm form) {
  geometry::Scene s;
  s.fluid.depth = 0.18;
  s.dx = 0.02;
  s.physics.shepard_form = form;
  s.time.dt = 0.9 * s.time.cfl * s.physics.h_factor * s.dx / s.physics.c0;
  // 3 cm under the surface on the right wall (where P3 sits) and mid-tank,
  // mid-depth on the right wall, the bottom mid-tank
  s.probes = {{"W15", 1.2, 0.15}, {"M15", 0.6, 0.15}, {"W09", 1.2, 0.09}, {"B", 0.6, 0.0}};
  s.gauges.clear();
  s.output.probe_every = 1e-2;
  return s;
}

// The mean of v over the samples with a < t <= b.
double window_mean(const std::vector<double>& t, const std::vector<double>& v, double a, double b) {
  double s = 0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] > a && t[k] <= b) { s += v[k]; ++n; }
  return n ? s / n : std::nan("");
}

// The largest relative departure of a 1-s mean from the first second's mean.
double worst_drift(const std::vector<double>& t, const std::vector<double>& v, double t_end) {
  const double ref = window_mean(t, v, 0.0, 1.0);
  double worst = 0;
  for (double a = 1.0; a + 1.0 <= t_end + 1e-9; a += 1.0) worst = std::max(worst, std::abs(window_mean(t, v, a, a + 1.0) / ref - 1));
  return worst;
}

studies::RunResult run(const geometry::Scene& s) {
  studies::RunOptions opt;
  opt.progress = false;
  auto r = studies::run_scene(s, opt);
  REQUIRE(r.status == studies::RunStatus::completed);
  return r;
}

}  // namespace

TEST_CASE("rest: a hydrostatic field is a fixed point of the hydrostatic Shepard filter, not of the paper's",
          "[rest][shepard]") {
  // One step from the hydrostatic lattice with the filter applied at that
  // step, against the same step without it: the difference is what one
  // application does. The paper's form lifts the top row (its neighbours all
  // lie below and are denser) by about rho0 g / c0^2 times the depth of the
  // neighbourhood's centroid; the hydrostatic form carries each neighbour to
  // the particle's height first, and leaves the free-surface row alone.
  // `bump`: a checkerboard of that many Pa on every particle below the top
  // two rows, which a filter must still take out.
  auto one_step = [](sph::ShepardForm form, int every, double bump) {
    geometry::Scene s = rest_scene(form);
    s.physics.shepard_every = every;
    sph::Problem prob = geometry::build_problem(s);
    const double c2 = s.physics.c0 * s.physics.c0;
    for (std::size_t i = 0; i < prob.fluid.size(); ++i) {
      const auto col = std::lround(prob.fluid[i].x / s.dx), row = std::lround(prob.fluid[i].y / s.dx);
      if (prob.fluid[i].y < 0.18 - 2.5 * s.dx) prob.fluid_rho[i] += ((col + row) % 2 ? bump : -bump) / c2;
    }
    sph::Solver solver(prob);
    solver.step();
    return solver.fluid();
  };
  const double c2 = sph::Physics{}.c0 * sph::Physics{}.c0;
  for (const auto form : {sph::ShepardForm::paper, sph::ShepardForm::hydrostatic}) {
    const auto plain = one_step(form, 0, 0.0), filtered = one_step(form, 1, 0.0);
    REQUIRE(plain.size() == filtered.size());
    const double top = *std::max_element(plain.y.begin(), plain.y.end());
    double top_shift = 0, worst = 0;  // Pa: mean over the top row, largest anywhere
    int n_top = 0;
    for (std::size_t i = 0; i < plain.size(); ++i) {
      REQUIRE(plain.id[i] == filtered.id[i]);
      const double dp = c2 * (filtered.rho[i] - plain.rho[i]);  // dP = c^2 drho, c ~ c0 here
      worst = std::max(worst, std::abs(dp));
      if (plain.y[i] > top - 0.25 * 0.02) { top_shift += dp; ++n_top; }
    }
    top_shift /= n_top;
    INFO(sph::to_string(form) << ": top row " << top_shift << " Pa per application, largest change " << worst << " Pa");
    if (form == sph::ShepardForm::paper) {
      // the centroid of the top row's neighbourhood lies ~0.4 h below it: rho0 g 0.4 h ~ 100 Pa
      CHECK(top_shift > 50.0);
    } else {
      CHECK(top_shift == 0.0);  // the free surface row is not filtered
      CHECK(worst < 0.5);       // every other particle stays on the hydrostatic profile
    }
    // the filter still filters: the checkerboard is mostly gone after one application
    const double bump = 10.0;
    const auto noisy = one_step(form, 0, bump), smoothed = one_step(form, 1, bump);
    double before = 0, after = 0;
    int n = 0;
    for (std::size_t i = 0; i < plain.size(); ++i)
      if (plain.y[i] < 0.18 - 3.5 * 0.02 && plain.x[i] > 0.1 && plain.x[i] < 1.1) {
        before += std::abs(c2 * (noisy.rho[i] - plain.rho[i]));
        after += std::abs(c2 * (smoothed.rho[i] - plain.rho[i]));
        ++n;
      }
    INFO("checkerboard of " << bump << " Pa: mean |dP| " << before / n << " Pa unfiltered, " << after / n << " Pa filtered");
    CHECK(before / n > 0.9 * bump);
    CHECK(after / n < 0.1 * bump);
  }
}

TEST_CASE("rest: the free surface's layer keeps its offset but not a spike", "[rest][shepard]") {
  // The top row put into tension (0.95 rho0, about -27 kPa: what a splash
  // does), one step with the filter applied: with the limit (the default)
  // each top-row particle comes out within the band (rho0 g h / c0^2) of its
  // neighbourhood's filtered value, so far above 0.95 rho0; without it the
  // row stays in tension. The bulk below is the same either way (it does
  // not average over the layer). The resting row's own offset, inside the
  // band, is left alone: the fixed-point test above.
  auto one_step = [](bool limit) {
    geometry::Scene s = rest_scene(sph::ShepardForm::hydrostatic);
    s.physics.shepard_every = 1;
    s.physics.shepard_surface_limit = limit;
    sph::Problem prob = geometry::build_problem(s);
    for (std::size_t i = 0; i < prob.fluid.size(); ++i)
      if (prob.fluid[i].y > 0.18 - 0.75 * s.dx) prob.fluid_rho[i] = 0.95 * s.physics.rho0;
    sph::Solver solver(prob);
    solver.step();
    return std::pair{solver.fluid(), solver.surface_band_clamps()};
  };
  const auto [with, clamped_with] = one_step(true);
  const auto [without, clamped_without] = one_step(false);
  REQUIRE(with.size() == without.size());
  const double top = *std::max_element(with.y.begin(), with.y.end());
  double top_min_with = 1e9, top_max_without = 0;
  int n_top = 0, bulk_differ = 0;
  for (std::size_t i = 0; i < with.size(); ++i) {
    REQUIRE(with.id[i] == without.id[i]);
    if (with.y[i] > top - 0.25 * 0.02) {
      top_min_with = std::min(top_min_with, with.rho[i]);
      top_max_without = std::max(top_max_without, without.rho[i]);
      ++n_top;
    } else if (with.y[i] < 0.18 - 3.5 * 0.02 && with.rho[i] != without.rho[i]) {
      ++bulk_differ;
    }
  }
  INFO(n_top << " top-row particles: smallest density with the limit " << top_min_with << ", largest without "
             << top_max_without);
  CHECK(n_top > 50);
  CHECK(top_max_without < 951.0);
  CHECK(top_min_with > 960.0);  // pulled most of the way to its neighbours (the second row at ~1000.9)
  CHECK(bulk_differ == 0);
  // The solver counts what the band pulled back: at least the whole top row, and nothing without the band.
  CHECK(clamped_with >= static_cast<std::size_t>(n_top));
  CHECK(clamped_without == 0);
}

TEST_CASE("rest: a tank at rest holds every probe and wall load for 20 s with the Shepard filter on",
          "[rest][physics][slow]") {
  // The searches' coarse resolutions are where the paper's filter drifted
  // most (dx = 0.02: +300 % at 3 cm depth in 18 s). Every 1-s mean of every
  // probe and wall load stays within 1 % of its first second's, with the
  // paper's model (delta = 0) and with density diffusion.
  const double delta = GENERATE(0.0, 0.1);
  geometry::Scene s = rest_scene(sph::ShepardForm::hydrostatic);
  s.physics.delta = delta;
  s.time.end = 20.0;
  const auto r = run(s);
  // The surface band never acts on a resting tank: its limit is for splashes and impacts.
  CHECK(r.summary.at("health").at("surface_band_clamps").get<std::size_t>() == 0);
  // The walls' pressure loads hold up the water's weight (hydrostatics),
  // and go on holding it: the run's own account of its pressure level.
  REQUIRE(r.weight.has_value());
  INFO("delta " << delta << ": the loads carry " << r.weight->first << " of the weight over the first " << r.weight->window
                << " s, " << r.weight->last << " over the last");
  CHECK(r.weight->first == Approx(1.0).epsilon(0.03));
  CHECK(std::abs(r.weight->change()) < 0.01);
  CHECK(r.summary.at("health").at("weight_carried").at("last").get<double>() == r.weight->last);
  for (const auto* h : {&r.probes, &r.loads})
    for (std::size_t c = 0; c < h->names.size(); ++c) {
      const std::string& name = h->names[c];
      if (name == "top") continue;  // the dry roof reads 0
      const auto& v = h->values[c];
      INFO("delta " << delta << ", " << name << ": first second " << window_mean(h->t, v, 0, 1) << ", last "
                    << window_mean(h->t, v, 19, 20) << ", worst 1-s drift " << 100 * worst_drift(h->t, v, 20.0) << " %");
      CHECK(worst_drift(h->t, v, 20.0) < 0.01);
    }
}

TEST_CASE("rest: a gentle roll off resonance keeps the mean pressure of linear theory", "[rest][theory][physics][slow]") {
  // 2 deg at omega = 5 (1.5 omega_1), ramped in over 3 periods: the linear
  // response has no mean, so over whole periods a tank-fixed probe reads its
  // hydrostatic pressure. The paper's filter pushed the mean P3 from 300 to
  // 621 Pa in 25 s at dx = 0.01 (omega 5, 4 deg). P1 (bottom) and the
  // mid-depth wall point against the theory's mean; P3, 1.5 dx under the
  // surface at this dx, against the same tank's reading at rest, which is
  // already 2-3 % above rho g (D - y) there (discretisation, not drift).
  geometry::Scene s = rest_scene(sph::ShepardForm::hydrostatic);
  s.probes = {{"P3", 1.2, 0.15}, {"W09", 1.2, 0.09}, {"P1", 1.17, 0.0}};
  geometry::Scene rest = s;
  rest.time.end = 2.0;
  const auto at_rest = run(rest);
  s.motion.type = geometry::MotionKind::roll;
  s.motion.amplitude_deg = 2.0;
  s.motion.omega = 5.0;
  s.motion.ramp = 3.0;
  const double T = 2 * std::numbers::pi / s.motion.omega;
  const int periods = 12, last = 4;
  s.time.end = periods * T;
  const auto r = run(s);
  studies::LinearRollInput in;
  in.depth = 0.18;
  in.theta0_deg = s.motion.amplitude_deg;
  in.omega = s.motion.omega;
  in.g = s.physics.g;
  in.rho = s.physics.rho0;
  in.t_end = 2 * T;
  std::vector<studies::LinearRollProbe> probes;
  for (const auto& p : s.probes) probes.push_back({p.name, p.x, p.y, {}, {}, 0.0, {}, 0.0});
  const auto lin = studies::linear_roll(in, probes);
  for (const auto& p : lin.probes) {
    const double theory = window_mean(lin.t, p.p_steady, T, 2 * T);
    const double rest_reading = window_mean(at_rest.probes.t, *at_rest.probes.column(p.name), 1.0, 2.0);
    const auto& v = *r.probes.column(p.name);
    const double sph_mean = window_mean(r.probes.t, v, (periods - last) * T, periods * T);
    INFO(p.name << ": SPH mean over the last " << last << " periods " << std::setprecision(6) << sph_mean
                << " Pa (periods 4-5: " << window_mean(r.probes.t, v, 3 * T, 5 * T) << " Pa), at rest " << rest_reading
                << " Pa, linear theory's mean " << theory << " Pa");
    CHECK(sph_mean == Approx(p.name == "P3" ? rest_reading : theory).epsilon(0.02));
  }
}

// The top two rows of a tank at rest, mid-tank (0.3 < x < 0.9): their mean
// pressure (c0^2 (rho - rho0)) and height at t, for the cause measurement of
// docs/solver.md ("Shepard filter").
struct Rows {
  double p[2], y[2];
};
std::vector<Rows> surface_rows(const geometry::Scene& s, const std::vector<double>& at) {
  sph::Solver a(geometry::build_problem(s));
  const auto& f0 = a.fluid();
  const double top = *std::max_element(f0.y.begin(), f0.y.end());
  std::vector<int> row(f0.size());
  for (std::size_t i = 0; i < f0.size(); ++i) row[f0.id[i]] = static_cast<int>(std::lround((top - f0.y[i]) / s.dx));
  std::vector<Rows> out;
  for (double t : at) {
    while (a.time() < t) a.step();
    const auto& f = a.fluid();
    Rows r{};
    int n[2] = {0, 0};
    for (std::size_t i = 0; i < f.size(); ++i) {
      const int k = row[f.id[i]];
      if (k > 1 || f.x[i] < 0.3 || f.x[i] > 0.9) continue;
      r.p[k] += s.physics.c0 * s.physics.c0 * (f.rho[i] - s.physics.rho0);
      r.y[k] += f.y[i];
      ++n[k];
    }
    for (int k = 0; k < 2; ++k) { r.p[k] /= n[k]; r.y[k] /= n[k]; }
    out.push_back(r);
  }
  return out;
}

TEST_CASE("rest: the free surface's rows keep their height and pressure only when the filter leaves them alone",
          "[rest][shepard][physics][slow]") {
  // Without the filter the top row settles ~50 Pa above the linear profile
  // (the truncated pressure sum needs it to hold the row up) and stays at
  // its height. A filter that smooths that offset away (the hydrostatic form
  // with physics.shepard_surface = 0) makes the top row sink onto the next;
  // leaving the surface layer out (the default) keeps it where the unfiltered
  // run has it.
  const std::vector<double> at = {1.0, 10.0};
  auto rows = [&](int every, double surface) {
    geometry::Scene s = rest_scene(sph::ShepardForm::hydrostatic);
    s.physics.shepard_every = every;
    s.physics.shepard_surface = surface;
    return surface_rows(s, at);
  };
  const auto none = rows(0, 0.97), smoothed = rows(20, 0.0), kept = rows(20, 0.97);
  auto show = [](const char* what, const std::vector<Rows>& r) {
    std::ostringstream o;
    o << what << ": top row " << r[0].p[0] << " -> " << r[1].p[0] << " Pa at y " << r[0].y[0] << " -> " << r[1].y[0]
      << " m; second row " << r[0].p[1] << " -> " << r[1].p[1] << " Pa";
    return o.str();
  };
  INFO(show("no filter", none));
  INFO(show("filter over the surface", smoothed));
  INFO(show("filter, surface layer left out", kept));
  const double rho_g_dx2 = 1000 * 9.8 * 0.02 / 2;  // the linear profile's top-row pressure, 98 Pa
  CHECK(none[1].p[0] > rho_g_dx2 + 30.0);             // the offset is there
  CHECK(std::abs(none[1].y[0] - none[0].y[0]) < 0.01 * 0.02);  // holds its height within 1 % of dx
  CHECK(none[1].y[0] - smoothed[1].y[0] > 4e-4);                 // sinks below it
  CHECK(std::abs(kept[1].y[0] - none[1].y[0]) < 1e-4);
  CHECK(kept[1].p[0] == Approx(none[1].p[0]).margin(5.0));
}

TEST_CASE("rest: the free-surface cut takes the surface layer of a sloshing tank, not the bulk", "[rest][shepard][slow]") {
  // Resonant roll, 8 deg: the particles whose kernel sum (fluid only, so
  // those within 4h of a wall are skipped) falls below the cut, against the
  // particles with no top-row particle (sum < 0.9) within 3h, which are
  // deep in the liquid whatever its shape.
  geometry::Scene s = rest_scene(sph::ShepardForm::hydrostatic);
  s.motion.type = geometry::MotionKind::roll;
  s.motion.amplitude_deg = 8;
  s.motion.omega = 3.357;
  const double cut = s.physics.shepard_surface, h = s.physics.h_factor * s.dx;
  sph::Solver a(geometry::build_problem(s));
  const sph::GaussianKernel K(h);
  for (double t : {1.0, 2.0, 3.0, 4.0}) {
    while (a.time() < t) a.step();
    const auto& f = a.fluid();
    const std::size_t n = f.size();
    std::vector<double> ks(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        const double dx = f.x[i] - f.x[j], dy = f.y[i] - f.y[j], r2 = dx * dx + dy * dy;
        if (r2 < K.support2()) ks[i] += f.mass / f.rho[j] * K.W_inside(r2);
      }
    int top = 0, layer = 0, deep = 0, deep_cut = 0;
    const auto& m = *a.problem().motion;
    for (std::size_t i = 0; i < n; ++i) {
      const sph::Vec2 X = m.to_tank(a.rigid_state(), {f.x[i], f.y[i]});
      if (X.x < 4 * h || X.x > s.tank.length - 4 * h || X.y < 4 * h) continue;
      top += ks[i] < 0.9;
      layer += ks[i] < cut;
      bool near_top = false;
      for (std::size_t j = 0; j < n && !near_top; ++j) {
        const double dx = f.x[i] - f.x[j], dy = f.y[i] - f.y[j];
        near_top = ks[j] < 0.9 && dx * dx + dy * dy < 9 * h * h;
      }
      if (!near_top) { ++deep; deep_cut += ks[i] < cut; }
    }
    INFO("t " << t << ": " << top << " top-row particles, " << layer << " below the cut " << cut << "; " << deep
              << " deep ones, " << deep_cut << " of them below the cut");
    CHECK(layer < 3 * top);               // about two rows
    CHECK(deep_cut <= 0.02 * deep);       // and not the bulk
  }
}
