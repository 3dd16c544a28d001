// Baffle lay-out: parameters and defaults to plates, with the checks of one
// baffle. The whole layout (gaps, thicknesses against dx, probes) is checked
// by check_layout (layout.cpp).
#include "geometry/baffle.hpp"

#include <yaml-cpp/yaml.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "geometry/layout.hpp"

namespace geometry {

namespace {

constexpr double kTol = 1e-9;

// At namespace scope, so that each list's array lives as long as the
// program (a list inside an aggregate temporary would die with it).
using Keys = std::initializer_list<const char*>;
const Keys kVertical = {"type", "name", "x", "height", "thickness"};
const Keys kT = {"type", "name", "x", "height", "top_width", "thickness", "top_thickness"};
const Keys kHorizontal = {"type", "name", "y", "length", "wall", "x", "span", "thickness"};
const Keys kHanging = {"type", "name", "x", "length", "thickness"};
const Keys kDoubleT = {"type", "name", "x", "spacing", "centre", "height", "top_width", "thickness", "top_thickness"};
const Keys kVerticalHorizontal = {"type", "name", "x", "height", "thickness", "horizontal_y", "horizontal_length", "wall"};
const Keys kDoubleVerticalHorizontal = {"type", "name", "x", "spacing", "centre", "height", "thickness",
                                        "horizontal_y", "horizontal_length", "wall"};
const Keys kTripleVertical = {"type", "name", "x", "spacing", "centre", "height", "thickness"};
const Keys kPlate = {"type", "name", "from", "to", "thickness"};
const Keys kPlates = {"type", "name", "plates", "thickness"};

struct TypeInfo {
  BaffleType type;
  const char* name;
  const Keys* keys;
};

const std::vector<TypeInfo>& types() {
  static const std::vector<TypeInfo> t = {
      {BaffleType::vertical, "vertical", &kVertical},
      {BaffleType::T, "T", &kT},
      {BaffleType::horizontal, "horizontal", &kHorizontal},
      {BaffleType::hanging, "hanging", &kHanging},
      {BaffleType::double_T, "double_T", &kDoubleT},
      {BaffleType::vertical_horizontal, "vertical_horizontal", &kVerticalHorizontal},
      {BaffleType::double_vertical_horizontal, "double_vertical_horizontal", &kDoubleVerticalHorizontal},
      {BaffleType::triple_vertical, "triple_vertical", &kTripleVertical},
      {BaffleType::plate, "plate", &kPlate},
      {BaffleType::plates, "plates", &kPlates}};
  return t;
}

const TypeInfo& info(BaffleType type) {
  for (const auto& t : types())
    if (t.type == type) return t;
  throw std::logic_error("baffle type without an entry");
}

[[noreturn]] void fail(std::string msg) {
  std::replace(msg.begin(), msg.end(), '\n', ' ');
  throw SceneError("scene: " + msg);
}

std::string num(double v) { return fmt::format("{}", v); }
std::string g6(double v) { return fmt::format("{:.6g}", v); }
std::string item(const std::string& path, std::size_t i) { return fmt::format("{}[{}]", path, i); }
std::string show(const Point& p) { return fmt::format("[{}, {}]", num(p[0]), num(p[1])); }
std::string bad_value(const std::string& key, double v, const std::string& why) {
  return fmt::format("{} = {}: {}", key, num(v), why);
}
std::string suffix(std::size_t k, std::size_t count) { return count > 1 ? fmt::format(" {}", k + 1) : ""; }

// One baffle being laid out: its parameters read with their defaults (each
// value used recorded in Baffle::params), its plates, and the first check
// that failed. The checks come in the order the parameters are read, so the
// problem reported is the first a reader of the scene file would meet.
class Laying {
 public:
  Laying(const BaffleSpec& spec, std::size_t index, const BaffleSite& site) : spec_(spec), site_(site) {
    out_.baffle.name = spec.name.empty() ? fmt::format("b{}", index) : spec.name;
    out_.baffle.type = to_string(spec.type);
    label_ = fmt::format("baffles[{}] ({})", index, out_.baffle.name);
  }

  const BaffleSpec& spec() const { return spec_; }
  const BaffleSite& site() const { return site_; }
  const std::string& label() const { return label_; }
  std::string key(const std::string& k) const { return label_ + "." + k; }
  Baffle& baffle() { return out_.baffle; }
  LaidOutBaffle finish() { return std::move(out_); }

