#include "studies/study_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>
#include "geometry/baffle.hpp"
#include "geometry/yaml_reader.hpp"

namespace studies {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void raise_study_error(const std::string& message) { throw StudyFileError(message); }

// Messages: "study: <file>: <key> = <value>: <what is wrong>".
geometry::YamlReader reader_of(const fs::path& file) {
  return geometry::YamlReader("study: " + file.string(), raise_study_error, geometry::YamlReader::AllowedKeys::listed);
}

std::string available(const Study& st) {
  if (st.conditions.empty()) return fmt::format("{}", fmt::join(st.case_names, ", "));
  // A plain loop, not std::views: clang 14 (the fuzz build) cannot compile libstdc++ 12's ranges.
  std::vector<std::string> names;
  for (const Condition& c : st.conditions) names.push_back(c.name);
  return fmt::format("{} (each as <case>@<condition>, conditions {})", fmt::join(st.designs, ", "), fmt::join(names, ", "));
}

// over onto base like merge_documents, but a null of over is kept (not
// applied): the variation is merged onto the base later, where the null
// removes the base's key (a condition's `omega: ~` under an irregular sea).
YAML::Node overlay(const YAML::Node& base, const YAML::Node& over) {
  if (!(base.IsDefined() && base.IsMap() && over.IsDefined() && over.IsMap())) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string key = kv.first.Scalar();
    out[key] = out[key].IsDefined() && out[key].IsMap() && kv.second.IsMap() ? overlay(out[key], kv.second)
                                                                             : YAML::Clone(kv.second);
  }
  return out;
}

// Every case under every condition, design-major: the expanded case's
// variation is the case's with the condition's keys, resolved against the
// case's own scene (its tank, g and motion). Refuses a baffle whose height
// is left to the filling depth when the conditions vary the filling.
void expand_conditions(const geometry::YamlReader& rd, const YAML::Node& list, Study& st) {
  st.conditions = read_conditions(rd, list, "conditions");
  const bool varies = std::any_of(st.conditions.begin(), st.conditions.end(),
                                  [](const Condition& c) { return c.changes_filling(); });
  std::vector<std::string> names;
  std::vector<YAML::Node> cases;
  for (std::size_t d = 0; d < st.designs.size(); ++d) {
    const YAML::Node& v = st.cases[d];
    const YAML::Node doc = v.IsNull() ? YAML::Clone(st.base) : merge_documents(st.base, v);
    if (varies && doc["baffles"] && doc["baffles"].IsSequence()) {
      std::vector<geometry::BaffleSpec> specs;
      try {
        specs = geometry::read_baffles(doc["baffles"]);
      } catch (const geometry::SceneError&) {
        // the scene reader names it when the case resolves
      }
      for (std::size_t b = 0; b < specs.size(); ++b)
        for (const std::string& k : geometry::depth_keys(specs[b]))
          rd.fail(fmt::format("case '{}': baffles[{}].{}: not given, so it is the filling depth, which the conditions "
                              "vary; state it in metres above the bottom",
                              st.designs[d], b, k));
    }
    for (std::size_t c = 0; c < st.conditions.size(); ++c) {
      ResolvedCondition r = resolve_condition(rd, st.conditions[c], doc);
      names.push_back(condition_case_name(st.designs[d], st.conditions[c].name));
      cases.push_back(v.IsNull() ? YAML::Clone(r.keys) : overlay(v, r.keys));
      st.design_of.push_back(d);
      st.condition_of.push_back(c);
      st.resolved.push_back(std::move(r));
    }
  }
  st.case_names = std::move(names);
  st.cases = std::move(cases);
}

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
  const geometry::YamlMap top(rd, root, "", {"study", "description", "base", "cases", "conditions", "envelope"});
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
  st.designs = st.case_names;
  if (top.has("envelope")) {
    st.envelope = top.get("envelope");
    if (!top.has("conditions")) rd.fail("envelope: needs 'conditions' (the fillings and motions each design is judged under)");
  }
  if (top.has("conditions")) expand_conditions(rd, top.get("conditions"), st);
  return st;
}

std::string condition_case_name(const std::string& design, const std::string& condition) {
  return design + "@" + condition;
}

std::vector<std::string> cases_of(const Study& st, const std::string& name) {
  if (st.conditions.empty() || std::find(st.case_names.begin(), st.case_names.end(), name) != st.case_names.end())
    return {name};
  const auto d = std::find(st.designs.begin(), st.designs.end(), name);
  if (d == st.designs.end()) return {name};
  std::vector<std::string> out;
  for (const Condition& c : st.conditions) out.push_back(condition_case_name(name, c.name));
  return out;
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
  st.designs = st.case_names;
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
