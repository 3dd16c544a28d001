#pragma once
#include <string>
#include <vector>

namespace CLI { class App; }

namespace slosh {

// slosh draw: a scene's layout to scale (tank, baffles, fluid, probes, with
// dimensions), or a particle snapshot coloured by pressure. Drawn by gnuplot.
struct DrawArgs {
  std::string scene, out, case_name, snapshot;
  std::vector<std::string> overrides;
  bool particles = false;      // layout: overlay the built particles and baffle load points
  int width = 1400;            // pixels
  std::string prange;          // snapshot: colour range "lo:hi" in Pa (default: 0 to the maximum)
};

// Adds the options of `slosh draw` to its subcommand.
void add_draw_options(CLI::App& sub, DrawArgs& a);
int cmd_draw(const DrawArgs& a);

}  // namespace slosh
