// Baffles: layout, validity, material, particles, loads, and a baffle that
// keeps two fluid bodies apart at rest.
#include <catch2/catch.hpp>

#include "geometry_support.hpp"

using namespace geometry_test;

TEST_CASE("geometry: a vertical plate's particles and surfaces match the nominal geometry at two resolutions",
          "[geometry]") {
  const double x = 0.6, h = 0.144, t = 0.024;
  for (double dx : {0.006, 0.008}) {
    INFO("dx = " << dx);
    const auto sc = scene("[{type: vertical, x: 0.6, height: 0.144, thickness: 0.024}]", dx);
    REQUIRE(sc.baffles.size() == 1);
    REQUIRE(sc.baffles[0].plates.size() == 1);
    const geometry::Plate& pl = sc.baffles[0].plates[0];
    CHECK(pl.x0 == Approx(x - t / 2));
    CHECK(pl.x1 == Approx(x + t / 2));
    CHECK(pl.y0 == 0.0);
    CHECK(pl.y1 == Approx(h));

    const sph::Problem p = geometry::build_problem(sc);
    REQUIRE(p.body_names.size() == 2);
    CHECK(p.body_names[0] == "tank");
    CHECK(p.body_names[1] == "b0");
    REQUIRE(p.wall_normal.size() == p.wall.size());
    const Dummies d = body(p, 1);
    const int nt = layers(t, dx), nl = layers(h, dx);
    CHECK(d.X.size() == static_cast<std::size_t>(nt * nl));
    double x0 = 1, x1 = -1, y0 = 1, y1 = -1;
    for (const auto& X : d.X) {
      x0 = std::min(x0, X.x);
      x1 = std::max(x1, X.x);
      y0 = std::min(y0, X.y);
      y1 = std::max(y1, X.y);
    }
    // half a (stretched) spacing inside each nominal surface
    CHECK(x0 == Approx(x - t / 2 + 0.5 * t / nt));
    CHECK(x1 == Approx(x + t / 2 - 0.5 * t / nt));
    CHECK(y0 == Approx(0.5 * h / nl));
    CHECK(y1 == Approx(h - 0.5 * h / nl));

    // one solid for the plate, with the baffle's body id
    REQUIRE(p.solids.size() == 5);
    CHECK(p.solids[4].body == 1);
    CHECK(p.solids[4].lo.x == Approx(x - t / 2));
    CHECK(p.solids[4].hi.y == Approx(h));

    // exposed faces: both sides and the top, not the foot on the bottom
    const auto faces = geometry::exposed_faces(sc.baffles[0], sc.tank);
    REQUIRE(faces.size() == 3);
    double flen = 0;
    for (const auto& f : faces) flen += f.length();
    CHECK(flen == Approx(2 * h + t));

    const sph::LoadGroup* g = load_group(p, "b0");
    REQUIRE(g);
    CHECK_FALSE(g->normal_only);
    CHECK(total_dl(*g) == Approx(2 * h + t));
    CHECK(g->points.size() == static_cast<std::size_t>(2 * layers(h, dx) + layers(t, dx)));
    for (const auto& pt : g->points) {
      const bool left = std::abs(pt.X.x - (x - t / 2)) < 1e-12 && pt.n.x == -1.0;
      const bool right = std::abs(pt.X.x - (x + t / 2)) < 1e-12 && pt.n.x == 1.0;
      const bool top = std::abs(pt.X.y - h) < 1e-12 && pt.n.y == 1.0;
      CHECK((left || right || top));
      CHECK(pt.X.y > 0.0);
      CHECK(pt.dl <= 1.5 * dx);
    }
    // normals: a particle by the left face points left, one under the top points up
    for (std::size_t k = 0; k < d.X.size(); ++k) {
      if (d.X[k].x < x - t / 2 + 0.5 * dx && d.X[k].y > 0.05 && d.X[k].y < 0.1) CHECK(d.n[k].x == -1.0);
      if (std::abs(d.X[k].x - x) < 0.5 * dx && d.X[k].y > h - 0.5 * dx) CHECK(d.n[k].y == 1.0);
    }
  }
}

