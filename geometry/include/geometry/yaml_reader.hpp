#pragma once
#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>
#include <yaml-cpp/yaml.h>
#include "geometry/input_error.hpp"

// Reading the YAML input files (scenes, study files, optimization studies)
// with one error style. Every problem is one line,
//   <source>: <key.path> = <value>: <what is wrong>
// (source: "scene", or the file), so a user can find the offending line
// without reading a stack of context.
namespace geometry {

// Key paths as messages show them: "tank.length", "probes[0]", and "key" at the top level.
std::string key_path(const std::string& path, const std::string& key);
std::string item_path(const std::string& path, std::size_t index);

// A node as the user wrote it, shortened: 'text' for a scalar, flow style for
// a map or a list, "(empty)" for none.
std::string shown(const YAML::Node& node);
// A number as messages show it: the shortest text that reads back the same.
std::string shown(double value);

// A name that is safe as a file name and a CSV column: non-empty, letters,
// digits, '_', '-' and '.' only (baffles, studies, conditions).
bool plain_name(std::string_view name);

class YamlReader {
 public:
  // Throws the caller's error type with the finished one-line message.
  using Raise = void (*)(const std::string& message);
  // Whether "unknown key" messages list the keys that are allowed.
  enum class AllowedKeys { unlisted, listed };

  YamlReader(std::string source, Raise raise, AllowedKeys allowed_keys = AllowedKeys::unlisted);

  [[noreturn]] void fail(std::string message) const;
  [[noreturn]] void bad_type(const std::string& path, const YAML::Node& node, std::string_view expected) const;
  [[noreturn]] void bad_value(const std::string& path, double value, std::string_view why) const;

  // The document of a file; a missing file or a syntax error (with its line
  // and column) is one of this reader's errors.
  YAML::Node load_file(const std::filesystem::path& file) const;

  // Scalars. Numbers are read locale-independently and whole (no octal
  // surprise for "010"), and must be finite; an integer is a number with no
  // fraction that fits an int.
  double number(const YAML::Node& node, const std::string& path) const;
  int integer(const YAML::Node& node, const std::string& path) const;
  bool boolean(const YAML::Node& node, const std::string& path) const;
  std::string string(const YAML::Node& node, const std::string& path) const;
  std::string name(const YAML::Node& node, const std::string& path) const;  // a string, not blank
  std::string word(const YAML::Node& node, const std::string& path, const std::vector<std::string>& allowed) const;
  YAML::Node sequence(const YAML::Node& node, const std::string& path) const;

  // Range checks of a value read at path.
  void positive(const std::string& path, double value, bool zero_ok = false) const;  // > 0, or >= 0

  // A map whose keys are all in `allowed`, each once.
  void check_keys(const YAML::Node& node, const std::string& path, std::initializer_list<const char*> allowed) const;

 private:
  std::string source_;
  Raise raise_;
  AllowedKeys allowed_keys_;
};

// One map of a document with a closed set of keys, checked on construction
// (unknown and duplicate keys are errors). get() of an absent key is an
// undefined node.
class YamlMap {
 public:
  YamlMap(const YamlReader& reader, const YAML::Node& node, std::string path, std::initializer_list<const char*> allowed);

  bool has(const char* key) const { return static_cast<bool>(node_[key]); }
  YAML::Node get(const char* key) const { return node_[key]; }
  std::string path(const char* key) const { return key_path(path_, key); }
  const std::string& path() const { return path_; }
  const YamlReader& reader() const { return *reader_; }

  // A key that must be there: "<path>: missing '<key>'" otherwise.
  YAML::Node required(const char* key) const;

  // Reads key into out when present; out keeps its default otherwise.
  void read(const char* key, double& out) const;
  void read(const char* key, int& out) const;
  void read(const char* key, bool& out) const;
  void read(const char* key, std::string& out) const;

 private:
  const YamlReader* reader_;
  YAML::Node node_;
  std::string path_;
};

}  // namespace geometry
