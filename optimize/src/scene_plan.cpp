// How the scene of a design is made (ScenePlan): the base scene with the
// fidelity's and the excitation's keys, the baffles as run laid out into it.
#include "optimize/study.hpp"

#include <fmt/format.h>
#include "geometry/baffle.hpp"
#include "geometry/layout.hpp"
#include "studies/study_file.hpp"

namespace optimize {

YAML::Node ScenePlan::document(Fidelity f, std::size_t e) const {
  const YAML::Node& level = f == Fidelity::search ? search_scene : fine_scene;
  YAML::Node over = level && level.IsMap() ? YAML::Clone(level) : YAML::Node(YAML::NodeType::Map);
  over["name"] = name + "-" + excitation_names.at(e);
  over["resolution"]["dx"] = fmt::format("{}", dx(f));
  const YAML::Node& t = f == Fidelity::search ? search_time : fine_time;
  if (t && t.IsMap() && t.size() > 0) over["time"] = YAML::Clone(t);
  const YAML::Node& m = excitation_motion.at(e);
  if (m && m.IsMap() && m.size() > 0) over["motion"] = YAML::Clone(m);
  if (e < excitation_fluid.size() && excitation_fluid[e] && excitation_fluid[e].IsMap() && excitation_fluid[e].size() > 0)
    over["fluid"] = YAML::Clone(excitation_fluid[e]);
  return studies::merge_documents(base, over);
}

std::vector<geometry::BaffleSpec> ScenePlan::as_run(std::vector<geometry::BaffleSpec> baffles, Fidelity f) const {
  if (min_layers <= 0) return baffles;
  const double t_run = min_layers * dx(f);
  // 'thinnest' is thin by request: it stays.
  auto thicken = [&](std::optional<geometry::Thickness>& t, double given_default) {
    if (t && t->thinnest) return;
    if ((t ? t->value : given_default) < t_run) t = geometry::Thickness{t_run};
  };
  for (geometry::BaffleSpec& b : baffles) {
    thicken(b.thickness, geometry::kPlateThickness);
    if (b.top_thickness) thicken(b.top_thickness, geometry::kPlateThickness);
    if (b.plates)
      for (geometry::LinePlate& p : *b.plates)
        if (p.thickness && *p.thickness < t_run) p.thickness = t_run;
  }
  return baffles;
}

geometry::Scene ScenePlan::scene(const std::vector<geometry::BaffleSpec>& baffles, Fidelity f, std::size_t e) const {
  return geometry::with_baffles(geometry::parse_scene(document(f, e), base_dir), as_run(baffles, f));
}

YAML::Node ScenePlan::scene_document(const std::vector<geometry::BaffleSpec>& baffles, Fidelity f, std::size_t e) const {
  YAML::Node doc = document(f, e);
  if (!baffles.empty()) {
    YAML::Node list = geometry::baffles_yaml(as_run(baffles, f));
    list.SetStyle(YAML::EmitterStyle::Flow);
    doc["baffles"] = list;
  }
  return doc;
}

}  // namespace optimize
