#pragma once
// A thin RAII layer over SQLite's C API for the memory: a connection and prepared statements
// whose failures are IoError / FormatError naming the database file.
#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <string>

namespace qaview::memory::detail {

/// The error SQLite reported for `db` as a qaview error naming `path`: FormatError for a file
/// that is not a database or is corrupt, IoError otherwise (disk full, I/O, busy, read-only).
[[noreturn]] void throw_sqlite(sqlite3* db, int code, const std::string& path, const std::string& what);

/// One prepared statement; step() returns true while there is a row.
class Statement {
public:
  Statement(sqlite3* db, const char* sql, const std::string& path);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, double v);
  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }
  Statement& bind(int i, const std::string& v);
  bool step();
  void reset();

  double real(int i) const { return sqlite3_column_double(stmt_, i); }
  std::int64_t integer(int i) const { return sqlite3_column_int64(stmt_, i); }
  std::string text(int i) const;

private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string path_;
};

/// Runs SQL without results (several statements allowed).
void exec(sqlite3* db, const char* sql, const std::string& path);

}  // namespace qaview::memory::detail
