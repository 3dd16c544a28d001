#include "optimize/design_space.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include "geometry/layout.hpp"

namespace optimize {
namespace {

constexpr double kThickness = 0.024;  // the paper's d, as the geometry layer defaults it
constexpr double kTopWidth = 0.2;
constexpr double kShelf = 0.15;
constexpr double kTouch = 1e-9;       // geometric tolerance, as in geometry/layout.cpp

[[noreturn]] void fail(const std::string& msg) { throw StudyError(msg); }

// A micrometre is far below any dx, and rounding to it gives every design one
// decimal text, so the same design always maps to the same scene and key.
double micro(double v) { return std::round(v * 1e6) / 1e6; }

std::string num(double v) { return fmt::format("{}", v); }

YAML::Node scalar(double v) { return YAML::Node(num(v)); }

YAML::Node point(double x, double y) {
  YAML::Node p(YAML::NodeType::Sequence);
  p.SetStyle(YAML::EmitterStyle::Flow);
  p.push_back(scalar(x));
  p.push_back(scalar(y));
  return p;
}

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

DesignSpace make_space(const std::string& family, std::vector<Param> free, std::map<std::string, double> fixed,
                       const std::string& wall, const std::vector<std::string>& plates, const std::string& where) {
  const auto& names = family_names();
  if (std::find(names.begin(), names.end(), family) == names.end())
    fail(fmt::format("{}.family = '{}': unknown family ({})", where, family, fmt::join(names, ", ")));
  DesignSpace s;
  s.family = family;
  s.wall = wall;
  s.plates = plates;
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
  s.defs = family_params(family, plates);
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
    const bool may_be_zero = p.name == "centre" || p.name == "x" || p.name.ends_with("_x") || p.name.ends_with("_y");
    if (p.lo < 0 || (!may_be_zero && p.lo <= 0))
      fail(fmt::format("{}.min = {}: must be {}", key, num(p.lo), may_be_zero ? ">= 0" : "> 0"));
    for (const Param& q : free)
      if (&q != &p && q.name == p.name) fail(fmt::format("{}: listed twice", key));
  }
  for (const auto& [name, v] : fixed) {
    const std::string key = fmt::format("{}.fixed.{}", where, name);
    if (!known(name)) fail(fmt::format("{}: not a parameter of family {} ({})", key, family, fmt::join(all, ", ")));
    const bool may_be_zero = name == "centre" || name == "x" || name.ends_with("_x") || name.ends_with("_y");
    if (v < 0 || (!may_be_zero && v <= 0)) fail(fmt::format("{} = {}: must be {}", key, num(v), may_be_zero ? ">= 0" : "> 0"));
  }
  if (family == "plates") {
    // A plate's place has no useful default: every plate parameter is given.
    for (const auto& d : s.defs)
      if (d.name != "thickness" && !fixed.count(d.name) &&
          std::none_of(free.begin(), free.end(), [&](const Param& p) { return p.name == d.name; }))
        fail(fmt::format("{}: parameter {} of the plate list is neither free nor fixed", where, d.name));
  }
  if (free.empty()) fail(fmt::format("{}.params: no free parameter to search", where));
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
  l.baffles = YAML::Node(YAML::NodeType::Sequence);
  return l;
}

Layout given_layout(const std::string& family, const YAML::Node& baffles, const geometry::Scene& parsed) {
  Layout l;
  l.family = family;
  l.baffles = YAML::Clone(baffles);
  for (const auto& b : parsed.baffles) {
    l.bodies.push_back(b.plates);
    for (const auto& [k, v] : b.params) l.dims.emplace_back(b.name + "." + k, v);
  }
  return l;
}

Layout layout(const DesignSpace& s, const std::vector<double>& x, const Context& c) {
  Layout out;
  out.family = s.family;
  std::map<std::string, double> val;  // own units
  for (std::size_t i = 0; i < s.free.size(); ++i) {
    val[s.free[i].name] = x[i];
    out.params.emplace_back(s.free[i].name, x[i]);
  }
  for (const auto& [k, v] : s.fixed) val[k] = v;
  const bool dbl = is_double(s.family);
  auto get = [&](const std::string& name) -> double {
    if (auto it = val.find(name); it != val.end()) return it->second;
    if (name == "height") return 1.0;
    if (name == "x" || name == "centre") return 0.5 * c.L;
    if (name == "thickness") return kThickness;
    if (name == "top_width") return kTopWidth;
    if (name == "length" || name == "horizontal_length") return kShelf;
    if (name == "spacing") return dbl ? c.L / 3.0 : c.L / 4.0;
    if (name == "horizontal_height") return val.count("height") ? val.at("height") : 1.0;
    return 0.0;  // plate-list parameters are always given (make_space)
  };
  // Metres, rounded: the layout's identity.
  std::map<std::string, double> m;
  for (const auto& d : s.defs) {
    const double v = get(d.name);
    m[d.name] = micro(d.depth_fraction ? v * c.D : v);
    out.dims.emplace_back(d.name, m[d.name]);
  }
  using geometry::Plate;
  YAML::Node list(YAML::NodeType::Sequence);
  auto add_baffle = [&](YAML::Node b, std::vector<Plate> plates) {
    b.SetStyle(YAML::EmitterStyle::Flow);
    list.push_back(b);
    out.bodies.push_back(std::move(plates));
  };
  const double t = m["thickness"];
  // The same arithmetic as the scene parser (geometry/src/scene.cpp), so that
  // these plates are the ones the scene will hold, bit for bit.
  auto vertical = [&](double xc, double h) { return Plate{xc - 0.5 * t, 0.0, xc + 0.5 * t, h, true, "vertical"}; };
  auto tee = [&](double xc, double h, double w, std::vector<Plate>& ps) {
    ps.push_back({xc - 0.5 * t, 0.0, xc + 0.5 * t, h - t, true, "vertical"});
    ps.push_back({xc - 0.5 * w, h - t, xc + 0.5 * w, h, false, "top"});
  };
  auto shelves = [&](double y, double len, std::vector<Plate>& ps) {
    if (s.wall == "left" || s.wall == "both") ps.push_back({0.0, y - t, len, y, false, "horizontal left"});
    if (s.wall == "right" || s.wall == "both") ps.push_back({c.L - len, y - t, c.L, y, false, "horizontal right"});
  };
  auto positions = [&](std::size_t n) {
    std::vector<double> xs;
    for (std::size_t k = 0; k < n; ++k)
      xs.push_back(m["centre"] + (static_cast<double>(k) - 0.5 * static_cast<double>(n - 1)) * m["spacing"]);
    return xs;
  };
  YAML::Node b;
  std::vector<Plate> ps;
  const std::string& f = s.family;
  if (f == "vertical") {
    b["type"] = "vertical";
    b["x"] = scalar(m["x"]);
    b["height"] = scalar(m["height"]);
    b["thickness"] = scalar(t);
    ps.push_back(vertical(m["x"], m["height"]));
    add_baffle(b, ps);
  } else if (f == "T") {
    b["type"] = "T";
    b["x"] = scalar(m["x"]);
    b["height"] = scalar(m["height"]);
    b["top_width"] = scalar(m["top_width"]);
    b["thickness"] = scalar(t);
    tee(m["x"], m["height"], m["top_width"], ps);
    out.joined.push_back({{0, 0}, {0, 1}});
    add_baffle(b, ps);
  } else if (f == "horizontal") {
    b["type"] = "horizontal";
    b["y"] = scalar(m["height"]);
    b["length"] = scalar(m["length"]);
    b["wall"] = s.wall;
    b["thickness"] = scalar(t);
    shelves(m["height"], m["length"], ps);
    add_baffle(b, ps);
  } else if (f == "double_T") {
    b["type"] = "double_T";
    b["spacing"] = scalar(m["spacing"]);
    b["centre"] = scalar(m["centre"]);
    b["height"] = scalar(m["height"]);
    b["top_width"] = scalar(m["top_width"]);
    b["thickness"] = scalar(t);
    for (double xc : positions(2)) tee(xc, m["height"], m["top_width"], ps);
    out.joined.push_back({{0, 0}, {0, 1}});
    out.joined.push_back({{0, 2}, {0, 3}});
    add_baffle(b, ps);
  } else if (f == "triple_vertical") {
    b["type"] = "triple_vertical";
    b["spacing"] = scalar(m["spacing"]);
    b["centre"] = scalar(m["centre"]);
    b["height"] = scalar(m["height"]);
    b["thickness"] = scalar(t);
    for (double xc : positions(3)) ps.push_back(vertical(xc, m["height"]));
    add_baffle(b, ps);
  } else if (f == "vertical_horizontal" || f == "double_vertical_horizontal") {
    b["type"] = f;
    if (f == "vertical_horizontal") {
      b["x"] = scalar(m["x"]);
    } else {
      b["spacing"] = scalar(m["spacing"]);
      b["centre"] = scalar(m["centre"]);
    }
    b["height"] = scalar(m["height"]);
    b["thickness"] = scalar(t);
    b["horizontal_y"] = scalar(m["horizontal_height"]);
    b["horizontal_length"] = scalar(m["horizontal_length"]);
    b["wall"] = s.wall;
    const std::vector<double> xs = f == "vertical_horizontal" ? std::vector<double>{m["x"]} : positions(2);
    for (double xc : xs) ps.push_back(vertical(xc, m["height"]));
    shelves(m["horizontal_height"], m["horizontal_length"], ps);
    add_baffle(b, ps);
  } else if (f == "plates") {
    // Separate bodies: each plate is a baffle of type 'plate', so no two may touch.
    for (std::size_t k = 0; k < s.plates.size(); ++k) {
      const double px = m[fmt::format("p{}_x", k)], py = m[fmt::format("p{}_y", k)];
      const double len = m[fmt::format("p{}_length", k)];
      YAML::Node pb;
      pb["type"] = "plate";
      if (s.plates[k] == "vertical") {
        pb["from"] = point(px, py);
        pb["to"] = point(px, py + len);
        pb["thickness"] = scalar(t);
        add_baffle(pb, {Plate{px - 0.5 * t, std::min(py, py + len), px + 0.5 * t, std::max(py, py + len), true, "plate"}});
      } else {
        const double yc = py - 0.5 * t;  // the scene gives a plate by its centre line
        pb["from"] = point(px, yc);
        pb["to"] = point(px + len, yc);
        pb["thickness"] = scalar(t);
        add_baffle(pb, {Plate{std::min(px, px + len), yc - 0.5 * t, std::max(px, px + len), yc + 0.5 * t, false, "plate"}});
      }
    }
  }
  out.baffles = list;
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

}  // namespace

std::vector<ConstraintValue> constraints(const Layout& l, const ConstraintSpec& sp, const Context& c) {
  std::vector<ConstraintValue> out;
  const double D = c.D > 0 ? c.D : c.H;
  const MaterialUse mu = material_of(l);
  if (sp.material_area > 0)
    out.push_back({"material_area", (mu.area - sp.material_area) / sp.material_area,
                   fmt::format("area {} m^2/m, budget {}", g(mu.area), g(sp.material_area))});
  if (sp.material_length > 0)
    out.push_back({"material_length", (mu.length - sp.material_length) / sp.material_length,
                   fmt::format("length {} m, budget {}", g(mu.length), g(sp.material_length))});

  struct Ref { std::size_t body, plate; const geometry::Plate* p; };
  std::vector<Ref> all;
  for (std::size_t i = 0; i < l.bodies.size(); ++i)
    for (std::size_t k = 0; k < l.bodies[i].size(); ++k) all.push_back({i, k, &l.bodies[i][k]});
  auto name = [](const Ref& r) { return fmt::format("baffle {} plate {} ({})", r.body, r.plate, r.p->role); };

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
    if (p.role == "top") {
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
      const bool joined = std::any_of(l.joined.begin(), l.joined.end(), [&](const auto& j) {
        const std::pair<std::size_t, std::size_t> pa{all[a].body, all[a].plate}, pb{all[b].body, all[b].plate};
        return (j.first == pa && j.second == pb) || (j.first == pb && j.second == pa);
      });
      if (joined) continue;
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
