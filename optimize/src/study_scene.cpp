// The study's base scene, its two fidelities (resolution, time and scene
// keys) and the check of the bare tank at both.
#include <filesystem>
#include <fmt/format.h>
#include "geometry/layout.hpp"
#include "studies/run.hpp"
#include "studies/study_file.hpp"
#include "study_reader.hpp"

namespace optimize::detail {

namespace fs = std::filesystem;

// The base scene: the scene every design is put into.
void read_base(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  const fs::path dir = fs::absolute(st.file).parent_path();
  ScenePlan& plan = st.plan;
  plan.name = st.name;
  plan.base_dir = dir;
  if (!root["base"] || !root["base"].IsMap()) rd.fail("base: missing or not a map (the scene every design is put into)");
  YAML::Node base = YAML::Clone(root["base"]);
  if (base["from"]) {
    const std::string from_text = rd.text(base["from"], "base.from");
    fs::path from = from_text;
    if (from.is_relative()) from = dir / from;
    std::error_code ec;
    if (!fs::is_regular_file(from, ec)) rd.fail(fmt::format("base.from = '{}': file not found ({})", from_text, from.string()));
    YAML::Node doc;
    try {
      if (studies::is_study_file(from)) {
        if (!base["case"]) rd.fail(fmt::format("base.from = '{}' is a study file: give base.case", from_text));
        const studies::Study s = studies::load_study(from);
        doc = studies::case_document(s, rd.text(base["case"], "base.case"));
      } else {
        if (base["case"]) rd.fail(fmt::format("base.case: '{}' is a scene file, not a study", from_text));
        doc = YAML::LoadFile(from.string());
      }
    } catch (const geometry::InputError& e) {
      rd.fail(fmt::format("base.from = '{}': {}", from_text, e.what()));
    } catch (const YAML::Exception& e) {
      rd.fail(fmt::format("base.from = '{}': {}", from_text, e.msg));
    }
    base.remove("from");
    base.remove("case");
    base = studies::merge_documents(doc, base);
    plan.base_dir = fs::absolute(from).parent_path();
  }
  base.remove("baffles");  // each design brings its own
  base.remove("name");
  // Snapshots cost time and disk and no evaluation reads them; best.yaml gets
  // the base's output keys back.
  st.run_output = base["output"] ? YAML::Clone(base["output"]) : YAML::Node();
  base["output"]["snapshot_every"] = 0;
  plan.base = base;
}

void read_resolution(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  ScenePlan& plan = st.plan;
  if (root["resolution"]) {
    const YAML::Node r = root["resolution"];
    rd.keys(r, "resolution", {"dx", "fine_dx", "rerun_best", "min_layers"});
    if (r["min_layers"]) plan.min_layers = rd.integer(r["min_layers"], "resolution.min_layers");
    if (r["dx"]) plan.search_dx = rd.number(r["dx"], "resolution.dx");
    if (r["fine_dx"] && !r["fine_dx"].IsNull()) plan.fine_dx = rd.number(r["fine_dx"], "resolution.fine_dx");
    if (r["rerun_best"]) st.rerun_best = rd.integer(r["rerun_best"], "resolution.rerun_best");
  }
  if (plan.search_dx == 0.0) {
    const YAML::Node bd = plan.base["resolution"]["dx"];
    plan.search_dx = bd ? rd.number(bd, "base.resolution.dx") : geometry::Scene{}.dx;
  }
  rd.positive(plan.search_dx, "resolution.dx");
  if (plan.fine_dx != 0.0) {
    rd.positive(plan.fine_dx, "resolution.fine_dx");
    if (plan.fine_dx >= plan.search_dx)
      rd.fail(fmt::format("resolution.fine_dx = {}: not finer than the search dx {}", plan.fine_dx, plan.search_dx));
  }
  if (plan.min_layers < 0 || plan.min_layers > 20)
    rd.fail(fmt::format("resolution.min_layers = {}: must be in 0 .. 20", plan.min_layers));
  if (st.rerun_best < 0) rd.fail(fmt::format("resolution.rerun_best = {}: must be >= 0", st.rerun_best));
  if (plan.fine_dx == 0.0) st.rerun_best = 0;
}

// The time and scene keys of each fidelity.
void read_levels(const Reader& rd, const YAML::Node& root, ScenePlan& plan) {
  for (const char* k : {"time", "fine_time"})
    if (root[k] && !root[k].IsMap()) rd.fail(fmt::format("{} = {}: expected a map of scene time keys", k, Reader::show(root[k])));
  for (const char* k : {"search_scene", "fine_scene"}) {
    const YAML::Node n = root[k];
    if (!n) continue;
    if (!n.IsMap()) rd.fail(fmt::format("{} = {}: expected a map of scene keys", k, Reader::show(n)));
    for (const auto& kv : n)
      for (const char* own : {"resolution", "time", "baffles", "name", "motion"})
        if (kv.first.Scalar() == own)
          rd.fail(fmt::format("{}.{}: set by the study itself (resolution.*, time, fine_time, design, excitations)", k, own));
  }
  plan.search_scene = root["search_scene"] ? YAML::Clone(root["search_scene"]) : YAML::Node(YAML::NodeType::Map);
  plan.fine_scene = root["fine_scene"] ? YAML::Clone(root["fine_scene"]) : YAML::Node(YAML::NodeType::Map);
  plan.search_time = root["time"] ? YAML::Clone(root["time"]) : YAML::Node(YAML::NodeType::Map);
  plan.fine_time = root["fine_time"] ? YAML::Clone(root["fine_time"]) : YAML::Clone(plan.search_time);
}


// The bare tank at both resolutions: the base scene must hold. Returns the
// search scene of the first excitation, and sets the contexts from it.
geometry::Scene check_bare_tank(const Reader& rd, OptimizationStudy& st) {
  const ScenePlan& plan = st.plan;
  geometry::Scene bare;
  for (Fidelity f : {Fidelity::search, Fidelity::fine}) {
    if (f == Fidelity::fine && plan.fine_dx == 0.0) continue;
    for (std::size_t e = 0; e < plan.excitation_names.size(); ++e) {
      geometry::Scene s;
      try {
        s = plan.scene({}, f, e);
      } catch (const geometry::SceneError& err) {
        rd.fail(fmt::format("the base scene at the {} dx ({}), excitation {}: {}", to_string(f),
                            f == Fidelity::search ? plan.search_dx : plan.fine_dx, plan.excitation_names[e], err.what()));
      }
      if (studies::excitation_period(s) <= 0 && s.motion.type != geometry::MotionKind::irregular)
        rd.fail(fmt::format("excitation {}: motion type '{}' has no period; impact peaks are counted per excitation "
                            "period (roll or sway with omega > 0), or scored by its extreme-value design loads (irregular)",
                            plan.excitation_names[e], geometry::to_string(s.motion.type)));
      if (!s.fluid.depth) rd.fail("base: fluid.depth is needed (design heights are fractions of the filling depth)");
      if (f == Fidelity::search && e == 0) {
        bare = s;
        st.context = context_of(s);
        st.context.min_layers = plan.min_layers;
        if (plan.min_layers > 0 && plan.min_layers * s.dx < geometry::min_plate_thickness(s.dx, s.physics.h_factor))
          rd.fail(fmt::format("resolution.min_layers = {}: a stand-in {} spacings thick is thinner than the least "
                              "this dx represents ({:.3g} dx); use at least 3",
                              plan.min_layers, plan.min_layers,
                              geometry::min_plate_thickness(1.0, s.physics.h_factor)));
      }
      if (f == Fidelity::fine && e == 0) {
        st.fine_context = context_of(s);
        st.fine_context.min_layers = plan.min_layers;
      }
    }
  }

  return bare;
}

}  // namespace optimize::detail
