#pragma once
#include <array>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>
#include "geometry/scene.hpp"

// One baffle from its parameters to its plates: the single home of the plate
// arithmetic, the baffle defaults and the checks of one baffle
// (docs/geometry.md). The scene reader (a baffles list in a scene file) and
// the optimizer's design spaces both describe a baffle as a BaffleSpec and
// both lay it out here, so the plates a design is measured by are the plates
// its scene holds.
namespace geometry {

// Defaults of the baffle parameters.
inline constexpr double kPlateThickness = 0.024;  // the paper's d (Table 4)
inline constexpr double kTopWidth = 0.2;          // a T's top plate width: unspecified in the paper
inline constexpr double kShelfLength = 0.15;      // a horizontal plate's length: unspecified in the paper

enum class BaffleType {
  vertical, T, horizontal, hanging, double_T, vertical_horizontal, double_vertical_horizontal, triple_vertical,
  plate, plates
};
const char* to_string(BaffleType type);
std::optional<BaffleType> parse_baffle_type(std::string_view text);
// "vertical, T, ..., plate or plates", for messages.
const char* baffle_type_list();
// The keys a baffle of this type takes, in the order a scene file writes them
// (the reader's allowed keys and the writer's order).
std::initializer_list<const char*> baffle_keys(BaffleType type);

// Which tank wall a horizontal plate is attached to; none: free-standing.
enum class Wall { left, right, both, none };
const char* to_string(Wall wall);
std::optional<Wall> parse_wall(std::string_view text);
// The walls a type admits (a horizontal plate given by its span stands free).
std::vector<Wall> allowed_walls(BaffleType type, bool span);

// A plate thickness: a length, or the thinnest plate the scene's resolution
// can represent (3h - dx, a hair above: 'thinnest' in a scene file).
struct Thickness {
  double value = kPlateThickness;
  bool thinnest = false;
};

using Point = std::array<double, 2>;

// One plate of a 'plates' baffle: its centre line and, unless the baffle's
// thickness, its own.
struct LinePlate {
  Point from{}, to{};
  std::optional<double> thickness;
};

// A baffle's parameters as given; an absent one takes its default when laid
// out (docs/geometry.md lists which type uses which).
struct BaffleSpec {
  BaffleType type = BaffleType::vertical;
  std::string name;                             // empty: "b<index>"
  std::optional<double> x;                      // the plate's position (single-position types)
  std::optional<std::vector<double>> xs;        // double_*, triple_vertical: the positions, instead of spacing/centre
  std::optional<double> spacing, centre;
  std::optional<double> y, height, length, top_width, horizontal_y, horizontal_length;
  std::optional<Thickness> thickness, top_thickness;
  std::optional<Wall> wall;
  std::optional<Point> span, from, to;
  std::optional<std::vector<LinePlate>> plates;
};

// What a baffle is laid out against.
struct BaffleSite {
  double length = 1.2, height = 0.6;    // the tank
  std::optional<double> depth;          // filling depth: the default height of a plate standing on the bottom
  double dx = 0.006, h_factor = 1.23;   // what 'thinnest' means
};
BaffleSite site_of(const Scene& scene);

// The keys of a spec whose value is left to the filling depth (a plate's
// height, a shelf's level, a hanging plate's length down to the still water):
// such a baffle is a different plate at each filling, so a study that varies
// the filling refuses it (docs/envelope.md). Empty: the spec is steel in the
// tank, the same at any filling.
std::vector<std::string> depth_keys(const BaffleSpec& spec);

// A laid-out baffle and the first check it fails: one line
// "scene: <key> = <value>: <why>" naming the baffle as baffles[index] (name);
// empty when it passes. The plates are laid out whatever the checks say, so
// a design outside its limits is still a layout to measure (the optimizer's
// constraints); a parameter missing with no default throws SceneError.
struct LaidOutBaffle {
  Baffle baffle;
  std::string problem;
};
LaidOutBaffle lay_out(const BaffleSpec& spec, std::size_t index, const BaffleSite& site);

// The scene with these baffles: each laid out (its problem thrown as
// SceneError), then the whole layout checked (check_layout).
Scene with_baffles(Scene scene, const std::vector<BaffleSpec>& baffles);

// A scene file's baffles list read into specs (types, keys and value types
// checked; values are checked when laid out). Throws SceneError. Defined with
// the scene reader (scene.cpp).
std::vector<BaffleSpec> read_baffles(const YAML::Node& list);

// The specs as a scene file's baffles list (each baffle a flow map, numbers
// in their shortest exact decimal form, so read_baffles gives them back bit
// for bit): what best.yaml and the optimizer's journal write.
YAML::Node baffles_yaml(const std::vector<BaffleSpec>& baffles);

}  // namespace geometry
