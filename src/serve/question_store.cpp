#include "qaview/serve/question_store.hpp"

#include <sqlite3.h>

#include <nlohmann/json.hpp>

#include "qaview/core/error.hpp"
#include "serve/api_json.hpp"

namespace qaview::serve {

namespace {

// One table; `record` is the question without its images as JSON (detail::question_record).
constexpr const char* kSchema =
    "CREATE TABLE IF NOT EXISTS questions(id INTEGER PRIMARY KEY, status TEXT NOT NULL, record TEXT NOT NULL, "
    "image BLOB, figure BLOB);"
    "CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
    "INSERT OR IGNORE INTO meta(key, value) VALUES('format', 'qaview-serve-questions 1');";

struct Closer {
  void operator()(sqlite3* db) const noexcept { sqlite3_close(db); }
};
struct Finalizer {
  void operator()(sqlite3_stmt* s) const noexcept { sqlite3_finalize(s); }
};
using Stmt = std::unique_ptr<sqlite3_stmt, Finalizer>;

PngBytes blob(sqlite3_stmt* s, int column) {
  if (sqlite3_column_type(s, column) == SQLITE_NULL) return nullptr;
  const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(s, column));
  const auto n = static_cast<std::size_t>(sqlite3_column_bytes(s, column));
  return std::make_shared<const std::vector<std::uint8_t>>(p, p + n);
}

}  // namespace

struct QuestionStore::Impl {
  std::filesystem::path file;
  std::unique_ptr<sqlite3, Closer> db;
  mutable std::mutex mutex;

  [[noreturn]] void fail(const std::string& what) const {
    throw IoError(file.string(), what + ": " + (db ? sqlite3_errmsg(db.get()) : "cannot open"));
  }
  Stmt prepare(const char* sql) const {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db.get(), sql, -1, &s, nullptr) != SQLITE_OK) fail("cannot prepare a statement");
    return Stmt(s);
  }
  void exec(const char* sql) const {
    if (sqlite3_exec(db.get(), sql, nullptr, nullptr, nullptr) != SQLITE_OK) fail("cannot run a statement");
  }
};

QuestionStore::QuestionStore(const std::filesystem::path& file) : impl_(std::make_unique<Impl>()) {
  impl_->file = file;
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  sqlite3* raw = nullptr;
  const int rc =
      sqlite3_open_v2(file.c_str(), &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX, nullptr);
  impl_->db.reset(raw);
  if (rc != SQLITE_OK) impl_->fail("cannot open the question database");
  sqlite3_busy_timeout(raw, 2000);
  // WAL: readers of other processes never block the server; NORMAL sync: a crash may lose the
  // last write, never corrupt the file.
  impl_->exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
  impl_->exec(kSchema);
  auto s = impl_->prepare("SELECT value FROM meta WHERE key = 'format'");
  if (sqlite3_step(s.get()) != SQLITE_ROW ||
      std::string(reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 0))) != "qaview-serve-questions 1")
    throw IoError(file.string(), "not a qaview-serve question database (format 1)");
}

QuestionStore::~QuestionStore() = default;

std::vector<Question> QuestionStore::load(std::size_t limit) const {
  std::lock_guard lock(impl_->mutex);
  auto s = impl_->prepare(
      "SELECT id, record, image, figure FROM (SELECT * FROM questions ORDER BY id DESC LIMIT ?) ORDER BY id");
  sqlite3_bind_int64(s.get(), 1, static_cast<sqlite3_int64>(std::min<std::size_t>(limit, 1u << 30)));
  std::vector<Question> out;
  int rc;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
    const auto id = static_cast<std::uint64_t>(sqlite3_column_int64(s.get(), 0));
    const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 1));
    try {
      Question q = detail::question_from_record(nlohmann::json::parse(text ? text : ""));
      q.id = id;
      q.image = blob(s.get(), 2);
      q.figure = blob(s.get(), 3);
      out.push_back(std::move(q));
    } catch (const std::exception& e) {
      throw FormatError(impl_->file.string(), "question " + std::to_string(id), e.what());
    }
  }
  if (rc != SQLITE_DONE) impl_->fail("cannot read the questions");
  return out;
}

void QuestionStore::save(const Question& q) {
  const std::string record = detail::question_record(q).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  const std::string status = to_string(q.status);
  std::lock_guard lock(impl_->mutex);
  auto s = impl_->prepare("INSERT OR REPLACE INTO questions(id, status, record, image, figure) VALUES(?, ?, ?, ?, ?)");
  sqlite3_bind_int64(s.get(), 1, static_cast<sqlite3_int64>(q.id));
  sqlite3_bind_text(s.get(), 2, status.data(), static_cast<int>(status.size()), SQLITE_STATIC);
  sqlite3_bind_text(s.get(), 3, record.data(), static_cast<int>(record.size()), SQLITE_STATIC);
  const auto bind_png = [&](int index, const PngBytes& png) {
    if (png)
      sqlite3_bind_blob(s.get(), index, png->data(), static_cast<int>(png->size()), SQLITE_STATIC);
    else
      sqlite3_bind_null(s.get(), index);
  };
  bind_png(4, q.image);
  bind_png(5, q.figure);
  if (sqlite3_step(s.get()) != SQLITE_DONE) impl_->fail("cannot save question " + std::to_string(q.id));
}

std::uint64_t QuestionStore::max_id() const {
  std::lock_guard lock(impl_->mutex);
  auto s = impl_->prepare("SELECT COALESCE(MAX(id), 0) FROM questions");
  if (sqlite3_step(s.get()) != SQLITE_ROW) impl_->fail("cannot read the questions");
  return static_cast<std::uint64_t>(sqlite3_column_int64(s.get(), 0));
}

const std::filesystem::path& QuestionStore::file() const noexcept {
  return impl_->file;
}

}  // namespace qaview::serve