  // Records the first failed check; the message is made only then.
  template <class Message>
  void check(bool ok, Message&& message) {
    if (!ok && out_.problem.empty()) out_.problem = "scene: " + message();
  }
  // A parameter with no value to go on: the earlier problem, if any, is the
  // one a reader meets first.
  [[noreturn]] void missing(const std::string& msg) const {
    if (!out_.problem.empty()) throw SceneError(out_.problem);
    fail(msg);
  }

  double num(const char* k, const std::optional<double>& v, double def) {
    const double x = v.value_or(def);
    out_.baffle.params.emplace_back(k, x);
    return x;
  }
  double positive(const char* k, const std::optional<double>& v, double def) {
    const double x = num(k, v, def);
    check(x > 0, [&] { return bad_value(key(k), x, "must be > 0"); });
    return x;
  }
  double thickness(const char* k, const std::optional<Thickness>& v, double def) {
    if (v && v->thinnest) {
      // a hair above the limit, so the layout check's >= holds after rounding
      const double t = min_plate_thickness(site_.dx, site_.h_factor) * (1.0 + 1e-9);
      out_.baffle.params.emplace_back(k, t);
      return t;
    }
    return positive(k, v ? std::optional<double>(v->value) : std::nullopt, def);
  }
  // A length whose default is the fluid depth (the paper's H_b = D).
  double depth_default(const char* k, const std::optional<double>& v, const char* what) {
    if (!v && !site_.depth) missing(fmt::format("{}: missing (its default, {}, needs fluid.depth)", key(k), what));
    return positive(k, v, site_.depth.value_or(0.0));
  }
  Wall wall(Wall def) {
    const Wall w = spec_.wall.value_or(def);
    const auto allowed = allowed_walls(spec_.type, spec_.span.has_value());
    check(std::find(allowed.begin(), allowed.end(), w) != allowed.end(), [&] {
      std::vector<const char*> names;
      for (Wall a : allowed) names.push_back(to_string(a));
      return fmt::format("{} = '{}': expected one of {}", key("wall"), to_string(w), fmt::join(names, ", "));
    });
    return w;
  }

  // Positions of count plates: 'x' as a list, or 'spacing' about 'centre'.
  // keys[k] names the parameter that places plate k, for messages.
  std::vector<double> positions(std::size_t count, double default_spacing, std::vector<std::string>& keys) {
    std::vector<double> xs;
    keys.clear();
    if (spec_.xs) {
      if (spec_.spacing || spec_.centre)
        missing(fmt::format("{}: give either 'x' (a list of {} positions) or 'spacing'/'centre', not both", label_, count));
      if (spec_.xs->size() != count)
        missing(fmt::format("{}: expected a list of {} numbers, got {}", key("x"), count, spec_.xs->size()));
      for (std::size_t k = 0; k < count; ++k) {
        xs.push_back((*spec_.xs)[k]);
        keys.push_back(item(key("x"), k));
        out_.baffle.params.emplace_back(fmt::format("x[{}]", k), xs.back());
      }
      return xs;
    }
    const double spacing = positive("spacing", spec_.spacing, default_spacing);
    const double centre = num("centre", spec_.centre, 0.5 * site_.length);
    for (std::size_t k = 0; k < count; ++k) {
      xs.push_back(centre + (static_cast<double>(k) - 0.5 * static_cast<double>(count - 1)) * spacing);
      keys.push_back(key("spacing"));
    }
    return xs;
  }

  // The top of a plate standing on the bottom must be under the roof.
  void check_top(const std::string& k, double value, double top) {
    const double H = site_.height;
    check(top <= H + kTol,
          [&] { return bad_value(k, value, fmt::format("top at {} m is above the tank roof ({} m)", g6(top), g6(H))); });
  }
  // A plate spanning x lo .. hi must be inside the tank.
  void check_span(const std::string& k, double value, double lo, double hi) {
    const double L = site_.length;
    check(lo >= -kTol && hi <= L + kTol, [&] {
      return bad_value(k, value, fmt::format("the plate spans x {} .. {} m, outside the tank (0 .. {} m)", g6(lo),
                                             g6(hi), g6(L)));
    });
  }