TEST_CASE("geometry: T, horizontal and hanging plates sit at their nominal surfaces at two resolutions", "[geometry]") {
  const double h = 0.144, w = 0.2, t = 0.024, len = 0.15;
  for (double dx : {0.006, 0.008}) {
    INFO("dx = " << dx);
    const auto sc = scene(
        "[{type: T, x: 0.6, height: 0.144, top_width: 0.2, thickness: 0.024},"
        " {type: horizontal, y: 0.3, length: 0.15, wall: right, thickness: 0.024},"
        " {type: horizontal, y: 0.3, length: 0.15, wall: left, thickness: 0.024, name: shelf},"
        " {type: hanging, x: 0.6, length: 0.2, thickness: 0.024}]",
        dx);
    const sph::Problem p = geometry::build_problem(sc);
    REQUIRE(p.body_names == std::vector<std::string>{"tank", "b0", "b1", "shelf", "b3"});

    // T: the vertical under the top plate, the top plate's top at H_b
    const auto& T = sc.baffles[0].plates;
    REQUIRE(T.size() == 2);
    CHECK(T[0].y1 == Approx(h - t));
    CHECK(T[1].y0 == Approx(h - t));
    CHECK(T[1].y1 == Approx(h));
    CHECK(T[1].x1 - T[1].x0 == Approx(w));
    CHECK(body(p, 1).X.size() ==
          static_cast<std::size_t>(layers(t, dx) * layers(h - t, dx) + layers(w, dx) * layers(t, dx)));
    // the contact between vertical and top plate is not a face
    CHECK(total_dl(*load_group(p, "b0")) == Approx(2 * (h - t) + w + (w - t) + 2 * t));
    for (const auto& pt : load_group(p, "b0")->points)
      CHECK_FALSE((std::abs(pt.X.y - (h - t)) < 1e-12 && std::abs(pt.X.x - 0.6) < t / 2));

    // horizontal on a wall: top, bottom and the free end; not the end on the wall
    const auto& R = sc.baffles[1].plates.at(0);
    CHECK(R.x0 == Approx(1.2 - len));
    CHECK(R.x1 == Approx(1.2));
    CHECK(R.y1 == Approx(0.3));
    CHECK(R.y0 == Approx(0.3 - t));
    CHECK(body(p, 2).X.size() == static_cast<std::size_t>(layers(len, dx) * layers(t, dx)));
    CHECK(total_dl(*load_group(p, "b1")) == Approx(2 * len + t));
    for (const auto& pt : load_group(p, "b1")->points) CHECK(pt.X.x < 1.2);
    CHECK(total_dl(*load_group(p, "shelf")) == Approx(2 * len + t));
    CHECK(load_group(p, "shelf")->points.size() == static_cast<std::size_t>(2 * layers(len, dx) + layers(t, dx)));

    // hanging from the roof: sides and lower end
    const auto& Hg = sc.baffles[3].plates.at(0);
    CHECK(Hg.y1 == Approx(0.6));
    CHECK(Hg.y0 == Approx(0.4));
    CHECK(total_dl(*load_group(p, "b3")) == Approx(2 * 0.2 + t));
    for (const auto& pt : load_group(p, "b3")->points) CHECK(pt.X.y < 0.6);
  }
}

TEST_CASE("geometry: no fluid particle starts inside or within dx/2 of a plate", "[geometry]") {
  const auto st = studies::load_study(kTable4);
  std::vector<geometry::Scene> scenes;
  for (const auto& c : st.case_names) scenes.push_back(studies::load_study_case(st, c));
  scenes.push_back(scene("[{type: plates, plates: [{from: [0.5, 0.1], to: [0.7, 0.1]}, {from: [0.6, 0.0], to: [0.6, 0.2]}]},"
                         " {type: hanging, x: 0.3, length: 0.45}, {type: horizontal, span: [0.8, 1.0], y: 0.1}]",
                         0.008));
  const std::size_t no_baffle = geometry::build_problem(scenes.front()).fluid.size();
  for (const auto& sc : scenes) {
    INFO(sc.name);
    const sph::Problem p = geometry::build_problem(sc);
    for (const auto& X : p.fluid)
      for (const auto& b : sc.baffles)
        for (const auto& pl : b.plates) REQUIRE(geometry::distance_to_plate(X, pl) >= 0.5 * sc.dx * (1 - 1e-6));
    if (!sc.baffles.empty()) CHECK(p.fluid.size() < no_baffle);
    // every dummy normal is a unit vector leading toward the nearest exposed face
    for (std::size_t i = 0; i < sc.baffles.size(); ++i) {
      const auto faces = geometry::exposed_faces(sc.baffles[i], sc.tank);
      const Dummies d = body(p, static_cast<std::uint16_t>(i + 1));
      REQUIRE_FALSE(d.X.empty());
      for (std::size_t k = 0; k < d.X.size(); ++k) {
        INFO("dummy at (" << d.X[k].x << ", " << d.X[k].y << ") n = (" << d.n[k].x << ", " << d.n[k].y << ")");
        REQUIRE(sph::norm(d.n[k]) == Approx(1.0));
        // some nearest point of an exposed face lies ahead along n
        std::vector<std::pair<double, sph::Vec2>> near;
        for (const auto& f : faces) {
          const sph::Vec2 ab = f.b - f.a;
          const double s = std::clamp(sph::dot(d.X[k] - f.a, ab) / sph::dot(ab, ab), 0.0, 1.0);
          const sph::Vec2 c = f.a + s * ab;
          near.push_back({sph::norm(d.X[k] - c), c});
        }
        double dist = 1e9;
        for (const auto& [r, c] : near) dist = std::min(dist, r);
        REQUIRE(dist < 0.5 * sc.baffles[i].plates[0].thickness() + sc.dx);
        bool ahead = false;
        for (const auto& [r, c] : near)
          if (r < dist + 1e-9 && sph::dot(d.n[k], c - d.X[k]) > 0.0) ahead = true;
        REQUIRE(ahead);
      }
    }
    // the solver's own check agrees: no fluid inside a solid at the start
    sph::Problem copy = p;
    copy.time.end = 0.01;
    sph::Solver solver(std::move(copy));  // the check records what it measured
    CHECK_FALSE(solver.check_health().has_value());
  }
}

