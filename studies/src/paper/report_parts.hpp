#pragma once
// What the paper report's parts share (studies/report.hpp is the public
// face): reading a study's summary rows, the text of table cells, Markdown and
// CSV, the writer every part writes its files through, and each table's
// section. Private to src/paper/.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "sph/io.hpp"
#include "studies/report.hpp"

namespace studies::paper {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- a summary row (report.cpp)

std::optional<double> num(const json& row, const std::string& key);
bool finished(const json& row);
std::string peak_key(const std::string& series, bool filtered);

// ---- cell text (report.cpp)

std::string no_decimals(double v);
std::string three_decimals(double v);
std::string signed_percent(double v);
// The shortest text that reads back to the same double.
std::string shortest(double v);
std::string case_number(const std::string& name);

// ---- Markdown and CSV (report.cpp)

std::string md_row(const std::vector<std::string>& cells);
std::string md_rule(std::size_t n);
std::string csv_text(const std::vector<std::vector<std::string>>& rows);

struct Writer {
  const ReportOptions& opt;
  ReportResult& res;
  void text(const fs::path& name, const std::string& content) {
    sph::io::write_text_atomic(opt.out / name, content);
    res.files.push_back(opt.out / name);
  }
  void note(const std::string& s) { res.notes.push_back(s); }
};

// ---- resolution (table4_scores.cpp)

// Per-case spacing ratio of a coarse study to a fine one, checked.
double spacing_ratio(const json& fine, const json& coarse, const std::string& name, const std::string& what);

// ---- history figures (history_figures.cpp)

// A figure of one history column for several cases; returns its file name
// relative to the report, or nothing when it could not be drawn.
std::optional<std::string> history_figure(Writer& w, const StudySummary& s, const std::string& tag,
                                          const std::vector<std::string>& cases, const std::string& file,
                                          const std::string& column, const std::string& title,
                                          const std::string& ylabel, const std::string& png,
                                          const std::function<std::string(const std::string&)>& label);

// ---- the Table 2 study and Table 3 (table2.cpp, table3.cpp)

// The paper's Table 3 (spec section 5): mean P3 impact peak, 30% filling.
struct PaperT3 {
  const char* name;
  double theta, omega, p3;
};
inline constexpr PaperT3 kTable3[] = {{"case03", 4, 3.357, 1726}, {"case02", 4, 2, 630},  {"case04", 4, 5, 878},
                                      {"case06", 8, 3.357, 3796}, {"case05", 8, 2, 906},  {"case07", 8, 5, 1410}};

// The qualitative picture of the paper's Figs. 6-8, for every case of the study.
std::string impact_structure_table(const StudySummary& s, bool filtered);
// P3 at each amplitude, and the right-bulkhead force by filling.
std::string table2_figures(Writer& w, const StudySummary& s, const std::string& kind);
// "Cases without baffles": Table 3 against the paper's, then the rest of the
// Table 2 study.
std::string table3_section(Writer& w, const StudySummary& s, const StudySummary* coarse, bool plots);

// ---- Table 4 and the paper's findings (table4.cpp, findings.cpp)

// A design's measure m: 0 right, 1 P3, 2 bottom, 3 the combined score.
double value_of(const DesignScore& d, int m);
double error_of(const DesignScore& d, int m);
inline const char* kMeasureNames[] = {"right-wall force", "P3 pressure", "bottom force", "combined score"};

// A statement about designs, checked against ours with the resolution error.
struct Finding {
  std::string text, measure, ours, verdict;
};
// The paper's findings (section 3.2), in its order, checked against ours.
std::vector<Finding> paper_findings(const std::vector<DesignScore>& d, const std::vector<Ranked>& ranked);
std::string findings_table(const std::vector<Finding>& findings, const std::string& reference);

std::string table4_section(Writer& w, const StudySummary& s, const StudySummary* coarse, bool plots);

}  // namespace studies::paper
