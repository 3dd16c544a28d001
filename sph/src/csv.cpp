#include "sph/csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <system_error>

namespace sph::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Cells of one line, RFC 4180 style: a cell that starts with a double quote
// runs to its closing quote and may hold commas (a doubled quote is one
// quote), as the study summaries write a diagnosis. False for an
// unterminated quote.
bool split(std::string_view line, std::vector<std::string>& cells) {
  cells.clear();
  while (true) {
    line = trim(line);
    if (!line.empty() && line.front() == '"') {
      std::string cell;
      std::size_t k = 1;
      while (true) {
        if (k >= line.size()) return false;
        if (line[k] == '"') {
          if (k + 1 < line.size() && line[k + 1] == '"') {
            cell += '"';
            k += 2;
            continue;
          }
          break;
        }
        cell += line[k++];
      }
      cells.push_back(std::move(cell));
      line.remove_prefix(k + 1);
      const std::size_t comma = line.find(',');
      if (comma == std::string_view::npos) break;
      line.remove_prefix(comma + 1);
      continue;
    }
    const std::size_t comma = line.find(',');
    cells.emplace_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  return true;
}

// The whole cell as a number, or nothing. from_chars: locale independent and
// correctly rounded, so a value written with 17 digits reads back exactly.
std::optional<double> to_number(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

bool all_numbers(const std::vector<std::string>& cells) {
  return std::all_of(cells.begin(), cells.end(), [](const std::string& c) { return to_number(c).has_value(); });
}

[[noreturn]] void raise(const std::string& source, std::size_t line, const std::string& what) {
  std::string msg = fmt::format("{}:{}: {}", source, line, what);
  std::replace(msg.begin(), msg.end(), '\n', ' ');
  throw CsvError(msg, line);
}

}  // namespace

std::string csv_text(std::string_view text) {
  if (text.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(text);
  std::string q = "\"";
  for (char c : text) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

CsvTable CsvTable::read(const std::filesystem::path& file, CsvHeader header) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::string msg = fmt::format("{}: cannot open", file.string());
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw CsvError(msg, 0);
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse(text, file.string(), header);
}

CsvTable CsvTable::parse(std::string_view text, std::string source, CsvHeader header) {
  CsvTable t;
  t.source_ = std::move(source);
  bool first = true;
  std::size_t lineno = 0;
  while (!text.empty()) {
    ++lineno;
    const std::size_t nl = text.find('\n');
    const std::string_view line = trim(text.substr(0, nl));
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
    if (line.empty() || line.front() == '#') continue;
    std::vector<std::string> cells;
    if (!split(line, cells)) raise(t.source_, lineno, fmt::format("row = '{}': a quoted value is not closed", line));
    if (first) {
      first = false;
      t.width_ = cells.size();
      if (header == CsvHeader::required || !all_numbers(cells)) {
        t.header_ = std::move(cells);
        t.header_line_ = lineno;
        t.header_text_ = line;
        continue;
      }
    }
    if (cells.size() != t.width_)
      raise(t.source_, lineno, fmt::format("row = '{}': expected {} values, got {}", line, t.width_, cells.size()));
    t.rows_.push_back({lineno, std::string(line), std::move(cells)});
  }
  return t;
}

std::optional<std::size_t> CsvTable::find(std::string_view name) const {
  const auto it = std::find(header_.begin(), header_.end(), name);
  if (it == header_.end()) return std::nullopt;
  return static_cast<std::size_t>(it - header_.begin());
}

std::size_t CsvTable::column(std::string_view name) const {
  if (const auto k = find(name)) return *k;
  if (header_.empty()) raise(source_, std::max<std::size_t>(header_line_, 1), fmt::format("no header; expected a column '{}'", name));
  raise(source_, header_line_, fmt::format("header = '{}': missing column '{}'", header_text_, name));
}

std::string CsvTable::column_name(std::size_t col) const {
  return col < header_.size() ? header_[col] : fmt::format("column {}", col + 1);
}

double CsvTable::number(std::size_t row, std::size_t col, NonFinite non_finite) const {
  const Row& r = rows_.at(row);
  const std::string& c = r.cells.at(col);
  const std::optional<double> v = to_number(c);
  if (!v) raise(source_, r.line, fmt::format("{} = '{}': expected a number", column_name(col), c));
  if (non_finite == NonFinite::refused && !std::isfinite(*v))
    raise(source_, r.line, fmt::format("{} = '{}': expected a finite number", column_name(col), c));
  return *v;
}

std::vector<double> CsvTable::numbers(std::size_t col, NonFinite non_finite) const {
  std::vector<double> out;
  out.reserve(rows_.size());
  for (std::size_t r = 0; r < rows_.size(); ++r) out.push_back(number(r, col, non_finite));
  return out;
}

std::vector<double> CsvTable::numbers(std::string_view name, NonFinite non_finite) const {
  return numbers(column(name), non_finite);
}

void CsvTable::fail(std::size_t line, const std::string& what) const { raise(source_, line, what); }

}  // namespace sph::io