TEST_CASE("geometry: invalid layouts are rejected with one-line messages naming baffle and dimension", "[geometry]") {
  const std::string blocks = "tank: {length: 1.2, height: 0.6}\nfluid: {blocks: [[0, 0, 1.2, 0.2]]}\n";
  struct Bad {
    std::string baffles;
    double dx;
    std::string base;
    std::vector<std::string> says;
  };
  const std::vector<Bad> cases = {
      {"[{type: vertical, x: 0.6, height: 0.144}, {type: vertical, x: 0.3, height: 0.7}]", 0.006, kBase,
       {"scene: baffles[1] (b1).height = 0.7: top at 0.7 m is above the tank roof (0.6 m)"}},
      {"[{type: vertical, x: 0.6, height: 0.144, thickness: 0.024}]", 0.01, kBase,
       {"baffles[0] (b0).thickness = 0.024", "thinner than 0.0269 m", "a finer dx allows thinner plates"}},
      {"[{type: vertical, x: 0.6}, {type: vertical, x: 0.61, name: second}]", 0.006, kBase,
       {"baffles[1] (second)", "overlaps", "baffles[0] (b0)"}},
      {"[{type: vertical, x: 0.6}, {type: vertical, x: 0.628}]", 0.006, kBase,
       {"baffles[1] (b1)", "0.004 m from baffles[0] (b0)", "less than dx = 0.006"}},
      {"[{type: plate, from: [0.3, 0.0], to: [0.4, 0.1]}]", 0.006, kBase,
       {"baffles[0] (b0).to = [0.4, 0.1]", "not axis-aligned"}},
      {"[{type: vertical, x: 1.19}]", 0.006, kBase, {"baffles[0] (b0).x = 1.19", "outside the tank (0 .. 1.2 m)"}},
      {"[{type: vertical, x: 0.015}]", 0.006, kBase, {"baffles[0] (b0)", "gap of 0.003 m to the left wall"}},
      {"[{type: wavy}]", 0.006, kBase, {"baffles[0] (b0).type = 'wavy'", "unknown baffle type"}},
      {"[{type: vertical, heigth: 0.1}]", 0.006, kBase, {"unknown key 'baffles[0] (b0).heigth'"}},
      {"[{type: vertical, x: 0.3, name: a}, {type: T, x: 0.8, name: a}]", 0.006, kBase,
       {"baffles[1] (a).name = 'a'", "duplicate"}},
      {"[{type: vertical, name: tank}]", 0.006, kBase, {"reserved"}},
      {"[{type: horizontal, y: 0.1, length: 0.6, wall: both}]", 0.006, kBase,
       {"baffles[0] (b0).length = 0.6", "would meet"}},
      {"[{type: T, top_width: 0.01}]", 0.006, kBase, {"baffles[0] (b0).top_width = 0.01", "narrower than the vertical"}},
      {"[{type: horizontal, y: 0.16, length: 0.15, wall: right}]", 0.006, kBase,
       {"probes[1] (P3) at (1.2, 0.15) is inside baffles[0] (b0)"}},
      {"[{type: hanging, length: 0.7, name: fin}]", 0.006, kBase,
       {"baffles[0] (fin).length = 0.7", "below the tank bottom"}},
      {"[{type: vertical, height: -0.1}]", 0.006, kBase, {"baffles[0] (b0).height = -0.1: must be > 0"}},
      {"[{type: vertical}]", 0.006, blocks, {"baffles[0] (b0).height: missing", "fluid.depth"}},
      {"[{type: horizontal, y: 0.01}]", 0.006, kBase, {"baffles[0] (b0).y = 0.01", "below the tank bottom"}},
      {"[{type: double_T, x: [0.4]}]", 0.006, kBase, {"baffles[0] (b0).x", "a list of 2 numbers"}},
      {"[{type: plates, plates: [{from: [0.2, 0], to: [0.2, 0.1]}, {from: [0.1, 0.1], to: [0.3, 0.1], thickness: 0.01}]}]",
       0.006, kBase, {"baffles[0] (b0).plates[1].thickness = 0.01", "thinner"}},
  };
  for (const auto& c : cases) {
    INFO(c.baffles);
    const std::string msg = error_of(c.baffles, c.dx, c.base);
    INFO(msg);
    REQUIRE_FALSE(msg.empty());
    CHECK(msg.find('\n') == std::string::npos);
    CHECK(msg.rfind("scene: ", 0) == 0);
    for (const auto& s : c.says) CHECK_THAT(msg, Contains(s));
  }
  // a Scene made in code is checked before particles are made
  geometry::Scene sc = scene("[{type: vertical}]");
  sc.baffles[0].plates[0].y1 = 0.9;
  CHECK_THROWS_WITH(geometry::build_problem(sc), Contains("baffles[0] (b0)") && Contains("outside the tank"));
}

