// A tiny SPH trade-off (tests/data/tradeoff_tiny.yaml: dx 0.03, 1.5 s, two
// families, two budgets) run through the command line, killed at a seeded
// random moment and resumed, and its HTML report looked at the way a
// reviewing engineer would: the page parses as HTML (libxml2's parser,
// xmllint), every picture it shows exists and is a PNG, every number in its
// answer, front and design tables is the number in designs.csv / front.csv,
// and it prints on A4 with no table or picture cut (print_check.hpp).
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
#include <set>
#include <thread>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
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

struct Column {
  std::string text, source;   // the header's words; the CSV column it shows (data-column), or ""
};

std::vector<Column> columns_of(const fs::path& page, const std::string& table) {
  const int n = std::stoi(xpath(page, fmt::format("count({}/thead/tr/th)", table)));
  std::vector<Column> cols;
  for (int c = 1; c <= n; ++c)
    cols.push_back({xpath(page, fmt::format("string({}/thead/tr/th[{}])", table, c)),
                    xpath(page, fmt::format("string({}/thead/tr/th[{}]/@data-column)", table, c))});
  return cols;
}

std::vector<std::string> split(const std::string& s, const std::string& sep) {
  std::vector<std::string> out;
  std::size_t from = 0;
  for (std::size_t at; (at = s.find(sep, from)) != std::string::npos; from = at + sep.size()) out.push_back(s.substr(from, at - from));
  out.push_back(s.substr(from));
  return out;
}

// One cell against the CSV row: a column of "x ± y" holds "a ± b" (or "a"
// when y has no value). Returns the numbers compared.
int compare_cell(const std::string& html, const std::string& source, const sph::io::CsvTable& csv, std::size_t row) {
  const auto names = split(source, " ± "), parts = split(html, " ± ");
  int compared = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto col = csv.find(names[i]);
    if (!col) continue;
    const std::string got = i < parts.size() ? parts[i] : "", want = csv.cell(row, *col);
    bool html_num = false, csv_num = false;
    const double h = parse_number(got, html_num), w = parse_number(want, csv_num);
    INFO("column " << names[i] << ": page '" << got << "', csv '" << want << "'");
    if (!csv_num) {
      if (want.empty()) CHECK_FALSE(html_num);  // no value is not shown as a number
      continue;
    }
    REQUIRE(html_num);
    CHECK(same_to_three_digits(h, w));
    ++compared;
  }
  return compared;
}

// Every numeric cell of an HTML table equals the CSV's value in the column
// its header names (data-column: the words on the page are for the reader),
// in the row of the same journal entry (the row's data-key). Returns the
// numbers compared.
int check_table_against_csv(const fs::path& page, const std::string& id, const sph::io::CsvTable& csv) {
  const std::string table = fmt::format("//table[@id='{}']", id);
  const int rows = std::stoi(xpath(page, fmt::format("count({}/tbody/tr)", table)));
  const auto cols = columns_of(page, table);
  std::map<std::string, std::size_t> csv_row;
  for (std::size_t r = 0; r < csv.rows(); ++r) csv_row[csv.cell(r, csv.column("journal_n"))] = r;
  int compared = 0;
  for (int r = 1; r <= rows; ++r) {
    const std::string n = xpath(page, fmt::format("string({}/tbody/tr[{}]/@data-key)", table, r));
    if (n.empty()) continue;  // a budget with no design
    REQUIRE(csv_row.count(n) == 1);
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (cols[c].source.empty()) continue;
      INFO(id << " row " << r << " (journal entry " << n << "), header '" << cols[c].text << "'");
      compared += compare_cell(xpath(page, fmt::format("string({}/tbody/tr[{}]/td[{}])", table, r, c + 1)), cols[c].source, csv,
                               csv_row.at(n));
    }
  }
  return compared;
}

// The tiny trade-off killed at a seeded random moment after its first
// evaluation was journalled (before it, a kill leaves nothing to resume),
// then the same command again: the same front and designs as the whole run.
void kill_and_resume(const TempDir& dir) {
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
  // Two runs of one scene give the same numbers but not the same wall time:
  // every column but the run time is compared.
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
}

