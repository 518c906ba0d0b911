#pragma once
/// @file
/// A strict RFC 4180 CSV reader (private to the library).
///
/// Accepted input: fields separated by `,`, records by CRLF or LF (a lone CR also ends a line);
/// a field that starts with `"` is quoted: it ends at the next lone `"`, `""` inside it is one
/// `"`, and it may contain `,`, CR and LF (kept as they are). A UTF-8 byte-order mark at the
/// start is skipped. The last record may or may not end with a line break. Lines with no
/// characters at all are skipped (they are not records). Spaces are part of a field.
/// Rejected with a FormatError naming the file, line and column: a `"` inside an unquoted field,
/// a character other than `,` or a line break after a closing quote, an unterminated quoted
/// field (reported at its opening quote).

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace qaview::world::detail {

/// One field and where it starts in the file.
struct CsvField {
  std::string value;       ///< unescaped text
  std::size_t line = 0;    ///< 1-based line of its first character (of its opening quote if quoted)
  std::size_t column = 0;  ///< 1-based column (in UTF-8 code points, BOM not counted)
};

/// One record (a row) of fields.
struct CsvRecord {
  std::vector<CsvField> fields;
  std::size_t line = 0;  ///< 1-based line on which the record starts
};

/// `line L, column C`, the `where` of a FormatError about a CSV position.
std::string csv_position(std::size_t line, std::size_t column);

/// Parses CSV text; `source` names the file in errors. Throws FormatError.
std::vector<CsvRecord> parse_csv(std::string_view text, const std::string& source);

/// Reads and parses a CSV file. Throws IoError (cannot read) or FormatError.
std::vector<CsvRecord> read_csv_file(const std::filesystem::path& path);

}  // namespace qaview::world::detail
