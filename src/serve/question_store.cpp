#include "qaview/serve/question_store.hpp"

#include <optional>

#include <nlohmann/json.hpp>

#include "core/detail/json_input.hpp"
#include "core/detail/sqlite.hpp"
#include "qaview/core/error.hpp"
#include "serve/api_json.hpp"

namespace qaview::serve {

namespace {

// `record` is the question without its images as JSON (detail::question_record); the pictures
// of its evidence (QuestionVerdict::evidence, by index) are rows of `evidence`, written in the
// same transaction as the question. A file of a server without verdicts gains the empty table.
constexpr const char* kSchema =
    "CREATE TABLE IF NOT EXISTS questions(id INTEGER PRIMARY KEY, status TEXT NOT NULL, record TEXT NOT NULL, "
    "image BLOB, figure BLOB);"
    "CREATE TABLE IF NOT EXISTS evidence(question INTEGER NOT NULL, idx INTEGER NOT NULL, image BLOB NOT NULL, "
    "PRIMARY KEY(question, idx));"
    "CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
    "INSERT OR IGNORE INTO meta(key, value) VALUES('format', 'qaview-serve-questions 1');";

namespace sqlite = qaview::detail::sqlite;
using sqlite::Call;
using sqlite::Statement;

constexpr const char* kNotOurs = "not a qaview-serve question database (format 1)";

PngBytes blob(const Statement& s, int column) {
  if (s.is_null(column)) return nullptr;
  return std::make_shared<const std::vector<std::uint8_t>>(s.blob(column));
}

/// Every failure is an IoError naming the file, in the words of the call that failed.
sqlite::Policy failures(std::string file) {
  return [file = std::move(file)](const sqlite::Failure& f) {
    const std::string what = !f.what.empty()           ? std::string(f.what)
                             : f.call == Call::open    ? "cannot open the question database"
                             : f.call == Call::prepare ? "cannot prepare a statement"
                                                       : "cannot run a statement";
    throw IoError(file, what + ": " + f.message);
  };
}

}  // namespace

struct QuestionStore::Impl {
  std::filesystem::path file;
  std::optional<sqlite::Connection> db;
  mutable std::mutex mutex;
};

QuestionStore::QuestionStore(const std::filesystem::path& file) : impl_(std::make_unique<Impl>()) {
  impl_->file = file;
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  auto& db = impl_->db.emplace(
      file.string(), sqlite::Options{SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX, 2000},
      failures(file.string()));
  // WAL: readers of other processes never block the server; NORMAL sync: a crash may lose the
  // last write, never corrupt the file.
  db.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
  db.exec(kSchema);
  Statement s(db, "SELECT value FROM meta WHERE key = 'format'");
  if (!s.step(kNotOurs) || s.text(0) != "qaview-serve-questions 1") throw IoError(file.string(), kNotOurs);
}

QuestionStore::~QuestionStore() = default;

std::vector<Question> QuestionStore::load(std::size_t limit) const {
  std::lock_guard lock(impl_->mutex);
  Statement s(*impl_->db,
              "SELECT id, record, image, figure FROM (SELECT * FROM questions ORDER BY id DESC LIMIT ?) ORDER BY id");
  s.bind(1, static_cast<std::int64_t>(std::min<std::size_t>(limit, 1u << 30)));
  std::vector<Question> out;
  while (s.step("cannot read the questions")) {
    const auto id = static_cast<std::uint64_t>(s.integer(0));
    try {
      Question q = detail::question_from_record(
          qaview::detail::parse_json(s.text(1), impl_->file.string() + ": question " + std::to_string(id)));
      q.id = id;
      q.image = blob(s, 2);
      q.figure = blob(s, 3);
      if (q.verdict && !q.verdict->evidence.empty()) {
        Statement e(*impl_->db, "SELECT idx, image FROM evidence WHERE question = ? ORDER BY idx");
        e.bind(1, static_cast<std::int64_t>(id));
        auto& images = q.verdict->evidence;
        while (e.step("cannot read the evidence"))
          if (const auto idx = e.integer(0); idx >= 0 && idx < static_cast<std::int64_t>(images.size()))
            images[static_cast<std::size_t>(idx)].image = blob(e, 1);
      }
      out.push_back(std::move(q));
    } catch (const std::exception& e) {
      throw FormatError(impl_->file.string(), "question " + std::to_string(id), e.what());
    }
  }
  return out;
}

void QuestionStore::save(const Question& q) {
  const std::string record = detail::question_record(q).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  const std::string status = to_string(q.status);
  const std::string what = "cannot save question " + std::to_string(q.id);
  std::lock_guard lock(impl_->mutex);
  // The question and its evidence pictures together: a crash keeps both or neither.
  sqlite::Transaction transaction(*impl_->db);
  Statement s(*impl_->db, "INSERT OR REPLACE INTO questions(id, status, record, image, figure) VALUES(?, ?, ?, ?, ?)");
  s.bind(1, static_cast<std::int64_t>(q.id)).bind(2, status).bind(3, record);
  const auto bind_png = [&](int index, const PngBytes& png) {
    if (png)
      s.bind_blob(index, *png);
    else
      s.bind_null(index);
  };
  bind_png(4, q.image);
  bind_png(5, q.figure);
  s.step(what);
  Statement clear(*impl_->db, "DELETE FROM evidence WHERE question = ?");
  clear.bind(1, static_cast<std::int64_t>(q.id));
  clear.step(what);
  if (q.verdict) {
    Statement add(*impl_->db, "INSERT INTO evidence(question, idx, image) VALUES(?, ?, ?)");
    for (std::size_t i = 0; i < q.verdict->evidence.size(); ++i) {
      if (!q.verdict->evidence[i].image) continue;
      add.bind(1, static_cast<std::int64_t>(q.id)).bind(2, static_cast<std::int64_t>(i));
      add.bind_blob(3, *q.verdict->evidence[i].image);
      add.step(what);
      add.reset();
    }
  }
  transaction.commit();
}

std::uint64_t QuestionStore::max_id() const {
  std::lock_guard lock(impl_->mutex);
  Statement s(*impl_->db, "SELECT COALESCE(MAX(id), 0) FROM questions");
  return s.step("cannot read the questions") ? static_cast<std::uint64_t>(s.integer(0)) : 0;
}

const std::filesystem::path& QuestionStore::file() const noexcept {
  return impl_->file;
}

}  // namespace qaview::serve
