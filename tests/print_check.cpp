#include "print_check.hpp"

#include <unistd.h>

#include <cstdlib>
#include <map>
#include <regex>
#include <set>
#include <fmt/format.h>

namespace test_support::print_check {

namespace fs = std::filesystem;

std::string chromium() {
  for (const char* c : {"chromium", "chromium-browser"})
    if (std::system(fmt::format("command -v {} >/dev/null 2>&1", c).c_str()) == 0) return c;
  return "";
}

bool print_to_pdf(const fs::path& html, const fs::path& pdf) {
  std::error_code ec;
  fs::remove(pdf, ec);
  // As root Chromium refuses to start without --no-sandbox.
  const std::string cmd = fmt::format("{} --headless --disable-gpu --no-pdf-header-footer {} --print-to-pdf={} file://{} "
                                      ">/dev/null 2>&1",
                                      chromium(), ::geteuid() == 0 ? "--no-sandbox" : "", pdf.string(),
                                      fs::absolute(html).string());
  return std::system(cmd.c_str()) == 0 && fs::exists(pdf) && fs::file_size(pdf) > 0;
}

namespace {

// Where mark() is in the page: the table it is in, and the row and cell.
struct Cursor {
  std::string table;
  bool head = false;
  int row = 0, col = 0, pictures = 0;
};

std::string id_of(const std::string& tag) {
  static const std::regex id_re("id=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(tag, m, id_re) ? m[1].str() : std::string();
}

// One tag of the page seen by mark(): the cursor moved, and the marked text
// when it is a cell with text or a picture.
std::string visit(const std::smatch& m, Cursor& at, std::vector<Mark>& marks) {
  const std::string tag = m[0].str();
  if (tag.rfind("<table", 0) == 0) at = {id_of(tag), false, 0, 0, at.pictures};
  else if (tag == "<thead>") at.head = true;
  else if (tag == "</thead>") at.head = false;
  else if (tag.rfind("<tr", 0) == 0) {
    at.row = at.head ? 0 : at.row + 1;
    at.col = 0;
  } else if (tag.rfind("<img", 0) == 0) {
    marks.push_back({fmt::format("https://print-check.invalid/picture/{}", ++at.pictures), "", 0, 0});
    return fmt::format("<a href=\"{}\">{}</a>", marks.back().uri, tag);
  } else if (m[1].matched) {
    ++at.col;
    if (m[2].str().find_first_not_of(" \n") == std::string::npos || at.table.empty()) return tag;
    marks.push_back({fmt::format("https://print-check.invalid/{}/{}/{}", at.table, at.row, at.col), at.table, at.row, at.col});
    return fmt::format("{}<a href=\"{}\">{}</a>{}", m[1].str(), marks.back().uri, m[2].str(), m[3].str());
  }
  return tag;
}

}  // namespace

Marked mark(const std::string& html) {
  static const std::regex tag_re("<table[^>]*>|</?thead>|<tr[^>]*>|<img[^>]*>|(<t[dh][^>]*>)([^<]*)(</t[dh]>)");
  Marked out;
  Cursor at;
  std::size_t done = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), tag_re); it != std::sregex_iterator(); ++it) {
    out.html += html.substr(done, static_cast<std::size_t>(it->position()) - done);
    out.html += visit(*it, at, out.marks);
    done = static_cast<std::size_t>(it->position() + it->length());
  }
  out.html += html.substr(done);
  return out;
}

namespace {

// The PDF's objects by number: each one's text up to its stream, if any
// (the dictionaries are all the check reads).
std::map<int, std::string> objects(const std::string& pdf) {
  std::map<int, std::string> out;
  for (std::size_t at = pdf.find(" 0 obj"); at != std::string::npos; at = pdf.find(" 0 obj", at + 1)) {
    std::size_t b = at;
    while (b > 0 && std::isdigit(static_cast<unsigned char>(pdf[b - 1]))) --b;
    if (b == at || (b > 0 && !std::isspace(static_cast<unsigned char>(pdf[b - 1])))) continue;
    const std::size_t body = at + 6, end = std::min(pdf.find("endobj", body), pdf.find("stream", body));
    out[std::stoi(pdf.substr(b, at - b))] = pdf.substr(body, end == std::string::npos ? std::string::npos : end - body);
  }
  return out;
}

// What follows a key in a dictionary's text ("" when it has no such key).
std::string after(const std::string& dict, const std::string& key) {
  const std::size_t k = dict.find(key);
  return k == std::string::npos ? std::string() : dict.substr(k + key.size());
}

// The object "N 0 R" names at the start of text, or -1.
int ref_at(const std::string& text) {
  static const std::regex ref_re("^\\s*(\\d+) 0 R");
  std::smatch m;
  return std::regex_search(text, m, ref_re) ? std::stoi(m[1].str()) : -1;
}

// The object numbers of "[a 0 R b 0 R]", or of the array object "N 0 R" names.
std::vector<int> refs(const std::string& text, const std::map<int, std::string>& objs) {
  static const std::regex list_re("^\\s*\\[([^\\]]*)\\]"), each_re("(\\d+) 0 R");
  std::smatch m;
  if (!std::regex_search(text, m, list_re)) return objs.count(ref_at(text)) ? refs(objs.at(ref_at(text)), objs) : std::vector<int>{};
  const std::string list = m[1].str();
  std::vector<int> out;
  for (auto it = std::sregex_iterator(list.begin(), list.end(), each_re); it != std::sregex_iterator(); ++it)
    out.push_back(std::stoi((*it)[1].str()));
  return out;
}

std::array<double, 4> box(const std::string& text) {
  std::array<double, 4> b{};
  std::sscanf(text.c_str(), " [%lf %lf %lf %lf", &b[0], &b[1], &b[2], &b[3]);
  return b;
}

// A page's links, its URI and rectangle each.
void read_links(const std::string& page, std::size_t index, const std::map<int, std::string>& objs, PdfLayout& out) {
  const std::string annots = after(page, "/Annots");
  if (annots.empty()) return;
  for (int a : refs(annots, objs)) {
    if (!objs.count(a)) continue;
    const std::string& d = objs.at(a);
    const std::string uri = after(d, "/URI (");
    if (uri.empty()) continue;
    out.links.push_back({uri.substr(0, uri.find(')')), index, box(after(d, "/Rect"))});
  }
}

// The page tree from node n down, pages in order; a page's MediaBox may be
// its parent's.
void read_pages(int n, const std::map<int, std::string>& objs, std::array<double, 4> media, PdfLayout& out, int depth = 0) {
  if (!objs.count(n) || depth > 32) return;
  const std::string& d = objs.at(n);
  if (const std::string m = after(d, "/MediaBox"); !m.empty()) media = box(m);
  const std::string kids = after(d, "/Kids");
  if (kids.empty()) {
    read_links(d, out.pages.size(), objs, out);
    out.pages.push_back(media);
    return;
  }
  for (int k : refs(kids, objs)) read_pages(k, objs, media, out, depth + 1);
}

}  // namespace

