#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace slosh {

struct HtmlReport {
  std::filesystem::path index;               // DIR/report/index.html
  std::string kind;                          // trade-off, optimization, study, run
  std::vector<std::filesystem::path> images;
  std::vector<std::string> notes;            // pictures that could not be drawn, and why
};

// The report page of a finished folder of slosh tradeoff, optimize, study or
// run (docs/report.md), with its pictures (when plots) and CSV tables in
// DIR/report/. Throws std::runtime_error (one line) for a folder it cannot read.
HtmlReport write_html_report(const std::filesystem::path& dir, bool plots = true);

// The paper's Tables 3 and 4 as a page: OUT/index.html beside the report.md,
// CSV tables and figures studies::write_report put in OUT. Returns its path.
std::filesystem::path write_tables_html(const std::filesystem::path& out);

}  // namespace slosh
