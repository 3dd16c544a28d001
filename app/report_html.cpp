// slosh report DIR --html: the page a reviewing engineer opens
// (docs/report.md). It reads what the commands wrote (front.json for a
// trade-off, summary.json and journal.jsonl for an optimization, summary.csv
// for a study, summary.json and the histories for a run) and writes
// DIR/report/index.html with its pictures beside it and the CSV tables a
// spreadsheet takes. Each kind of folder has its page (page_*.cpp); here
// is what the pages share, and the choice of page by what the folder holds.
#include "report_html.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include "html.hpp"
#include "report_pages.hpp"
#include "sph/csv.hpp"
#include "studies/build_info.hpp"
#include "studies/gnuplot.hpp"

namespace slosh::pages {

using html::Cell;
using html::Row;

std::string num(double v) {
  if (!std::isfinite(v)) return "-";
  // 1234 s reads better as 1230 than as 1.23e+03: the same three digits.
  const double a = std::abs(v);
  if (a >= 1000 && a < 1e15) return fmt::format("{:.0f}", std::stod(fmt::format("{:.3g}", v)));
  return fmt::format("{:.3g}", v);
}
std::string num(const json& v) { return v.is_number() ? num(v.get<double>()) : std::string("-"); }
Cell ncell(const json& v) { return {num(v), "num"}; }
Cell ncell(double v) { return {num(v), "num"}; }

json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("report: cannot read {}", file.string()));
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(fmt::format("report: {}: not JSON ({})", file.string(), e.what()));
  }
}

std::string params_text(const json& params) {
  std::string s;
  if (params.is_object())
    for (const auto& [k, v] : params.items()) s += fmt::format("{}{}={}", s.empty() ? "" : " ", k, num(v));
  return s;
}

std::string datablock(const std::string& name, const std::vector<std::vector<std::string>>& rows) {
  std::string s = "$" + name + " << EOD\n";
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) s += (i ? " " : "") + r[i];
    s += "\n";
  }
  if (rows.empty()) s += "NaN NaN\n";
  return s + "EOD\n";
}
std::string quoted(const std::string& s) { return studies::gnuplot_string(s); }
std::string gnum(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : "NaN"; }

std::string png_head(const fs::path& out, int w, int h) {
  return fmt::format("set terminal pngcairo size {},{} noenhanced font ',11'\nset output {}\n", w, h,
                     quoted(studies::gnuplot_part_path(out).string()));
}

namespace {

// A run's history file, when it has one.
std::optional<sph::io::CsvTable> read_history(const fs::path& csv) {
  if (!fs::exists(csv)) return std::nullopt;
  return sph::io::CsvTable::read(csv);
}

// One history column, thinned to at most n points (every k-th sample); empty
// when the file or the column is missing.
std::vector<std::pair<double, double>> history(const std::optional<sph::io::CsvTable>& t, const std::string& column,
                                               std::size_t n = 3000) {
  std::vector<std::pair<double, double>> out;
  const auto c = t ? t->find(column) : std::nullopt;
  if (!c) return out;
  const std::size_t tc = t->column("t");
  const std::size_t k = std::max<std::size_t>(1, t->rows() / n);
  for (std::size_t r = 0; r < t->rows(); r += k) out.emplace_back(t->number(r, tc), t->number(r, *c));
  return out;
}

}  // namespace

void draw_histories(const fs::path& run, const fs::path& bare, const std::string& title, const fs::path& out) {
  struct Panel {
    const char* file;
    const char* column;
    const char* unit;
  };
  const Panel panels[] = {{"probes.csv", "P1", "p [Pa]"}, {"probes.csv", "P3", "p [Pa]"},
                          {"loads.csv", "right", "load [N/m]"}, {"loads.csv", "bottom", "load [N/m]"}};
  // Each file read once, for all its panels.
  std::map<std::string, std::optional<sph::io::CsvTable>> design, bare_tank;
  for (const char* f : {"probes.csv", "loads.csv"}) {
    design[f] = read_history(run / f);
    bare_tank[f] = bare.empty() ? std::nullopt : read_history(bare / f);
  }
  std::string data, plots;
  int n = 0;
  for (const Panel& p : panels) {
    const auto d = history(design.at(p.file), p.column), b = history(bare_tank.at(p.file), p.column);
    if (d.empty()) continue;
    auto rows = [](const std::vector<std::pair<double, double>>& v) {
      std::vector<std::vector<std::string>> r;
      for (const auto& [t, y] : v) r.push_back({gnum(t), gnum(y)});
      return r;
    };
    data += datablock(fmt::format("d{}", n), rows(d)) + datablock(fmt::format("b{}", n), rows(b));
    plots += fmt::format("set title {1}\nset ylabel {2}\nset xlabel 't [s]'\n"
                         "plot $b{0} u 1:2 w l lc rgb '#999999' t 'bare tank', $d{0} u 1:2 w l lw 1.5 lc rgb '#1f5fa8' t 'design'\n",
                         n, quoted(fmt::format("{} ({})", p.column, title)), quoted(p.unit));
    ++n;
  }
  if (n == 0) throw std::runtime_error(fmt::format("no histories in {}", run.string()));
  const int rows_n = (n + 1) / 2;
  studies::run_gnuplot(data + png_head(out, 1300, 380 * rows_n) + "set grid\nset key top right\n" +
                           fmt::format("set multiplot layout {},2\n", rows_n) + plots + "unset multiplot\nunset output\n",
                       out);
}

