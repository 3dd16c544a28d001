#pragma once
#include <optional>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>
#include "geometry/yaml_reader.hpp"

// Operating conditions (issue 31, docs/envelope.md): a tank is partly filled
// at every level in service, so a design is judged over a list of fillings
// and motions, each with the weight of its share of the operational profile.
// One reader and one resolver serve study files (`slosh study`, every case
// under every condition) and optimization and trade-off files (`conditions`,
// the successor of `excitations`).
//
//   conditions:
//     - {name: f10_r1.0, filling: 0.1, motion: {omega_ratio: 1.0}, weight: 0.1}
//     - {name: f30_w3.357, depth: 0.18, motion: {omega: 3.357}}
//
// `filling` is a fraction of the tank height, `depth` metres; neither keeps
// the scene's own filling. `motion` holds scene motion keys merged onto the
// scene's motion key by key; for a regular roll or sway `omega_ratio` states
// the frequency as a ratio to the first natural frequency at the condition's
// own depth (the linear theory's omega_1 = sqrt(g k tanh(k D)), k = pi / L).
namespace studies {

struct Condition {
  std::string name;
  double weight = 1.0;
  std::optional<double> filling;   // fraction of the tank height
  std::optional<double> depth;     // m
  YAML::Node motion;               // a map (maybe empty); may hold omega_ratio
  std::string where;               // its key path, for messages ("conditions[2]")
  bool changes_filling() const { return filling || depth; }
};

// A list of conditions at `key` (a non-empty sequence; names plain and
// unique, weights positive, filling in (0, 1), depth positive). `allowed`
// names the keys a condition may have (an unknown one is refused in one
// line); `excitations` lists take the same keys as `conditions`.
std::vector<Condition> read_conditions(const geometry::YamlReader& rd, const YAML::Node& list, const std::string& key,
                                       std::initializer_list<const char*> allowed = {"name", "weight", "filling", "depth",
                                                                                     "motion"});

// What a condition is on one scene: its depth, and the first natural
// frequency there.
struct ResolvedCondition {
  double depth = 0.0;        // m
  double filling = 0.0;      // depth over the tank height
  double omega_1 = 0.0;      // rad/s, linear theory at that depth
  double omega = 0.0;        // the motion's frequency (0: none, or irregular)
  std::string motion_type;   // the motion's type after the merge
  YAML::Node keys;           // what it puts onto the scene document: fluid.depth and motion (either may be absent)
};

// The condition against a scene document (the tank, g, the base filling and
// motion are read from it, with the scene's defaults where absent):
// omega_ratio becomes omega. Fails through rd, naming the condition's key, for
// omega_ratio with an irregular or no motion, or beside omega, and a depth
// that is not inside the tank.
ResolvedCondition resolve_condition(const geometry::YamlReader& rd, const Condition& c, const YAML::Node& doc);

// Why a probe term cannot be scored under a condition: the probe at height y
// is above its still water, so the bare tank may not load it. Empty when it
// is wet. `key` is the term's key path (objective.terms.P3, envelope.terms.P3).
std::string dry_probe_problem(const std::string& key, double y, const std::string& condition, double depth);

// The first linear natural frequency of the liquid, rad/s.
double first_natural_frequency(double length, double depth, double g);

}  // namespace studies
