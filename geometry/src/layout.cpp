// Baffle layouts: validity checks, material measure, exposed faces and dummy
// particles of the plates. docs/geometry.md describes the rules.
#include "geometry/layout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include "geometry/yaml_reader.hpp"
#include "sph/walls.hpp"

namespace geometry {
namespace {

// Geometric tolerance (m): layouts are given to a fraction of a millimetre, so
// anything below a nanometre is rounding.
constexpr double kEps = 1e-9;

[[noreturn]] void fail(std::string msg) {
  std::replace(msg.begin(), msg.end(), '\n', ' ');
  throw SceneError("scene: " + msg);
}

std::string g(double v) { return fmt::format("{:.6g}", v); }

std::string show_plate(const Plate& p) {
  return fmt::format("plate '{}' (x {} .. {}, y {} .. {})", p.role, g(p.x0), g(p.x1), g(p.y0), g(p.y1));
}

bool touch_or_overlap(const Plate& a, const Plate& b) {
  return a.x0 <= b.x1 + kEps && b.x0 <= a.x1 + kEps && a.y0 <= b.y1 + kEps && b.y0 <= a.y1 + kEps;
}

double gap(const Plate& a, const Plate& b) {
  const double gx = std::max({0.0, a.x0 - b.x1, b.x0 - a.x1});
  const double gy = std::max({0.0, a.y0 - b.y1, b.y0 - a.y1});
  return std::hypot(gx, gy);
}

bool strictly_inside(sph::Vec2 q, const Plate& p, double tol = kEps) {
  return q.x > p.x0 + tol && q.x < p.x1 - tol && q.y > p.y0 + tol && q.y < p.y1 - tol;
}

// The point of a face nearest to p, and whether it is an end of the face.
sph::Vec2 nearest_on(sph::Vec2 p, const Face& f, bool& at_end) {
  const sph::Vec2 d = f.b - f.a;
  const double L2 = sph::dot(d, d);
  const double t = L2 > 0 ? sph::dot(p - f.a, d) / L2 : 0.0;
  at_end = t <= 0.0 || t >= 1.0;
  return f.a + std::clamp(t, 0.0, 1.0) * d;
}

// A probe is covered by a plate when it lies strictly inside it, or on a tank
// wall under the footprint of a plate attached to that wall.
bool probe_covered(sph::Vec2 q, const Plate& p, const TankSpec& tank) {
  if (strictly_inside(q, p)) return true;
  const bool in_x = q.x > p.x0 + kEps && q.x < p.x1 - kEps;
  const bool in_y = q.y > p.y0 + kEps && q.y < p.y1 - kEps;
  if (std::abs(q.y) < kEps && p.y0 < kEps && in_x) return true;
  if (std::abs(q.y - tank.height) < kEps && p.y1 > tank.height - kEps && in_x) return true;
  if (std::abs(q.x) < kEps && p.x0 < kEps && in_y) return true;
  if (std::abs(q.x - tank.length) < kEps && p.x1 > tank.length - kEps && in_y) return true;
  return false;
}

}  // namespace

double min_plate_thickness(double dx, double h_factor) { return 3.0 * h_factor * dx - dx; }

std::string baffle_label(const Scene& scene, std::size_t index) {
  return fmt::format("baffles[{}] ({})", index, index < scene.baffles.size() ? scene.baffles[index].name : "?");
}

double Face::length() const { return sph::norm(b - a); }

double distance_to_plate(sph::Vec2 p, const Plate& r) {
  const double gx = std::max({0.0, r.x0 - p.x, p.x - r.x1});
  const double gy = std::max({0.0, r.y0 - p.y, p.y - r.y1});
  return std::hypot(gx, gy);
}

namespace {

// A baffle's name: it names loads.csv columns, so it must be a valid,
// unique column name.
void check_name(const Scene& sc, std::size_t i, std::set<std::string>& names) {
  const Baffle& b = sc.baffles[i];
  const std::string label = baffle_label(sc, i);
  if (b.name.empty()) fail(fmt::format("baffles[{}].name = '': must not be empty", i));
  if (!plain_name(b.name))
    fail(fmt::format("{}.name = '{}': use letters, digits, '_', '-' or '.' only (it names loads.csv columns)",
                     label, b.name));
  if (b.name == "tank") fail(fmt::format("{}.name = 'tank': reserved for the tank walls", label));
  if (!names.insert(b.name).second) fail(fmt::format("{}.name = '{}': duplicate baffle name", label, b.name));
  if (b.plates.empty()) fail(fmt::format("{}: has no plates", label));
}

// Each plate on its own: inside the tank, representable at this dx, and not
// a gap to a wall that no fluid fits into.
void check_plates(const Scene& sc, std::size_t i) {
  const double L = sc.tank.length, H = sc.tank.height, dx = sc.dx;
  const double tmin = min_plate_thickness(dx, sc.physics.h_factor);
  const Baffle& b = sc.baffles[i];
  const std::string label = baffle_label(sc, i);
  for (const Plate& p : b.plates) {
    if (!(p.x1 > p.x0) || !(p.y1 > p.y0)) fail(fmt::format("{}: {} is empty", label, show_plate(p)));
    if (p.x0 < -kEps || p.x1 > L + kEps || p.y0 < -kEps || p.y1 > H + kEps)
      fail(fmt::format("{}: {} is outside the tank (x 0 .. {}, y 0 .. {})", label, show_plate(p), g(L), g(H)));
    if (p.thickness() < tmin - kEps)
      fail(fmt::format("{}.{} = {}: thinner than {} m, the least this dx can represent (thickness + dx >= 3h, "
                       "h = {}*dx, dx = {}: fluid on the two faces would see each other through the plate); "
                       "a finer dx allows thinner plates",
                       label, p.thickness_key, g(p.thickness()), g(tmin), g(sc.physics.h_factor), g(dx)));
    if (p.length() < dx - kEps)
      fail(fmt::format("{}.{}: {} is {} m long, less than one particle spacing dx = {}", label, p.length_key,
                       show_plate(p), g(p.length()), g(dx)));
    // A gap to a wall that no fluid particle fits into is a mistake: the
    // plate was meant to be attached, or further away.
    const struct { double gap; const char* wall; } walls[] = {
        {p.x0, "left wall"}, {L - p.x1, "right wall"}, {p.y0, "tank bottom"}, {H - p.y1, "tank roof"}};
    for (const auto& w : walls)
      if (w.gap > kEps && w.gap < dx - kEps)
        fail(fmt::format("{}: {} leaves a gap of {} m to the {}, narrower than dx = {}: no fluid fits; attach "
                         "it to the wall or leave at least dx",
                         label, show_plate(p), g(w.gap), w.wall, g(dx)));
  }
}

void check_plate_pairs(const Scene& sc) {
  const double dx = sc.dx;
  // Pairs of plates: of different baffles they must not touch; any two that do
  // not touch must leave room for fluid between them.
  for (std::size_t i = 0; i < sc.baffles.size(); ++i) {
    for (std::size_t j = 0; j <= i; ++j) {
      const Baffle& bi = sc.baffles[i];
      const Baffle& bj = sc.baffles[j];
      for (std::size_t a = 0; a < bi.plates.size(); ++a) {
        for (std::size_t c = 0; c < (i == j ? a : bj.plates.size()); ++c) {
          const Plate& pa = bi.plates[a];
          const Plate& pc = bj.plates[c];
          if (touch_or_overlap(pa, pc)) {
            if (i == j) continue;  // plates of one baffle join
            fail(fmt::format("{}: {} overlaps or touches {} {}; plates of different baffles must not touch (to "
                             "join plates, list them in one baffle of type 'plates')",
                             baffle_label(sc, i), show_plate(pa), baffle_label(sc, j), show_plate(pc)));
          }
          const double d = gap(pa, pc);
          if (d < dx - kEps)
            fail(fmt::format("{}: {} is {} m from {} {}, less than dx = {}: no fluid fits between them; join them "
                             "or move them apart",
                             baffle_label(sc, i), show_plate(pa), g(d), baffle_label(sc, j), show_plate(pc), g(dx)));
        }
      }
    }
  }
}

void check_probes_clear(const Scene& sc) {
  for (std::size_t k = 0; k < sc.probes.size(); ++k) {
    const sph::Vec2 q{sc.probes[k].x, sc.probes[k].y};
    for (std::size_t i = 0; i < sc.baffles.size(); ++i)
      for (const Plate& p : sc.baffles[i].plates)
        if (probe_covered(q, p, sc.tank))
          fail(fmt::format("probes[{}] ({}) at ({}, {}) is inside {} {}: move the probe or the baffle", k,
                           sc.probes[k].name, g(q.x), g(q.y), baffle_label(sc, i), show_plate(p)));
  }
}

}  // namespace

void check_layout(const Scene& sc) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < sc.baffles.size(); ++i) {
    check_name(sc, i, names);
    check_plates(sc, i);
  }
  check_plate_pairs(sc);
  check_probes_clear(sc);
}

