// The scene's baffles section. Each baffle is a map with a 'type' and that
// type's parameters. Here its keys and value types are read into a
// BaffleSpec; lay_out (baffle.cpp) fills in the defaults, checks the values
// and lays out the plates, and check_layout (layout.cpp) then checks the
// whole layout.
#include "scene_parts.hpp"

#include <yaml-cpp/yaml.h>
#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "geometry/layout.hpp"

namespace geometry::scene_parts {

namespace {

Point read_point(const YAML::Node& n, const std::string& path) {
  if (!n.IsSequence() || n.size() != 2) bad_type(path, n, "a list of 2 numbers [x, y]");
  return {as_double(n[0], item(path, 0)), as_double(n[1], item(path, 1))};
}

std::optional<double> read_number(const Section& s, const char* k) {
  if (!s.has(k)) return std::nullopt;
  return as_double(s.get(k), s.path(k));
}

std::optional<Point> read_point(const Section& s, const char* k) {
  if (!s.has(k)) return std::nullopt;
  return read_point(s.get(k), s.path(k));
}

// A length, or 'thinnest' (the thinnest plate the scene's dx represents).
std::optional<Thickness> read_thickness(const Section& s, const char* k) {
  if (!s.has(k)) return std::nullopt;
  const YAML::Node v = s.get(k);
  if (v.IsScalar() && v.Scalar() == "thinnest") return Thickness{0.0, true};
  return Thickness{as_double(v, s.path(k)), false};
}

std::optional<Wall> read_wall(const Section& s, BaffleType type) {
  if (!s.has("wall")) return std::nullopt;
  const std::string text = as_string(s.get("wall"), s.path("wall"));
  const auto allowed = allowed_walls(type, s.has("span"));
  const auto wall = parse_wall(text);
  if (!wall || std::find(allowed.begin(), allowed.end(), *wall) == allowed.end()) {
    std::vector<const char*> names;
    for (Wall w : allowed) names.push_back(to_string(w));
    fail(fmt::format("{} = '{}': expected one of {}", s.path("wall"), text, fmt::join(names, ", ")));
  }
  return wall;
}

// 'x' of a type with several vertical plates: a list of their positions.
std::optional<std::vector<double>> read_positions(const Section& s, std::size_t count) {
  if (!s.has("x")) return std::nullopt;
  const YAML::Node list = s.get("x");
  if (!list.IsSequence() || list.size() != count)
    bad_type(s.path("x"), list, fmt::format("a list of {} numbers", count).c_str());
  std::vector<double> xs;
  for (std::size_t k = 0; k < count; ++k) xs.push_back(as_double(list[k], item(s.path("x"), k)));
  return xs;
}

std::optional<std::vector<LinePlate>> read_line_plates(const Section& s) {
  if (!s.has("plates")) return std::nullopt;
  const YAML::Node list = sequence(s.get("plates"), s.path("plates"));
  std::vector<LinePlate> plates;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string path = item(s.path("plates"), k);
    Section ps(list[k], path, {"from", "to", "thickness"});
    for (const char* key : {"from", "to"})
      if (!ps.has(key)) fail(fmt::format("{}: missing '{}'", path, key));
    plates.push_back({read_point(ps.get("from"), ps.path("from")), read_point(ps.get("to"), ps.path("to")),
                      read_number(ps, "thickness")});
  }
  return plates;
}

std::size_t position_count(BaffleType type) {
  switch (type) {
    case BaffleType::double_T:
    case BaffleType::double_vertical_horizontal: return 2;
    case BaffleType::triple_vertical: return 3;
    default: return 0;
  }
}

// The name and type of baffle i; the label messages name it by.
BaffleType read_type(const YAML::Node& n, std::size_t i, BaffleSpec& b, std::string& label) {
  const std::string path = item("baffles", i);
  if (!n.IsMap()) bad_type(path, n, "a map with a 'type' and its parameters");
  if (n["name"]) b.name = as_name(n["name"], path + ".name");
  label = fmt::format("{} ({})", path, b.name.empty() ? fmt::format("b{}", i) : b.name);
  if (!n["type"]) fail(fmt::format("{}: missing 'type' ({})", label, baffle_type_list()));
  const std::string text = as_string(n["type"], label + ".type");
  const auto type = parse_baffle_type(text);
  if (!type) fail(fmt::format("{}.type = '{}': unknown baffle type ({})", label, text, baffle_type_list()));
  return *type;
}

}  // namespace

BaffleSpec read_baffle(const YAML::Node& n, std::size_t i) {
  BaffleSpec b;
  std::string label;
  b.type = read_type(n, i, b, label);
  const Section s(n, label, baffle_keys(b.type));
  if (const std::size_t count = position_count(b.type)) b.xs = read_positions(s, count);
  else b.x = read_number(s, "x");
  b.spacing = read_number(s, "spacing");
  b.centre = read_number(s, "centre");
  b.y = read_number(s, "y");
  b.height = read_number(s, "height");
  b.length = read_number(s, "length");
  b.top_width = read_number(s, "top_width");
  b.horizontal_y = read_number(s, "horizontal_y");
  b.horizontal_length = read_number(s, "horizontal_length");
  b.thickness = read_thickness(s, "thickness");
  b.top_thickness = read_thickness(s, "top_thickness");
  b.wall = read_wall(s, b.type);
  b.span = read_point(s, "span");
  b.from = read_point(s, "from");
  b.to = read_point(s, "to");
  b.plates = read_line_plates(s);
  return b;
}

}  // namespace geometry::scene_parts
