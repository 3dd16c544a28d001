#pragma once
#include <string>
#include <vector>

namespace CLI { class App; }

namespace slosh {

// slosh convergence: one scene at several spacings; accuracy against run time.
struct ConvergenceArgs {
  std::string scene, out, case_name;
  std::vector<std::string> overrides;
  std::vector<double> dx = {0.015, 0.01, 0.008, 0.006, 0.005};  // the paper's five spacings
  double adaptive_dx = 0.0;
  bool no_progress = false;
};

void add_convergence_options(CLI::App& sub, ConvergenceArgs& a);
int cmd_convergence(const ConvergenceArgs& a);

}  // namespace slosh
