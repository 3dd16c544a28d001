// Plates as walls: each face of a thin plate has layers of its own, a thin
// plate holds the fluid through a resonant roll, the solid guard and the
// plate no-penetration condition.
#include <catch2/catch.hpp>

#include "geometry_support.hpp"

using namespace geometry_test;

TEST_CASE("geometry: each face of a thin plate has half the wall layers of its own, unseen from the other side",
          "[geometry][walls]") {
  // 0.024 m at dx = 0.008 is 3 layers: on its own lattice one face would get
  // one layer and the other two (the mid-plane row goes to one face).
  for (double dx : {0.008, 0.006}) {
    INFO("dx = " << dx);
    const auto sc = scene("[{type: vertical, x: 0.6, height: 0.144, thickness: 0.024}]", dx);
    const sph::Problem p = geometry::build_problem(sc);
    REQUIRE(p.wall_reach.size() == p.wall.size());
    const int nl = layers(0.144, dx);
    const double xl = 0.6 - 0.012, xr = 0.6 + 0.012, y = 0.144 / nl * (nl / 2 + 0.5);  // a lattice row
    // Fluid half a spacing in front of each face, at mid-height.
    for (int side : {-1, 1}) {
      const sph::Vec2 F{side < 0 ? xl - 0.5 * dx : xr + 0.5 * dx, y};
      const sph::Vec2 G{side < 0 ? xr + 0.5 * dx : xl - 0.5 * dx, y};  // the other side
      std::vector<double> depths;
      for (std::size_t k = 0; k < p.wall.size(); ++k) {
        if (p.wall_body[k] != 1 || std::abs(p.wall[k].y - y) > 0.25 * dx) continue;
        const sph::Vec2 r = F - p.wall[k], rg = G - p.wall[k];
        const bool sees = r.x * p.wall_normal[k].x + r.y * p.wall_normal[k].y > -p.wall_reach[k];
        const bool other_sees = rg.x * p.wall_normal[k].x + rg.y * p.wall_normal[k].y > -p.wall_reach[k];
        if (sees) {
          // no dummy acts on both sides' fluid: that would couple them through the plate
          CHECK_FALSE(other_sees);
          depths.push_back(std::abs(p.wall[k].x - (side < 0 ? xl : xr)));
        }
      }
      std::sort(depths.begin(), depths.end());
      // Half the wall's layers per face (a 4-layer plate's own split): the
      // 3-layer plate's single-layer face gets one far-side copy.
      REQUIRE(depths.size() == static_cast<std::size_t>(sc.tank.wall_layers / 2));
      for (std::size_t k = 0; k < depths.size(); ++k) CHECK(depths[k] == Approx((k + 0.5) * 0.024 / layers(0.024, dx)));
    }
  }
}

TEST_CASE("geometry: a 3-layer plate holds the fluid through a resonant roll", "[geometry][walls][physics][slow]") {
  // Before each face had its own layers, this scene put a particle into the
  // plate (0.06 m = 3 layers at dx = 0.02) well inside the first second.
  const std::string base = R"(
tank: {length: 1.2, height: 0.6}
fluid: {depth: 0.18}
time: {end: 2.0, dt: 1.6e-4}
motion: {type: roll, amplitude_deg: 8, omega: 3.357}
output: {snapshot_every: 0, probe_every: 1.0e-3}
)";
  geometry::Scene sc = scene("[{type: vertical, x: 0.6, height: 0.18, thickness: 0.06}]", 0.02, base);
  sph::Solver solver(geometry::build_problem(sc));
  std::optional<sph::HealthIssue> issue;
  while (solver.time() < sc.time.end - 1e-12 && !issue) {
    solver.step();
    if (solver.steps() % 20 == 0) issue = solver.check_health();
  }
  INFO((issue ? issue->message() : std::string("healthy")));
  CHECK_FALSE(issue);
}