 private:
  const BaffleSpec& spec_;
  const BaffleSite& site_;
  std::string label_;
  LaidOutBaffle out_;
};

void add_vertical(Laying& a, const std::string& xkey, double x, double height, double t, const std::string& tag) {
  a.check_span(xkey, x, x - 0.5 * t, x + 0.5 * t);
  a.baffle().plates.push_back({x - 0.5 * t, 0.0, x + 0.5 * t, height, true, "vertical" + tag, "thickness", "height"});
}

void add_T(Laying& a, const std::string& xkey, double x, double height, double w, double t, double tt,
           const std::string& tag) {
  a.check(w >= t - kTol, [&] {
    return bad_value(a.key("top_width"), w, fmt::format("narrower than the vertical plate (thickness {} m)", g6(t)));
  });
  a.check(height > tt + kTol, [&] {
    return bad_value(a.key("height"), height,
                     fmt::format("no room for the vertical plate under the top plate (top_thickness {} m)", g6(tt)));
  });
  a.check_span(xkey, x, x - 0.5 * w, x + 0.5 * w);
  a.baffle().plates.push_back({x - 0.5 * t, 0.0, x + 0.5 * t, height - tt, true, "vertical" + tag, "thickness", "height"});
  a.baffle().plates.push_back({x - 0.5 * w, height - tt, x + 0.5 * w, height, false, "top" + tag, "top_thickness", "top_width"});
}

// Horizontal plates with their top surface at y, attached to a wall (left,
// right, both) or free-standing over x - length/2 .. x + length/2 (none).
void add_horizontal(Laying& a, const std::string& ykey, double y, double length, double t, Wall wall,
                    const std::string& lkey, std::optional<double> x, const std::string& xkey) {
  const double L = a.site().length, H = a.site().height, dx = a.site().dx;
  a.check(y <= H + kTol, [&] { return bad_value(ykey, y, fmt::format("top at {} m is above the tank roof ({} m)", g6(y), g6(H))); });
  a.check(y - t >= -kTol, [&] {
    return bad_value(ykey, y, fmt::format("the plate (thickness {} m, top at y) would reach below the tank bottom", g6(t)));
  });
  a.check(length <= L + kTol, [&] { return bad_value(lkey, length, fmt::format("longer than the tank ({} m)", g6(L))); });
  a.check(!(wall == Wall::both && 2.0 * length > L - dx + kTol), [&] {
    return bad_value(lkey, length,
                     fmt::format("the plates from both walls would meet or leave less than dx between them (2 x length > "
                                 "{} m); use one plate (wall: none) or shorter ones",
                                 g6(L - dx)));
  });
  const std::string length_key = lkey.substr(lkey.rfind('.') + 1);
  Baffle& b = a.baffle();
  if (wall == Wall::left || wall == Wall::both)
    b.plates.push_back({0.0, y - t, length, y, false, "horizontal left", "thickness", length_key});
  if (wall == Wall::right || wall == Wall::both)
    b.plates.push_back({L - length, y - t, L, y, false, "horizontal right", "thickness", length_key});
  if (wall == Wall::none) {
    const double xc = x.value_or(0.5 * L);
    a.check_span(xkey, xc, xc - 0.5 * length, xc + 0.5 * length);
    b.plates.push_back({xc - 0.5 * length, y - t, xc + 0.5 * length, y, false, "horizontal", "thickness", length_key});
  }
}

// A plate given by its centre line from .. to (axis-aligned) and thickness.
Plate line_plate(Laying& a, const Point& from, const Point& to, double t, const std::string& path,
                 const std::string& tkey) {
  const bool same_x = std::abs(from[0] - to[0]) < kTol, same_y = std::abs(from[1] - to[1]) < kTol;
  a.check(!(same_x && same_y),
          [&] { return fmt::format("{}.to = {}: the same point as 'from'; a plate needs a length", path, show(to)); });
  if (!same_x && !same_y)
    a.missing(fmt::format("{}.to = {}: the plate from {} to {} is not axis-aligned; only horizontal or vertical plates "
                          "are supported (give 'from' and 'to' the same x or the same y)",
                          path, show(to), show(from), show(to)));
  const std::string prefix = tkey.substr(0, tkey.size() - std::string("thickness").size());
  if (same_x)
    return {from[0] - 0.5 * t, std::min(from[1], to[1]), from[0] + 0.5 * t, std::max(from[1], to[1]), true, "plate",
            tkey, prefix + "to"};
  return {std::min(from[0], to[0]), from[1] - 0.5 * t, std::max(from[0], to[0]), from[1] + 0.5 * t, false, "plate", tkey,
          prefix + "to"};
}

// ---- one function per type ---------------------------------------------------------

void vertical(Laying& a) {
  const BaffleSpec& s = a.spec();
  const double x = a.num("x", s.x, 0.5 * a.site().length);
  const double height = a.depth_default("height", s.height, "the fluid depth");
  const double t = a.thickness("thickness", s.thickness, kPlateThickness);
  a.check_top(a.key("height"), height, height);
  add_vertical(a, a.key("x"), x, height, t, "");
}

void tee(Laying& a) {
  const BaffleSpec& s = a.spec();
  const double x = a.num("x", s.x, 0.5 * a.site().length);
  const double height = a.depth_default("height", s.height, "the fluid depth");
  const double w = a.positive("top_width", s.top_width, kTopWidth);
  const double t = a.thickness("thickness", s.thickness, kPlateThickness);
  const double tt = a.thickness("top_thickness", s.top_thickness, t);
  a.check_top(a.key("height"), height, height);
  add_T(a, a.key("x"), x, height, w, t, tt, "");
}

void horizontal(Laying& a) {
  const BaffleSpec& s = a.spec();
  const double y = a.depth_default("y", s.y, "the fluid depth");
  const double t = a.thickness("thickness", s.thickness, kPlateThickness);
  if (s.span) {
    if (s.length) a.missing(fmt::format("{}: give either 'span' or 'length', not both", a.label()));
    if (s.x) a.missing(fmt::format("{}: give either 'span' or 'x', not both", a.label()));
    const Wall wall = a.wall(Wall::none);
    const Point& sp = *s.span;
    a.check(sp[1] > sp[0], [&] { return fmt::format("{}.span = [{}, {}]: needs x1 > x0", a.label(), num(sp[0]), num(sp[1])); });
    a.baffle().params.emplace_back("span[0]", sp[0]);
    a.baffle().params.emplace_back("span[1]", sp[1]);
    add_horizontal(a, a.key("y"), y, sp[1] - sp[0], t, wall, a.key("span"), 0.5 * (sp[0] + sp[1]), a.key("span"));
    return;
  }
  const Wall wall = a.wall(Wall::both);
  const double length = a.positive("length", s.length, kShelfLength);
  std::optional<double> x;
  if (s.x) {
    a.check(wall == Wall::none,
            [&] { return fmt::format("{}.x: only for a free-standing plate (wall: none)", a.label()); });
    x = a.num("x", s.x, 0.5 * a.site().length);
  }
  add_horizontal(a, a.key("y"), y, length, t, wall, a.key("length"), x, a.key("x"));
}

void hanging(Laying& a) {
  const BaffleSpec& s = a.spec();
  const double L = a.site().length, H = a.site().height;
  const double x = a.num("x", s.x, 0.5 * L);
  if (!s.length && !a.site().depth)
    a.missing(fmt::format("{}: missing (its default, down to the still-water level, needs fluid.depth)", a.key("length")));
  const double length = a.positive("length", s.length, H - a.site().depth.value_or(0.0));
  const double t = a.thickness("thickness", s.thickness, kPlateThickness);
  a.check(length <= H + kTol, [&] {
    return bad_value(a.key("length"), length, fmt::format("the lower end at {} m is below the tank bottom", g6(H - length)));
  });
  a.check_span(a.key("x"), x, x - 0.5 * t, x + 0.5 * t);
  a.baffle().plates.push_back({x - 0.5 * t, H - length, x + 0.5 * t, H, true, "hanging", "thickness", "length"});
}

void double_tee(Laying& a) {
  const BaffleSpec& s = a.spec();
  std::vector<std::string> keys;
  const auto xs = a.positions(2, a.site().length / 3.0, keys);
  const double height = a.depth_default("height", s.height, "the fluid depth");
  const double w = a.positive("top_width", s.top_width, kTopWidth);
  const double t = a.thickness("thickness", s.thickness, kPlateThickness);
  const double tt = a.thickness("top_thickness", s.top_thickness, t);
  a.check_top(a.key("height"), height, height);
  for (std::size_t k = 0; k < xs.size(); ++k) add_T(a, keys[k], xs[k], height, w, t, tt, suffix(k, xs.size()));
}

void triple_vertical(Laying& a) {
  const BaffleSpec& s = a.spec();
  std::vector<std::string> keys;
  const auto xs = a.positions(3, a.site().length / 4.0, keys);
  const double height = a.depth_default("height", s.height, "the fluid depth");
  const double t = a.thickness("thickness", s.thickness, kPlateThickness);
  a.check_top(a.key("height"), height, height);
  for (std::size_t k = 0; k < xs.size(); ++k) add_vertical(a, keys[k], xs[k], height, t, suffix(k, xs.size()));
}

void vertical_horizontal(Laying& a) {
  const BaffleSpec& s = a.spec();
  std::vector<std::string> keys;
  std::vector<double> xs;
  if (s.type == BaffleType::double_vertical_horizontal) {
    xs = a.positions(2, a.site().length / 3.0, keys);
  } else {
    xs = {a.num("x", s.x, 0.5 * a.site().length)};
    keys = {a.key("x")};
  }
  const double height = a.depth_default("height", s.height, "the fluid depth");
  const double t = a.thickness("thickness", s.thickness, kPlateThickness);
  const double hy = a.positive("horizontal_y", s.horizontal_y, height);
  const double hl = a.positive("horizontal_length", s.horizontal_length, kShelfLength);
  const Wall wall = a.wall(Wall::both);
  a.check_top(a.key("height"), height, height);
  for (std::size_t k = 0; k < xs.size(); ++k) add_vertical(a, keys[k], xs[k], height, t, suffix(k, xs.size()));
  add_horizontal(a, a.key("horizontal_y"), hy, hl, t, wall, a.key("horizontal_length"), std::nullopt, "");
}

void single_plate(Laying& a) {
  const BaffleSpec& s = a.spec();
  for (const auto& [k, p] : {std::pair{"from", &s.from}, std::pair{"to", &s.to}})
    if (!*p) a.missing(fmt::format("{}: missing '{}' (a plate is given by its centre line from [x, y] to [x, y])", a.label(), k));
  const double t = a.thickness("thickness", s.thickness, kPlateThickness);
  a.baffle().plates.push_back(line_plate(a, *s.from, *s.to, t, a.label(), "thickness"));
}

void plate_list(Laying& a) {
  const BaffleSpec& s = a.spec();
  const double t_default = a.thickness("thickness", s.thickness, kPlateThickness);
  if (!s.plates) a.missing(fmt::format("{}: missing 'plates' (a list of {{from, to, thickness}})", a.label()));
  if (s.plates->empty()) a.missing(fmt::format("{}.plates = []: give at least one plate", a.label()));
  for (std::size_t k = 0; k < s.plates->size(); ++k) {
    const LinePlate& lp = (*s.plates)[k];
    const std::string path = item(a.key("plates"), k);
    const double t = lp.thickness.value_or(t_default);
    a.check(t > 0, [&] { return bad_value(path + ".thickness", t, "must be > 0"); });
    Plate p = line_plate(a, lp.from, lp.to, t, path, fmt::format("plates[{}].thickness", k));
    p.role = fmt::format("plate {}", k + 1);
    a.baffle().plates.push_back(p);
  }
}

// ---- the YAML writer -----------------------------------------------------------

YAML::Node scalar(double v) { return YAML::Node(num(v)); }

YAML::Node flow_list(const std::vector<double>& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  for (double x : v) n.push_back(scalar(x));
  return n;
}

YAML::Node thickness_yaml(const Thickness& t) { return t.thinnest ? YAML::Node("thinnest") : scalar(t.value); }

// The value of one key of a spec; nullopt when it is absent.
std::optional<YAML::Node> value_yaml(const BaffleSpec& s, std::string_view k) {
  using V = std::optional<YAML::Node>;
  auto opt = [](const std::optional<double>& v) { return v ? V(scalar(*v)) : std::nullopt; };
  auto point = [](const std::optional<Point>& p) { return p ? V(flow_list({(*p)[0], (*p)[1]})) : std::nullopt; };
  if (k == "type") return YAML::Node(to_string(s.type));
  if (k == "name") return s.name.empty() ? std::nullopt : V(YAML::Node(s.name));
  if (k == "x") return s.xs ? V(flow_list(*s.xs)) : opt(s.x);
  if (k == "spacing") return opt(s.spacing);
  if (k == "centre") return opt(s.centre);
  if (k == "y") return opt(s.y);
  if (k == "height") return opt(s.height);
  if (k == "length") return opt(s.length);
  if (k == "top_width") return opt(s.top_width);
  if (k == "horizontal_y") return opt(s.horizontal_y);
  if (k == "horizontal_length") return opt(s.horizontal_length);
  if (k == "thickness") return s.thickness ? V(thickness_yaml(*s.thickness)) : std::nullopt;
  if (k == "top_thickness") return s.top_thickness ? V(thickness_yaml(*s.top_thickness)) : std::nullopt;
  if (k == "wall") return s.wall ? V(YAML::Node(to_string(*s.wall))) : std::nullopt;
  if (k == "span") return point(s.span);
  if (k == "from") return point(s.from);
  if (k == "to") return point(s.to);
  if (k == "plates" && s.plates) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (const LinePlate& p : *s.plates) {
      YAML::Node m;
      m["from"] = flow_list({p.from[0], p.from[1]});
      m["to"] = flow_list({p.to[0], p.to[1]});
      if (p.thickness) m["thickness"] = scalar(*p.thickness);
      m.SetStyle(YAML::EmitterStyle::Flow);
      list.push_back(m);
    }
    return list;
  }
  return std::nullopt;
}

}  // namespace

