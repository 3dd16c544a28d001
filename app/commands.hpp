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
