#pragma once
// Private: the one thin RAII layer over SQLite's C API (knowledge base, image memory, question
// store): a connection, prepared statements, transactions. Every failure goes to the
// connection's policy, which throws the caller's IoError / FormatError naming the file, so that
// each caller keeps its own wording while none repeats the open / prepare / ROLLBACK code.
#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace qaview::detail::sqlite {

/// What the helper was doing when SQLite refused.
enum class Call { open, prepare, bind, step, exec, close };

/// One refusal, for a Policy to turn into an exception.
struct Failure {
  Call call;
  int code;                 ///< SQLite's result code (extended when Options::extended_codes).
  std::string message;      ///< SQLite's explanation (sqlite3_errmsg, or sqlite3_errstr without a handle).
  std::string_view what{};  ///< The caller's words for this call (Statement::step(what)), or empty.
};

/// Throws the caller's exception for a failure (it must throw: it is not expected to return).
using Policy = std::function<void(const Failure&)>;

/// The usual policy, naming `file`: FormatError(file, "database", what + ": " + message) for a
/// file that is not a database or is corrupt, IoError(file, what + ": disk full (" + message +
/// ")") for a full disk, IoError(file, what + ": " + message) otherwise. `what` is the failure's
/// own words, else `opening` for an open and `preparing a query`, `binding a value`, `query`,
/// `statement`, `closing the database` for the other calls.
Policy classify(std::string file, std::string opening = "cannot open the database");

/// `file:` URI opening `path` read-only and immutable (with SQLITE_OPEN_URI): SQLite then takes
/// no lock and writes no journal, so that a file of a read-only folder or medium opens too.
std::string immutable_uri(const std::filesystem::path& path);

/// How a connection opens.
struct Options {
  int flags = SQLITE_OPEN_READONLY;  ///< SQLITE_OPEN_* (READONLY, READWRITE | CREATE, URI, [NO|FULL]MUTEX).
  int busy_timeout_ms = 0;           ///< How long to wait for another connection's lock (0: not at all).
  bool extended_codes = false;       ///< Failure::code is an extended result code.
};

/// An open database; closed by the destructor (or close()). Statements and transactions refer
/// to it: it must outlive them and not move while they exist.
class Connection {
public:
  /// Opens `name` (a path, or a `file:` URI with SQLITE_OPEN_URI); a refusal goes to `policy`
  /// as Call::open (SQLite opens a file lazily: a file that is not a database fails later).
  Connection(const std::string& name, const Options& options, Policy policy);
  ~Connection();
  Connection(Connection&&) noexcept = default;
  Connection& operator=(Connection&&) noexcept = default;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  /// Runs SQL without results (several statements allowed).
  void exec(const char* sql);
  /// Whether a table of that name exists.
  bool has_table(std::string_view name);
  /// `PRAGMA user_version`: the number the writer stamped on the file (-1 without an answer).
  std::int64_t user_version();
  /// The rowid of the last INSERT on this connection.
  std::int64_t last_insert_rowid() const noexcept;
  /// Closes now, reporting a refusal (e.g. statements left open) as Call::close.
  void close();

  sqlite3* handle() const noexcept { return db_.get(); }
  /// Reports SQLite's current error on this connection to the policy; throws.
  [[noreturn]] void fail(Call call, int code, std::string_view what = {}) const;
  /// Reports a failure to the policy; throws.
  [[noreturn]] void report(const Failure& failure) const;

private:
  struct Closer {
    void operator()(sqlite3* db) const noexcept { sqlite3_close_v2(db); }
  };

  std::unique_ptr<sqlite3, Closer> db_;
  Policy policy_;
};

/// One prepared statement; every value goes through a bind() call, never into the SQL text.
class Statement {
public:
  Statement(Connection& db, const char* sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, double v);
  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }
  Statement& bind(int i, std::string_view v);
  Statement& bind(int i, const char* v) { return bind(i, std::string_view(v)); }
  Statement& bind_blob(int i, std::span<const std::uint8_t> v);
  Statement& bind_null(int i);

  /// Steps once: true while there is a row, false when done. A failure goes to the policy with
  /// `what` (the caller's words for it, may be empty).
  bool step(std::string_view what = {});
  /// Steps to the end (an INSERT, or any statement whose rows do not matter) and resets.
  void run();
  /// Rewinds for new bindings (the old ones are cleared).
  void reset();

  int type(int i) const { return sqlite3_column_type(stmt_, i); }
  bool is_null(int i) const { return type(i) == SQLITE_NULL; }
  double real(int i) const { return sqlite3_column_double(stmt_, i); }
  std::int64_t integer(int i) const { return sqlite3_column_int64(stmt_, i); }
  std::string text(int i) const;
  std::vector<std::uint8_t> blob(int i) const;

private:
  Statement& check_bind(int rc);

  Connection& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

/// BEGIN IMMEDIATE on construction, ROLLBACK in the destructor unless commit() succeeded: a
/// throw between the two leaves the database as it was.
class Transaction {
public:
  explicit Transaction(Connection& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;

  void commit();

private:
  Connection& db_;
  bool done_ = false;
};

}  // namespace qaview::detail::sqlite