Material material(const Baffle& b) {
  Material m;
  std::vector<double> xs, ys;
  for (const Plate& p : b.plates) {
    xs.insert(xs.end(), {p.x0, p.x1});
    ys.insert(ys.end(), {p.y0, p.y1});
    m.length += p.length();
  }
  std::sort(xs.begin(), xs.end());
  std::sort(ys.begin(), ys.end());
  // Union area by coordinate compression: each cell of the grid of plate
  // edges is either covered by some plate or not.
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    for (std::size_t j = 0; j + 1 < ys.size(); ++j) {
      const double w = xs[i + 1] - xs[i], h = ys[j + 1] - ys[j];
      if (w <= 0 || h <= 0) continue;
      const sph::Vec2 c{0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[j] + ys[j + 1])};
      const bool covered = std::any_of(b.plates.begin(), b.plates.end(),
                                       [&](const Plate& p) { return strictly_inside(c, p, 0.0); });
      if (covered) m.area += w * h;
    }
  }
  return m;
}

Material material(const Scene& sc) {
  Material m;
  for (const Baffle& b : sc.baffles) {
    const Material mb = material(b);
    m.area += mb.area;
    m.length += mb.length;
  }
  return m;
}

std::vector<Face> exposed_faces(const Baffle& b, const TankSpec& tank) {
  std::vector<Face> faces;
  constexpr double probe_off = 1e-7;  // how far outside a face its cover is tested
  for (std::size_t k = 0; k < b.plates.size(); ++k) {
    const Plate& p = b.plates[k];
    struct Edge { sph::Vec2 a, b, n; bool along_x; };
    const Edge edges[] = {
        {{p.x0, p.y0}, {p.x1, p.y0}, {0, -1}, true},  // bottom
        {{p.x1, p.y0}, {p.x1, p.y1}, {1, 0}, false},  // right
        {{p.x0, p.y1}, {p.x1, p.y1}, {0, 1}, true},   // top
        {{p.x0, p.y0}, {p.x0, p.y1}, {-1, 0}, false}, // left
    };
    for (const Edge& e : edges) {
      const double s0 = e.along_x ? e.a.x : e.a.y, s1 = e.along_x ? e.b.x : e.b.y;
      std::vector<double> cuts = {s0, s1};
      for (std::size_t j = 0; j < b.plates.size(); ++j) {
        if (j == k) continue;
        const Plate& o = b.plates[j];
        const double ends[2] = {e.along_x ? o.x0 : o.y0, e.along_x ? o.x1 : o.y1};
        for (double c : ends)
          if (c > s0 && c < s1) cuts.push_back(c);
      }
      std::sort(cuts.begin(), cuts.end());
      auto point = [&](double s) { return e.along_x ? sph::Vec2{s, e.a.y} : sph::Vec2{e.a.x, s}; };
      bool open = false;
      double start = 0;
      auto close = [&](double end) {
        if (open && end - start > kEps) faces.push_back({point(start), point(end), e.n, k});
        open = false;
      };
      for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
        if (cuts[c + 1] - cuts[c] <= kEps) continue;
        const sph::Vec2 q = point(0.5 * (cuts[c] + cuts[c + 1])) + probe_off * e.n;
        bool covered = q.x <= 0.0 || q.x >= tank.length || q.y <= 0.0 || q.y >= tank.height;
        for (std::size_t j = 0; j < b.plates.size() && !covered; ++j)
          if (j != k && strictly_inside(q, b.plates[j], 0.0)) covered = true;
        if (covered) {
          close(cuts[c]);
        } else if (!open) {
          open = true;
          start = cuts[c];
        }
      }
      close(cuts.back());
    }
  }
  return faces;
}