PdfLayout read_pdf(const std::string& pdf) {
  const auto objs = objects(pdf);
  PdfLayout out;
  for (const auto& [n, d] : objs)
    if (d.find("/Type /Catalog") != std::string::npos) {
      read_pages(ref_at(after(d, "/Pages")), objs, {}, out);
      break;
    }
  return out;
}

namespace {

// Whether a rectangle lies on its paper, clear of the edge: with 12 mm
// margins nothing printed whole comes within a point of it, while what runs
// off the side is clipped at it or left out.
bool on_paper(const std::array<double, 4>& r, const std::array<double, 4>& page) {
  constexpr double edge = 1.0;
  return r[0] >= page[0] + edge && r[2] <= page[2] - edge && r[1] >= page[1] + edge && r[3] <= page[3] - edge;
}

std::string what(const Mark& m) {
  if (m.picture()) return "picture " + m.uri.substr(m.uri.rfind('/') + 1);
  return m.row == 0 ? fmt::format("table {} header cell {}", m.table, m.col) : fmt::format("table {} row {} cell {}", m.table, m.row, m.col);
}

std::string pages_text(const std::set<std::size_t>& pages) {
  std::string s;
  for (std::size_t p : pages) s += (s.empty() ? "" : ", ") + std::to_string(p + 1);
  return s;
}

// Where each table's header and rows fell: the pages of each.
struct TablePages {
  std::map<std::string, std::set<std::size_t>> header;
  std::map<std::pair<std::string, int>, std::set<std::size_t>> rows;
};

// One mark's problems: missing, off the paper, in pieces on two pages.
void check_mark(const Mark& m, const std::vector<const Link*>& links, const PdfLayout& pdf, std::vector<std::string>& out,
                TablePages& tables) {
  if (links.empty()) {
    out.push_back(what(m) + ": not in the PDF (cut off the paper?)");
    return;
  }
  std::set<std::size_t> pages;
  for (const Link* l : links) {
    pages.insert(l->page);
    if (!on_paper(l->rect, pdf.pages[l->page]))
      out.push_back(fmt::format("{}: x {:.0f} to {:.0f} pt on page {}, beyond the paper's edge ({:.0f} pt wide)", what(m), l->rect[0],
                                l->rect[2], l->page + 1, pdf.pages[l->page][2]));
  }
  // A header row is printed again on each page its table runs onto.
  if (m.row != 0 && pages.size() > 1) out.push_back(fmt::format("{}: in pieces on pages {}", what(m), pages_text(pages)));
  if (m.picture()) return;
  auto& into = m.row == 0 ? tables.header[m.table] : tables.rows[{m.table, m.row}];
  into.insert(pages.begin(), pages.end());
}

}  // namespace

std::vector<std::string> cut_problems(const std::vector<Mark>& marks, const PdfLayout& pdf) {
  std::map<std::string, std::vector<const Link*>> by_uri;
  for (const Link& l : pdf.links) by_uri[l.uri].push_back(&l);
  std::vector<std::string> out;
  TablePages tables;
  for (const Mark& m : marks) check_mark(m, by_uri[m.uri], pdf, out, tables);
  std::set<std::pair<std::string, std::size_t>> headless;
  for (const auto& [row, pages] : tables.rows) {
    if (pages.size() > 1)
      out.push_back(fmt::format("table {} row {}: its cells on pages {} (the row cut by a page break)", row.first, row.second,
                                pages_text(pages)));
    for (std::size_t p : pages)
      if (!tables.header[row.first].count(p) && headless.insert({row.first, p}).second)
        out.push_back(fmt::format("table {}: page {} holds rows of it but not its header row", row.first, p + 1));
  }
  return out;
}

}  // namespace test_support::print_check
