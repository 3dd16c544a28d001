#pragma once
// What the optimizer's tests share: an analytic evaluator with a known
// optimum that counts its runs and can kill the process at one of them, the
// paper study it compares with, and the journal read back as JSON.
#include <signal.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "optimize/design_space.hpp"
#include "optimize/evaluator.hpp"
#include "optimize/objective.hpp"

namespace test_support::optimize_support {

using namespace ::optimize;
namespace fs = std::filesystem;
using nlohmann::json;

inline double dim(const Layout& l, const std::string& name) {
  for (const auto& [k, v] : l.dims)  // a family's "height", a given layout's "b0.height"
    if (k == name || (k.size() > name.size() && k.ends_with("." + name))) return v;
  return NAN;
}

// An objective of the layout's dimensions; the bare tank scores `bare`.
// Counts the runs it is asked for, and can stop the process at one of them.
struct Analytic : Evaluator {
  std::function<double(const Layout&, Fidelity)> f;
  std::vector<std::string> quantities = {"base/P1"};
  int runs = 0;
  int kill_at = 0;  // SIGKILL this process at this run (a kill at any moment)
  double max_height = 1e9;  // taller designs are refused as the scene check would
  std::string resolve(const Layout& l, Fidelity) override {
    if (l.family != "bare" && dim(l, "height") > max_height) throw InvalidDesign("scene: taller than the tank allows");
    return l.text();
  }
  Outcome evaluate(const Layout& l, Fidelity fid) override {
    ++runs;
    if (kill_at && runs == kill_at) ::raise(SIGKILL);
    Outcome o;
    o.seconds = 0.001;
    for (const auto& q : quantities) o.parts[q] = l.family == "bare" ? 2.0 : 2.0 * f(l, fid);
    return o;
  }
};

// Height (fraction of D) and position of one vertical plate; the optimum
// without a budget is at 1.3 D, the case-10 budget caps the height at D.
inline double bowl(const Layout& l, Fidelity) {
  const double h = dim(l, "height") / 0.18, x = dim(l, "x");
  return (x - 0.45) * (x - 0.45) / 0.1 + (h - 1.3) * (h - 1.3) + 0.2;
}

inline std::vector<json> journal_lines(const fs::path& p, bool drop_times) {
  std::vector<json> out;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    json j = json::parse(line);
    if (drop_times) {
      j.erase("seconds");
      j.erase("finished");
    }
    out.push_back(j);
  }
  return out;
}

inline const char* const kPaper = R"(
study: paper
base:
  tank: {length: 1.2, height: 0.6}
  fluid: {depth: 0.18}
  resolution: {dx: 0.006}
  motion: {type: roll, amplitude_deg: 8, omega: 3.357}
cases:
  case10: {baffles: [{type: vertical, x: 0.6, height: 0.18, thickness: 0.024}]}
  case11: {baffles: [{type: vertical, x: 0.6, height: 0.144, thickness: 0.024}]}
)";

// The paper's tank at 30% filling as a design context, a one-term objective,
// and the single vertical plate's design space.
inline Context tank() {
  Context c;
  c.L = 1.2;
  c.H = 0.6;
  c.D = 0.18;
  c.dx = 0.006;
  c.probes = {{"P1", 1.17, 0.0}, {"P3", 1.2, 0.15}};
  return c;
}

inline ObjectiveSpec one_term() {
  ObjectiveSpec o;
  o.terms = {{"P1", 1.0, ""}};
  o.excitations = {{"base", 1.0}};
  return o;
}

inline DesignSpace vertical_space() {
  return make_space("vertical", {{"height", 0.3, 1.6, 0.6}, {"x", 0.15, 1.05, 0.8}}, {{"thickness", 0.024}}, "both", {},
                    "design");
}

}  // namespace test_support::optimize_support
