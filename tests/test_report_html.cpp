// A tiny SPH trade-off (tests/data/tradeoff_tiny.yaml: dx 0.03, 1.5 s, two
// families, two budgets) run through the command line, killed at a seeded
// random moment and resumed, and its HTML report looked at the way a
// reviewing engineer would: the page parses as HTML (libxml2's parser,
// xmllint), every picture it shows exists and is a PNG, and every number in
// its front and design tables is the number in front.csv / designs.csv.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <regex>
#include <thread>
#include <fmt/format.h>
#include "print_check.hpp"
#include "sph/csv.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using test_support::slurp;
using test_support::TempDir;
namespace print = test_support::print_check;

namespace {

const fs::path kTiny = fs::path(SLOSH_SOURCE_DIR) / "tests" / "data" / "tradeoff_tiny.yaml";

int run_slosh(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string(SLOSH_BINARY) + " --threads 2 " + args + " >" + log.string() + " 2>&1";
  return std::system(cmd.c_str());
}

// stdout of a shell command.
std::string output_of(const std::string& cmd) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> p(::popen(cmd.c_str(), "r"), ::pclose);
  if (!p) return out;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p.get())) > 0) out.append(buf.data(), n);
  return out;
}

bool xmllint_or_warn() {
  if (std::system("xmllint --version >/dev/null 2>&1") == 0) return true;
  WARN("xmllint not found (Debian package libxml2-utils): the HTML checks of this test are skipped");
  return false;
}

// One XPath value of the page, as libxml2's HTML parser reads it.
std::string xpath(const fs::path& page, const std::string& expr) {
  std::string s = output_of(fmt::format("xmllint --html --xpath \"{}\" {} 2>/dev/null", expr, page.string()));
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();  // xmllint ends a value with a newline
  return s;
}

double parse_number(const std::string& s, bool& ok) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  ok = !s.empty() && end && *end == '\0';
  return v;
}

// Whether a number on the page is the CSV file's to the page's three
// significant digits: within half a unit of the CSV value's third digit
// (that is 5e-3 of it for a leading 1, 5e-4 for a leading 9). Rounding moves
// a number no further; a wrong third digit does, where a flat 5e-3 of the
// value would let 0.638 stand for 0.636. The CSV's six digits of the value
// the page rounded add the 1e-5.
bool same_to_three_digits(double page, double csv) {
  if (csv == 0) return page == 0;
  const double half_unit = 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(csv))) - 2);
  return std::abs(page - csv) <= half_unit + 1e-5 * std::abs(csv);
}

// Every numeric cell of an HTML table equals the CSV's value in the column of
// the same name (units in brackets aside), in the row of the same journal
// entry, to the page's three significant digits. Returns the cells compared.
int check_table_against_csv(const fs::path& page, const std::string& id, const sph::io::CsvTable& csv) {
  const std::string table = fmt::format("//table[@id='{}']", id);
  const int rows = std::stoi(xpath(page, fmt::format("count({}/tbody/tr)", table)));
  const int cols = std::stoi(xpath(page, fmt::format("count({}/thead/tr/th)", table)));
  std::vector<std::string> header;
  for (int c = 1; c <= cols; ++c) {
    std::string h = xpath(page, fmt::format("string({}/thead/tr/th[{}])", table, c));
    if (const auto b = h.find(" ["); b != std::string::npos) h = h.substr(0, b);
    header.push_back(h);
  }
  const auto jn = std::find(header.begin(), header.end(), "journal_n");
  REQUIRE(jn != header.end());
  std::map<std::string, std::size_t> csv_row;
  for (std::size_t r = 0; r < csv.rows(); ++r) csv_row[csv.cell(r, csv.column("journal_n"))] = r;
  int compared = 0;
  for (int r = 1; r <= rows; ++r) {
    auto cell = [&](std::size_t c) { return xpath(page, fmt::format("string({}/tbody/tr[{}]/td[{}])", table, r, c + 1)); };
    const std::string n = cell(static_cast<std::size_t>(jn - header.begin()));
    REQUIRE(csv_row.count(n) == 1);
    const std::size_t row = csv_row.at(n);
    for (std::size_t c = 0; c < header.size(); ++c) {
      const auto col = csv.find(header[c]);
      if (!col || header[c] == "journal_n") continue;
      const std::string html = cell(c), want = csv.cell(row, *col);
      bool html_num = false, csv_num = false;
      const double h = parse_number(html, html_num), w = parse_number(want, csv_num);
      INFO(id << " row " << r << " (journal entry " << n << "), column " << header[c] << ": page '" << html << "', csv '" << want << "'");
      if (!csv_num) {
        if (want.empty()) CHECK_FALSE(html_num);  // no value is not shown as a number
        continue;
      }
      REQUIRE(html_num);
      CHECK(same_to_three_digits(h, w));
      ++compared;
    }
  }
  return compared;
}

}  // namespace