// Every picture exists beside the page and is a non-empty PNG; how many.
int check_pictures(const fs::path& page) {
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
  return images;
}

// The title says what was studied (tests/data/tradeoff_tiny.yaml's base: the
// paper's tank at 30 % filling, case 6's roll), and the tables' headers are
// words, not CSV column names.
void check_words(const fs::path& page) {
  CHECK(xpath(page, "string(//h1)") == "Baffle trade-off: 1.2 m x 0.6 m tank, 30 % filling, roll 8 deg at 3.36 rad/s");
  for (const char* id : {"recommendations", "front", "designs"}) {
    const std::string table = fmt::format("//table[@id='{}']", id);
    for (const auto& c : columns_of(page, table)) {
      INFO(id << " header '" << c.text << "' (" << c.source << ")");
      CHECK(c.text.find('_') == std::string::npos);
      CHECK(c.text.find(" ratio") == std::string::npos);
    }
    CHECK(std::stoi(xpath(page, fmt::format("count({}/following::dl[1][@class='glossary']/dt)", table))) >= 4);
  }
}

// The answer: a row per budget, each the design designs.csv recommends for
// that budget, said how it was found, its numbers the CSV's.
void check_answer(const fs::path& page, const fs::path& out, const sph::io::CsvTable& designs) {
  const auto front = nlohmann::json::parse(slurp(out / "front.json"));
  const std::string table = "//table[@id='recommendations']";
  REQUIRE(std::stoi(xpath(page, fmt::format("count({}/tbody/tr)", table))) == static_cast<int>(front["budgets"].size()));
  const auto cols = columns_of(page, table);
  const auto found_col = std::find_if(cols.begin(), cols.end(), [](const Column& c) { return c.text == "found by"; }) - cols.begin();
  REQUIRE(found_col < static_cast<long>(cols.size()));
  int with_design = 0;
  for (std::size_t r = 1; r <= front["budgets"].size(); ++r) {
    const auto cell = [&](long c) { return xpath(page, fmt::format("string({}/tbody/tr[{}]/td[{}])", table, r, c + 1)); };
    const std::string n = xpath(page, fmt::format("string({}/tbody/tr[{}]/@data-key)", table, r));
    if (n.empty()) continue;
    ++with_design;
    std::size_t row = designs.rows();
    for (std::size_t k = 0; k < designs.rows(); ++k)
      if (designs.cell(k, designs.column("journal_n")) == n) row = k;
    REQUIRE(row < designs.rows());
    INFO("answer row " << r << ", journal entry " << n);
    const auto budgets = split(designs.cell(row, designs.column("recommended_for")), ";");
    CHECK(std::find(budgets.begin(), budgets.end(), cell(0)) != budgets.end());
    const std::string source = designs.cell(row, designs.column("source"));
    CHECK(cell(found_col).rfind(source == "paper" ? "compared: the paper's " : "searched: the ", 0) == 0);
  }
  CHECK(with_design >= 1);
  CHECK(check_table_against_csv(page, "recommendations", designs) >= 2 * with_design);
}

// Printed to A4 by headless Chromium (scripts/report_screenshot.sh with a
// .pdf): a few pages, nothing cut (print_check.hpp).
void check_print(const fs::path& out, const TempDir& dir) {
  const fs::path page = out / "report" / "index.html", pdf = dir / "page.pdf";
  const std::string said = output_of(fmt::format("bash {}/scripts/report_screenshot.sh {} {}", SLOSH_SOURCE_DIR, out.string(), pdf.string()));
  const auto printed = print::read_pdf(slurp(pdf));
  const std::size_t pages = printed.pages.size();
  INFO(said);
  CHECK(said.find(fmt::format("({} A4 pages)", pages)) != std::string::npos);
  CHECK(pages >= 3);
  for (const auto& m : printed.pages) CHECK((std::abs(m[2] - 595) < 2 && std::abs(m[3] - 842) < 2));  // A4 portrait, in points
  const auto marked = print::mark(slurp(page));
  // Every picture and the cells of every table are marked, or the check would pass on what it did not see.
  const auto marks_in = [&](const std::string& table) {
    return std::count_if(marked.marks.begin(), marked.marks.end(), [&](const print::Mark& m) { return m.table == table; });
  };
  CHECK(marks_in("") == std::stoi(xpath(page, "count(//img)")));
  for (const char* id : {"recommendations", "front", "designs"})
    CHECK(marks_in(id) >= 5 * std::stoi(xpath(page, fmt::format("count(//table[@id='{}']/tbody/tr)", id))));
  const fs::path copy = page.parent_path() / "print_check.html";  // beside the page, for its pictures
  std::ofstream(copy) << marked.html;
  REQUIRE(print::print_to_pdf(copy, dir / "marked.pdf"));
  const auto layout = print::read_pdf(slurp(dir / "marked.pdf"));
  CHECK(layout.pages.size() == pages);  // the links moved nothing
  const auto problems = print::cut_problems(marked.marks, layout);
  for (std::size_t i = 0; i < problems.size() && i < 20; ++i) FAIL_CHECK(problems[i]);
  CHECK(problems.empty());
}

