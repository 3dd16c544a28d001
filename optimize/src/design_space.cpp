#include "optimize/design_space.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include "geometry/baffle.hpp"
#include "geometry/layout.hpp"

namespace optimize {
namespace {

constexpr double kTouch = 1e-9;       // geometric tolerance, as in geometry/layout.cpp

[[noreturn]] void fail(const std::string& msg) { throw StudyError(msg); }

// A micrometre is far below any dx, and rounding to it gives every design one
// decimal text, so the same design always maps to the same scene and key.
double micro(double v) { return std::round(v * 1e6) / 1e6; }

std::string num(double v) { return fmt::format("{}", v); }

bool is_double(const std::string& f) { return f == "double_T" || f == "double_vertical_horizontal"; }

}  // namespace

Context context_of(const geometry::Scene& s) {
  Context c;
  c.L = s.tank.length;
  c.H = s.tank.height;
  c.D = s.fluid.depth.value_or(0.0);
  c.dx = s.dx;
  c.h_factor = s.physics.h_factor;
  c.probes = s.probes;
  return c;
}

const std::vector<std::string>& family_names() {
  static const std::vector<std::string> names = {"vertical",         "T",
                                                 "horizontal",       "double_T",
                                                 "vertical_horizontal", "double_vertical_horizontal",
                                                 "triple_vertical",  "plates"};
  return names;
}

std::vector<ParamDef> family_params(const std::string& f, const std::vector<std::string>& plates) {
  const ParamDef height{"height", true, "height of the highest surface above the bottom, fraction of D"};
  const ParamDef x{"x", false, "centre of the vertical plate, m from the left wall"};
  const ParamDef t{"thickness", false, "plate thickness, m"};
  const ParamDef top{"top_width", false, "width of the T's top plate, m"};
  const ParamDef spacing{"spacing", false, "distance between the vertical plates, m"};
  const ParamDef centre{"centre", false, "middle of the group of vertical plates, m from the left wall"};
  const ParamDef hh{"horizontal_height", true, "top surface of the wall shelves, fraction of D"};
  const ParamDef hl{"horizontal_length", false, "length of each wall shelf, m"};
  if (f == "vertical") return {height, x, t};
  if (f == "T") return {height, x, top, t};
  if (f == "horizontal")
    return {{"height", true, "top surface of the wall shelves, fraction of D"}, {"length", false, "shelf length, m"}, t};
  if (f == "double_T") return {height, spacing, centre, top, t};
  if (f == "vertical_horizontal") return {height, x, hh, hl, t};
  if (f == "double_vertical_horizontal") return {height, spacing, centre, hh, hl, t};
  if (f == "triple_vertical") return {height, spacing, centre, t};
  if (f == "plates") {
    std::vector<ParamDef> out;
    for (std::size_t k = 0; k < plates.size(); ++k) {
      const bool v = plates[k] == "vertical";
      out.push_back({fmt::format("p{}_x", k), false,
                     v ? "centre of the plate, m from the left wall" : "left end of the plate, m from the left wall"});
      out.push_back({fmt::format("p{}_y", k), true,
                     v ? "lower end of the plate, fraction of D" : "top surface of the plate, fraction of D"});
      out.push_back({fmt::format("p{}_length", k), v,
                     v ? "length of the plate, fraction of D" : "length of the plate, m"});
    }
    out.push_back(t);
    return out;
  }
  fail(fmt::format("unknown family '{}' ({})", f, fmt::join(family_names(), ", ")));
}

std::vector<double> DesignSpace::to_params(const std::vector<double>& u) const {
  std::vector<double> x(free.size());
  for (std::size_t i = 0; i < free.size(); ++i) x[i] = free[i].lo + std::clamp(u[i], 0.0, 1.0) * (free[i].hi - free[i].lo);
  return x;
}

std::vector<double> DesignSpace::to_unit(const std::vector<double>& x) const {
  std::vector<double> u(free.size());
  for (std::size_t i = 0; i < free.size(); ++i) u[i] = (x[i] - free[i].lo) / (free[i].hi - free[i].lo);
  return u;
}

namespace {

// The family is known, and a plate list or a wall is given only to the
// families that take one.
void check_family(const std::string& family, const std::string& wall, const std::vector<std::string>& plates,
                  const std::string& where) {
  const auto& names = family_names();
  if (std::find(names.begin(), names.end(), family) == names.end())
    fail(fmt::format("{}.family = '{}': unknown family ({})", where, family, fmt::join(names, ", ")));
  if (family == "plates") {
    if (plates.empty()) fail(fmt::format("{}.plates: the plate-list family needs a list of orientations, e.g. [vertical, horizontal]", where));
    for (std::size_t k = 0; k < plates.size(); ++k)
      if (plates[k] != "vertical" && plates[k] != "horizontal")
        fail(fmt::format("{}.plates[{}] = '{}': expected vertical or horizontal", where, k, plates[k]));
  } else if (!plates.empty()) {
    fail(fmt::format("{}.plates: only for the family 'plates'", where));
  }
  const bool shelves = family == "horizontal" || family == "vertical_horizontal" || family == "double_vertical_horizontal";
  if (shelves) {
    if (wall != "left" && wall != "right" && wall != "both")
      fail(fmt::format("{}.wall = '{}': expected left, right or both", where, wall));
  } else if (wall != "both") {
    fail(fmt::format("{}.wall: only for families with wall shelves (horizontal, vertical_horizontal, double_vertical_horizontal)", where));
  }
}

bool may_be_zero(const std::string& name) {
  return name == "centre" || name == "x" || name.ends_with("_x") || name.ends_with("_y");
}

// The free and fixed parameters against the family's (s.defs).
void check_params(const DesignSpace& s, const std::vector<Param>& free, const std::map<std::string, double>& fixed,
                  const std::string& where) {
  const std::string& family = s.family;
  auto known = [&](const std::string& n) {
    return std::any_of(s.defs.begin(), s.defs.end(), [&](const ParamDef& d) { return d.name == n; });
  };
  std::vector<std::string> all;
  for (const auto& d : s.defs) all.push_back(d.name);
  for (const Param& p : free) {
    const std::string key = fmt::format("{}.params.{}", where, p.name);
    if (!known(p.name)) fail(fmt::format("{}: not a parameter of family {} ({})", key, family, fmt::join(all, ", ")));
    if (fixed.count(p.name)) fail(fmt::format("{}: given both as free and as fixed", key));
    if (!(p.lo < p.hi)) fail(fmt::format("{} = [{}, {}]: min must be below max", key, num(p.lo), num(p.hi)));
    if (p.start < p.lo || p.start > p.hi)
      fail(fmt::format("{}.start = {}: outside [{}, {}]", key, num(p.start), num(p.lo), num(p.hi)));
    const bool zero_ok = may_be_zero(p.name);
    if (p.lo < 0 || (!zero_ok && p.lo <= 0))
      fail(fmt::format("{}.min = {}: must be {}", key, num(p.lo), zero_ok ? ">= 0" : "> 0"));
    for (const Param& q : free)
      if (&q != &p && q.name == p.name) fail(fmt::format("{}: listed twice", key));
  }
  for (const auto& [name, v] : fixed) {
    const std::string key = fmt::format("{}.fixed.{}", where, name);
    if (!known(name)) fail(fmt::format("{}: not a parameter of family {} ({})", key, family, fmt::join(all, ", ")));
    const bool zero_ok = may_be_zero(name);
    if (v < 0 || (!zero_ok && v <= 0)) fail(fmt::format("{} = {}: must be {}", key, num(v), zero_ok ? ">= 0" : "> 0"));
  }
  if (family == "plates") {
    // A plate's place has no useful default: every plate parameter is given.
    for (const auto& d : s.defs)
      if (d.name != "thickness" && !fixed.count(d.name) &&
          std::none_of(free.begin(), free.end(), [&](const Param& p) { return p.name == d.name; }))
        fail(fmt::format("{}: parameter {} of the plate list is neither free nor fixed", where, d.name));
  }
  if (free.empty()) fail(fmt::format("{}.params: no free parameter to search", where));
}

}  // namespace

DesignSpace make_space(const std::string& family, std::vector<Param> free, std::map<std::string, double> fixed,
                       const std::string& wall, const std::vector<std::string>& plates, const std::string& where) {
  check_family(family, wall, plates, where);
  DesignSpace s;
  s.family = family;
  s.wall = wall;
  s.plates = plates;
  s.defs = family_params(family, plates);
  check_params(s, free, fixed, where);
  s.free = std::move(free);
  s.fixed = std::move(fixed);
  return s;
}

std::string Layout::text() const {
  std::string s = family;
  for (const auto& [k, v] : dims) s += fmt::format(" {}={}", k, num(v));
  return s;
}

Layout bare_layout() {
  Layout l;
  l.family = "bare";
  return l;
}

Layout given_layout(const std::string& family, const YAML::Node& baffles, const geometry::Scene& parsed) {
  Layout l;
  l.family = family;
  l.baffles = geometry::read_baffles(baffles);
  l.written = YAML::Clone(baffles);
  for (const auto& b : parsed.baffles) {
    l.bodies.push_back(b.plates);
    for (const auto& [k, v] : b.params) l.dims.emplace_back(b.name + "." + k, v);
  }
  return l;
}

namespace {

// The value of every parameter of the space at x, own units: the free ones,
// the fixed ones, and the geometry layer's defaults for the rest.
std::map<std::string, double> values(const DesignSpace& s, const std::vector<double>& x, const Context& c) {
  std::map<std::string, double> val;
  for (std::size_t i = 0; i < s.free.size(); ++i) val[s.free[i].name] = x[i];
  for (const auto& [k, v] : s.fixed) val[k] = v;
  auto get = [&](const std::string& name) -> double {
    if (auto it = val.find(name); it != val.end()) return it->second;
    if (name == "height") return 1.0;
    if (name == "x" || name == "centre") return 0.5 * c.L;
    if (name == "thickness") return geometry::kPlateThickness;
    if (name == "top_width") return geometry::kTopWidth;
    if (name == "length" || name == "horizontal_length") return geometry::kShelfLength;
    if (name == "spacing") return is_double(s.family) ? c.L / 3.0 : c.L / 4.0;
    if (name == "horizontal_height") return val.count("height") ? val.at("height") : 1.0;
    return 0.0;  // plate-list parameters are always given (make_space)
  };
  std::map<std::string, double> all;
  for (const auto& d : s.defs) all[d.name] = get(d.name);
  return all;
}

// Each plate of the plate-list family is a baffle of its own (type 'plate'),
// so no two may touch.
std::vector<geometry::BaffleSpec> plate_list(const DesignSpace& s, std::map<std::string, double>& m) {
  using geometry::BaffleSpec;
  std::vector<BaffleSpec> out;
  const geometry::Thickness t{m["thickness"]};
  for (std::size_t k = 0; k < s.plates.size(); ++k) {
    const double px = m[fmt::format("p{}_x", k)], py = m[fmt::format("p{}_y", k)];
    const double len = m[fmt::format("p{}_length", k)];
    BaffleSpec b;
    b.type = geometry::BaffleType::plate;
    b.thickness = t;
    if (s.plates[k] == "vertical") {
      b.from = geometry::Point{px, py};
      b.to = geometry::Point{px, py + len};
    } else {
      const double yc = py - 0.5 * t.value;  // a plate is given by its centre line, p_y is its top surface
      b.from = geometry::Point{px, yc};
      b.to = geometry::Point{px + len, yc};
    }
    out.push_back(b);
  }
  return out;
}

// The scene's baffles of a family instance, every dimension in metres.
std::vector<geometry::BaffleSpec> family_baffles(const DesignSpace& s, std::map<std::string, double>& m) {
  using geometry::BaffleType;
  if (s.family == "plates") return plate_list(s, m);
  geometry::BaffleSpec b;
  b.type = *geometry::parse_baffle_type(s.family);
  b.thickness = geometry::Thickness{m["thickness"]};
  const bool group = s.family == "double_T" || s.family == "triple_vertical" || s.family == "double_vertical_horizontal";
  if (group) {
    b.spacing = m["spacing"];
    b.centre = m["centre"];
  } else if (s.family != "horizontal") {
    b.x = m["x"];
  }
  if (s.family == "horizontal") {
    b.y = m["height"];
    b.length = m["length"];
  } else {
    b.height = m["height"];
  }
  if (s.family == "T" || s.family == "double_T") b.top_width = m["top_width"];
  if (s.family == "vertical_horizontal" || s.family == "double_vertical_horizontal") {
    b.horizontal_y = m["horizontal_height"];
    b.horizontal_length = m["horizontal_length"];
  }
  if (s.family == "horizontal" || s.family == "vertical_horizontal" || s.family == "double_vertical_horizontal")
    b.wall = geometry::parse_wall(s.wall);
  return {b};
}

geometry::BaffleSite site_of(const Context& c) {
  return {c.L, c.H, c.D > 0 ? std::optional<double>(c.D) : std::nullopt, c.dx, c.h_factor};
}

}  // namespace

const char* to_string(VerticalUnit u) {
  switch (u) {
    case VerticalUnit::depth: return "depth";
    case VerticalUnit::metres: return "metres";
    case VerticalUnit::tank: return "tank";
  }
  return "depth";
}

Layout layout(const DesignSpace& s, const std::vector<double>& x, const Context& c) {
  Layout out;
  out.family = s.family;
  for (std::size_t i = 0; i < s.free.size(); ++i) out.params.emplace_back(s.free[i].name, x[i]);
  // Metres, rounded: the layout's identity.
  std::map<std::string, double> m = values(s, x, c);
  const double vertical = s.heights == VerticalUnit::metres ? 1.0 : s.heights == VerticalUnit::tank ? c.H : c.D;
  for (const auto& d : s.defs) {
    m[d.name] = micro(d.depth_fraction ? m[d.name] * vertical : m[d.name]);
    out.dims.emplace_back(d.name, m[d.name]);
  }
  out.baffles = family_baffles(s, m);
  // The plates as the geometry layer lays them out; a design outside the
  // geometry's limits is still laid out, and the constraints measure by how much.
  const geometry::BaffleSite site = site_of(c);
  for (std::size_t i = 0; i < out.baffles.size(); ++i) out.bodies.push_back(geometry::lay_out(out.baffles[i], i, site).baffle.plates);
  if (s.family == "T") out.joined.push_back({{0, 0}, {0, 1}});
  if (s.family == "double_T") {
    out.joined.push_back({{0, 0}, {0, 1}});
    out.joined.push_back({{0, 2}, {0, 3}});
  }
  return out;
}

MaterialUse material_of(const Layout& l) {
  MaterialUse u;
  for (const auto& plates : l.bodies) {
    geometry::Baffle b;
    b.plates = plates;
    const auto m = geometry::material(b);
    u.area += m.area;
    u.length += m.length;
  }
  return u;
}

namespace {

double gap(const geometry::Plate& a, const geometry::Plate& b) {
  const double gx = std::max({0.0, a.x0 - b.x1, b.x0 - a.x1});
  const double gy = std::max({0.0, a.y0 - b.y1, b.y0 - a.y1});
  return std::hypot(gx, gy);
}

// One constraint as the largest of its items; -1 when it has none.
struct Worst {
  std::string name;
  double value = -1.0;
  std::string detail = "nothing to measure";
  bool any = false;
  void item(double v, std::string why) {
    if (!any || v > value) {
      value = v;
      detail = std::move(why);
      any = true;
    }
  }
  ConstraintValue get() const { return {name, value, detail}; }
};

std::string g(double v) { return fmt::format("{:.4g}", v); }

struct Ref { std::size_t body, plate; const geometry::Plate* p; };

std::string name(const Ref& r) { return fmt::format("baffle {} plate {} ({})", r.body, r.plate, r.p->role); }

// Plates of one body joined at a seam (a T's top on its vertical) have no gap to keep.
bool joined(const Layout& l, const Ref& a, const Ref& b) {
  return std::any_of(l.joined.begin(), l.joined.end(), [&](const auto& j) {
    const std::pair<std::size_t, std::size_t> pa{a.body, a.plate}, pb{b.body, b.plate};
    return (j.first == pa && j.second == pb) || (j.first == pb && j.second == pa);
  });
}

void material_budgets(const Layout& l, const ConstraintSpec& sp, std::vector<ConstraintValue>& out) {
  const MaterialUse mu = material_of(l);
  if (sp.material_area > 0)
    out.push_back({"material_area", (mu.area - sp.material_area) / sp.material_area,
                   fmt::format("area {} m^2/m, budget {}", g(mu.area), g(sp.material_area))});
  if (sp.material_length > 0)
    out.push_back({"material_length", (mu.length - sp.material_length) / sp.material_length,
                   fmt::format("length {} m, budget {}", g(mu.length), g(sp.material_length))});
}

}  // namespace

std::vector<ConstraintValue> constraints(const Layout& l, const ConstraintSpec& sp, const Context& c) {
  std::vector<ConstraintValue> out;
  const double D = c.D > 0 ? c.D : c.H;
  material_budgets(l, sp, out);

  std::vector<Ref> all;
  for (std::size_t i = 0; i < l.bodies.size(); ++i)
    for (std::size_t k = 0; k < l.bodies[i].size(); ++k) all.push_back({i, k, &l.bodies[i][k]});

  // The geometry layer refuses a gap narrower than dx, and the thinnest plate
  // and shortest plate the search dx can represent; the study's clearances and
  // buildable sizes can only add to that.
  const double wall_c = std::max(sp.wall_clearance, c.dx), roof_c = std::max(sp.roof_clearance, c.dx);
  const double bottom_c = std::max(sp.bottom_clearance, c.dx), plate_c = std::max(sp.plate_clearance, c.dx);
  // A probe near a plate face reads like a probe on a wall; only one inside or
  // on a plate is meaningless (the geometry layer refuses it), hence 1 mm.
  const double probe_c = std::max(sp.probe_clearance, 1e-3);
  const double tmin =
      c.min_layers > 0 ? sp.min_thickness : std::max(sp.min_thickness, geometry::min_plate_thickness(c.dx, c.h_factor));
  const double lmin = std::max(sp.min_length, c.dx);

  Worst inside{"inside_tank"}, shape{"shape"}, wall{"wall_clearance"}, roof{"roof_clearance"}, bottom{"bottom_clearance"};
  Worst thick{"min_thickness"}, len{"min_length"}, pair{"plate_clearance"}, probe{"probe_clearance"};
  for (const Ref& r : all) {
    const geometry::Plate& p = *r.p;
    inside.item(std::max({-p.x0, p.x1 - c.L, -p.y0, p.y1 - c.H}) / D, name(r) + " against the tank walls");
    // A plate that ends at a wall is attached to it; one off the wall must
    // leave room for fluid and for building.
    if (p.x0 > kTouch) wall.item((wall_c - p.x0) / D, fmt::format("{} is {} m from the left wall", name(r), g(p.x0)));
    if (c.L - p.x1 > kTouch)
      wall.item((wall_c - (c.L - p.x1)) / D, fmt::format("{} is {} m from the right wall", name(r), g(c.L - p.x1)));
    roof.item((roof_c - (c.H - p.y1)) / D, fmt::format("{} is {} m under the roof", name(r), g(c.H - p.y1)));
    if (p.y0 > kTouch) bottom.item((bottom_c - p.y0) / D, fmt::format("{} is {} m above the bottom", name(r), g(p.y0)));
    thick.item((tmin - p.thickness()) / D, fmt::format("{} is {} m thick, least {}", name(r), g(p.thickness()), g(tmin)));
    len.item((lmin - p.length()) / D, fmt::format("{} is {} m long, least {}", name(r), g(p.length()), g(lmin)));
    if (p.role.rfind("top", 0) == 0) {
      // A T's top plate must be at least as wide as the vertical under it.
      const geometry::Plate& v = l.bodies[r.body][r.plate - 1];
      shape.item((v.width() - p.width()) / D, fmt::format("{}: top {} m narrower than the vertical {} m", name(r),
                                                          g(p.width()), g(v.width())));
    }
    for (const auto& q : c.probes) {
      const double d = geometry::distance_to_plate({q.x, q.y}, p);
      probe.item((probe_c - d) / D, fmt::format("probe {} is {} m from {}", q.name, g(d), name(r)));
    }
  }
  for (std::size_t a = 0; a < all.size(); ++a)
    for (std::size_t b = a + 1; b < all.size(); ++b) {
      if (joined(l, all[a], all[b])) continue;
      const double d = gap(*all[a].p, *all[b].p);
      pair.item((plate_c - d) / D, fmt::format("{} and {} are {} m apart", name(all[a]), name(all[b]), g(d)));
    }
  for (const Worst* w : {&inside, &shape, &wall, &roof, &bottom, &thick, &len, &pair, &probe}) out.push_back(w->get());
  return out;
}

const ConstraintValue* worst_violation(const std::vector<ConstraintValue>& cs, double tol) {
  const ConstraintValue* w = nullptr;
  for (const auto& c : cs)
    if (c.value > tol && (!w || c.value > w->value)) w = &c;
  return w;
}

}  // namespace optimize
