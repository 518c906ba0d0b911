// The private RFC 4180 reader behind the knowledge-base CSV import.
#include <catch2/catch.hpp>

#include <fstream>
#include <string>
#include <vector>

#include "qaview/core/error.hpp"
#include "test_support.hpp"
#include "world/detail/csv.hpp"

using qaview::FormatError;
using qaview::world::detail::CsvRecord;
using qaview::world::detail::parse_csv;
using qaview::world::detail::read_csv_file;

namespace {

std::vector<std::vector<std::string>> values(const std::vector<CsvRecord>& records) {
  std::vector<std::vector<std::string>> out;
  for (const auto& r : records) {
    out.emplace_back();
    for (const auto& f : r.fields) out.back().push_back(f.value);
  }
  return out;
}

using Rows = std::vector<std::vector<std::string>>;

/// The `where` of the FormatError that parsing `text` throws (fails the test if none).
std::string error_where(const std::string& text) {
  try {
    parse_csv(text, "t.csv");
  } catch (const FormatError& e) {
    CHECK(e.path() == "t.csv");
    CHECK(std::string(e.what()).find("t.csv: " + e.where() + ": ") == 0);
    return e.where();
  }
  FAIL("no FormatError for: " << text);
  return {};
}

}  // namespace

TEST_CASE("csv: plain fields, LF and CRLF, last line without a break") {
  CHECK(values(parse_csv("a,b,c\n1,2,3\n", "t.csv")) == Rows{{"a", "b", "c"}, {"1", "2", "3"}});
  CHECK(values(parse_csv("a,b,c\r\n1,2,3\r\n", "t.csv")) == Rows{{"a", "b", "c"}, {"1", "2", "3"}});
  CHECK(values(parse_csv("a,b\r\n1,2", "t.csv")) == Rows{{"a", "b"}, {"1", "2"}});
  CHECK(values(parse_csv("a,b\r1,2\r", "t.csv")) == Rows{{"a", "b"}, {"1", "2"}});
}

TEST_CASE("csv: empty fields, spaces kept, empty lines skipped") {
  CHECK(values(parse_csv(",,\n x , y\n", "t.csv")) == Rows{{"", "", ""}, {" x ", " y"}});
  CHECK(values(parse_csv("a\n\n\r\nb\n", "t.csv")) == Rows{{"a"}, {"b"}});
  CHECK(values(parse_csv("a,\n", "t.csv")) == Rows{{"a", ""}});
  CHECK(parse_csv("", "t.csv").empty());
  CHECK(parse_csv("\n\r\n", "t.csv").empty());
}

TEST_CASE("csv: quoted fields with escaped quotes, commas and line breaks") {
  CHECK(values(parse_csv("\"a,b\",\"say \"\"hi\"\"\",\"\"\n", "t.csv")) == Rows{{"a,b", "say \"hi\"", ""}});
  CHECK(values(parse_csv("\"two\nlines\",x\r\n\"crlf\r\nkept\",y", "t.csv")) ==
        Rows{{"two\nlines", "x"}, {"crlf\r\nkept", "y"}});
  CHECK(values(parse_csv("\"\"\"\"\n", "t.csv")) == Rows{{"\""}});
  CHECK(values(parse_csv("\"end\"", "t.csv")) == Rows{{"end"}});
}

TEST_CASE("csv: a UTF-8 byte-order mark is skipped and not counted as a column") {
  const auto records = parse_csv("\xEF\xBB\xBFname,office\n", "t.csv");
  REQUIRE(records.size() == 1);
  CHECK(values(records) == Rows{{"name", "office"}});
  CHECK(records[0].fields[0].column == 1);
  CHECK(records[0].fields[1].column == 6);
}

TEST_CASE("csv: records and fields know their line and column") {
  // Line 1: header; line 2: a quoted field spanning lines 2-3; line 4: blank; line 5: a record.
  const auto records = parse_csv("h1,h2\n\"x\ny\",z\n\nab,\xC3\xA9t\xC3\xA9,q\n", "t.csv");
  REQUIRE(records.size() == 3);
  CHECK(records[0].line == 1);
  CHECK(records[1].line == 2);
  CHECK(records[1].fields[0].line == 2);
  CHECK(records[1].fields[0].column == 1);
  CHECK(records[1].fields[1].line == 3);  // `z` starts on line 3, after `y",`
  CHECK(records[1].fields[1].column == 4);
  CHECK(records[2].line == 5);
  CHECK(records[2].fields[1].column == 4);
  CHECK(records[2].fields[2].column == 8);  // "été" is 3 code points (5 bytes)
}

TEST_CASE("csv: malformed quoting is a FormatError naming file, line and column") {
  CHECK(error_where("a,b\nx,y\"z\n") == "line 2, column 4");                  // quote inside an unquoted field
  CHECK(error_where("a,b\n\"x\"y,z\n") == "line 2, column 4");                // text after the closing quote
  CHECK(error_where("a,b\nc,\"never closed\nmore\n") == "line 2, column 3");  // at the opening quote
  CHECK(error_where("\"a\" ,b\n") == "line 1, column 4");                     // a space after the closing quote
}

TEST_CASE("csv: read_csv_file reads a file and reports a missing one as IoError") {
  qaview::test::TempDir dir;
  const auto path = dir / "t.csv";
  {
    std::ofstream out(path, std::ios::binary);
    out << "a,\"b\nc\"\r\n";
  }
  CHECK(values(read_csv_file(path)) == Rows{{"a", "b\nc"}});
  CHECK_THROWS_AS(read_csv_file(dir / "missing.csv"), qaview::IoError);
  try {
    read_csv_file(dir / "missing.csv");
  } catch (const qaview::IoError& e) {
    CHECK(e.path() == (dir / "missing.csv").string());
  }
}
