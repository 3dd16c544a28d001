// slosh report: a thin layer over studies::write_report.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <CLI/CLI.hpp>
#include "studies/report.hpp"
#include "report_html.hpp"
#include "subcommand.hpp"

namespace slosh {

namespace {

// The paper's Table 3 comparison and the Table 4 ranking from finished study
// folders, as markdown, CSV and figures (docs/studies.md).
struct ReportArgs {
  std::string dir, table2, table2_coarse, table4, table4_coarse, out, reference = "case06";
  double order = 1.0;
  bool raw = false, no_plots = false, html = false;
};

void add_report_options(CLI::App& sub, ReportArgs& a) {
  sub.add_option("--table2", a.table2, "finished slosh study folder of studies/paper/table2.yaml");
  sub.add_option("--table2-coarse", a.table2_coarse, "the same study at a coarser dx (resolution error of Table 3)");
  sub.add_option("--table4", a.table4, "finished slosh study folder of studies/paper/table4.yaml");
  sub.add_option("--table4-coarse", a.table4_coarse, "the same study at a coarser dx (resolution error, ties)");
  sub.add_option("dir", a.dir, "a finished folder of slosh tradeoff, optimize, study or run (with --html)")
      ->check(CLI::ExistingDirectory);
  sub.add_option("--out", a.out, "report folder of the paper's tables: report.md, table3.csv, table4.csv, figures");
  sub.add_flag("--html", a.html, "write an HTML page: DIR/report/index.html, or OUT/index.html for the paper's tables");
  sub.add_option("--order", a.order, "convergence order p of the resolution error |fine - coarse| / (r^p - 1)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--reference", a.reference, "the no-baffle case the Table 4 ratios divide by");
  sub.add_flag("--raw", a.raw, "rank Table 4 by the raw peaks (default: the low-pass filtered ones)");
  sub.add_flag("--no-plots", a.no_plots, "no figures");
}

int cmd_report(const ReportArgs& a) {
  if (!a.dir.empty()) {
    if (!a.html) throw std::runtime_error("report: a folder is reported as HTML: add --html (slosh report DIR --html)");
    if (!a.table2.empty() || !a.table4.empty() || !a.out.empty())
      throw std::runtime_error("report: give either a folder (DIR --html) or the paper's tables (--table2/--table4 --out)");
    const HtmlReport h = write_html_report(a.dir, !a.no_plots);
    for (const auto& n : h.notes) std::fprintf(stderr, "slosh: note: %s\n", n.c_str());
    std::printf("report (%s): %s (%zu pictures beside it)\n", h.kind.c_str(), h.index.c_str(), h.images.size());
    return 0;
  }
  if (a.out.empty()) throw std::runtime_error("report: --out is required for the paper's tables (or give a folder and --html)");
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
  if (a.html) std::printf("report: %s\n", write_tables_html(a.out).c_str());
  return 0;
}

}  // namespace

Subcommand report_subcommand() {
  return make_subcommand("report", "an HTML report of a finished folder (DIR --html), or the paper's Tables 3 and 4 from study folders", add_report_options, cmd_report);
}

}  // namespace slosh
