#pragma once
#include <string>
#include <vector>

namespace CLI { class App; }

namespace slosh {

struct PlotArgs {
  std::vector<std::string> series;
  std::string out, title, xlabel = "t [s]", ylabel, xrange;
};
void add_plot_options(CLI::App& cmd, PlotArgs& a);
int cmd_plot(const PlotArgs& a);

}  // namespace slosh
