// The scene reader's one-line errors, typed reads and file paths, shared by
// every section (scene_parts.hpp). Every error is a SceneError whose what()
// is one line of the form
//   scene: <key path> = <value>: <what is wrong>
// so a user can find the offending line without reading a stack of context.
#include "scene_parts.hpp"

#include <yaml-cpp/yaml.h>
#include <fmt/format.h>

#include <system_error>

namespace geometry::scene_parts {

[[noreturn]] void raise_scene_error(const std::string& message) { throw SceneError(message); }

const YamlReader& scene_reader() {
  static const YamlReader reader("scene", raise_scene_error);
  return reader;
}

// The section parsers' names for the shared reader (geometry/yaml_reader.hpp).
[[noreturn]] void fail(std::string msg) { scene_reader().fail(std::move(msg)); }
std::string join(const std::string& path, const std::string& key) { return key_path(path, key); }
std::string item(const std::string& path, std::size_t i) { return item_path(path, i); }
std::string num(double v) { return shown(v); }
std::string show(const YAML::Node& n) { return shown(n); }
[[noreturn]] void bad_type(const std::string& path, const YAML::Node& n, const char* expected) {
  scene_reader().bad_type(path, n, expected);
}
[[noreturn]] void bad_value(const std::string& path, double v, const std::string& why) {
  scene_reader().bad_value(path, v, why);
}
double as_double(const YAML::Node& n, const std::string& path) { return scene_reader().number(n, path); }
std::string as_string(const YAML::Node& n, const std::string& path) { return scene_reader().string(n, path); }
std::string as_name(const YAML::Node& n, const std::string& path) { return scene_reader().name(n, path); }
YAML::Node sequence(const YAML::Node& n, const std::string& path) { return scene_reader().sequence(n, path); }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

fs::path resolve(const fs::path& base_dir, const std::string& file) {
  fs::path p(file);
  if (p.is_relative()) p = base_dir / p;
  return fs::absolute(p).lexically_normal();
}

void require_file(const fs::path& p, const std::string& key, const std::string& as_written) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) fail(fmt::format("{} = '{}': file not found ({})", key, as_written, p.string()));
}

}  // namespace geometry::scene_parts
