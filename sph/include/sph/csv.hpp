#pragma once
#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

// Reading CSV: the histories the writers in io.hpp produce, and the tables a
// scene takes as input (motion tables, reference series). A header names the
// columns; every row has as many cells as the header. Blank lines and lines
// starting with '#' are skipped, cells are trimmed, numbers are read
// locale-independently and round-trip exact. Every problem is one line
// naming the file, the line and the column:
//   <file>:<line>: <column> = '<cell>': <what is wrong>
namespace sph::io {

// A text cell as the reader below reads it back: as it is, or quoted (RFC
// 4180, quotes doubled) when it holds a comma, a quote or a line break. The
// one quoting rule of every CSV writer (summaries, designs, envelopes).
std::string csv_text(std::string_view text);

class CsvError : public std::runtime_error {
 public:
  CsvError(const std::string& message, std::size_t line) : std::runtime_error(message), line_(line) {}
  // The file's line (1-based) the message is about; 0 when the file could not be read.
  std::size_t line() const { return line_; }

 private:
  std::size_t line_;
};

// Whether the first line must be a header, or may be data (a first line whose
// cells are all numbers is then the first row, and the columns are unnamed).
enum class CsvHeader { required, optional };

// Whether nan and inf are values, or errors like any other non-number.
enum class NonFinite { refused, allowed };

class CsvTable {
 public:
  static CsvTable read(const std::filesystem::path& file, CsvHeader header = CsvHeader::required);
  // The same from text in memory; source names it in messages.
  static CsvTable parse(std::string_view text, std::string source, CsvHeader header = CsvHeader::required);

  const std::string& source() const { return source_; }
  // Empty when the file holds no line at all, or an optional header is absent.
  const std::vector<std::string>& header() const { return header_; }
  std::size_t header_line() const { return header_line_; }  // 0: no header
  const std::string& header_text() const { return header_text_; }
  std::size_t width() const { return width_; }
  std::size_t rows() const { return rows_.size(); }
  std::size_t line(std::size_t row) const { return rows_.at(row).line; }
  const std::string& text(std::size_t row) const { return rows_.at(row).text; }  // as written, trimmed
  const std::string& cell(std::size_t row, std::size_t col) const { return rows_.at(row).cells.at(col); }

  std::optional<std::size_t> find(std::string_view name) const;
  // The index of a named column; a missing one is an error naming the columns there are.
  std::size_t column(std::string_view name) const;
  // A column as messages name it: its header name, or "column <k>" (1-based).
  std::string column_name(std::size_t col) const;

  double number(std::size_t row, std::size_t col, NonFinite non_finite = NonFinite::refused) const;
  std::vector<double> numbers(std::size_t col, NonFinite non_finite = NonFinite::refused) const;
  std::vector<double> numbers(std::string_view name, NonFinite non_finite = NonFinite::refused) const;

  // A problem the caller finds (a time that does not increase, too few rows)
  // in this table's style: "<file>:<line>: <what>".
  [[noreturn]] void fail(std::size_t line, const std::string& what) const;

 private:
  struct Row {
    std::size_t line;
    std::string text;
    std::vector<std::string> cells;
  };
  std::string source_;
  std::vector<std::string> header_;
  std::size_t header_line_ = 0;
  std::string header_text_;
  std::size_t width_ = 0;
  std::vector<Row> rows_;
};

}  // namespace sph::io
