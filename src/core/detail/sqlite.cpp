#include "core/detail/sqlite.hpp"

#include <cctype>
#include <utility>

#include "qaview/core/error.hpp"

namespace qaview::detail::sqlite {

namespace {

std::string_view default_words(Call call) noexcept {
  switch (call) {
    case Call::open:
      return "cannot open the database";
    case Call::prepare:
      return "preparing a query";
    case Call::bind:
      return "binding a value";
    case Call::step:
      return "query";
    case Call::exec:
      return "statement";
    case Call::close:
      return "closing the database";
  }
  return "query";
}

}  // namespace

Policy classify(std::string file, std::string opening) {
  return [file = std::move(file), opening = std::move(opening)](const Failure& f) {
    const std::string what(!f.what.empty() ? f.what : f.call == Call::open ? opening : default_words(f.call));
    const int primary = f.code & 0xff;
    if (primary == SQLITE_NOTADB || primary == SQLITE_CORRUPT)
      throw FormatError(file, "database", what + ": " + f.message);
    if (primary == SQLITE_FULL) throw IoError(file, what + ": disk full (" + f.message + ")");
    throw IoError(file, what + ": " + f.message);
  };
}

std::string immutable_uri(const std::filesystem::path& path) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string uri = "file:";
  for (const char ch : std::filesystem::absolute(path).generic_string()) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || c == '/' || c == '-' || c == '.' || c == '_' || c == '~') {
      uri += ch;
    } else {
      uri += '%';
      uri += kHex[c >> 4U];
      uri += kHex[c & 0xFU];
    }
  }
  return uri + "?mode=ro&immutable=1";
}

// ---------------------------------------------------------------------------------------------
// Connection

Connection::Connection(const std::string& name, const Options& options, Policy policy) : policy_(std::move(policy)) {
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(name.c_str(), &raw, options.flags, nullptr);
  db_.reset(raw);  // closed even when the open failed (SQLite returns a handle for the message)
  if (rc != SQLITE_OK) fail(Call::open, rc);
  if (options.extended_codes) sqlite3_extended_result_codes(raw, 1);
  if (options.busy_timeout_ms > 0) sqlite3_busy_timeout(raw, options.busy_timeout_ms);
}

Connection::~Connection() = default;

void Connection::report(const Failure& failure) const {
  policy_(failure);
  throw Error("SQLite: " + failure.message);  // a policy that did not throw
}

void Connection::fail(Call call, int code, std::string_view what) const {
  report({call, code, db_ ? sqlite3_errmsg(db_.get()) : sqlite3_errstr(code), what});
}

void Connection::exec(const char* sql) {
  const int rc = sqlite3_exec(db_.get(), sql, nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) fail(Call::exec, rc);
}

bool Connection::has_table(std::string_view name) {
  Statement s(*this, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?1");
  s.bind(1, name);
  return s.step();
}

std::int64_t Connection::user_version() {
  Statement s(*this, "PRAGMA user_version");
  return s.step() ? s.integer(0) : -1;
}

std::int64_t Connection::last_insert_rowid() const noexcept {
  return sqlite3_last_insert_rowid(db_.get());
}

void Connection::close() {
  sqlite3* db = db_.release();
  const int rc = sqlite3_close(db);
  if (rc == SQLITE_OK) return;
  Failure failure{Call::close, rc, sqlite3_errmsg(db)};
  sqlite3_close_v2(db);  // closes once the statements left open are finalized
  report(failure);
}

// ---------------------------------------------------------------------------------------------
// Statement

Statement::Statement(Connection& db, const char* sql) : db_(db) {
  const int rc = sqlite3_prepare_v2(db.handle(), sql, -1, &stmt_, nullptr);
  if (rc != SQLITE_OK) db.fail(Call::prepare, rc);
}

Statement::~Statement() {
  sqlite3_finalize(stmt_);
}

Statement& Statement::check_bind(int rc) {
  if (rc != SQLITE_OK) db_.fail(Call::bind, rc);
  return *this;
}

Statement& Statement::bind(int i, double v) {
  return check_bind(sqlite3_bind_double(stmt_, i, v));
}

Statement& Statement::bind(int i, std::int64_t v) {
  return check_bind(sqlite3_bind_int64(stmt_, i, v));
}

Statement& Statement::bind(int i, std::string_view v) {
  return check_bind(sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
}

Statement& Statement::bind_blob(int i, std::span<const std::uint8_t> v) {
  return check_bind(sqlite3_bind_blob(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
}

Statement& Statement::bind_null(int i) {
  return check_bind(sqlite3_bind_null(stmt_, i));
}

bool Statement::step(std::string_view what) {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  Failure failure{Call::step, rc, sqlite3_errmsg(db_.handle()), what};
  sqlite3_reset(stmt_);  // the statement can run again
  db_.report(failure);
}

void Statement::run() {
  while (step()) {
  }
  reset();
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

std::string Statement::text(int i) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, i));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i))) : std::string();
}

std::vector<std::uint8_t> Statement::blob(int i) const {
  const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_, i));
  return p ? std::vector<std::uint8_t>(p, p + sqlite3_column_bytes(stmt_, i)) : std::vector<std::uint8_t>();
}

// ---------------------------------------------------------------------------------------------
// Transaction

Transaction::Transaction(Connection& db) : db_(db) {
  db_.exec("BEGIN IMMEDIATE");
}

Transaction::~Transaction() {
  if (!done_) sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);  // may be rolled back already
}

void Transaction::commit() {
  db_.exec("COMMIT");
  done_ = true;
}

}  // namespace qaview::detail::sqlite
