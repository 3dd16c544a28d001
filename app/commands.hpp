#pragma once
#include <string>
#include <vector>
#include "geometry/scene.hpp"

namespace slosh {

struct RunArgs {
  std::string scene, out, case_name;
  std::vector<std::string> overrides;
  bool no_progress = false;
};
int cmd_run(const RunArgs& a);

struct BenchArgs {
  std::string scene;
  long steps = 400;
  int repeat = 3;
  std::vector<int> threads = {1, 2};
  std::string json;
  bool scaling = false;  // also time tanks of 1e3 .. 1e6 particles
  double warm = 0.0;     // time case 1 from the state at this simulated time (s)
};
int cmd_bench(const BenchArgs& a);

struct ValidateArgs {
  std::string scene, out = "out/case01", plot;
  std::vector<std::string> overrides;
  bool reuse = false;
};
int cmd_validate(const ValidateArgs& a);

// A scene file, or one case of a study file, with key=value overrides applied.
geometry::Scene load_scene_or_case(const std::string& file, const std::string& case_name,
                                   const std::vector<std::string>& overrides);

// Source tree root (for default scene paths), from SLOSH_ROOT or the build.
std::string source_root();

}  // namespace slosh
