// The designs of the paper (or any study's cases) a study compares with.
#include <filesystem>
#include <set>
#include <fmt/format.h>
#include "geometry/baffle.hpp"
#include "studies/study_file.hpp"
#include "study_reader.hpp"

namespace optimize::detail {

namespace fs = std::filesystem;

namespace {

// Case n of study cs (key: where it is listed), but for whether it is re-run fine.
CompareCase read_case(const Reader& rd, const ScenePlan& plan, const studies::Study& cs, const YAML::Node& n,
                      const std::string& key) {
  CompareCase cc;
  cc.name = rd.text(n, key);
  YAML::Node doc;
  try {
    doc = studies::case_document(cs, cc.name);
  } catch (const geometry::InputError& e) {
    rd.fail(fmt::format("{} = '{}': {}", key, cc.name, e.what()));
  }
  cc.baffles = doc["baffles"] ? YAML::Clone(doc["baffles"]) : YAML::Node(YAML::NodeType::Sequence);
  if (!cc.baffles.IsSequence() || cc.baffles.size() == 0)
    rd.fail(fmt::format("{} = '{}': the case has no baffles to compare with", key, cc.name));
  cc.family = cc.baffles.size() == 1 && cc.baffles[0]["type"] ? cc.baffles[0]["type"].Scalar() : "mixed";
  // Plates (for the material) from a parse at a dx fine enough for any
  // plate: a design too thin for the search dx is still a layout, and its
  // evaluation records that it cannot be represented there.
  try {
    // The plates as designed, not their stand-ins.
    YAML::Node doc = plan.document(Fidelity::search, 0);
    doc["resolution"]["dx"] = 0.001;
    doc["time"]["dt"] = "adaptive";
    const geometry::Scene parsed =
        geometry::with_baffles(geometry::parse_scene(doc, plan.base_dir), geometry::read_baffles(cc.baffles));
    cc.layout = given_layout(cc.family, cc.baffles, parsed);
  } catch (const geometry::SceneError& e) {
    rd.fail(fmt::format("{} = '{}': its baffles do not fit this study's scene: {}", key, cc.name, e.what()));
  }
  cc.layout.family = cc.family;
  return cc;
}

}  // namespace

// The designs to compare with (before constraints: a budget may name one).
void read_compare(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  const ScenePlan& plan = st.plan;
  const fs::path dir = fs::absolute(st.file).parent_path();
  if (root["compare"]) {
    const YAML::Node c = root["compare"];
    rd.keys(c, "compare", {"study", "cases", "fine_cases"});
    if (!c["study"] || !c["cases"]) rd.fail("compare: needs 'study' (a study file) and 'cases' (a list of its cases)");
    const std::string stext = rd.text(c["study"], "compare.study");
    fs::path sfile = stext;
    if (sfile.is_relative()) sfile = dir / sfile;
    studies::Study cs;
    try {
      cs = studies::load_study(sfile);
    } catch (const geometry::InputError& e) {
      rd.fail(fmt::format("compare.study = '{}': {}", stext, e.what()));
    }
    if (!c["cases"].IsSequence()) rd.fail(fmt::format("compare.cases = {}: expected a list of case names", Reader::show(c["cases"])));
    std::set<std::string> fine_set;
    const bool fine_given = static_cast<bool>(c["fine_cases"]);
    if (fine_given) {
      if (!c["fine_cases"].IsSequence())
        rd.fail(fmt::format("compare.fine_cases = {}: expected a list of case names", Reader::show(c["fine_cases"])));
      for (std::size_t k = 0; k < c["fine_cases"].size(); ++k)
        fine_set.insert(rd.text(c["fine_cases"][k], fmt::format("compare.fine_cases[{}]", k)));
    }
    for (std::size_t k = 0; k < c["cases"].size(); ++k) {
      CompareCase cc = read_case(rd, plan, cs, c["cases"][k], fmt::format("compare.cases[{}]", k));
      cc.fine = plan.fine_dx > 0 && (!fine_given || fine_set.count(cc.name));
      st.compare.push_back(std::move(cc));
    }
    for (const auto& n : fine_set)
      if (std::none_of(st.compare.begin(), st.compare.end(), [&](const CompareCase& x) { return x.name == n; }))
        rd.fail(fmt::format("compare.fine_cases: '{}' is not in compare.cases", n));
  }
}

}  // namespace optimize::detail