// Case 10's plate drawn 4 spacings thick at dx = 0.012 in the resonant
// tank: fluid pouring over its top is driven into it at about 1.1 s.
const std::string kLeakingPlate = "[{type: vertical, x: 0.6, height: 0.18, thickness: 0.048}]";
const std::string kLeakingPlateBase = R"(
tank: {length: 1.2, height: 0.6}
fluid: {depth: 0.18}
time: {end: 2.0, dt: 9.0e-5}
motion: {type: roll, amplitude_deg: 8, omega: 3.357}
probes: [{name: P3, x: 1.2, y: 0.15}]
)";

// A T (vertical 0.57-0.63 x 0-0.24, top 0.45-0.75 x 0.24-0.30) at dx 0.02
// in the resonant tank, for the tests of what the guard and the
// no-penetration condition do to particles put inside it.
const std::string kRolledT = "[{type: T, x: 0.6, height: 0.3, top_width: 0.3, thickness: 0.06}]";
const std::string kRolledTBase = R"(
tank: {length: 1.2, height: 0.6}
fluid: {depth: 0.18}
time: {end: 1.0, dt: 1.6e-4}
motion: {type: roll, amplitude_deg: 8, omega: 3.357}
)";

// Fluid particles of a rolled tank set and read in the tank frame, for the
// tests of what the guard and the no-penetration condition do to them.
struct RolledParticles {
  const sph::Motion& m;
  const sph::RigidState& rs;
  sph::FluidParticles& f;
  // Particle i at tank-frame X, moving at v_rel relative to the tank.
  void put(std::size_t i, sph::Vec2 X, sph::Vec2 v_rel) const {
    const sph::Vec2 x = m.to_world(rs, X);
    const sph::Vec2 v = m.velocity(rs, x) + sph::Motion::rotate(rs, v_rel);
    f.x[i] = x.x;
    f.y[i] = x.y;
    f.vx[i] = v.x;
    f.vy[i] = v.y;
  }
  // Its velocity relative to the tank, in the tank frame.
  sph::Vec2 rel_vel(std::size_t i) const {
    const sph::Vec2 d = sph::Vec2{f.vx[i], f.vy[i]} - m.velocity(rs, {f.x[i], f.y[i]});
    sph::RigidState back;  // the inverse rotation
    back.theta = -rs.theta;
    return sph::Motion::rotate(back, d);
  }
};

// Steps the rolled T's solver to 0.3 s, where the tank is tilted (so that
// what acts on particles must work in the tank frame).
static void roll_to_tilt(sph::Solver& solver) {
  while (solver.time() < 0.3) solver.step();
  REQUIRE(std::abs(solver.rigid_state().theta) > 0.05);
}

// The rolled T 0.3 s in, for the guard's tests: its scene, solver, motion
// and pose, the leak tolerance and the fluid to put particles in.
struct TiltedT {
  geometry::Scene sc = scene(kRolledT, 0.02, kRolledTBase);
  sph::Solver solver{geometry::build_problem(sc)};
  const sph::Motion& m = *solver.problem().motion;
  // Rolled before the pose is taken: members are initialised in this order.
  const sph::RigidState& rs = (roll_to_tilt(solver), solver.rigid_state());
  const double tol = solver.problem().leak_tolerance * sc.dx;
  sph::FluidParticles& f = solver.mutable_fluid();
};