// Drawn (scripts/report_screenshot.sh) and printed by headless Chromium.
void check_in_browser(const fs::path& out, const TempDir& dir) {
  if (print::chromium().empty()) {
    WARN("chromium not found (Debian package chromium): the headless-browser screenshot and print checks are skipped");
    return;
  }
  const fs::path shot = dir / "shot.png";
  CHECK(std::system(fmt::format("bash {}/scripts/report_screenshot.sh {} {} 1400 2000 >/dev/null", SLOSH_SOURCE_DIR,
                                out.string(), shot.string()).c_str()) == 0);
  REQUIRE(fs::exists(shot));
  CHECK(fs::file_size(shot) > 50000);  // a drawn page, not a blank one
  check_print(out, dir);
}

}  // namespace

TEST_CASE("report: a tiny trade-off, killed and resumed, and its HTML page checked against its CSV files", "[slow][report_html]") {
  TempDir dir;
  const fs::path out = dir / "whole";
  REQUIRE(run_slosh(fmt::format("tradeoff {} --out {} --quiet", kTiny.string(), out.string()), dir / "whole.log") == 0);
  kill_and_resume(dir);

  REQUIRE(run_slosh(fmt::format("report {} --html", out.string()), dir / "report.log") == 0);
  const fs::path page = out / "report" / "index.html";
  REQUIRE(fs::exists(page));
  if (!xmllint_or_warn()) return;
  // It parses: libxml2's HTML parser reports nothing.
  CHECK(output_of(fmt::format("xmllint --html --noout {} 2>&1", page.string())).empty());
  // The trade-off plot, the history, and a layout, histories and snapshot per
  // recommended design (one design may be recommended under several budgets).
  std::set<int> recommended;
  const nlohmann::json front_json = nlohmann::json::parse(slurp(out / "front.json"));
  for (const auto& b : front_json["budgets"])
    if (b["recommended"].is_number()) recommended.insert(b["recommended"].get<int>());
  REQUIRE_FALSE(recommended.empty());
  CHECK(check_pictures(page) == 2 + 3 * static_cast<int>(recommended.size()));
  check_words(page);
  // Its numbers are the CSV files'.
  const auto front = sph::io::CsvTable::read(out / "front.csv");
  const auto designs = sph::io::CsvTable::read(out / "designs.csv");
  CHECK(std::stoi(xpath(page, "count(//table[@id='front']/tbody/tr)")) == static_cast<int>(front.rows()));
  CHECK(std::stoi(xpath(page, "count(//table[@id='designs']/tbody/tr)")) == static_cast<int>(designs.rows()));
  CHECK(check_table_against_csv(page, "front", front) >= 5 * static_cast<int>(front.rows()));
  CHECK(check_table_against_csv(page, "designs", designs) >= 5 * static_cast<int>(designs.rows()));
  check_answer(page, out, designs);
  // The front in the CSV is non-dominated: material up, score down.
  for (std::size_t r = 1; r < front.rows(); ++r) {
    CHECK(front.number(r, front.column("material_area")) > front.number(r - 1, front.column("material_area")));
    CHECK(front.number(r, front.column("objective")) < front.number(r - 1, front.column("objective")));
  }
  check_in_browser(out, dir);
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
