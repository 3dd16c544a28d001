#pragma once
#include <string>
#include <vector>

namespace CLI { class App; }

namespace slosh {

// slosh optimize: the baffle design optimizer (docs/optimize.md).
struct OptimizeArgs {
  std::string study, out;
  std::vector<std::string> overrides;
  bool no_progress = false;
};
void add_optimize_options(CLI::App& cmd, OptimizeArgs& a);
int cmd_optimize(const OptimizeArgs& a);

}  // namespace slosh