TEST_CASE_METHOD(TiltedT, "geometry: the solid guard puts fluid found inside a plate back at the leak depth",
                 "[geometry][health]") {
  // The T in the rolled tank, so that the guard must work in the tank frame.
  const RolledParticles rp{m, rs, f};
  auto put = [&](std::size_t i, sph::Vec2 X, sph::Vec2 v_rel) { rp.put(i, X, v_rel); };
  auto tank_pos = [&](std::size_t i) { return m.to_tank(rs, {f.x[i], f.y[i]}); };
  auto rel_vel = [&](std::size_t i) { return rp.rel_vel(i); };
  // 1: in the top plate, 1.25 dx below its top, moving down into it and sideways.
  put(0, {0.5, 0.275}, {0.3, -0.5});
  // 2: in the vertical plate under the junction: its nearest face (the top,
  // 0.022 m away) is covered by the top plate, so it leaves by the right face
  // (0.025 m), the nearest exposed one.
  put(1, {0.605, 0.218}, {0.0, 0.0});
  // 3: near the plate but outside the leak depth: left alone.
  put(2, {0.6 + 0.03 - 0.5 * tol, 0.1}, {-0.2, 0.0});
  const sph::Vec2 untouched = {f.x[2], f.y[2]};
  const sph::Vec2 v0_before = {f.vx[0], f.vy[0]};
  sc.guard_solids = false;
  {
    sph::Solver off(geometry::build_problem(sc));
    CHECK(off.guard_solids() == 0);  // turned off: nothing moves
  }
  CHECK(solver.guard_solids() == 2);
  CHECK(solver.guarded() == 2);
  const sph::Vec2 X0 = tank_pos(0), X1 = tank_pos(1);
  CHECK(X0.x == Approx(0.5).margin(1e-9));
  CHECK(X0.y == Approx(0.30 - tol).margin(1e-7));
  // Velocity into the plate (relative to it) removed, along the normal only.
  CHECK(rel_vel(0).y == Approx(0.0).margin(1e-9));
  CHECK(rel_vel(0).x > 0.29);
  const sph::Vec2 tangent = sph::Motion::rotate(rs, {1.0, 0.0});
  CHECK((f.vx[0] - v0_before.x) * tangent.x + (f.vy[0] - v0_before.y) * tangent.y == Approx(0.0).margin(1e-12));
  CHECK(X1.x == Approx(0.63 - tol).margin(1e-7));
  CHECK(X1.y == Approx(0.218).margin(1e-9));
  CHECK(f.x[2] == untouched.x);
  CHECK(f.y[2] == untouched.y);
  CHECK(solver.max_guarded_depth() == Approx(0.025).margin(1e-9));
  // The health check no longer finds fluid inside a solid.
  const auto issue = solver.check_health();
  CHECK((!issue || issue->what.find("inside solid") == std::string::npos));
}

TEST_CASE_METHOD(TiltedT,
                 "geometry: the solid guard takes fluid in a tank wall back into the tank, round a covered corner if it must",
                 "[geometry][health]") {
  // Issue 30: case 19's double T stopped in three irregular seas because the
  // guard sent fluid out through the outer face of the bottom and right walls
  // (4 layers, 0.08 m here): under a plate's foot and in the tank's corner
  // the inner face is covered (by the plate, by the other wall), so the
  // outer face was the nearest exposed one. The union's nearest free point,
  // inside the container, is the corner.
  const double t = sc.tank.wall_layers * sc.dx;
  REQUIRE(t > 3 * tol);
  const RolledParticles rp{m, rs, f};
  auto tank_pos = [&](std::size_t i) { return m.to_tank(rs, {f.x[i], f.y[i]}); };
  // 1: in the bottom wall, nearer its outer face than its inner one.
  const sph::Vec2 A{0.3, -0.6 * t};
  // 2: in the right wall by more than tol, under the bottom's surface: its
  // inner face is covered there by the bottom wall.
  const sph::Vec2 B{1.2 + 1.25 * tol, -0.3 * tol};
  // 3: in the bottom wall under the T's foot (the vertical plate is 0.57-0.63
  // wide and stands on the bottom), just right of the foot's left corner.
  const sph::Vec2 C{0.572, -1.1 * tol};
  rp.put(0, A, {0.0, -0.4});
  rp.put(1, B, {0.5, -0.5});
  rp.put(2, C, {0.0, -0.4});
  const std::size_t inside_before = sph::fluid_inside_solids(solver.state());
  REQUIRE(inside_before >= 3);
  CHECK(solver.guard_solids() == 3);
  // Put back to the leak depth, not into the fluid: all three are still
  // inside a solid (what summary.json's inside_solids_final counts).
  CHECK(sph::fluid_inside_solids(solver.state()) == inside_before);
  const sph::Vec2 a = tank_pos(0), b = tank_pos(1), c = tank_pos(2);
  // Straight up through the inner face, onto the leak depth.
  CHECK(a.x == Approx(A.x).margin(1e-9));
  CHECK(a.y == Approx(-tol).margin(1e-7));
  CHECK(rp.rel_vel(0).y == Approx(0.0).margin(1e-9));
  // Towards the corners (1.2, 0) and (0.57, 0), stopping tol short of them.
  auto towards = [&](sph::Vec2 from, sph::Vec2 to, sph::Vec2 got) {
    const sph::Vec2 d = to - from;
    const double len = std::sqrt(d.x * d.x + d.y * d.y);
    const sph::Vec2 want{to.x - tol * d.x / len, to.y - tol * d.y / len};
    CHECK(got.x == Approx(want.x).margin(1e-7));
    CHECK(got.y == Approx(want.y).margin(1e-7));
  };
  towards(B, {1.2, 0.0}, b);
  towards(C, {0.57, 0.0}, c);
  CHECK(solver.max_guarded_depth() == Approx(0.6 * t).margin(1e-9));  // A's way up
  // Every one counted on the tank (the bottom and right walls are its solids).
  REQUIRE(solver.guarded_by_body().size() == solver.problem().body_names.size() + 1);
  std::size_t tank = 0;
  for (std::size_t k = 0; k < solver.problem().body_names.size(); ++k)
    if (solver.problem().body_names[k] == "tank") tank = solver.guarded_by_body()[k];
  CHECK(tank == 3);
  // The health check finds nothing: no fluid outside the tank or in a solid.
  const auto issue = solver.check_health();
  INFO((issue ? issue->message() : std::string("healthy")));
  CHECK_FALSE(issue);
}

