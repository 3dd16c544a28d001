#include "geometry/build.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include "geometry/layout.hpp"
#include "geometry/motion_table.hpp"
#include "geometry/sea_state.hpp"
#include "sph/walls.hpp"

namespace geometry {

namespace {

// Number of lattice cells of size close to dx across a length: the lattice is
// stretched by at most half a cell so that particles fill the length exactly.
int cells_across(double length, double dx) { return std::max(1, static_cast<int>(std::lround(length / dx))); }

void add_fluid_block(sph::Problem& p, const std::array<double, 4>& b, const Scene& s) {
  const double x0 = b[0], y0 = b[1], x1 = b[2], y1 = b[3];
  const int nx = cells_across(x1 - x0, s.dx), ny = cells_across(y1 - y0, s.dx);
  const double sx = (x1 - x0) / nx, sy = (y1 - y0) / ny;
  const double B = s.physics.B();
  for (int j = 0; j < ny; ++j) {
    const double y = y0 + (j + 0.5) * sy;
    // Hydrostatic start (inverse Tait of rho0 g depth) so the run does not begin
    // with a pressure wave; the depth is measured to the block's own top.
    const double ph = s.physics.rho0 * s.physics.g * (y1 - y);
    const double rho = s.physics.rho0 * std::pow(ph / B + 1.0, 1.0 / s.physics.gamma);
    for (int i = 0; i < nx; ++i) {
      p.fluid.push_back({x0 + (i + 0.5) * sx, y});
      p.fluid_rho.push_back(rho);
    }
  }
}

// A uniform number in [-1, 1) from a counter: splitmix64 of (seed, replica,
// particle, axis). Counter-based rather than a stream so that a particle's
// jitter depends on nothing but its index in the built lattice, whatever
// order or thread computes it.
double jitter_unit(std::uint64_t seed, int replica, std::size_t i, int axis) {
  std::uint64_t z = seed * 0x9e3779b97f4a7c15ull ^ (static_cast<std::uint64_t>(replica) << 40) ^ (i << 1 | axis);
  for (int r = 0; r < 2; ++r) {  // two rounds: the inputs differ in few bits
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
  }
  return static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0;
}

// An ensemble member's perturbation (docs/ensembles.md): every fluid particle
// moved by at most jitter x dx in x and in y. Densities stay as built: the
// hydrostatic pressure error this leaves is rho0 g jitter dx, some 1e-6 Pa
// at the paper's dx, where impacts are kPa.
void jitter_fluid(sph::Problem& p, const Scene& s) {
  if (!s.ensemble.perturbed()) return;
  const double a = s.ensemble.jitter * s.dx;
  for (std::size_t i = 0; i < p.fluid.size(); ++i) {
    p.fluid[i].x += a * jitter_unit(s.ensemble.seed, s.ensemble.replica, i, 0);
    p.fluid[i].y += a * jitter_unit(s.ensemble.seed, s.ensemble.replica, i, 1);
  }
}

// Dummy particles of a closed rectangular tank: `layers` rows outside each
// wall on the same lattice as the fluid, corners filled.
void add_tank_walls(sph::Problem& p, const Scene& s, std::uint16_t body) {
  const double L = s.tank.length, H = s.tank.height;
  const int nx = cells_across(L, s.dx), ny = cells_across(H, s.dx), n = s.tank.wall_layers;
  const double sx = L / nx, sy = H / ny;
  for (int j = -n; j < ny + n; ++j) {
    for (int i = -n; i < nx + n; ++i) {
      if (i >= 0 && i < nx && j >= 0 && j < ny) continue;
      p.wall.push_back({(i + 0.5) * sx, (j + 0.5) * sy});
      p.wall_body.push_back(body);
      // normal of the nearest tank face, into the tank; corners point diagonally in
      const double nx_ = i < 0 ? 1.0 : (i >= nx ? -1.0 : 0.0);
      const double ny_ = j < 0 ? 1.0 : (j >= ny ? -1.0 : 0.0);
      const double len = std::sqrt(nx_ * nx_ + ny_ * ny_);
      p.wall_normal.push_back({nx_ / len, ny_ / len});
      // nothing lies behind a tank wall; the solver's default reach
      p.wall_reach.push_back(sph::kFaceSlack * s.dx);
    }
  }
  const double t = n * std::max(sx, sy);
  p.solids.push_back({{-t, -t}, {0.0, H + t}, body});
  p.solids.push_back({{L, -t}, {L + t, H + t}, body});
  p.solids.push_back({{-t, -t}, {L + t, 0.0}, body});
  p.solids.push_back({{-t, H}, {L + t, H + t}, body});
}

sph::LoadGroup wall_load(const std::string& name, sph::Vec2 a, sph::Vec2 b, sph::Vec2 normal, double dx) {
  sph::LoadGroup g;
  g.name = name;
  g.normal_only = true;
  const double len = sph::norm(b - a);
  const int n = cells_across(len, dx);
  for (int k = 0; k < n; ++k) {
    const double f = (k + 0.5) / n;
    g.points.push_back({a + f * (b - a), normal, len / n});
  }
  return g;
}

// Fluid lattice points inside a plate or within dx/2 of one are removed: a
// fluid particle then stands at least dx/2 off every plate face, as it does
// off the tank walls, and never starts inside a solid.
void remove_fluid_in_plates(sph::Problem& p, const Scene& s) {
  if (s.baffles.empty()) return;
  const double keep = 0.5 * s.dx * (1.0 - 1e-6);  // exactly dx/2 off a face is kept
  std::size_t out = 0;
  for (std::size_t i = 0; i < p.fluid.size(); ++i) {
    bool near = false;
    for (const Baffle& b : s.baffles) {
      for (const Plate& pl : b.plates)
        if (distance_to_plate(p.fluid[i], pl) < keep) { near = true; break; }
      if (near) break;
    }
    if (near) continue;
    p.fluid[out] = p.fluid[i];
    p.fluid_rho[out] = p.fluid_rho[i];
    ++out;
  }
  p.fluid.resize(out);
  p.fluid_rho.resize(out);
}

// Dummy particles, solids and the load group of one baffle (one body).
void add_baffle(sph::Problem& p, const Scene& s, const Baffle& b, std::uint16_t body) {
  p.body_names.push_back(b.name);
  const BaffleDummies d = baffle_dummies(b, s.tank, s.dx);
  for (std::size_t k = 0; k < d.X.size(); ++k) {
    p.wall.push_back(d.X[k]);
    p.wall_body.push_back(body);
    p.wall_normal.push_back(d.n[k]);
    p.wall_reach.push_back(d.reach[k]);
  }
  for (const Plate& pl : b.plates) p.solids.push_back({{pl.x0, pl.y0}, {pl.x1, pl.y1}, body, true});
  sph::LoadGroup g;
  g.name = b.name;
  g.normal_only = false;
  for (const Face& f : exposed_faces(b, s.tank)) {
    const double len = f.length();
    const int n = cells_across(len, s.dx);
    for (int k = 0; k < n; ++k) {
      const double t = (k + 0.5) / n;
      g.points.push_back({f.a + t * (f.b - f.a), f.n, len / n});
    }
  }
  p.loads.push_back(std::move(g));
}

}  // namespace

std::shared_ptr<const sph::Motion> make_motion(const Scene& s) {
  const sph::Vec2 c = s.motion.centre ? sph::Vec2{(*s.motion.centre)[0], (*s.motion.centre)[1]}
                                      : sph::Vec2{0.5 * s.tank.length, 0.5 * s.tank.height};
  const double deg = M_PI / 180.0;
  const double ramp = s.motion.omega > 0 ? s.motion.ramp * 2.0 * M_PI / s.motion.omega : 0.0;  // periods -> s
  switch (s.motion.type) {
    case MotionKind::none: return sph::make_no_motion(c);
    case MotionKind::roll:
      return sph::make_roll(s.motion.amplitude_deg * deg, s.motion.omega, s.motion.phase_deg * deg, c, ramp);
    case MotionKind::sway: return sph::make_sway(s.motion.amplitude, s.motion.omega, s.motion.phase_deg * deg, c, ramp);
    case MotionKind::table: return sph::make_table_motion(load_motion_table(s.motion.file), c);
    case MotionKind::irregular: {
      const double tp = sea::model_peak_period(s.motion, s.physics.g);  // ramp: peak periods -> s
      return sph::make_harmonic_sum(sea::realised_components(s.motion, s.physics.g, s.ensemble.replica),
                                    s.motion.irregular.dof, c, s.motion.ramp * tp);
    }
  }
  throw SceneError("scene: motion.type: unknown");
}

sph::Problem build_problem(const Scene& s) {
  check_layout(s);  // a Scene made in code has not been through parse_scene
  sph::Problem p;
  p.physics = s.physics;
  p.time = s.time;
  p.dx = s.dx;
  p.probe_min_support = s.probe_min_support;
  p.health_every = s.health_every;
  p.leak_tolerance = s.leak_tolerance;
  p.guard_solids = s.guard_solids;
  p.density_band = s.density_band;
  const double L = s.tank.length, H = s.tank.height;
  p.domain_lo = {0.0, 0.0};
  p.domain_hi = {L, H};

  if (s.fluid.depth) add_fluid_block(p, {0.0, 0.0, L, *s.fluid.depth}, s);
  for (const auto& b : s.fluid.blocks) add_fluid_block(p, b, s);

  remove_fluid_in_plates(p, s);
  jitter_fluid(p, s);

  p.body_names.push_back("tank");
  add_tank_walls(p, s, 0);

  p.motion = make_motion(s);

  for (const auto& pd : s.probes) {
    const auto n = probe_wall_normal(pd.x, pd.y, s.tank);
    p.probes.push_back({pd.name, {pd.x, pd.y}, {n[0], n[1]}, pd.diameter, pd.rate_hz > 0 ? 1.0 / pd.rate_hz : 0.0});
  }
  for (const auto& gd : s.gauges) p.gauges.push_back({gd.name, gd.x, 0.0, H});

  p.loads.push_back(wall_load("left", {0.0, 0.0}, {0.0, H}, {1.0, 0.0}, s.dx));
  p.loads.push_back(wall_load("right", {L, 0.0}, {L, H}, {-1.0, 0.0}, s.dx));
  p.loads.push_back(wall_load("bottom", {0.0, 0.0}, {L, 0.0}, {0.0, 1.0}, s.dx));
  p.loads.push_back(wall_load("top", {0.0, H}, {L, H}, {0.0, -1.0}, s.dx));

  // Baffles: body i + 1, after the tank so that body 0 stays the tank.
  for (std::size_t i = 0; i < s.baffles.size(); ++i) add_baffle(p, s, s.baffles[i], static_cast<std::uint16_t>(i + 1));
  return p;
}

double planned_particle_steps(const Scene& s) {
  const sph::Problem p = build_problem(s);
  return static_cast<double>(p.fluid.size() + p.wall.size()) * s.time.end / planned_dt(s);
}

std::vector<std::string> body_kinds(const sph::Problem& p) {
  std::vector<std::string> k;
  for (const auto& name : p.body_names) k.push_back(name == "tank" ? "wall" : "baffle");
  return k;
}

}  // namespace geometry
