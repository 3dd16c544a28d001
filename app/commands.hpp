#pragma once
#include <filesystem>
#include <string>
#include <vector>
#include "geometry/layout.hpp"
#include "geometry/scene.hpp"

namespace studies {
struct Study;
}

namespace slosh {

struct RunArgs {
  std::string scene, out, case_name;
  std::vector<std::string> overrides;
  int replicas = 0;  // 0: as the scene says (ensemble.replicas)
  bool no_progress = false;
};
int cmd_run(const RunArgs& a);

struct ValidateArgs {
  std::string scene, out = "out/case01", plot;
  std::vector<std::string> overrides;
  bool reuse = false;
};
int cmd_validate(const ValidateArgs& a);

// A scene file, or one case of a study file, with key=value overrides applied.
geometry::Scene load_scene_or_case(const std::string& file, const std::string& case_name,
                                   const std::vector<std::string>& overrides);

// The same as an unparsed YAML document, and the folder its relative paths
// resolve from: what a worker rank is sent to run it (studies/cluster.hpp).
struct SceneDocument {
  std::string text, base_dir;
};
SceneDocument scene_document_or_case(const std::string& file, const std::string& case_name,
                                     const std::vector<std::string>& overrides);

// --replicas N, as the scene key it stands for (ensemble.replicas; none for 0).
std::vector<std::string> with_replicas(std::vector<std::string> overrides, int replicas);

// Pictures for reports (slosh draw's two kinds): a scene's layout to scale,
// and a particle snapshot (.vtp or particle .csv) coloured by pressure
// (prange "lo:hi" in Pa, or "" for 0 to the maximum). Each returns what its
// caption needs: the plates' material, the snapshot's time (NaN if unknown).
// `fillings`: other still-water levels (name, depth in m) drawn as dashed
// lines on the same layout: the conditions a design is judged under.
geometry::Material draw_layout_png(const geometry::Scene& scene, const std::filesystem::path& out, int width = 1400,
                                   bool particles = false,
                                   const std::vector<std::pair<std::string, double>>& fillings = {});
// The still-water levels of a study design's conditions (empty for a scene,
// a study without conditions or one that keeps the filling), in the study's order.
std::vector<std::pair<std::string, double>> condition_fillings(const studies::Study& study, const std::string& design);
double draw_snapshot_png(const std::filesystem::path& snapshot, const std::filesystem::path& out, int width = 1400,
                         const std::string& prange = "", const std::string& title = "");

// Source tree root (for default scene paths), from SLOSH_ROOT or the build.
std::string source_root();

}  // namespace slosh