TEST_CASE("geometry: with the solid guard a run that leaked into a plate completes, unchanged up to the leak",
          "[geometry][health][physics][slow]") {
  // Case 10's plate drawn 4 spacings thick at dx = 0.012: without the guard
  // fluid pouring over its top is driven into it at about 1.1 s under the
  // paper's Shepard form. (Under the hydrostatic form this run no longer
  // leaks within its 2 s; the guard is tested on the run that does.)
  geometry::Scene sc = scene(kLeakingPlate, 0.012, kLeakingPlateBase + "physics: {shepard_form: paper}\n");
  struct Outcome {
    std::vector<double> p3;  // every health check
    std::optional<sph::HealthIssue> issue;
    std::size_t guarded = 0, fluid = 0;
  };
  auto run = [&](bool guard) {
    geometry::Scene s = sc;
    s.guard_solids = guard;
    sph::Solver solver(geometry::build_problem(s));
    Outcome o;
    while (solver.time() < s.time.end - 1e-12 && !o.issue) {
      solver.step();
      if (solver.steps() % 20 == 0) {
        o.issue = solver.guard_and_check_health();
        o.p3.push_back(sph::probe_pressures(solver.state())[0]);
      }
    }
    o.guarded = solver.guarded();
    o.fluid = solver.fluid().size();
    return o;
  };
  const Outcome off = run(false), on = run(true);
  REQUIRE(off.issue);
  CHECK(off.issue->what.find("inside solid") != std::string::npos);
  INFO((on.issue ? on.issue->message() : std::string("healthy")));
  CHECK_FALSE(on.issue);
  CHECK(on.p3.size() > off.p3.size());
  // Bitwise the same until the check that stopped the unguarded run.
  REQUIRE(on.p3.size() >= off.p3.size());
  bool same = true;
  for (std::size_t k = 0; k + 1 < off.p3.size(); ++k) same = same && on.p3[k] == off.p3[k];
  CHECK(same);
  // A few particles moved, none lost.
  CHECK(on.guarded > 0);
  CHECK(on.guarded < 100);
  CHECK(on.fluid == off.fluid);
}

