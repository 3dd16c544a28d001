#pragma once
// The study file's reader and its sections, one file each: the entry and the
// order of the sections (study.cpp), the base scene and the fidelities
// (study_scene.cpp), the excitations and the objective (study_objective.cpp),
// the design spaces and the constraints (study_design.cpp), the compared
// designs (study_compare.cpp), the optimizer and its penalties
// (study_optimizer.cpp) and the trade-off (study_tradeoff.cpp). Internal to
// the optimize library.
#include <algorithm>
#include <cctype>
#include <initializer_list>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>
#include "geometry/scene.hpp"
#include "geometry/yaml_reader.hpp"
#include "optimize/study.hpp"

namespace optimize::detail {

[[noreturn]] inline void raise_study_error(const std::string& message) { throw StudyError(message); }

// The shared reader (geometry/yaml_reader.hpp) under the names the study's
// reading uses. Messages: "<file>: <key> = <value>: <what is wrong>", one line.
class Reader {
 public:
  explicit Reader(std::string file)
      : yaml_(std::move(file), raise_study_error, geometry::YamlReader::AllowedKeys::listed) {}

  [[noreturn]] void fail(std::string msg) const { yaml_.fail(std::move(msg)); }
  static std::string show(const YAML::Node& n) { return geometry::shown(n); }
  void keys(const YAML::Node& n, const std::string& path, std::initializer_list<const char*> allowed) const {
    yaml_.check_keys(n, path, allowed);
  }
  double number(const YAML::Node& n, const std::string& path) const { return yaml_.number(n, path); }
  int integer(const YAML::Node& n, const std::string& path) const { return yaml_.integer(n, path); }
  std::string text(const YAML::Node& n, const std::string& path) const { return yaml_.name(n, path); }
  std::string word(const YAML::Node& n, const std::string& path, const std::vector<std::string>& allowed) const {
    return yaml_.word(n, path, allowed);
  }
  void positive(double v, const std::string& path, bool zero_ok = false) const { yaml_.positive(path, v, zero_ok); }
  const geometry::YamlReader& yaml() const { return yaml_; }

 private:
  geometry::YamlReader yaml_;
};

using geometry::plain_name;

void read_base(const Reader& rd, const YAML::Node& root, OptimizationStudy& st);
void read_resolution(const Reader& rd, const YAML::Node& root, OptimizationStudy& st);
void read_levels(const Reader& rd, const YAML::Node& root, ScenePlan& plan);
geometry::Scene check_bare_tank(const Reader& rd, OptimizationStudy& st);

void read_excitations(const Reader& rd, const YAML::Node& root, OptimizationStudy& st);
// A study whose conditions vary the filling states its designs as steel in
// the tank: no design space in fractions of D, no compared case whose height
// is left to the depth (docs/envelope.md).
void check_fillings(const Reader& rd, const OptimizationStudy& st);
// The linear screen (`screen:`): drops the conditions whose linear wall force
// is below a fraction of the largest, before anything runs.
void screen_conditions(const Reader& rd, const YAML::Node& root, OptimizationStudy& st);
void read_objective(const Reader& rd, const YAML::Node& root, const geometry::Scene& bare, OptimizationStudy& st);

void read_design(const Reader& rd, const YAML::Node& root, OptimizationStudy& st);
void read_constraints(const Reader& rd, const YAML::Node& root, OptimizationStudy& st);
void check_feasible(const Reader& rd, const OptimizationStudy& st);

void read_compare(const Reader& rd, const YAML::Node& root, OptimizationStudy& st);

void read_optimizer(const Reader& rd, const YAML::Node& root, OptimizationStudy& st);
void read_penalty(const Reader& rd, const YAML::Node& root, OptimizationStudy& st);

void read_tradeoff(const Reader& rd, const YAML::Node& root, OptimizationStudy& st);

}  // namespace optimize::detail