std::vector<sph::Vec2> plate_lattice(const Plate& p, double dx) {
  const int nx = std::max(1, static_cast<int>(std::lround(p.width() / dx)));
  const int ny = std::max(1, static_cast<int>(std::lround(p.height() / dx)));
  const double sx = p.width() / nx, sy = p.height() / ny;
  std::vector<sph::Vec2> pts;
  pts.reserve(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) pts.push_back({p.x0 + (i + 0.5) * sx, p.y0 + (j + 0.5) * sy});
  return pts;
}

namespace {

bool inside_or_on(sph::Vec2 q, const Plate& p) {
  return q.x >= p.x0 - kEps && q.x <= p.x1 + kEps && q.y >= p.y0 - kEps && q.y <= p.y1 + kEps;
}

// Distance from X along the unit direction u to where it leaves the baffle
// (the union of its plates), marched in steps of dx / 64.
double exit_distance(const Baffle& b, sph::Vec2 X, sph::Vec2 u, double dx) {
  const double h = dx / 64.0;
  double t = 0.0;
  for (int it = 0; it < 1 << 20; ++it) {
    const sph::Vec2 P = X + t * u;
    bool in = false;
    for (const Plate& p : b.plates) in = in || inside_or_on(P, p);
    if (!in) return t;
    t += h;
  }
  return t;
}

// The unit normal of a plate dummy at X, from the baffle's exposed faces.
sph::Vec2 dummy_normal(const sph::Vec2& X, const std::vector<Face>& faces) {
  // Normal of the nearest exposed face; equidistant faces (a corner)
  // average. Where the nearest point is the end of a face (the inner
  // corner where two joined plates meet), the direction to that point;
  // a face as near as such an end wins over it.
  double best = 1e300;
  for (const Face& f : faces) {
    bool at_end = false;
    best = std::min(best, sph::norm(nearest_on(X, f, at_end) - X));
  }
  sph::Vec2 n_face{0, 0}, n_end{0, 0}, first_face{0, 0}, first_end{0, 0};
  for (const Face& f : faces) {
    bool at_end = false;
    const sph::Vec2 q = nearest_on(X, f, at_end);
    const double dist = sph::norm(q - X);
    if (dist > best + kEps) continue;
    if (!at_end || dist <= kEps) {
      if (sph::norm(n_face) == 0 && sph::norm(first_face) == 0) first_face = f.n;
      n_face = n_face + f.n;
    } else {
      const sph::Vec2 u = (1.0 / dist) * (q - X);
      if (sph::norm(first_end) == 0) first_end = u;
      n_end = n_end + u;
    }
  }
  // Opposite faces at the same distance (the mid-plane of a plate with an
  // odd number of layers) cancel: such a particle takes the first of them
  // (faces run bottom, right, top, left), so it still has one side.
  if (sph::norm(first_face) > 0 && sph::norm(n_face) < 1e-6) n_face = first_face;
  if (sph::norm(first_end) > 0 && sph::norm(n_end) < 1e-6) n_end = first_end;
  const sph::Vec2 n = sph::norm(first_face) > 0 ? n_face : n_end;
  const double len = sph::norm(n);
  return len > 0 ? (1.0 / len) * n : sph::Vec2{0, 0};
}

// One dummy per lattice point of each plate (a point inside an earlier
// plate of the baffle is that plate's), with its normal.
void add_plate_dummies(const Baffle& b, const std::vector<Face>& faces, double dx, BaffleDummies& d) {
  for (std::size_t k = 0; k < b.plates.size(); ++k) {
    for (const sph::Vec2& X : plate_lattice(b.plates[k], dx)) {
      bool dup = false;
      for (std::size_t j = 0; j < k && !dup; ++j) dup = strictly_inside(X, b.plates[j]);
      if (dup) continue;
      const sph::Vec2 un = dummy_normal(X, faces);
      d.X.push_back(X);
      d.n.push_back(un);
      // Fluid up to kFaceSlack = 1.5 dx behind its own dummy still feels it (fluid turning
      // round a plate's corner); the other side's fluid lies further behind
      // (T - depth + dx/2 >= 1.85 dx at the thinnest plate) and never does.
      // Tighter, mid-plane reaches for these dummies stopped case 11 at
      // dx = 0.006 at 0.23 s.
      d.reach.push_back(sph::kFaceSlack * dx);
      d.far_side.push_back(false);
    }
  }
}

void add_far_side_layers(const Baffle& b, const TankSpec& tank, const std::vector<Face>& faces, double dx,
                         BaffleDummies& d) {
  // Far-side layers: continue each plate's lattice through its exposed faces
  // until the face has half the tank wall's layers of its own (2 of 4): what
  // each face of a 4-layer plate has, the layering that holds at the paper's
  // dx = 0.006. More (all wall_layers per face) was tried and is worse: with
  // wall tension on, the extra layers pull fluid in where the liquid draws
  // back from a plate (case 11 at dx = 0.006 stopped at 0.23 s).
  const std::size_t n_real = d.X.size();
  const int layers = std::max(1, tank.wall_layers / 2);
  for (const Face& f : faces) {
    const Plate& pl = b.plates[f.plate];
    const int nx = std::max(1, static_cast<int>(std::lround(pl.width() / dx)));
    const int ny = std::max(1, static_cast<int>(std::lround(pl.height() / dx)));
    const double sx = pl.width() / nx, sy = pl.height() / ny;
    const bool vertical_face = std::abs(f.n.x) > 0.5;  // normal along x: tangent along y
    const double step = vertical_face ? sx : sy;       // lattice spacing along the normal
    const int nt = vertical_face ? ny : nx;
    const double lo = vertical_face ? std::min(f.a.y, f.b.y) : std::min(f.a.x, f.b.x);
    const double hi = vertical_face ? std::max(f.a.y, f.b.y) : std::max(f.a.x, f.b.x);
    const sph::Vec2 inward = -1.0 * f.n;
    // A plate at least a wall thick along this normal gives each face its
    // half already (and corner dummies, whose normals are diagonal, must not
    // get copies): nothing to add.
    if ((vertical_face ? nx : ny) >= std::max(1, tank.wall_layers)) continue;
    for (int j = 0; j < nt; ++j) {
      const double t = vertical_face ? pl.y0 + (j + 0.5) * sy : pl.x0 + (j + 0.5) * sx;
      if (t < lo - kEps || t > hi + kEps) continue;
      const sph::Vec2 q = vertical_face ? sph::Vec2{f.a.x, t} : sph::Vec2{t, f.a.y};  // on the face
      const double thick = exit_distance(b, q + (0.5 * step) * inward, inward, dx) + 0.5 * step;
      for (int k = 0; k < layers; ++k) {
        const double depth = (k + 0.5) * step;
        const sph::Vec2 P = q + depth * inward;
        // A lattice point of this face's own (its real dummy has this normal)
        // needs no copy; one that belongs to the other face (beyond the
        // mid-plane, or the mid-plane row itself) or lies beyond the plate gets
        // one that only this face's fluid sees.
        bool own = false;
        for (std::size_t r = 0; r < n_real && !own; ++r)
          own = sph::norm(d.X[r] - P) < 1e-6 * dx && d.n[r].x * f.n.x + d.n[r].y * f.n.y > 0.99;
        if (own) continue;
        d.X.push_back(P);
        d.n.push_back(f.n);
        d.reach.push_back(0.5 * thick - depth);
        d.far_side.push_back(true);
      }
    }
  }
}

}  // namespace

BaffleDummies baffle_dummies(const Baffle& b, const TankSpec& tank, double dx) {
  BaffleDummies d;
  const std::vector<Face> faces = exposed_faces(b, tank);
  add_plate_dummies(b, faces, dx, d);
  add_far_side_layers(b, tank, faces, dx, d);
  return d;
}

}  // namespace geometry
