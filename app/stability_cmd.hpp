#pragma once
#include <string>
#include <vector>

namespace CLI { class App; }

namespace slosh {

// slosh stability: the stiff and extreme scenes of the stability suite.
struct StabilityArgs {
  std::string study, out;
  std::vector<std::string> overrides;
  double dx = 0.0, end_cap = 0.0;
  bool tiny = false, no_progress = false;
};

void add_stability_options(CLI::App& sub, StabilityArgs& a);
int cmd_stability(const StabilityArgs& a);

}  // namespace slosh