TEST_CASE("geometry: the material measure of known layouts", "[geometry]") {
  const double t = 0.024;
  auto mat = [](const std::string& b) { return geometry::material(scene(b)); };
  auto m = mat("[{type: vertical, x: 0.6, height: 0.144}]");
  CHECK(m.area == Approx(t * 0.144));
  CHECK(m.length == Approx(0.144));
  m = mat("[{type: T, height: 0.18, top_width: 0.2}]");
  CHECK(m.area == Approx(t * (0.18 - t) + 0.2 * t));
  CHECK(m.length == Approx(0.18 - t + 0.2));
  m = mat("[{type: double_T, height: 0.144, top_width: 0.2}]");
  CHECK(m.area == Approx(2 * (t * (0.144 - t) + 0.2 * t)));
  m = mat("[{type: horizontal, y: 0.144, length: 0.15, wall: both}]");
  CHECK(m.area == Approx(2 * 0.15 * t));
  CHECK(m.length == Approx(0.3));
  m = mat("[{type: triple_vertical, height: 0.144}, {type: hanging, x: 0.45, length: 0.3, thickness: 0.03}]");
  CHECK(m.area == Approx(3 * 0.144 * t + 0.3 * 0.03));
  CHECK(m.length == Approx(3 * 0.144 + 0.3));
  // a cross of two joined plates: the overlap counts once
  m = mat("[{type: plates, plates: [{from: [0.5, 0.1], to: [0.7, 0.1]}, {from: [0.6, 0.0], to: [0.6, 0.2]}]}]");
  CHECK(m.area == Approx(0.2 * t + 0.2 * t - t * t));
  CHECK(m.length == Approx(0.4));
  CHECK(mat("[]").area == 0.0);
}

