#include "world/detail/csv.hpp"

#include "core/detail/text_input.hpp"
#include "qaview/core/error.hpp"

namespace qaview::world::detail {
namespace {

/// A UTF-8 continuation byte (10xxxxxx) does not start a new column.
bool is_continuation(char c) noexcept {
  return (static_cast<unsigned char>(c) & 0xC0U) == 0x80U;
}

bool is_line_break(char c) noexcept {
  return c == '\n' || c == '\r';
}

/// Scans text with a running line / column.
class Cursor {
public:
  explicit Cursor(std::string_view text) : text_(text) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
  }
  bool done() const noexcept { return pos_ >= text_.size(); }
  char peek() const noexcept { return text_[pos_]; }
  bool next_is(char c) const noexcept { return pos_ + 1 < text_.size() && text_[pos_ + 1] == c; }
  std::size_t line() const noexcept { return line_; }
  std::size_t column() const noexcept { return column_; }

  /// Consumes one character that is not a line break, appending it to `out` when given.
  void take(std::string* out = nullptr) {
    const char c = text_[pos_++];
    if (out) *out += c;
    if (!is_continuation(c)) ++column_;
  }
  /// Consumes a line break (CRLF, LF or CR), appending it to `out` when given.
  void take_line_break(std::string* out = nullptr) {
    const std::size_t length = (peek() == '\r' && next_is('\n')) ? 2 : 1;
    if (out) out->append(text_.substr(pos_, length));
    pos_ += length;
    ++line_;
    column_ = 1;
  }

private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::size_t column_ = 1;
};

CsvField parse_field(Cursor& in, const std::string& source) {
  CsvField field;
  field.line = in.line();
  field.column = in.column();
  if (in.done() || in.peek() != '"') {
    while (!in.done() && in.peek() != ',' && !is_line_break(in.peek())) {
      if (in.peek() == '"')
        throw FormatError(source, csv_position(in.line(), in.column()),
                          "'\"' inside an unquoted field (quote the whole field and write a quote as \"\")");
      in.take(&field.value);
    }
    return field;
  }
  in.take();  // opening quote
  for (;;) {
    if (in.done())
      throw FormatError(source, csv_position(field.line, field.column),
                        "quoted field is not terminated (missing closing '\"')");
    if (is_line_break(in.peek())) {
      in.take_line_break(&field.value);
    } else if (in.peek() != '"') {
      in.take(&field.value);
    } else if (in.next_is('"')) {
      in.take(&field.value);  // the first of "" is the quote, the second is dropped
      in.take();
    } else {
      in.take();  // closing quote
      break;
    }
  }
  if (!in.done() && in.peek() != ',' && !is_line_break(in.peek()))
    throw FormatError(source, csv_position(in.line(), in.column()),
                      "expected ',' or the end of the line after a closing '\"'");
  return field;
}

}  // namespace

std::string csv_position(std::size_t line, std::size_t column) {
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

std::vector<CsvRecord> parse_csv(std::string_view text, const std::string& source) {
  std::vector<CsvRecord> records;
  Cursor in(text);
  while (!in.done()) {
    if (is_line_break(in.peek())) {  // an empty line is not a record
      in.take_line_break();
      continue;
    }
    CsvRecord record;
    record.line = in.line();
    for (;;) {
      record.fields.push_back(parse_field(in, source));
      if (in.done() || in.peek() != ',') break;
      in.take();  // separator
    }
    records.push_back(std::move(record));
    if (!in.done()) in.take_line_break();
  }
  return records;
}

std::vector<CsvRecord> read_csv_file(const std::filesystem::path& path) {
  return parse_csv(qaview::detail::read_text_file(path), path.string());
}

}  // namespace qaview::world::detail