TEST_CASE("geometry: the plate no-penetration condition removes only a velocity into a plate", "[geometry][health]") {
  // The T of the guard test in the same rolled tank; the condition is called
  // directly on particles put where it must and must not act.
  geometry::Scene sc = scene(kRolledT, 0.02, kRolledTBase + "physics: {plate_no_penetration: true}\n");
  sph::Solver solver(geometry::build_problem(sc));
  roll_to_tilt(solver);
  const sph::Problem& prob = solver.problem();
  const sph::Motion& m = *prob.motion;
  const sph::RigidState& rs = solver.rigid_state();
  std::vector<std::size_t> plates;
  for (std::size_t k = 0; k < prob.solids.size(); ++k)
    if (prob.solids[k].plate) plates.push_back(k);
  REQUIRE(plates.size() == 2);  // the T's two plates; the tank's four wall slabs are not plates
  auto& f = solver.mutable_fluid();
  const RolledParticles rp{m, rs, f};
  auto put = [&](std::size_t i, sph::Vec2 X, sph::Vec2 v_rel) { rp.put(i, X, v_rel); };
  auto rel_vel = [&](std::size_t i) { return rp.rel_vel(i); };
  // 0: just under the top plate's top face (0.1 dx), moving down into it and sideways.
  put(0, {0.5, 0.298}, {0.3, -0.5});
  // 1: in the vertical plate under the junction, moving left: its top face is
  // covered by the top plate, so the way out is the right face, and moving
  // left is moving in.
  put(1, {0.605, 0.218}, {-0.4, 0.2});
  // 2: inside the top plate but moving out of it: left alone.
  put(2, {0.5, 0.295}, {0.1, 0.7});
  // 3: outside the plate, moving towards it: left alone (it has not crossed the surface).
  put(3, {0.5, 0.305}, {0.0, -1.0});
  // 4: inside the right tank wall's slab, moving into it: the tank walls are not plates.
  put(4, {1.205, 0.1}, {1.0, 0.0});
  std::vector<sph::Vec2> X(5), v(5);
  for (std::size_t i = 0; i < 5; ++i) X[i] = {f.x[i], f.y[i]}, v[i] = {f.vx[i], f.vy[i]};
  const std::size_t n = sph::keep_out_of_plates(prob, plates, m.frame(rs), f);
  CHECK(n == 2);
  for (std::size_t i = 0; i < 5; ++i) {  // nothing moves
    CHECK(f.x[i] == X[i].x);
    CHECK(f.y[i] == X[i].y);
  }
  CHECK(rel_vel(0).y == Approx(0.0).margin(1e-12));
  CHECK(rel_vel(0).x == Approx(0.3).margin(1e-12));
  CHECK(rel_vel(1).x == Approx(0.0).margin(1e-12));
  CHECK(rel_vel(1).y == Approx(0.2).margin(1e-12));
  for (std::size_t i = 2; i < 5; ++i) {
    CHECK(f.vx[i] == v[i].x);
    CHECK(f.vy[i] == v[i].y);
  }
  // Off (the paper's model), the solver has no plates to keep fluid out of.
  sc.physics.plate_no_penetration = false;
  sph::Solver off(geometry::build_problem(sc));
  for (int k = 0; k < 200; ++k) off.step();
  CHECK(off.plate_corrections() == 0);
}

TEST_CASE("geometry: the plate no-penetration condition keeps fluid out of a 4-layer plate without the guard",
          "[geometry][health][physics][slow]") {
  // The leaking plate of the guard test: case 10's plate drawn 4 spacings
  // thick at dx = 0.012, where fluid is driven into it at about 1.1 s
  // without the guard. With the condition and no guard it must complete,
  // with nothing put back and no mass lost.
  geometry::Scene sc = scene(kLeakingPlate, 0.012,
                             kLeakingPlateBase + "physics: {plate_no_penetration: true}\nhealth: {guard_solids: false}\n");
  sph::Solver solver(geometry::build_problem(sc));
  const double mass0 = solver.total_fluid_mass();
  std::optional<sph::HealthIssue> issue;
  while (solver.time() < sc.time.end - 1e-12 && !issue) {
    solver.step();
    if (solver.steps() % 20 == 0) issue = solver.guard_and_check_health();
  }
  INFO((issue ? issue->message() : std::string("healthy")));
  CHECK_FALSE(issue);
  CHECK(solver.guarded() == 0);
  CHECK(solver.plate_corrections() > 0);
  CHECK(solver.total_fluid_mass() == Approx(mass0).epsilon(1e-12));
}