TEST_CASE("geometry: a full-height baffle keeps two fluid bodies apart, each at its own hydrostatic pressure",
          "[geometry][physics][slow]") {
  // 0.6 x 0.4 tank, wall to roof at x = 0.3 (4 layers at dx = 0.015), 0.3 m of
  // water on the left, 0.15 m on the right.
  const double dx = 0.015, D1 = 0.3, D2 = 0.15, xb = 0.3;
  const std::string base = R"(
tank: {length: 0.6, height: 0.4}
fluid: {blocks: [[0, 0, 0.3, 0.3], [0.3, 0, 0.6, 0.15]]}
time: {end: 2.0}
probes: [{name: L, x: 0.135, y: 0.0}, {name: R, x: 0.465, y: 0.0}]
)";
  geometry::Scene s = scene("[{type: vertical, x: 0.3, height: 0.4, thickness: 0.06, name: wall}]", dx, base);
  s.time.dt = 0.9 * s.time.cfl * s.physics.h_factor * dx / s.physics.c0;
  sph::Solver solver(geometry::build_problem(s));
  const auto& f0 = solver.fluid();
  std::vector<int> side(f0.size());
  for (std::size_t i = 0; i < f0.size(); ++i) side[f0.id[i]] = f0.x[i] < xb ? 0 : 1;
  std::vector<double> pl, pr, fx;
  std::size_t fx_col = 0;
  const auto cols = sph::load_columns(solver.problem());
  for (std::size_t k = 0; k < cols.size(); ++k)
    if (cols[k] == "wall_fx") fx_col = k + 1;
  REQUIRE(fx_col > 0);
  while (solver.time() < 2.0) {
    solver.step();
    if (solver.steps() % 50 == 0) {
      const auto& f = solver.fluid();
      for (std::size_t i = 0; i < f.size(); ++i) REQUIRE((f.x[i] < xb ? 0 : 1) == side[f.id[i]]);
    }
    if (solver.time() > 1.5 && solver.steps() % 20 == 0) {
      const auto p = sph::probe_pressures(solver.state());
      pl.push_back(p[0]);
      pr.push_back(p[1]);
      fx.push_back(sph::loads(solver.state())[fx_col - 1]);
    }
  }
  auto mean = [](const std::vector<double>& v) {
    double a = 0;
    for (double x : v) a += x;
    return a / static_cast<double>(v.size());
  };
  const double rg = s.physics.rho0 * s.physics.g;
  INFO("left " << mean(pl) << " Pa (rho g D = " << rg * D1 << "), right " << mean(pr) << " Pa (" << rg * D2
               << "), baffle fx " << mean(fx) << " N/m (" << 0.5 * rg * (D1 * D1 - D2 * D2) << ")");
  CHECK(mean(pl) == Approx(rg * D1).epsilon(0.02));
  CHECK(mean(pr) == Approx(rg * D2).epsilon(0.02));
  // the net push of the deeper side on the plate, per metre
  CHECK(mean(fx) == Approx(0.5 * rg * (D1 * D1 - D2 * D2)).epsilon(0.03));
  CHECK_FALSE(solver.check_health().has_value());
}

TEST_CASE("geometry: slosh draw without gnuplot names the package to install", "[geometry][cli]") {
  TempDir dir;  // an empty PATH: no gnuplot on it
  const std::string cmd = "PATH=" + dir.path.string() + " " + std::string(SLOSH_BINARY) + " draw " + kTable4.string() +
                          " --case case10 --out " + (dir.path / "x.png").string() + " > " +
                          (dir.path / "log").string() + " 2>&1";
  CHECK(std::system(cmd.c_str()) != 0);
  std::ifstream log(dir.path / "log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Contains("gnuplot not found") && Contains("gnuplot-nox"));
  CHECK_FALSE(fs::exists(dir.path / "x.png"));
  CHECK_FALSE(fs::exists(dir.path / "x.part.png"));
}

TEST_CASE("geometry: slosh draw writes a layout and a snapshot picture", "[geometry][cli]") {
  if (std::system("gnuplot --version >/dev/null 2>&1") != 0) {
    WARN("gnuplot not installed (Debian package gnuplot-nox): slosh draw not tested");
    return;
  }
  TempDir dir;
  const fs::path png = dir.path / "case19.png";
  const std::string bin = SLOSH_BINARY;
  const std::string cmd = bin + " draw " + kTable4.string() + " --case case19 --particles --out " + png.string() +
                          " > " + (dir.path / "log").string() + " 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK(fs::file_size(png) > 10000);

  // a snapshot as the solver writes it
  const auto sc2 = scene("[{type: T, x: 0.6, height: 0.144, thickness: 0.04}]", 0.012);
  const sph::Problem p = geometry::build_problem(sc2);
  const sph::Solver solver(p);
  const fs::path vtp = dir.path / "snap.vtp", csv = dir.path / "snap.csv";
  sph::io::write_vtp(vtp, solver.fluid(), solver.walls(), geometry::body_kinds(p), 0.0);
  sph::io::write_particles_csv(csv, solver.fluid(), solver.walls(), geometry::body_kinds(p));
  for (const fs::path& snap : {vtp, csv}) {
    const fs::path out = dir.path / (snap.extension().string().substr(1) + ".png");
    const std::string c = bin + " draw --snapshot " + snap.string() + " --out " + out.string() + " > " +
                          (dir.path / "log").string() + " 2>&1";
    REQUIRE(std::system(c.c_str()) == 0);
    CHECK(fs::file_size(out) > 10000);
  }
  // a study file without --case names its cases
  const std::string c = bin + " draw " + kTable4.string() + " --out " + (dir.path / "x.png").string() + " > " +
                        (dir.path / "log").string() + " 2>&1";
  CHECK(std::system(c.c_str()) != 0);
  std::ifstream log(dir.path / "log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Contains("give --case NAME") && Contains("case10") && Contains("case22"));
}
