#include "studies/study_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>
#include "geometry/yaml_reader.hpp"

namespace studies {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void raise_study_error(const std::string& message) { throw StudyFileError(message); }

// Messages: "study: <file>: <key> = <value>: <what is wrong>".
geometry::YamlReader reader_of(const fs::path& file) {
  return geometry::YamlReader("study: " + file.string(), raise_study_error, geometry::YamlReader::AllowedKeys::listed);
}

std::string available(const Study& st) { return fmt::format("{}", fmt::join(st.case_names, ", ")); }

}  // namespace

YAML::Node merge_documents(const YAML::Node& base, const YAML::Node& over) {
  if (!over.IsDefined()) return YAML::Clone(base);
  if (!(base.IsDefined() && base.IsMap() && over.IsMap())) return YAML::Clone(over);
  YAML::Node out(YAML::NodeType::Map);
  std::set<std::string> done;
  // Base keys first, in their order, merged with the case's; then the case's new keys.
  for (const auto& kv : base) {
    const std::string key = kv.first.Scalar();
    done.insert(key);
    const YAML::Node o = over[key];
    if (!o.IsDefined()) {
      out[key] = YAML::Clone(kv.second);
    } else if (!o.IsNull()) {
      out[key] = merge_documents(kv.second, o);
    }  // null: removed
  }
  for (const auto& kv : over) {
    const std::string key = kv.first.Scalar();
    if (done.count(key) || kv.second.IsNull()) continue;
    out[key] = YAML::Clone(kv.second);
  }
  return out;
}

Study load_study(const fs::path& file) {
  const YAML::Node root = geometry::YamlReader("study", raise_study_error).load_file(file);
  const geometry::YamlReader rd = reader_of(file);
  if (!root.IsMap()) rd.fail("expected a map with 'study', 'base' and 'cases'");
  const geometry::YamlMap top(rd, root, "", {"study", "description", "base", "cases"});
  for (const char* key : {"study", "base", "cases"}) (void)top.required(key);
  Study st;
  st.file = file;
  st.name = rd.name(top.get("study"), "study");
  top.read("description", st.description);
  st.base = top.get("base");
  if (!st.base.IsMap()) rd.bad_type("base", st.base, "a map (a scene)");
  const YAML::Node cases = top.get("cases");
  if (!cases.IsMap() || cases.size() == 0) rd.bad_type("cases", cases, "a non-empty map of case name -> variation");
  for (const auto& kv : cases) {
    if (!kv.first.IsScalar() || kv.first.Scalar().empty())
      rd.fail(fmt::format("cases: case names must be plain names, got {}", geometry::shown(kv.first)));
    const std::string name = kv.first.Scalar();
    if (name.find('/') != std::string::npos || name.find('\\') != std::string::npos)
      rd.fail(fmt::format("case '{}': a case name must not contain a path separator", name));
    if (std::find(st.case_names.begin(), st.case_names.end(), name) != st.case_names.end())
      rd.fail(fmt::format("case '{}' is listed twice", name));
    const YAML::Node v = kv.second;
    if (!v.IsNull() && !v.IsMap())
      rd.fail(fmt::format("case '{}' must be a map of the keys it changes ({{}} for the base as it is)", name));
    st.case_names.push_back(name);
    st.cases.push_back(v);
  }
  return st;
}

YAML::Node case_document(const Study& st, const std::string& case_name) {
  const auto it = std::find(st.case_names.begin(), st.case_names.end(), case_name);
  if (it == st.case_names.end())
    reader_of(st.file).fail(fmt::format("no case '{}' in study {} (cases: {})", case_name, st.name, available(st)));
  const YAML::Node& v = st.cases[static_cast<std::size_t>(it - st.case_names.begin())];
  YAML::Node doc = v.IsNull() ? YAML::Clone(st.base) : merge_documents(st.base, v);
  doc["name"] = case_name;
  return doc;
}

geometry::Scene load_study_case(const Study& st, const std::string& case_name,
                                const std::vector<std::string>& overrides) {
  YAML::Node doc = case_document(st, case_name);
  try {
    geometry::apply_overrides(doc, overrides);
    return geometry::parse_scene(doc, fs::absolute(st.file).parent_path());
  } catch (const geometry::SceneError& e) {
    throw geometry::SceneError(fmt::format("{} [case {}]: {}", st.file.string(), case_name, e.what()));
  }
}

geometry::Scene load_study_case(const fs::path& file, const std::string& case_name,
                                const std::vector<std::string>& overrides) {
  return load_study_case(load_study(file), case_name, overrides);
}

Study scene_as_study(const fs::path& scene_file, const std::string& name) {
  Study st;
  st.file = scene_file;
  st.name = name;
  st.base = geometry::YamlReader("study", raise_study_error).load_file(scene_file);
  st.case_names = {name};
  st.cases = {YAML::Node(YAML::NodeType::Map)};
  return st;
}

bool is_study_file(const fs::path& file) {
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    return root.IsMap() && static_cast<bool>(root["study"]);
  } catch (const YAML::Exception&) {
    return false;
  }
}

}  // namespace studies