const char* to_string(BaffleType type) { return info(type).name; }

std::optional<BaffleType> parse_baffle_type(std::string_view text) {
  for (const auto& t : types())
    if (text == t.name) return t.type;
  return std::nullopt;
}

const char* baffle_type_list() {
  return "vertical, T, horizontal, hanging, double_T, vertical_horizontal, double_vertical_horizontal, "
         "triple_vertical, plate or plates";
}

std::initializer_list<const char*> baffle_keys(BaffleType type) { return *info(type).keys; }

const char* to_string(Wall wall) {
  switch (wall) {
    case Wall::left: return "left";
    case Wall::right: return "right";
    case Wall::both: return "both";
    case Wall::none: return "none";
  }
  return "?";
}

std::optional<Wall> parse_wall(std::string_view text) {
  for (Wall w : {Wall::left, Wall::right, Wall::both, Wall::none})
    if (text == to_string(w)) return w;
  return std::nullopt;
}

std::vector<Wall> allowed_walls(BaffleType type, bool span) {
  if (type == BaffleType::horizontal)
    return span ? std::vector<Wall>{Wall::none} : std::vector<Wall>{Wall::left, Wall::right, Wall::both, Wall::none};
  return {Wall::left, Wall::right, Wall::both};
}

BaffleSite site_of(const Scene& scene) {
  return {scene.tank.length, scene.tank.height, scene.fluid.depth, scene.dx, scene.physics.h_factor};
}

