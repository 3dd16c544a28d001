#pragma once
#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include "optimize/evaluator.hpp"
#include "optimize/study.hpp"
#include "studies/run.hpp"

// The production evaluator: each design is a scene (ScenePlan), run in
// process with studies::run_scene, and measured by the mean impact peaks of
// docs/peaks.md.
namespace optimize {

using SceneRunner = std::function<studies::RunResult(const geometry::Scene&, const studies::RunOptions&)>;

class SphEvaluator : public Evaluator {
 public:
  // runs_dir: where run folders go (empty: none); keep: "none", "fine" or "all".
  // runner: studies::run_scene unless a test substitutes one.
  SphEvaluator(const ScenePlan& plan, bool filtered, std::filesystem::path runs_dir, std::string keep,
               SceneRunner runner = {});

  std::string resolve(const Layout& layout, Fidelity f) override;
  Outcome evaluate(const Layout& layout, Fidelity f) override;
  double relative_cost(Fidelity f) const override;

  int solver_calls() const { return solver_calls_.load(); }

 private:
  // One solver run of an evaluation: an excitation's scene, or one member of it.
  struct PlannedRun {
    std::size_t excitation = 0;
    geometry::Scene scene;
    std::string hash;
    studies::RunOptions ro;
  };
  // The runs, in order, until the first that does not complete (serially);
  // under MPI all of them at once over the ranks (docs/cluster.md).
  std::vector<studies::RunResult> run_planned(const Layout& layout, Fidelity f, const std::vector<PlannedRun>& plan);
  // A copy: evaluations of several searches may run at once
  // (cluster::concurrently), and the plan and the cache are read under mu_.
  std::vector<geometry::Scene> scenes(const Layout& layout, Fidelity f);
  const ScenePlan& plan_;
  bool filtered_;
  std::filesystem::path runs_dir_;
  std::string keep_;
  SceneRunner runner_;
  std::string cached_for_;
  std::vector<geometry::Scene> cached_;
  std::atomic<int> solver_calls_{0};
  std::mutex mu_;  // plan_ (its YAML documents) and the scene cache
  double fine_cost_ = 1.0;
};

// The quantities of one completed run, as the objective reads them:
// "EXCITATION/NAME" for every probe (Pa), every tank wall load (left, right,
// bottom, top; N/m), and baffle_fx / baffle_fy (N/m: the sum over baffles of
// the mean impact peak of |fx| and |fy|, which change sign every half period).
// Mean impact peaks of the low-pass filtered histories when `filtered`, of
// the raw ones otherwise. A history with no impact peak (a quiet record)
// counts its largest value after T/4 instead, and says so in notes.
// When a kept run's particle snapshot for reports is taken: 3T/4 into the
// last whole period the run reaches (the paper's phase of Figures 6-10,
// 3T + 3T/4, needs 3.75 T of simulated time; a 3.2 T search run gets
// 2T + 3T/4). 0 when the scene has no period or is shorter than 3T/4.
double phase_snapshot_time(const geometry::Scene& scene);

Parts measure_run(const studies::RunResult& r, const geometry::Scene& scene, const std::string& excitation,
                  bool filtered, std::vector<std::string>& notes);

}  // namespace optimize
