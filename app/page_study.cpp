// The pages of tables: a study folder's cases (summary.csv), and the paper's
// Tables 3 and 4 beside the report.md that studies::write_report made.
#include <algorithm>
#include <fstream>
#include <sstream>
#include <fmt/format.h>
#include "report_html.hpp"
#include "report_pages.hpp"

namespace slosh::pages {

void study_page(Report& r) {
  r.page = html::Page(fmt::format("Study {}", r.dir.filename().string()));
  r.page.h2("Cases", "cases");
  csv_table(r, r.dir / "summary.csv", "cases");
  fs::copy_file(r.dir / "summary.csv", r.out / "summary.csv", fs::copy_options::overwrite_existing);
  r.page.para("Each case's run folder (histories, summary.json) is beside summary.csv; slosh report CASE_DIR --html "
              "draws one.", "dim");
  provenance(r, nullptr, {fmt::format("folder: {}", r.dir.string())});
}

}  // namespace slosh::pages

namespace slosh {

namespace fs = std::filesystem;

fs::path write_tables_html(const fs::path& out) {
  using namespace pages;
  Report r;
  r.dir = r.out = out;
  r.page = html::Page("The paper's Tables 3 and 4, reproduced");
  std::vector<fs::path> csvs, pngs;
  for (const auto& e : fs::directory_iterator(out)) {
    if (e.path().extension() == ".csv") csvs.push_back(e.path());
    if (e.path().extension() == ".png") pngs.push_back(e.path());
  }
  std::sort(csvs.begin(), csvs.end());
  std::sort(pngs.begin(), pngs.end());
  for (const auto& c : csvs) {
    r.page.h2(c.filename().string(), c.stem().string());
    csv_table(r, c, c.stem().string());
  }
  if (!pngs.empty()) r.page.h2("Figures", "figures");
  for (const auto& p : pngs) r.page.figure(p.filename().string(), p.stem().string());
  if (fs::exists(out / "report.md")) {
    std::ifstream in(out / "report.md");
    std::stringstream md;
    md << in.rdbuf();
    r.page.h2("The report's text (report.md)", "text");
    r.page.pre(md.str());
  }
  provenance(r, nullptr, {fmt::format("folder: {}", out.string())});
  r.page.write(out / "index.html");
  return out / "index.html";
}

}  // namespace slosh
