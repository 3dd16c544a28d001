#pragma once
#include <string>

namespace CLI { class App; }

namespace slosh {

// slosh report: the paper's Table 3 comparison and the Table 4 ranking from
// finished study folders, as markdown, CSV and figures (docs/studies.md).
struct ReportArgs {
  std::string table2, table2_coarse, table4, table4_coarse, out, reference = "case06";
  double order = 1.0;
  bool raw = false, no_plots = false;
};

void add_report_options(CLI::App& sub, ReportArgs& a);
int cmd_report(const ReportArgs& a);

}  // namespace slosh
