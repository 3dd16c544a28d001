#include "studies/study_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>

namespace studies {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(std::string msg) {
  std::replace(msg.begin(), msg.end(), '\n', ' ');
  std::replace(msg.begin(), msg.end(), '\r', ' ');
  throw geometry::SceneError("study: " + msg);
}

YAML::Node load_yaml(const fs::path& file) {
  try {
    return YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    fail(fmt::format("cannot open '{}'", file.string()));
  } catch (const YAML::Exception& e) {
    fail(fmt::format("{}:{}:{}: YAML syntax error: {}", file.string(), e.mark.line + 1, e.mark.column + 1, e.msg));
  }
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
  const YAML::Node root = load_yaml(file);
  if (!root.IsMap()) fail(fmt::format("{}: expected a map with 'study', 'base' and 'cases'", file.string()));
  Study st;
  st.file = file;
  for (const auto& kv : root) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    if (key != "study" && key != "description" && key != "base" && key != "cases")
      fail(fmt::format("{}: unknown key '{}' (study, description, base, cases)", file.string(), key));
  }
  for (const char* key : {"study", "base", "cases"})
    if (!root[key]) fail(fmt::format("{}: missing '{}'", file.string(), key));
  if (!root["study"].IsScalar() || root["study"].Scalar().empty())
    fail(fmt::format("{}: study must be a name", file.string()));
  st.name = root["study"].Scalar();
  if (root["description"]) {
    if (!root["description"].IsScalar()) fail(fmt::format("{}: description must be text", file.string()));
    st.description = root["description"].Scalar();
  }
  st.base = root["base"];
  if (!st.base.IsMap()) fail(fmt::format("{}: base must be a map (a scene)", file.string()));
  const YAML::Node cases = root["cases"];
  if (!cases.IsMap() || cases.size() == 0)
    fail(fmt::format("{}: cases must be a non-empty map of case name -> variation", file.string()));
  for (const auto& kv : cases) {
    if (!kv.first.IsScalar() || kv.first.Scalar().empty())
      fail(fmt::format("{}: case names must be plain names", file.string()));
    const std::string name = kv.first.Scalar();
    if (name.find('/') != std::string::npos || name.find('\\') != std::string::npos)
      fail(fmt::format("{}: case '{}': a case name must not contain a path separator", file.string(), name));
    if (std::find(st.case_names.begin(), st.case_names.end(), name) != st.case_names.end())
      fail(fmt::format("{}: case '{}' is listed twice", file.string(), name));
    const YAML::Node v = kv.second;
    if (!v.IsNull() && !v.IsMap())
      fail(fmt::format("{}: case '{}' must be a map of the keys it changes ({{}} for the base as it is)",
                       file.string(), name));
    st.case_names.push_back(name);
    st.cases.push_back(v);
  }
  return st;
}

YAML::Node case_document(const Study& st, const std::string& case_name) {
  const auto it = std::find(st.case_names.begin(), st.case_names.end(), case_name);
  if (it == st.case_names.end())
    fail(fmt::format("{}: no case '{}' in study {} (cases: {})", st.file.string(), case_name, st.name, available(st)));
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

bool is_study_file(const fs::path& file) {
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    return root.IsMap() && static_cast<bool>(root["study"]);
  } catch (const YAML::Exception&) {
    return false;
  }
}

}  // namespace studies