std::vector<std::string> depth_keys(const BaffleSpec& s) {
  switch (s.type) {
    case BaffleType::vertical:
    case BaffleType::T:
    case BaffleType::double_T:
    case BaffleType::triple_vertical:
    case BaffleType::vertical_horizontal:
    case BaffleType::double_vertical_horizontal:
      if (!s.height) return {"height"};
      return {};
    case BaffleType::horizontal:
      if (!s.y) return {"y"};
      return {};
    case BaffleType::hanging:
      if (!s.length) return {"length"};
      return {};
    case BaffleType::plate:
    case BaffleType::plates:
      return {};
  }
  return {};
}

LaidOutBaffle lay_out(const BaffleSpec& spec, std::size_t index, const BaffleSite& site) {
  Laying a(spec, index, site);
  switch (spec.type) {
    case BaffleType::vertical: vertical(a); break;
    case BaffleType::T: tee(a); break;
    case BaffleType::horizontal: horizontal(a); break;
    case BaffleType::hanging: hanging(a); break;
    case BaffleType::double_T: double_tee(a); break;
    case BaffleType::triple_vertical: triple_vertical(a); break;
    case BaffleType::vertical_horizontal:
    case BaffleType::double_vertical_horizontal: vertical_horizontal(a); break;
    case BaffleType::plate: single_plate(a); break;
    case BaffleType::plates: plate_list(a); break;
  }
  return a.finish();
}

Scene with_baffles(Scene scene, const std::vector<BaffleSpec>& baffles) {
  const BaffleSite site = site_of(scene);
  scene.baffles.clear();
  for (std::size_t i = 0; i < baffles.size(); ++i) {
    LaidOutBaffle b = lay_out(baffles[i], i, site);
    if (!b.problem.empty()) throw SceneError(b.problem);
    scene.baffles.push_back(std::move(b.baffle));
  }
  check_layout(scene);
  return scene;
}

YAML::Node baffles_yaml(const std::vector<BaffleSpec>& baffles) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const BaffleSpec& s : baffles) {
    YAML::Node b;
    for (const char* k : baffle_keys(s.type))
      if (const auto v = value_yaml(s, k)) b[k] = *v;
    b.SetStyle(YAML::EmitterStyle::Flow);
    list.push_back(b);
  }
  return list;
}

}  // namespace geometry
