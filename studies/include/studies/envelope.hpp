#pragma once
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>
#include <nlohmann/json.hpp>
#include "studies/study_file.hpp"

// The service envelope of a study with conditions (issue 31, docs/envelope.md):
// each design's mean impact peaks under each condition divided by the bare
// tank's under the same condition, scored and combined the way the optimizer
// scores a design (optimize/objective.hpp): the weighted mean of the term
// ratios per condition, then the conditions' weighted mean or their worst.
//
//   envelope:
//     bare: case06                     the case without baffles
//     terms: {P1: 1, right: 1, left: 1, bottom: 1}
//     combine: weighted                weighted | worst | design (which one ranks)
//
// A run with an irregular motion is measured by its extreme-value design
// load instead of its mean impact peak: the GPD most probable maximum of
// each term (docs/extremes.md; its realisations' MPMs averaged). `design`
// ranks by the design value: the largest ratio of any term's load, design
// over bare tank, over every condition.
//     peaks: filtered                  filtered | raw (docs/peaks.md)
//     screen: {below: 0.2, damping: 0.05}   optional: skip conditions the linear theory says excite little
namespace studies {

// The linear theory's look at a condition before any SPH run, of the bare
// tank under a regular roll with a modal damping ratio that keeps resonance
// finite (a screening device, not the tank's damping): the steady run-up at
// the right wall (the still-water point's pressure amplitude over rho g, m)
// and the largest steady right-wall force less the hydrostatic one (N/m),
// which is what the screen ranks by, since the envelope scores wall loads.
// NaN for a motion the theory does not take (sway, irregular, none): such a
// condition is always run.
struct LinearLook {
  double run_up = NAN, wall_force = NAN;
};
LinearLook linear_look(const geometry::Scene& bare, double damping);

struct ConditionScreen {
  std::string condition;
  double run_up = NAN, wall_force = NAN;
  double fraction = 1.0;    // of the largest wall force
  bool kept = true;
};

struct EnvelopeSpec {
  std::string bare;
  std::vector<std::pair<std::string, double>> terms;
  std::string combine = "weighted";
  std::string peaks = "filtered";
  // envelope.screen: conditions whose linear wall force is below `below` x the largest
  // are not run (their cells say so). below 0: every condition runs.
  double screen_below = 0.0, screen_damping = 0.05;
  std::vector<ConditionScreen> screen;   // per condition, when screened
  bool kept(const std::string& condition) const;
};

// The study's envelope section, checked against its cases and conditions: the
// bare case exists and has no baffles, each term is a probe or a wall load,
// and no probe term lies above the still water of any condition (its bare
// tank would have nothing to normalise by). With envelope.screen, the linear
// theory's run-up of every condition is computed here (bare scenes parsed).
// Throws StudyFileError.
std::optional<EnvelopeSpec> read_envelope(const Study& study);

struct EnvelopeCell {
  std::string condition;
  std::optional<double> score;                        // none: a run missing or unstable
  std::vector<std::pair<std::string, double>> ratios;  // term -> design / bare
  int samples = 0;                                     // runs (replicas) behind the design's value
  bool extreme = false;                                // the ratios are of extreme-value design loads (irregular runs)
  std::string missing;                                 // why there is no score
};

struct EnvelopeDesign {
  std::string name;
  std::vector<EnvelopeCell> cells;           // one per condition, in the study's order
  std::optional<double> weighted, worst;     // over the conditions; none unless every cell has a score
  std::string worst_condition;               // where it helps least
  std::optional<double> design_value;        // the largest single-term ratio over the conditions
  std::string design_value_at;               // "condition/term" of it
  bool above_bare = false;                   // some condition scores above 1, or a term ratio above 1
};

struct EnvelopeCondition {
  std::string name;
  double weight = 1, depth = 0, filling = 0, omega = 0, omega_1 = 0;
  std::string motion_type;
  std::optional<double> run_up, wall_force, screen_fraction;  // the linear screen's, when screened
  bool kept = true;
};

struct EnvelopeTable {
  EnvelopeSpec spec;
  std::vector<EnvelopeCondition> conditions;
  std::vector<EnvelopeDesign> designs;       // every case but the bare one
  std::vector<std::string> best;             // per condition: the design with the lowest score ("" if none)
};

// The table from the study folder's runs (DIR/<case>/summary.json, or the
// replicas DIR/<case>.rNN/: their mean peaks averaged first).
EnvelopeTable envelope_table(const Study& study, const EnvelopeSpec& spec, const std::filesystem::path& dir);

// envelope.json and envelope.csv in dir (one writer), and its reader.
void write_envelope(const EnvelopeTable& table, const std::filesystem::path& dir);
nlohmann::ordered_json envelope_json(const EnvelopeTable& table);

}  // namespace studies
