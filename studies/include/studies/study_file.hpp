#pragma once
#include <filesystem>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>
#include "geometry/scene.hpp"
#include "studies/conditions.hpp"

// Study files: a base scene and named variations of it, so that a family of
// cases (the paper's Table 2, Table 4) is written once.
//
//   study: table4
//   description: ...            (optional)
//   base: { ...a full scene... }
//   cases:
//     case06: {}                              the base as it is
//     case10: {baffles: [{type: vertical, x: 0.6, height: 0.18}]}
//
// A case is deep-merged onto the base: maps merge key by key, lists and
// scalars replace, and a null value (~) removes the key. The scene's name is
// the case name. Command-line overrides apply after the merge.
//
// A study may list `conditions` (studies/conditions.hpp, docs/envelope.md):
// every case then runs under each, as the case "<case>@<condition>" (the
// condition's filling and motion merged onto the case), design-major, and
// `--case <case>` selects all of that case's conditions. A case whose baffle
// leaves a height to the filling depth is refused when the conditions vary
// the filling: it would be a different plate at each.
namespace studies {

// A study file that cannot be used (its own structure, or an unknown case):
// one line, "study: <file>: <what is wrong>". A case's scene errors are
// geometry::SceneError.
class StudyFileError : public geometry::InputError {
 public:
  using geometry::InputError::InputError;
};

struct Study {
  std::string name;                     // the 'study' key
  std::string description;
  std::filesystem::path file;           // as given to load_study
  std::vector<std::string> case_names;  // in file order
  YAML::Node base;                      // the base scene document
  std::vector<YAML::Node> cases;        // the variation of each case, parallel to case_names
  // With conditions: the cases as written (the designs), the conditions, and
  // for each entry of case_names its design and condition. Without, designs
  // is case_names and conditions is empty.
  std::vector<std::string> designs;
  std::vector<Condition> conditions;
  std::vector<ResolvedCondition> resolved;  // per entry of case_names, with conditions
  std::vector<std::size_t> design_of, condition_of;
  YAML::Node envelope;                  // the 'envelope' section as written (studies/envelope.hpp reads it)
};

// The case name of a design under a condition.
std::string condition_case_name(const std::string& design, const std::string& condition);

// The entries of case_names a --case name stands for: itself, or with
// conditions every condition of that design. Unknown names are returned as
// they are (case_document names the choices).
std::vector<std::string> cases_of(const Study& study, const std::string& name);

// Read and check a study file's structure (not yet its scenes). Errors are
// StudyFileError.
Study load_study(const std::filesystem::path& file);

// Deep merge of over onto base (a new document; neither input changes).
YAML::Node merge_documents(const YAML::Node& base, const YAML::Node& over);

// The merged scene document of one case (name set to the case name), before
// overrides. An unknown case name throws StudyFileError, listing the available ones.
YAML::Node case_document(const Study& study, const std::string& case_name);

// One case as a validated scene: merged, overrides applied, parsed. Scene
// errors are prefixed with the study file and case.
geometry::Scene load_study_case(const std::filesystem::path& file, const std::string& case_name,
                                const std::vector<std::string>& overrides = {});
geometry::Scene load_study_case(const Study& study, const std::string& case_name,
                                const std::vector<std::string>& overrides = {});

// A scene file as a study of one case, `name`, the scene as it is: how a
// scene's ensemble runs as the members of a study (docs/ensembles.md).
Study scene_as_study(const std::filesystem::path& scene_file, const std::string& name);

// Whether a YAML file is a study (a map with the top-level key 'study')
// rather than a scene. False for a file that cannot be read or parsed.
bool is_study_file(const std::filesystem::path& file);

}  // namespace studies
