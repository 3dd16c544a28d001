#pragma once
// What the report's page kinds share (report_html.hpp is the public face):
// the numbers on a page, the folder being reported on, gnuplot datablocks,
// the design-against-bare-tank histories, kept runs and their snapshots, the
// provenance list; and each page kind's entry. Private to the HTML report.
#include <exception>
#include <filesystem>
#include <string>
#include <vector>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include "html.hpp"

namespace slosh::pages {

namespace fs = std::filesystem;
using nlohmann::json;

// Numbers on the page: three significant digits, what an engineer reads off
// a one-sample score whose resolution error is a few per cent (the CSV files
// keep six).
std::string num(double v);
std::string num(const json& v);
html::Cell ncell(const json& v);
html::Cell ncell(double v);

json read_json(const fs::path& file);
// "k=v k=v" of a design's parameters.
std::string params_text(const json& params);

// A gnuplot datablock.
std::string datablock(const std::string& name, const std::vector<std::vector<std::string>>& rows);
std::string quoted(const std::string& s);
std::string gnum(double v);
std::string png_head(const fs::path& out, int w, int h);

struct Report {
  fs::path dir, out;             // the folder reported on; its report/ folder
  bool plots = true;
  html::Page page{"report"};
  std::vector<fs::path> images;
  std::vector<std::string> notes;

  // Draws a picture by f(out) and puts it on the page; a failure is a note,
  // not the end of the report.
  template <class F>
  void picture(const std::string& file, const std::string& caption, F&& draw) {
    if (!plots) return;
    try {
      draw(out / file);
      images.push_back(out / file);
      page.figure(file, caption);
    } catch (const std::exception& e) {
      notes.push_back(fmt::format("{}: not drawn: {}", file, e.what()));
      page.para(fmt::format("({} could not be drawn: {})", file, e.what()), "dim");
    }
  }
};

// Histories of a design's run against the bare tank's: P1, P3, the right
// wall and the bottom (whichever the runs recorded).
void draw_histories(const fs::path& run, const fs::path& bare, const std::string& title, const fs::path& out);
// The run folder of a record's first scene at the fine dx, when it was kept.
fs::path fine_run(const fs::path& dir, const json& rec);
// The last phase snapshot (snapshots/at_*.vtp) of a run, or none.
fs::path phase_snapshot(const fs::path& run);
void provenance(Report& r, const json& prov, const std::vector<std::string>& extra);
// A CSV file as a table, its numbers to the page's digits.
void csv_table(Report& r, const fs::path& csv, const std::string& id);

// The page kinds (page_tradeoff.cpp, page_optimization.cpp, page_study.cpp,
// page_run.cpp, page_irregular.cpp), each of the folder r.dir into r.page.
void tradeoff_page(Report& r);
void optimization_page(Report& r);
void study_page(Report& r);
void run_page(Report& r);
// An irregular run, or a study folder of realisations (page_irregular.cpp).
bool is_irregular_folder(const fs::path& dir);
void irregular_page(Report& r);
// A study run over its conditions, with envelope.json (page_envelope.cpp).
bool is_envelope_folder(const fs::path& dir);
void envelope_page(Report& r);

}  // namespace slosh::pages
