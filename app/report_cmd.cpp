// slosh report: a thin layer over studies::write_report.
#include "report_cmd.hpp"

#include <cstdio>
#include <CLI/CLI.hpp>
#include "studies/report.hpp"

namespace slosh {

void add_report_options(CLI::App& sub, ReportArgs& a) {
  sub.add_option("--table2", a.table2, "finished slosh study folder of studies/paper/table2.yaml");
  sub.add_option("--table2-coarse", a.table2_coarse, "the same study at a coarser dx (resolution error of Table 3)");
  sub.add_option("--table4", a.table4, "finished slosh study folder of studies/paper/table4.yaml");
  sub.add_option("--table4-coarse", a.table4_coarse, "the same study at a coarser dx (resolution error, ties)");
  sub.add_option("--out", a.out, "report folder: report.md, table3.csv, table4.csv, figures")->required();
  sub.add_option("--order", a.order, "convergence order p of the resolution error |fine - coarse| / (r^p - 1)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--reference", a.reference, "the no-baffle case the Table 4 ratios divide by");
  sub.add_flag("--raw", a.raw, "rank Table 4 by the raw peaks (default: the low-pass filtered ones)");
  sub.add_flag("--no-plots", a.no_plots, "no figures");
}

int cmd_report(const ReportArgs& a) {
  studies::ReportOptions opt;
  opt.table2 = a.table2;
  opt.table2_coarse = a.table2_coarse;
  opt.table4 = a.table4;
  opt.table4_coarse = a.table4_coarse;
  opt.out = a.out;
  opt.order = a.order;
  opt.filtered = !a.raw;
  opt.reference = a.reference;
  opt.plots = !a.no_plots;
  const studies::ReportResult r = studies::write_report(opt);
  for (const auto& n : r.notes) std::fprintf(stderr, "slosh: note: %s\n", n.c_str());
  std::printf("report: %s (and %zu more files in %s)\n", r.markdown.c_str(), r.files.size(), a.out.c_str());
  return 0;
}

}  // namespace slosh
