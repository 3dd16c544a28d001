#pragma once
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

// The HTML of `slosh report --html`: one self-contained page, built with
// plain strings. Every piece of text that comes from data goes through
// escape(), here and nowhere else; the builder's text arguments are escaped
// by it, and only raw() takes markup.
namespace slosh::html {

// &, <, >, " and ' as entities: safe in element content and in quoted attributes.
std::string escape(std::string_view text);

struct Cell {
  std::string text;
  std::string cls;     // a CSS class ("num", "dim"), or ""
};
struct Row {
  std::vector<Cell> cells;
  bool highlight = false;   // drawn shaded (a design on the front)
  std::string key;          // data-key: what the row is of (a journal entry), so a test can find its CSV row
};
// A column's header: words and unit for the reader, and (data-column) the
// name of the CSV column it shows, so that a test compares the cell with the
// CSV file whatever the words say.
struct Column {
  std::string text;
  std::string source;
};
// A term of a table's glossary and what it means.
struct Term {
  std::string term, meaning;
};

class Page {
 public:
  explicit Page(std::string title);
  void h2(std::string_view text, std::string_view id = "");
  void h3(std::string_view text);
  void para(std::string_view text, std::string_view cls = "");
  void list(const std::vector<std::string>& items);
  // A table with a header row, in its own box that scrolls sideways on a
  // narrow screen; id names it for tests and links. A plain header names
  // its columns by their CSV names.
  void table(const std::vector<Column>& header, const std::vector<Row>& rows, std::string_view id = "");
  void table(const std::vector<std::string>& header, const std::vector<Row>& rows, std::string_view id = "");
  // What a table's headers and values mean, under it.
  void glossary(const std::vector<Term>& terms);
  // An image beside the page (src relative to it) with its caption.
  void figure(std::string_view src, std::string_view caption);
  void pre(std::string_view text);
  void raw(std::string_view markup);
  std::string text() const;
  // The page, written atomically.
  void write(const std::filesystem::path& file) const;

 private:
  std::string title_, body_;
};

}  // namespace slosh::html
