#pragma once
#include <string>
#include <vector>

namespace CLI { class App; }

namespace slosh {

// slosh peaks: a finished run's impact peaks again, at other filter cut-offs,
// from its CSV histories; nothing is rerun.
struct PeaksArgs {
  std::string run;                      // a run's output folder
  std::vector<std::string> columns = {"P3"};
  std::vector<double> filters = {0, 5, 10, 20, 50};
};

void add_peaks_options(CLI::App& sub, PeaksArgs& a);
int cmd_peaks(const PeaksArgs& a);

}  // namespace slosh