fs::path fine_run(const fs::path& dir, const json& rec) {
  if (!rec.is_object() || !rec.contains("scene_hashes") || rec["scene_hashes"].empty()) return {};
  const fs::path p = dir / "runs" / ("fine_" + rec["scene_hashes"][0].get<std::string>());
  return fs::is_directory(p) ? p : fs::path();
}

fs::path phase_snapshot(const fs::path& run) {
  if (run.empty() || !fs::is_directory(run / "snapshots")) return {};
  std::vector<fs::path> at;
  for (const auto& e : fs::directory_iterator(run / "snapshots"))
    if (e.path().filename().string().rfind("at_", 0) == 0 && e.path().extension() == ".vtp") at.push_back(e.path());
  std::sort(at.begin(), at.end());
  return at.empty() ? fs::path() : at.back();
}

void provenance(Report& r, const json& prov, const std::vector<std::string>& extra) {
  r.page.h2("Provenance", "provenance");
  std::vector<std::string> items;
  if (prov.is_object()) {
    items.push_back("command: " + prov.value("command", std::string("-")));
    items.push_back("build (git): " + prov.value("build", std::string("-")));
    items.push_back("finished: " + prov.value("finished", std::string("-")));
    items.push_back(fmt::format("threads: {}", prov.value("threads", 0)));
  }
  for (const auto& e : extra) items.push_back(e);
  items.push_back(std::string("report made by build ") + studies::build_id());
  r.page.list(items);
}

void csv_table(Report& r, const fs::path& csv, const std::string& id) {
  const auto t = sph::io::CsvTable::read(csv);
  std::vector<Row> rows;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    Row row;
    for (std::size_t c = 0; c < t.width(); ++c) {
      const std::string& x = t.cell(i, c);
      char* end = nullptr;
      const double v = std::strtod(x.c_str(), &end);
      const bool is_num = !x.empty() && end && *end == '\0';
      row.cells.push_back(is_num ? Cell{num(v), "num"} : Cell{x, ""});
    }
    rows.push_back(row);
  }
  r.page.table(t.header(), rows, id);
}

}  // namespace slosh::pages

namespace slosh {

namespace fs = std::filesystem;

HtmlReport write_html_report(const fs::path& dir, bool plots) {
  using namespace pages;
  if (!fs::is_directory(dir)) throw std::runtime_error(fmt::format("report: {}: not a folder", dir.string()));
  Report r;
  r.dir = dir;
  r.out = dir / "report";
  r.plots = plots;
  // What the folder is, before anything is written into it.
  std::string kind;
  if (fs::exists(dir / "front.json")) kind = "trade-off";
  else if (fs::exists(dir / "journal.jsonl") && fs::exists(dir / "summary.json")) kind = "optimization";
  else if (fs::exists(dir / "summary.json") && fs::exists(dir / "probes.csv")) kind = "run";
  else if (fs::exists(dir / "summary.csv")) kind = "study";
  // An envelope study may hold irregular runs: its envelope page comes first.
  if (kind == "study" && is_envelope_folder(dir)) kind = "envelope";
  if ((kind.empty() || kind == "run" || kind == "study") && is_irregular_folder(dir)) kind = "irregular";
  if (kind.empty())
    throw std::runtime_error(fmt::format("report: {}: neither a run, a study, an optimization nor a trade-off folder "
                                         "(no front.json, journal.jsonl, summary.json or summary.csv)",
                                         dir.string()));
  fs::create_directories(r.out);
  if (kind == "trade-off") tradeoff_page(r);
  else if (kind == "irregular") irregular_page(r);
  else if (kind == "envelope") envelope_page(r);
  else if (kind == "optimization") optimization_page(r);
  else if (kind == "run") run_page(r);
  else study_page(r);
  r.page.write(r.out / "index.html");
  return {r.out / "index.html", kind, r.images, r.notes};
}

}  // namespace slosh
