#include "html.hpp"

#include <fmt/format.h>
#include "sph/io.hpp"

namespace slosh::html {

std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

std::string attr(std::string_view name, std::string_view value) {
  return value.empty() ? std::string() : fmt::format(" {}=\"{}\"", name, escape(value));
}

// Readable on a laptop and on A4 paper: no scripts, no fonts to fetch. On
// screen a wide table scrolls inside its own box rather than pushing the page
// off the right edge. In print there is no scrolling, so the tables get small
// type and wrap their headers to fit the page width; a row, a figure or a
// heading with what follows is never split by a page break, and a table's
// header row is repeated on every page it runs onto.
constexpr const char* kStyle = R"(body{font-family:sans-serif;max-width:1300px;margin:1em auto;padding:0 1em;color:#222;line-height:1.4}
h1{font-size:1.6em;border-bottom:2px solid #444}h2{font-size:1.3em;margin-top:1.6em;border-bottom:1px solid #aaa}
div.table-wrap{max-width:100%;overflow-x:auto;margin:0.6em 0}
table{border-collapse:collapse;font-size:0.9em}th,td{border:1px solid #bbb;padding:3px 7px}
th{background:#eee;text-align:left;vertical-align:bottom}td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
tr.front td{background:#eef6ff}td.dim{color:#777}p.answer{font-size:1.05em;background:#f6f6f0;padding:0.7em;border-left:4px solid #686}
#recommendations td,#recommendations th{padding:5px 9px}#recommendations{font-size:1em}
dl.glossary{font-size:0.85em;color:#444;margin:0.3em 0 1em;display:grid;grid-template-columns:max-content auto;gap:0.1em 0.8em}
dl.glossary dt{font-weight:bold}dl.glossary dd{margin:0}
div.figure{margin:0.8em 0}div.figure img{max-width:100%;border:1px solid #ddd}p.caption{font-size:0.9em;color:#444;margin-top:0.2em}
pre{background:#f4f4f4;padding:0.5em;overflow-x:auto;font-size:0.85em}
@page{size:A4;margin:14mm 12mm}
@media print{body{max-width:none;margin:0;padding:0;font-size:9.5pt;line-height:1.3}
h1{font-size:15pt}h2{font-size:12pt;margin-top:1em}h2,h3,h3+p{break-after:avoid}
div.table-wrap{overflow:visible}table{font-size:7pt;width:100%}#recommendations{font-size:8.5pt}
th,td,#recommendations td,#recommendations th{padding:1px 3px}thead{display:table-header-group}
tr,div.figure,dl.glossary{break-inside:avoid}div.figure img{max-width:100%;height:auto;border:0}
th,tr.front td{-webkit-print-color-adjust:exact;print-color-adjust:exact}
pre{white-space:pre-wrap;overflow:visible}})";

}  // namespace

Page::Page(std::string title) : title_(std::move(title)) {}

void Page::h2(std::string_view text, std::string_view id) { body_ += fmt::format("<h2{}>{}</h2>\n", attr("id", id), escape(text)); }
void Page::h3(std::string_view text) { body_ += fmt::format("<h3>{}</h3>\n", escape(text)); }
void Page::para(std::string_view text, std::string_view cls) {
  body_ += fmt::format("<p{}>{}</p>\n", attr("class", cls), escape(text));
}
void Page::list(const std::vector<std::string>& items) {
  body_ += "<ul>\n";
  for (const auto& i : items) body_ += fmt::format("<li>{}</li>\n", escape(i));
  body_ += "</ul>\n";
}

void Page::table(const std::vector<Column>& header, const std::vector<Row>& rows, std::string_view id) {
  body_ += fmt::format("<div class=\"table-wrap\"><table{}>\n<thead><tr>", attr("id", id));
  for (const auto& h : header) body_ += fmt::format("<th{}>{}</th>", attr("data-column", h.source), escape(h.text));
  body_ += "</tr></thead>\n<tbody>\n";
  for (const Row& r : rows) {
    body_ += fmt::format("<tr{}{}>", attr("data-key", r.key), attr("class", r.highlight ? "front" : ""));
    for (const Cell& c : r.cells) body_ += fmt::format("<td{}>{}</td>", attr("class", c.cls), escape(c.text));
    body_ += "</tr>\n";
  }
  body_ += "</tbody>\n</table></div>\n";
}

void Page::table(const std::vector<std::string>& header, const std::vector<Row>& rows, std::string_view id) {
  std::vector<Column> cols;
  for (const auto& h : header) cols.push_back({h, h});
  table(cols, rows, id);
}

void Page::glossary(const std::vector<Term>& terms) {
  body_ += "<dl class=\"glossary\">";
  for (const Term& t : terms) body_ += fmt::format("<dt>{}</dt><dd>{}</dd>", escape(t.term), escape(t.meaning));
  body_ += "</dl>\n";
}

void Page::figure(std::string_view src, std::string_view caption) {
  // div and p rather than figure and figcaption: HTML4 parsers (libxml2's,
  // which the tests use) know them, and every browser draws them the same.
  body_ += fmt::format("<div class=\"figure\"><img src=\"{}\" alt=\"{}\"><p class=\"caption\">{}</p></div>\n",
                       escape(src), escape(caption), escape(caption));
}

void Page::pre(std::string_view text) { body_ += fmt::format("<pre>{}</pre>\n", escape(text)); }
void Page::raw(std::string_view markup) { body_ += markup; }

std::string Page::text() const {
  return fmt::format("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{0}</title>\n"
                     "<style>\n{1}\n</style>\n</head>\n<body>\n<h1>{0}</h1>\n{2}</body>\n</html>\n",
                     escape(title_), kStyle, body_);
}

void Page::write(const std::filesystem::path& file) const { sph::io::write_text_atomic(file, text()); }

}  // namespace slosh::html
