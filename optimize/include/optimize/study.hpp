#pragma once
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>
#include "geometry/scene.hpp"
#include "optimize/design_space.hpp"
#include "optimize/evaluations.hpp"
#include "optimize/evaluator.hpp"
#include "optimize/objective.hpp"
#include "optimize/search.hpp"

// Optimization study files (studies/optimize/*.yaml, docs/optimize.md): the
// base scene, the resolutions, excitations, objective, design spaces,
// constraints, algorithm and the paper's designs to compare with; and the
// driver that runs one to the end and writes its outputs.
namespace optimize {

// How the scene of a design is made: the base scene with the design's
// baffles, the fidelity's dx and time keys and the excitation's motion keys
// merged onto it. One place, so that the optimizer, its re-runs and best.yaml
// hold the same scene.
struct ScenePlan {
  std::string name;                 // scenes are named "<study>-<excitation>" (the name is in the scene hash)
  YAML::Node base;                  // base scene document, its baffles removed
  std::filesystem::path base_dir;   // relative paths of the base scene resolve here
  double search_dx = 0.0, fine_dx = 0.0;   // fine_dx 0: no re-runs
  YAML::Node search_time, fine_time;       // maps merged onto the base's time
  YAML::Node search_scene, fine_scene;     // scene keys merged onto the base at each fidelity (a coarse model's physics)
  std::vector<std::string> excitation_names;
  std::vector<YAML::Node> excitation_motion;   // maps merged onto the base's motion (may be empty; omega_ratio resolved)
  // Conditions (issue 31, studies/conditions.hpp): the fluid keys an
  // excitation sets (its filling; absent or empty: the base's) and its still
  // water depth as run.
  std::vector<YAML::Node> excitation_fluid;
  std::vector<double> excitation_depth;
  // Stand-in plates: at each dx a plate thinner than min_layers x dx is run
  // that thick, about its centre line (a shelf and a T's top plate keep their
  // top surface, as the geometry layer lays them out). 0: plates as designed.
  // Material and constraints are always those of the design.
  int min_layers = 0;

  double dx(Fidelity f) const { return f == Fidelity::search ? search_dx : fine_dx; }
  // The scene without baffles, as a document.
  YAML::Node document(Fidelity f, std::size_t excitation) const;
  // The baffles as run at f: stand-in thicknesses (min_layers).
  std::vector<geometry::BaffleSpec> as_run(std::vector<geometry::BaffleSpec> baffles, Fidelity f) const;
  // The scene of a design: document() parsed, the baffles as run laid out
  // into it. Throws geometry::SceneError.
  geometry::Scene scene(const std::vector<geometry::BaffleSpec>& baffles, Fidelity f, std::size_t excitation) const;
  // The same scene as a document (best.yaml).
  YAML::Node scene_document(const std::vector<geometry::BaffleSpec>& baffles, Fidelity f, std::size_t excitation) const;
};

// A design of the paper (or any fixed layout) to score beside the optimum.
struct CompareCase {
  std::string name, family;        // family: the baffle type, or "mixed"
  YAML::Node baffles;
  bool fine = true;                // re-run at the fine dx too
  Layout layout;                   // plates from a parse at the finer dx
};

// A trade-off (docs/tradeoff.md): the same study searched under each of
// several material budgets, its designs placed on a material-score plane.
struct Budget {
  std::string label;     // a compared case's name, or the number as given
  double area = 0.0;     // m^2/m
};
struct TradeoffSpec {
  std::vector<Budget> budgets;     // ascending
  // Which designs are re-run at the fine dx: the recommended design of each
  // budget ("budgets"), every design on the front ("front"), or none.
  std::string fine = "budgets";
};

struct OptimizationStudy {
  std::string name, description;
  std::filesystem::path file;
  YAML::Node document;             // the study as run (overrides applied), for DIR/study.yaml
  ScenePlan plan;
  Context context;                 // of the bare tank at the search dx (constraints use it)
  Context fine_context;
  int rerun_best = 3;
  std::string peaks = "filtered";  // filtered | raw
  ObjectiveSpec objective;
  std::vector<DesignSpace> spaces;
  ConstraintSpec constraints;
  LoopOptions optimizer;
  PenaltySpec penalty;
  std::vector<CompareCase> compare;
  std::string keep_runs = "fine";  // none | fine | all: which runs write their folders under DIR/runs
  YAML::Node run_output;           // the base scene's output keys (best.yaml keeps its snapshots)
  std::optional<TradeoffSpec> tradeoff;   // a trade-off study; constraints.material_area is then its largest budget
  // `screen: {below, damping}` (docs/envelope.md): the conditions the linear
  // theory's wall force put below `below` x the largest were dropped before
  // the search; what it said, one line (empty without a screen).
  std::string screen_note;
};

// Read, override (--set key.path=value, as for scenes) and check a study,
// including the scenes of the bare tank at both resolutions and the compared
// designs, before anything is written. Errors are StudyError, one line naming
// the file, the key and the value.
OptimizationStudy load_optimization_study(const std::filesystem::path& file,
                                          const std::vector<std::string>& overrides = {});

// Whether a YAML file is an optimization study (top-level key 'optimization'),
// and whether it is a trade-off (also 'tradeoff').
bool is_optimization_file(const std::filesystem::path& file);
bool is_tradeoff_file(const std::filesystem::path& file);

struct StudyRunOptions {
  std::filesystem::path out;
  std::string command;                                  // the command line, for the outputs' provenance
  bool sync = true;                                     // fsync each journal line
  Evaluator* evaluator = nullptr;                       // default: the SPH evaluator of the study
  std::function<void(const std::string&)> log;          // a line per evaluation and stage
  std::function<void(const std::string&)> status;       // the one-line progress (a terminal redraws it)
};

// Run a study to the end, or resume it from DIR/journal.jsonl, and write
// DIR/best.yaml, DIR/summary.json, DIR/summary.csv. Returns the summary.
nlohmann::json run_study(const OptimizationStudy& study, const StudyRunOptions& opt);

// Run a trade-off study (study.tradeoff set) to the end, or resume it from
// DIR/journal.jsonl: the search under each budget, the compared designs, the
// fine re-runs; writes DIR/front.csv, front.json, designs.csv, summary.json
// and DIR/recommended/<budget>.yaml. Returns front.json's content.
nlohmann::json run_tradeoff(const OptimizationStudy& study, const StudyRunOptions& opt);

}  // namespace optimize
