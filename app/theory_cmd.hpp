#pragma once
#include <string>
#include <vector>

namespace CLI { class App; }

namespace slosh {

// slosh theory: linear potential-flow pressures of a rolling scene's probes.
struct TheoryArgs {
  std::string scene, case_name, csv;
  std::vector<std::string> overrides;
  int modes = 60;
};

void add_theory_options(CLI::App& sub, TheoryArgs& a);
int cmd_theory(const TheoryArgs& a);

}  // namespace slosh
