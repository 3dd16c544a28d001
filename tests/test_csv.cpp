// The shared CSV reader (sph/csv.hpp): columns by name, numbers read exactly,
// and one-line errors naming the file, the line and the column.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "sph/csv.hpp"
#include "support.hpp"

namespace {

using sph::io::CsvError;
using sph::io::CsvHeader;
using sph::io::CsvTable;
using sph::io::NonFinite;

// The message of the CsvError that f throws, checked to be one line.
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const CsvError& e) {
    const std::string msg = e.what();
    CHECK(msg.find('\n') == std::string::npos);
    return msg;
  }
  FAIL("no CsvError thrown");
  return "";
}

}  // namespace

TEST_CASE("csv: a header, then rows read by column name", "[csv]") {
  const CsvTable t = CsvTable::parse("# a comment\nt, P1 ,P3\r\n0,1.5,2\n\n0.1,+2e3,-0.25\n", "h.csv");
  CHECK(t.header() == std::vector<std::string>{"t", "P1", "P3"});
  CHECK(t.header_line() == 2);
  REQUIRE(t.rows() == 2);
  CHECK(t.line(1) == 5);
  CHECK(t.numbers("t") == std::vector<double>{0, 0.1});
  CHECK(t.numbers("P1") == std::vector<double>{1.5, 2000});
  CHECK(t.numbers(2) == std::vector<double>{2, -0.25});
  CHECK(t.cell(1, 2) == "-0.25");
  CHECK(t.text(1) == "0.1,+2e3,-0.25");
  CHECK_FALSE(t.find("P2"));
}

TEST_CASE("csv: values written with 17 digits read back exactly", "[csv]") {
  const double x = 0.1 + 0.2, y = std::nextafter(1.0, 2.0);
  const CsvTable t = CsvTable::parse("t,v\n0.30000000000000004,1.0000000000000002\n", "e.csv");
  CHECK(t.number(0, 0) == x);
  CHECK(t.number(0, 1) == y);
}

TEST_CASE("csv: bad cells name the file, the line and the column", "[csv]") {
  const CsvTable t = CsvTable::parse("t,P1\n0,1\n0.1,abc\n0.2,nan\n0.3,-inf\n", "h.csv");
  CHECK(error_of([&] { t.numbers("P1"); }) == "h.csv:3: P1 = 'abc': expected a number");
  CHECK(error_of([&] { t.number(2, 1); }) == "h.csv:4: P1 = 'nan': expected a finite number");
  CHECK(std::isnan(t.number(2, 1, NonFinite::allowed)));
  CHECK(t.number(3, 1, NonFinite::allowed) == -INFINITY);
  CHECK(error_of([&] { t.numbers("P2"); }) == "h.csv:1: header = 't,P1': missing column 'P2'");
  CHECK(error_of([&] { t.fail(t.line(1), "t = 0.1: not strictly increasing"); }) ==
        "h.csv:3: t = 0.1: not strictly increasing");
}

TEST_CASE("csv: every row has the header's width", "[csv]") {
  CHECK(error_of([] { CsvTable::parse("t,P1\n0,1\n0.1\n", "h.csv"); }) ==
        "h.csv:3: row = '0.1': expected 2 values, got 1");
  CHECK(error_of([] { CsvTable::parse("t,P1\n0,1,2\n", "h.csv"); }) ==
        "h.csv:2: row = '0,1,2': expected 2 values, got 3");
}

TEST_CASE("csv: an optional header, an empty file, a missing file", "[csv]") {
  const CsvTable bare = CsvTable::parse("0,1\n0.1,2\n", "r.csv", CsvHeader::optional);
  CHECK(bare.header().empty());
  CHECK(bare.rows() == 2);
  CHECK(bare.numbers(1) == std::vector<double>{1, 2});
  CHECK(error_of([&] { bare.numbers("t"); }) == "r.csv:1: no header; expected a column 't'");
  const CsvTable named = CsvTable::parse("t,p\n0,1\n", "r.csv", CsvHeader::optional);
  CHECK(named.header() == std::vector<std::string>{"t", "p"});
  CHECK(named.rows() == 1);
  const CsvTable headerless = CsvTable::parse("0,1\n0.1,abc\n", "r.csv", CsvHeader::optional);
  CHECK(error_of([&] { headerless.numbers(1); }) == "r.csv:2: column 2 = 'abc': expected a number");

  const CsvTable empty = CsvTable::parse("\n# nothing\n", "e.csv");
  CHECK(empty.header().empty());
  CHECK(empty.rows() == 0);

  test_support::TempDir dir;
  const auto missing = dir / "none.csv";
  try {
    CsvTable::read(missing);
    FAIL("no error for a missing file");
  } catch (const CsvError& e) {
    CHECK(std::string(e.what()) == missing.string() + ": cannot open");
    CHECK(e.line() == 0);
  }
  CHECK(CsvTable::read(dir.write("ok.csv", "t,v\n0,1\n")).numbers("v") == std::vector<double>{1});
}

TEST_CASE("csv: a quoted value holds commas and quotes, as a study summary writes a diagnosis", "[csv]") {
  // The row of an unstable case: its diagnosis names a position (x, y).
  const CsvTable t = CsvTable::parse(
      "case,status,diagnosis,dx\nc1,unstable,\"density 0.77 (particle 3, at (0.6, 0.17) m) \"\"here\"\"\",0.012\nc2,completed,,0.01\n",
      "summary.csv");
  REQUIRE(t.rows() == 2);
  CHECK(t.cell(0, 2) == "density 0.77 (particle 3, at (0.6, 0.17) m) \"here\"");
  CHECK(t.numbers("dx") == std::vector<double>{0.012, 0.01});
  CHECK(t.cell(1, 2).empty());
  CHECK_THROWS_WITH(CsvTable::parse("a,b\n\"open,1\n", "x.csv"), Catch::Contains("x.csv:2") && Catch::Contains("not closed"));
  // The writers' one quoting rule reads back as written.
  const std::string text = "density 0.77 (particle 3, at (0.6, 0.17) m) \"here\"";
  CHECK(sph::io::csv_text("plain") == "plain");
  const CsvTable back = CsvTable::parse("a,b\n" + sph::io::csv_text(text) + ",1\n", "w.csv");
  CHECK(back.cell(0, 0) == text);
}
