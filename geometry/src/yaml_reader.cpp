#include "geometry/yaml_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <system_error>

namespace geometry {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// The whole text as a finite number (from_chars: locale independent).
std::optional<double> finite_number(std::string_view text) {
  std::string_view s = trim(text);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

bool names_a_special_value(std::string_view s) {
  std::string lower(s);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  return lower.find("inf") != std::string::npos || lower.find("nan") != std::string::npos;
}

}  // namespace

std::string key_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string item_path(const std::string& path, std::size_t index) { return fmt::format("{}[{}]", path, index); }

std::string shown(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "(empty)";
  std::string s;
  if (node.IsScalar()) {
    s = "'" + node.Scalar() + "'";
  } else {
    YAML::Emitter e;
    e << YAML::Flow << node;
    s = e.c_str();
  }
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

std::string shown(double value) { return fmt::format("{}", value); }

bool plain_name(std::string_view name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

YamlReader::YamlReader(std::string source, Raise raise, AllowedKeys allowed_keys)
    : source_(std::move(source)), raise_(raise), allowed_keys_(allowed_keys) {}

// One line, always: a stray newline (from yaml-cpp or a file name) would break
// the one-line contract, so it becomes a space.
void YamlReader::fail(std::string message) const {
  std::string line = source_ + ": " + message;
  std::replace(line.begin(), line.end(), '\n', ' ');
  std::replace(line.begin(), line.end(), '\r', ' ');
  raise_(line);
  throw InputError(line);  // a Raise that returned
}

void YamlReader::bad_type(const std::string& path, const YAML::Node& node, std::string_view expected) const {
  fail(fmt::format("{} = {}: expected {}", path, shown(node), expected));
}

void YamlReader::bad_value(const std::string& path, double value, std::string_view why) const {
  fail(fmt::format("{} = {}: {}", path, shown(value), why));
}

YAML::Node YamlReader::load_file(const std::filesystem::path& file) const {
  try {
    return YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    fail(fmt::format("cannot open '{}'", file.string()));
  } catch (const YAML::Exception& e) {
    // yaml-cpp counts lines and columns from 0
    fail(fmt::format("{}:{}:{}: YAML syntax error: {}", file.string(), e.mark.line + 1, e.mark.column + 1, e.msg));
  }
}

double YamlReader::number(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) bad_type(path, node, "a number");
  const std::optional<double> v = finite_number(node.Scalar());
  if (!v) bad_type(path, node, names_a_special_value(node.Scalar()) ? "a finite number" : "a number");
  return *v;
}

int YamlReader::integer(const YAML::Node& node, const std::string& path) const {
  const std::optional<double> v = node.IsScalar() ? finite_number(node.Scalar()) : std::nullopt;
  if (!v || *v != std::floor(*v) || *v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max())
    bad_type(path, node, "an integer");
  return static_cast<int>(*v);
}

bool YamlReader::boolean(const YAML::Node& node, const std::string& path) const {
  bool v = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, v)) bad_type(path, node, "true or false");
  return v;
}

std::string YamlReader::string(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) bad_type(path, node, "a string");
  return node.Scalar();
}

std::string YamlReader::name(const YAML::Node& node, const std::string& path) const {
  std::string s = string(node, path);
  if (trim(s).empty()) fail(fmt::format("{} = '{}': must not be empty", path, s));
  return s;
}

std::string YamlReader::word(const YAML::Node& node, const std::string& path,
                             const std::vector<std::string>& allowed) const {
  std::string v = name(node, path);
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end())
    fail(fmt::format("{} = '{}': expected one of {}", path, v, fmt::join(allowed, ", ")));
  return v;
}

YAML::Node YamlReader::sequence(const YAML::Node& node, const std::string& path) const {
  if (!node.IsSequence()) bad_type(path, node, "a list");
  return node;
}

void YamlReader::positive(const std::string& path, double value, bool zero_ok) const {
  if (zero_ok ? value < 0 : !(value > 0)) bad_value(path, value, zero_ok ? "must be >= 0" : "must be > 0");
}

void YamlReader::check_keys(const YAML::Node& node, const std::string& path,
                            std::initializer_list<const char*> allowed) const {
  const std::string where = path.empty() ? std::string("(top level)") : path;
  if (!node.IsMap()) bad_type(where, node, "a map");
  std::set<std::string> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) fail(fmt::format("{}: keys must be plain names, got {}", where, shown(kv.first)));
    const std::string key = kv.first.Scalar();
    const bool known = std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; });
    if (!known) {
      if (allowed_keys_ == AllowedKeys::listed)
        fail(fmt::format("unknown key '{}' ({})", key_path(path, key), fmt::join(allowed, ", ")));
      fail(fmt::format("unknown key '{}'", key_path(path, key)));
    }
    if (!seen.insert(key).second) fail(fmt::format("duplicate key '{}'", key_path(path, key)));
  }
}

YamlMap::YamlMap(const YamlReader& reader, const YAML::Node& node, std::string path,
                 std::initializer_list<const char*> allowed)
    : reader_(&reader), node_(node), path_(std::move(path)) {
  reader.check_keys(node_, path_, allowed);
}

YAML::Node YamlMap::required(const char* key) const {
  if (!has(key)) reader_->fail(path_.empty() ? fmt::format("missing '{}'", key) : fmt::format("{}: missing '{}'", path_, key));
  return get(key);
}

void YamlMap::read(const char* key, double& out) const {
  if (has(key)) out = reader_->number(get(key), path(key));
}
void YamlMap::read(const char* key, int& out) const {
  if (has(key)) out = reader_->integer(get(key), path(key));
}
void YamlMap::read(const char* key, bool& out) const {
  if (has(key)) out = reader_->boolean(get(key), path(key));
}
void YamlMap::read(const char* key, std::string& out) const {
  if (has(key)) out = reader_->string(get(key), path(key));
}

}  // namespace geometry
