#pragma once
// Whether a page prints on paper without cutting anything (print_check.cpp):
// Chromium's own print layout, read back from the PDF it writes.
//
// Every non-empty table cell and every picture of a copy of the page is put
// inside a link to its own address (https://print-check.invalid/...). Links
// change nothing in the layout, and Chromium writes each as a link
// annotation: the page it fell on and its rectangle there, one rectangle per
// piece. From those the check finds what a reader of the printout would miss:
// a cell or picture that is not in the PDF at all or touches the paper's edge
// (cut off at the side), one in pieces on two pages or a row whose cells are
// on different pages (a row cut by a page break), and a page holding rows of
// a table without its header row (the header not repeated).
#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace test_support::print_check {

// Chromium's command (chromium or chromium-browser), or "" when there is none.
std::string chromium();
// Prints an HTML file to an A4 PDF the way the docs tell an engineer to
// (headless Chromium, no header or footer lines); whether the PDF was written.
bool print_to_pdf(const std::filesystem::path& html, const std::filesystem::path& pdf);

// One thing marked in the page: a table cell (row 0 is the header row,
// col from 1) or a picture (table empty).
struct Mark {
  std::string uri, table;
  int row = 0, col = 0;
  bool picture() const { return table.empty(); }
};
struct Marked {
  std::string html;
  std::vector<Mark> marks;
};
// The page with its cells and pictures in links (its tables need ids).
Marked mark(const std::string& html);

// The link annotations of a PDF as Chromium (Skia) writes it: plain
// dictionaries, no object streams. Pages in reading order, from 0.
struct Link {
  std::string uri;
  std::size_t page = 0;
  std::array<double, 4> rect{};   // x0 y0 x1 y1, points from the lower left
};
struct PdfLayout {
  std::vector<std::array<double, 4>> pages;   // each page's MediaBox
  std::vector<Link> links;
};
PdfLayout read_pdf(const std::string& pdf);

// What a reader of the printout would miss, one line each; empty: nothing.
std::vector<std::string> cut_problems(const std::vector<Mark>& marks, const PdfLayout& pdf);

}  // namespace test_support::print_check
