// What the scene reader's sections share (private to geometry/src): the
// reader's one-line errors and typed reads, and each section parser. Each
// section lives in its own file (scene_*.cpp); parse_scene (scene.cpp) calls
// them in an order where later checks can use earlier values.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/baffle.hpp"
#include "geometry/scene.hpp"
#include "geometry/yaml_reader.hpp"

namespace geometry::scene_parts {

namespace fs = std::filesystem;

const YamlReader& scene_reader();

// The section parsers' names for the shared reader (geometry/yaml_reader.hpp).
[[noreturn]] void fail(std::string msg);
std::string join(const std::string& path, const std::string& key);
std::string item(const std::string& path, std::size_t i);
std::string num(double v);
std::string show(const YAML::Node& n);
[[noreturn]] void bad_type(const std::string& path, const YAML::Node& n, const char* expected);
[[noreturn]] void bad_value(const std::string& path, double v, const std::string& why);
double as_double(const YAML::Node& n, const std::string& path);
std::string as_string(const YAML::Node& n, const std::string& path);
std::string as_name(const YAML::Node& n, const std::string& path);
YAML::Node sequence(const YAML::Node& n, const std::string& path);

// A map section of the scene with a closed set of keys.
class Section : public YamlMap {
 public:
  Section(const YAML::Node& node, std::string path, std::initializer_list<const char*> allowed)
      : YamlMap(scene_reader(), node, std::move(path), allowed) {}
};

std::string_view trim(std::string_view s);
fs::path resolve(const fs::path& base_dir, const std::string& file);
void require_file(const fs::path& p, const std::string& key, const std::string& as_written);

// ---- sections (scene_tank.cpp, scene_numerics.cpp, scene_motion.cpp,
// scene_sensors.cpp, scene_run.cpp, scene_baffles.cpp) ----
void parse_tank(const YAML::Node& n, TankSpec& tank);
void parse_fluid(const YAML::Node* n, const TankSpec& tank, double dx, FluidSpec& fluid);
void parse_resolution(const YAML::Node& n, const TankSpec& tank, double& dx);
void parse_time(const YAML::Node& n, sph::TimeControl& time);
void parse_physics(const YAML::Node& n, sph::Physics& ph);
// The fixed step against the CFL limit; `time` is the document's time section (may be absent).
void check_time_step(const Scene& sc, const YAML::Node& time);
void check_run_size(const Scene& sc);
void parse_motion(const YAML::Node& n, const fs::path& base_dir, const TankSpec& tank, double c0, MotionSpec& m);
// After the output and ensemble sections: the realised irregular record against the run.
void check_irregular(const Scene& sc);
void parse_probes(const YAML::Node& n, const TankSpec& tank, std::vector<ProbeDef>& probes);
void parse_gauges(const YAML::Node& n, const TankSpec& tank, std::vector<GaugeDef>& gauges);
void check_unique_names(const Scene& sc);
void parse_reference(const YAML::Node& n, const fs::path& base_dir, const std::vector<ProbeDef>& probes,
                     std::map<std::string, ReferenceSpec>& refs);
void parse_measurement(const YAML::Node& n, Scene& sc);
void parse_output(const YAML::Node& n, OutputSpec& out);
void parse_ensemble(const YAML::Node& n, Scene& sc);
void parse_health(const YAML::Node& n, Scene& sc);
BaffleSpec read_baffle(const YAML::Node& n, std::size_t i);
// ---- overrides (scene_overrides.cpp) ----
std::vector<std::string> split_key(const std::string& key, const std::string& override_text);
void set_path(YAML::Node node, const std::vector<std::string>& parts, std::size_t i, const YAML::Node& value,
              const std::string& override_text);

}  // namespace geometry::scene_parts
