#pragma once
// What the geometry tests share: a base scene with baffles, the one-line
// error of a layout, a body's dummies, load groups, and the paper's Table 4.

#include <catch2/catch.hpp>

#include "support.hpp"
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <optional>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "geometry/build.hpp"
#include "geometry/layout.hpp"
#include "geometry/scene.hpp"
#include "sph/io.hpp"
#include "sph/no_penetration.hpp"
#include "sph/solver.hpp"
#include "studies/study_file.hpp"

namespace fs = std::filesystem;

namespace geometry_test {

using Catch::Matchers::Contains;
using geometry::SceneError;

inline const std::string kBase = R"(
tank: {length: 1.2, height: 0.6}
fluid: {depth: 0.18}
time: {end: 1.0}
)";

// A scene: the base above (or another), dx, and a baffles list in flow YAML.
inline geometry::Scene scene(const std::string& baffles, double dx = 0.006, const std::string& base = kBase) {
  const std::string text = base + "resolution: {dx: " + std::to_string(dx) + "}\n" + "baffles: " + baffles + "\n";
  return geometry::parse_scene(YAML::Load(text), ".");
}

// The message of the SceneError a scene throws ("" if none).
inline std::string error_of(const std::string& baffles, double dx = 0.006, const std::string& base = kBase) {
  try {
    (void)scene(baffles, dx, base);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

struct Dummies {
  std::vector<sph::Vec2> X, n;
};
// The dummies of body b on the plates' own lattice: without the far-side
// layers (outside the plates, or a second copy at a lattice point that
// belongs to the other face), which the far-side test below checks.
inline Dummies body(const sph::Problem& p, std::uint16_t b) {
  Dummies d;
  for (std::size_t k = 0; k < p.wall.size(); ++k) {
    if (p.wall_body[k] != b) continue;
    bool in_solid = false;
    for (const auto& s : p.solids)
      in_solid = in_solid || (s.body == b && p.wall[k].x > s.lo.x && p.wall[k].x < s.hi.x && p.wall[k].y > s.lo.y &&
                              p.wall[k].y < s.hi.y);
    bool dup = false;
    for (const auto& X : d.X) dup = dup || sph::norm(X - p.wall[k]) < 1e-9;
    if (!in_solid || dup) continue;
    d.X.push_back(p.wall[k]);
    d.n.push_back(p.wall_normal[k]);
  }
  return d;
}

inline const sph::LoadGroup* load_group(const sph::Problem& p, const std::string& name) {
  for (const auto& g : p.loads)
    if (g.name == name) return &g;
  return nullptr;
}

inline double total_dl(const sph::LoadGroup& g) {
  double s = 0;
  for (const auto& pt : g.points) s += pt.dl;
  return s;
}

inline int layers(double extent, double dx) { return std::max(1, static_cast<int>(std::lround(extent / dx))); }

struct TempDir : test_support::TempDir {
  TempDir() : test_support::TempDir("slosh_geometry_test_") {}
};

inline const fs::path kTable4 = fs::path(SLOSH_SOURCE_DIR) / "studies/paper/table4.yaml";


}  // namespace geometry_test
