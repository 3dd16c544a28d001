// Optimization study files: reading and checking them, section by section
// in the order one needs another (each section's reader is named in
// study_reader.hpp). The driver that runs one is in driver.cpp.
#include "optimize/study.hpp"

#include <fmt/format.h>
#include "geometry/scene.hpp"
#include "study_reader.hpp"

namespace optimize {

namespace fs = std::filesystem;
using namespace detail;

bool is_tradeoff_file(const fs::path& file) {
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    return root.IsMap() && static_cast<bool>(root["optimization"]) && static_cast<bool>(root["tradeoff"]);
  } catch (const YAML::Exception&) {
    return false;
  }
}

bool is_optimization_file(const fs::path& file) {
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    return root.IsMap() && static_cast<bool>(root["optimization"]);
  } catch (const YAML::Exception&) {
    return false;
  }
}

namespace {

// The study file with its overrides applied, its top-level keys checked.
YAML::Node load_root(const Reader& rd, const fs::path& file, const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw StudyError(fmt::format("{}: cannot open", file.string()));
  } catch (const YAML::Exception& e) {
    rd.fail(fmt::format("{}:{}: YAML syntax error: {}", e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  try {
    geometry::apply_overrides(root, overrides);
  } catch (const geometry::SceneError& e) {
    std::string m = e.what();
    if (m.rfind("scene: ", 0) == 0) m = m.substr(7);
    rd.fail(m);
  }
  if (!root.IsMap()) rd.fail("expected a map with the keys of an optimization study (docs/optimize.md)");
  rd.keys(root, "", {"optimization", "description", "base", "resolution", "time", "fine_time", "search_scene",
                     "fine_scene", "excitations", "conditions",
                     "objective", "design", "constraints", "optimizer", "penalty", "compare", "output", "tradeoff",
                     "screen"});
  return root;
}

void read_name(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  if (!root["optimization"]) rd.fail("missing 'optimization' (the study's name)");
  st.name = rd.text(root["optimization"], "optimization");
  if (!plain_name(st.name)) rd.fail(fmt::format("optimization = '{}': use letters, digits, '_', '-' or '.'", st.name));
  if (root["description"]) st.description = rd.text(root["description"], "description");
}

void read_output(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  if (root["output"]) {
    rd.keys(root["output"], "output", {"keep_runs"});
    if (root["output"]["keep_runs"])
      st.keep_runs = rd.word(root["output"]["keep_runs"], "output.keep_runs", {"none", "fine", "all"});
  }
}

}  // namespace

OptimizationStudy load_optimization_study(const fs::path& file, const std::vector<std::string>& overrides) {
  const Reader rd(file.string());
  const YAML::Node root = load_root(rd, file, overrides);
  OptimizationStudy st;
  st.file = file;
  st.document = YAML::Clone(root);
  read_name(rd, root, st);
  read_base(rd, root, st);
  read_resolution(rd, root, st);
  read_levels(rd, root, st.plan);
  read_excitations(rd, root, st);
  screen_conditions(rd, root, st);
  const geometry::Scene bare = check_bare_tank(rd, st);
  read_objective(rd, root, bare, st);
  read_design(rd, root, st);
  read_compare(rd, root, st);
  check_fillings(rd, st);
  read_constraints(rd, root, st);
  read_tradeoff(rd, root, st);
  read_optimizer(rd, root, st);
  read_penalty(rd, root, st);
  check_feasible(rd, st);
  read_output(rd, root, st);
  return st;
}

}  // namespace optimize
