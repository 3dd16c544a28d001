// The scene's tank and the liquid in it: tank and fluid sections.
#include "scene_parts.hpp"

#include <yaml-cpp/yaml.h>
#include <fmt/format.h>

#include <array>

namespace geometry::scene_parts {

namespace {

std::array<double, 4> parse_block(const YAML::Node& n, const std::string& path) {
  if (!n.IsSequence() || n.size() != 4) bad_type(path, n, "a list of 4 numbers [x0, y0, x1, y1]");
  std::array<double, 4> b{};
  for (std::size_t i = 0; i < 4; ++i) b[i] = as_double(n[i], item(path, i));
  return b;
}

std::string show_block(const std::array<double, 4>& b) {
  return fmt::format("[{}, {}, {}, {}]", num(b[0]), num(b[1]), num(b[2]), num(b[3]));
}

}  // namespace

void parse_tank(const YAML::Node& n, TankSpec& tank) {
  Section s(n, "tank", {"length", "height", "wall_layers"});
  s.read("length", tank.length);
  s.read("height", tank.height);
  s.read("wall_layers", tank.wall_layers);
  if (tank.length <= 0) bad_value(s.path("length"), tank.length, "must be > 0");
  if (tank.height <= 0) bad_value(s.path("height"), tank.height, "must be > 0");
  if (tank.wall_layers < 1 || tank.wall_layers > 20)
    bad_value(s.path("wall_layers"), tank.wall_layers, "must be in 1 .. 20");
}

void parse_fluid(const YAML::Node* n, const TankSpec& tank, double dx, FluidSpec& fluid) {
  if (!n) fail("fluid: missing; give exactly one of 'depth' or 'blocks'");
  Section s(*n, "fluid", {"depth", "blocks"});
  if (s.has("depth") == s.has("blocks")) fail("fluid: give exactly one of 'depth' or 'blocks'");
  if (s.has("depth")) {
    const double d = as_double(s.get("depth"), s.path("depth"));
    if (d <= 0 || d >= tank.height)
      bad_value(s.path("depth"), d, fmt::format("must be in (0, tank height {})", num(tank.height)));
    if (d < dx) bad_value(s.path("depth"), d, fmt::format("is less than one particle spacing dx = {}", num(dx)));
    fluid.depth = d;
    return;
  }
  const YAML::Node list = sequence(s.get("blocks"), s.path("blocks"));
  if (list.size() == 0) fail("fluid.blocks = []: give at least one block [x0, y0, x1, y1]");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = item(s.path("blocks"), i);
    const auto b = parse_block(list[i], path);
    const std::string shown = show_block(b);
    if (b[2] <= b[0]) fail(fmt::format("{} = {}: needs x1 > x0", path, shown));
    if (b[3] <= b[1]) fail(fmt::format("{} = {}: needs y1 > y0", path, shown));
    if (b[0] < 0 || b[2] > tank.length || b[1] < 0 || b[3] > tank.height)
      fail(fmt::format("{} = {}: outside the tank (0 .. {}, 0 .. {})", path, shown, num(tank.length), num(tank.height)));
    if (b[2] - b[0] < dx || b[3] - b[1] < dx)
      fail(fmt::format("{} = {}: smaller than one particle spacing dx = {}", path, shown, num(dx)));
    for (std::size_t j = 0; j < fluid.blocks.size(); ++j) {
      const auto& o = fluid.blocks[j];
      const bool overlap = b[0] < o[2] && o[0] < b[2] && b[1] < o[3] && o[1] < b[3];
      if (overlap)
        fail(fmt::format("{} = {}: overlaps {} = {}", path, shown, item(s.path("blocks"), j), show_block(o)));
    }
    fluid.blocks.push_back(b);
  }
}

}  // namespace geometry::scene_parts
