#pragma once
#include <map>
#include <string>
#include <vector>

// The objective: a weighted sum of measured quantities, each divided by the
// same quantity for the tank without baffles under the same excitation, so
// that the bare tank scores 1 (docs/optimize.md). Several excitations combine
// as a weighted mean or as the worst case.
namespace optimize {

// Measured quantities of one evaluation, keyed "EXCITATION/QUANTITY"
// (e.g. "resonance/P1", "resonance/right"). Ordered, so journal text is stable.
using Parts = std::map<std::string, double>;

struct Term {
  std::string quantity;    // a probe name, a wall load (left, right, bottom, top), baffle_fx or baffle_fy
  double weight = 1.0;
  std::string normaliser;  // the bare-tank quantity it is divided by (itself, except for baffle loads)
};

struct Excitation {
  std::string name;
  double weight = 1.0;
};

struct ObjectiveSpec {
  std::vector<Term> terms;
  std::vector<Excitation> excitations;
  std::string combine = "weighted";  // weighted | worst | design (the largest single load ratio over the excitations)
};

struct Score {
  double value = 0.0;
  std::map<std::string, double> ratios;        // "EXCITATION/QUANTITY" -> design / bare
  std::map<std::string, double> per_excitation;
};

// Throws std::runtime_error naming the part when a quantity is missing or the
// bare tank's value is not positive (it could not normalise).
Score score(const ObjectiveSpec& spec, const Parts& design, const Parts& bare);

// The parts the objective reads from a design and from the bare tank.
std::vector<std::string> design_parts(const ObjectiveSpec& spec);
std::vector<std::string> bare_parts(const ObjectiveSpec& spec);

}  // namespace optimize
