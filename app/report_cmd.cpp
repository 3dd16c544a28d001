// slosh report: a thin layer over studies::write_report.
#include <cstdio>
#include <string>
#include <CLI/CLI.hpp>
#include "studies/report.hpp"
#include "subcommand.hpp"

namespace slosh {

namespace {

// The paper's Table 3 comparison and the Table 4 ranking from finished study
// folders, as markdown, CSV and figures (docs/studies.md).
struct ReportArgs {
  std::string table2, table2_coarse, table4, table4_coarse, out, reference = "case06";
  double order = 1.0;
  bool raw = false, no_plots = false;
};

void add_report_options(CLI::App& sub, ReportArgs& a) {
  sub.add_option("--table2", a.table2, "finished slosh study folder of studies/paper/table2.yaml");
  sub.add_option("--table2-coarse", a.table2_coarse, "the same study at a coarser dx (resolution error of Table 3)");
  sub.add_option("--table4", a.table4, "finished slosh study folder of studies/paper/table4.yaml");
  sub.add_option("--table4-coarse", a.table4_coarse, "the same study at a coarser dx (resolution error, ties)");
  add_out_option(sub, a.out, "report folder: report.md, table3.csv, table4.csv, figures");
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

}  // namespace

Subcommand report_subcommand() {
  return make_subcommand("report", "the paper's Tables 3 and 4 from finished study folders (markdown, CSV)", add_report_options, cmd_report);
}

}  // namespace slosh