TEST_CASE("report: a tiny trade-off, killed and resumed, and its HTML page checked against its CSV files", "[slow][report_html]") {
  TempDir dir;
  // Uninterrupted.
  REQUIRE(run_slosh(fmt::format("tradeoff {} --out {} --quiet", kTiny.string(), (dir / "whole").string()), dir / "whole.log") == 0);
  // Killed at a seeded random moment after its first evaluation was
  // journalled (before it, a kill leaves nothing to resume), then the same
  // command again.
  std::mt19937 rng(20261215);
  const int kill_ms = std::uniform_int_distribution<int>(0, 4000)(rng);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const std::string out = (dir / "killed").string();
    std::freopen("/dev/null", "w", stdout);
    ::execl(SLOSH_BINARY, SLOSH_BINARY, "--threads", "2", "tradeoff", kTiny.c_str(), "--out", out.c_str(), "--quiet",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  for (int i = 0; i < 600 && !fs::exists(dir / "killed" / "journal.jsonl"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::this_thread::sleep_for(std::chrono::milliseconds(kill_ms));
  ::kill(pid, SIGKILL);
  int wstatus = 0;
  ::waitpid(pid, &wstatus, 0);
  INFO("killed after " << kill_ms << " ms");
  REQUIRE(WIFSIGNALED(wstatus));
  CHECK_FALSE(fs::exists(dir / "killed" / "front.csv"));
  REQUIRE(run_slosh(fmt::format("tradeoff {} --out {} --quiet", kTiny.string(), (dir / "killed").string()), dir / "resumed.log") == 0);
  CHECK(slurp(dir / "resumed.log").find("resuming from") != std::string::npos);
  // The same front and designs. Two runs of one scene give the same numbers
  // but not the same wall time: every column but the run time is compared.
  for (const char* f : {"front.csv", "designs.csv"}) {
    const auto a = sph::io::CsvTable::read(dir / "killed" / f), b = sph::io::CsvTable::read(dir / "whole" / f);
    REQUIRE(a.header() == b.header());
    REQUIRE(a.rows() == b.rows());
    for (std::size_t r = 0; r < a.rows(); ++r)
      for (std::size_t c = 0; c < a.width(); ++c)
        if (a.header()[c] != "seconds") {
          INFO(f << " row " << r << " column " << a.header()[c]);
          CHECK(a.cell(r, c) == b.cell(r, c));
        }
  }

  // The report.
  REQUIRE(run_slosh(fmt::format("report {} --html", (dir / "whole").string()), dir / "report.log") == 0);
  const fs::path page = dir / "whole" / "report" / "index.html";
  REQUIRE(fs::exists(page));
  if (!xmllint_or_warn()) return;
  // It parses: libxml2's HTML parser reports nothing.
  CHECK(output_of(fmt::format("xmllint --html --noout {} 2>&1", page.string())).empty());
  // Every picture exists beside it and is a non-empty PNG.
  const std::string srcs = xpath(page, "//img/@src");
  std::regex src_re("src=\"([^\"]+)\"");
  int images = 0;
  for (auto it = std::sregex_iterator(srcs.begin(), srcs.end(), src_re); it != std::sregex_iterator(); ++it) {
    const fs::path img = page.parent_path() / (*it)[1].str();
    INFO(img);
    REQUIRE(fs::exists(img));
    CHECK(fs::file_size(img) > 1000);
    CHECK(slurp(img).rfind("\x89PNG\r\n", 0) == 0);
    ++images;
  }
  CHECK(images >= 6);  // the trade-off plot, the history, and a layout, histories and snapshot per recommended design
  // Its numbers are the CSV files'.
  const auto front = sph::io::CsvTable::read(dir / "whole" / "front.csv");
  const auto designs = sph::io::CsvTable::read(dir / "whole" / "designs.csv");
  CHECK(std::stoi(xpath(page, "count(//table[@id='front']/tbody/tr)")) == static_cast<int>(front.rows()));
  CHECK(std::stoi(xpath(page, "count(//table[@id='designs']/tbody/tr)")) == static_cast<int>(designs.rows()));
  CHECK(check_table_against_csv(page, "front", front) >= 5 * static_cast<int>(front.rows()));
  CHECK(check_table_against_csv(page, "designs", designs) >= 5 * static_cast<int>(designs.rows()));
  // The front in the CSV is non-dominated: material up, score down.
  for (std::size_t r = 1; r < front.rows(); ++r) {
    CHECK(front.number(r, front.column("material_area")) > front.number(r - 1, front.column("material_area")));
    CHECK(front.number(r, front.column("objective")) < front.number(r - 1, front.column("objective")));
  }
  // The answer names a design and its reduction.
  CHECK(xpath(page, "string(//p[@class='answer'])").find("load reduction") != std::string::npos);
  // And a browser draws it (scripts/report_screenshot.sh, headless Chromium).
  if (std::system("command -v chromium >/dev/null 2>&1") != 0) {
    WARN("chromium not found (Debian package chromium): the headless-browser screenshot check is skipped");
    return;
  }
  const fs::path shot = dir / "shot.png";
  CHECK(std::system(fmt::format("bash {}/scripts/report_screenshot.sh {} {} 1400 2000 >/dev/null", SLOSH_SOURCE_DIR,
                                (dir / "whole").string(), shot.string()).c_str()) == 0);
  REQUIRE(fs::exists(shot));
  CHECK(fs::file_size(shot) > 50000);  // a drawn page, not a blank one
}

TEST_CASE("report: a folder that is no slosh output is refused in one line", "[report_html]") {
  TempDir dir;
  std::ofstream(dir / "notes.txt") << "x";
  CHECK(run_slosh(fmt::format("report {} --html", dir.path.string()), dir / "log.txt") != 0);
  const std::string log = slurp(dir / "log.txt");
  CHECK(log.find("neither a run, a study, an optimization nor a trade-off folder") != std::string::npos);
  CHECK(std::count(log.begin(), log.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(dir / "report" / "index.html"));
}

TEST_CASE("report: the page's text is escaped once, in one function", "[report_html]") {
  // Through the command line: a study name with markup reaches the page escaped.
  TempDir dir;
  fs::create_directories(dir / "s");
  std::ofstream(dir / "s" / "summary.csv") << "case,note\nc1,<b>&\"x\"</b>\n";
  REQUIRE(run_slosh(fmt::format("report {} --html --no-plots", (dir / "s").string()), dir / "log.txt") == 0);
  const std::string html = slurp(dir / "s" / "report" / "index.html");
  CHECK(html.find("&lt;b&gt;&amp;&quot;x&quot;&lt;/b&gt;") != std::string::npos);
  CHECK(html.find("<b>&") == std::string::npos);
}

namespace {

// Three tables, each cut one way on paper: too wide to fit beside A4, rows
// taller than what is left of a page and free to break, and a header row
// that is a plain row (not repeated).
std::string badly_printing_page() {
  std::string html = "<!DOCTYPE html><html><head><style>@page{size:A4;margin:14mm 12mm}td{white-space:nowrap}"
                     "#tall td{white-space:normal;vertical-align:top}#tall td+td{width:60px}</style></head><body>\n"
                     "<table id=\"wide\"><thead><tr>";
  for (int c = 0; c < 40; ++c) html += fmt::format("<th>column {}</th>", c);
  html += "</tr></thead><tbody><tr>";
  for (int c = 0; c < 40; ++c) html += fmt::format("<td>value {}</td>", c);
  html += "</tr></tbody></table>\n<table id=\"tall\"><thead><tr><th>a</th><th>b</th></tr></thead><tbody>\n";
  for (int r = 0; r < 6; ++r) {
    html += fmt::format("<tr><td>first {}</td><td>", r);
    for (int w = 0; w < 40; ++w) html += fmt::format("word{} ", w);
    html += "</td></tr>\n";
  }
  html += "</tbody></table>\n<table id=\"plain\"><thead style=\"display:table-row-group\"><tr><th>head</th></tr></thead><tbody>\n";
  for (int r = 0; r < 120; ++r) html += fmt::format("<tr><td>row {}</td></tr>\n", r);
  html += "</tbody></table></body></html>\n";
  return html;
}

}  // namespace

TEST_CASE("report: the print check finds a table cut at the side, a row cut by a page break and a header not repeated, "
          "and none on a page of the report's",
          "[report_html]") {
  if (print::chromium().empty()) {
    WARN("chromium not found (Debian package chromium): the print check is skipped");
    return;
  }
  TempDir dir;
  const std::string html = badly_printing_page();
  const auto bad = print::mark(html);
  dir.write("bad.html", bad.html);
  REQUIRE(print::print_to_pdf(dir / "bad.html", dir / "bad.pdf"));
  const auto problems = print::cut_problems(bad.marks, print::read_pdf(slurp(dir / "bad.pdf")));
  const auto found = [&](const std::string& a, const std::string& b) {
    return std::any_of(problems.begin(), problems.end(),
                       [&](const std::string& p) { return p.find(a) != std::string::npos && p.find(b) != std::string::npos; });
  };
  CHECK(found("table wide ", "not in the PDF"));
  CHECK(found("table tall row ", "cut by a page break"));
  CHECK(found("table plain: page ", "not its header row"));
  CHECK_FALSE(found("table tall", "header"));  // a header repeated is not taken for one missing

  // The report's own stylesheet: a study's long table of twelve columns
  // prints whole, its header on every page. Its notes wrap to more lines
  // than widows and orphans (2 each) keep together, so that only the
  // stylesheet's break-inside keeps its rows whole.
  fs::create_directories(dir / "s");
  std::ofstream csv(dir / "s" / "summary.csv");
  csv << "case,note,a,b,c,d,e,f,g,h,i,j\n";
  std::string note;
  for (int w = 0; w < 15; ++w) note += "a note long enough to wrap ";
  for (int r = 0; r < 40; ++r)
    csv << fmt::format("case{:03d},{},{}\n", r, note, fmt::join(std::vector<double>(10, 1234.5678 + r), ","));
  csv.close();
  REQUIRE(run_slosh(fmt::format("report {} --html --no-plots", (dir / "s").string()), dir / "log.txt") == 0);
  const auto good = print::mark(slurp(dir / "s" / "report" / "index.html"));
  dir.write("good.html", good.html);
  REQUIRE(print::print_to_pdf(dir / "good.html", dir / "good.pdf"));
  const auto layout = print::read_pdf(slurp(dir / "good.pdf"));
  CHECK(layout.pages.size() >= 3);
  for (const auto& p : print::cut_problems(good.marks, layout)) FAIL_CHECK(p);
}
