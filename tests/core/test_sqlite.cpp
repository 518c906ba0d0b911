// The shared SQLite helper: transactions roll back on a throw, failures name the file.
#include <catch2/catch.hpp>

#include <fstream>
#include <stdexcept>

#include "core/detail/sqlite.hpp"
#include "qaview/core/error.hpp"
#include "test_support.hpp"

using namespace qaview;
namespace sqlite = qaview::detail::sqlite;

namespace {

constexpr sqlite::Options kCreate{SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE};

sqlite::Connection open_table(const std::filesystem::path& file) {
  sqlite::Connection db(file.string(), kCreate, sqlite::classify(file.string()));
  db.exec("CREATE TABLE IF NOT EXISTS t(v TEXT NOT NULL)");
  return db;
}

std::int64_t rows(sqlite::Connection& db, std::string_view v) {
  sqlite::Statement s(db, "SELECT count(*) FROM t WHERE v = ?1");
  s.bind(1, v);
  REQUIRE(s.step());
  return s.integer(0);
}

void insert(sqlite::Connection& db, std::string_view v) {
  sqlite::Statement(db, "INSERT INTO t(v) VALUES(?1)").bind(1, v).run();
}

}  // namespace

TEST_CASE("a transaction that throws rolls back, a committed one keeps its row", "[core][sqlite]") {
  const test::TempDir dir;
  const auto file = dir / "t.sqlite";
  {
    auto db = open_table(file);
    CHECK_THROWS_AS(
        [&] {
          sqlite::Transaction tx(db);
          insert(db, "lost");
          CHECK(rows(db, "lost") == 1);  // inside the transaction the row is there
          throw std::runtime_error("stop");
        }(),
        std::runtime_error);
    CHECK(rows(db, "lost") == 0);
    {
      sqlite::Transaction tx(db);
      insert(db, "kept");
      tx.commit();
    }
    CHECK(rows(db, "kept") == 1);
    // A transaction left without commit() rolls back too; the connection is usable afterwards.
    {
      sqlite::Transaction tx(db);
      insert(db, "forgotten");
    }
    CHECK(rows(db, "forgotten") == 0);
  }
  auto again = open_table(file);  // on disk as well
  CHECK(rows(again, "kept") == 1);
  CHECK(rows(again, "lost") == 0);
}

TEST_CASE("a file that is not a database is a FormatError naming the file", "[core][sqlite]") {
  const test::TempDir dir;
  const auto file = dir / "junk.sqlite";
  std::ofstream(file) << "this is not a database at all, just some text that fills a header.....";
  sqlite::Connection db(file.string(), {SQLITE_OPEN_READONLY}, sqlite::classify(file.string()));
  try {
    db.has_table("t");
    FAIL("no error");
  } catch (const FormatError& e) {
    CHECK(e.path() == file.string());
    CHECK(e.where() == "database");
    CHECK_THAT(e.what(), Catch::Contains("junk.sqlite") && Catch::Contains("not a database"));
  }
}

TEST_CASE("a missing file opened read-only is an IoError naming the file", "[core][sqlite]") {
  const test::TempDir dir;
  const auto file = dir / "missing.sqlite";
  try {
    sqlite::Connection db(file.string(), {SQLITE_OPEN_READONLY}, sqlite::classify(file.string(), "cannot open"));
    FAIL("no error");
  } catch (const IoError& e) {
    CHECK(e.path() == file.string());
    CHECK_THAT(e.what(), Catch::StartsWith(file.string() + ": cannot open: "));
  }
  CHECK_FALSE(std::filesystem::exists(file));  // read-only: nothing created
}

TEST_CASE("failures go to the connection's policy with the caller's words", "[core][sqlite]") {
  const test::TempDir dir;
  const auto file = dir / "p.sqlite";
  std::vector<sqlite::Call> calls;
  const sqlite::Policy policy = [&](const sqlite::Failure& f) {
    calls.push_back(f.call);
    throw IoError(file.string(), std::string(f.what.empty() ? "-" : f.what) + ": " + f.message);
  };
  sqlite::Connection db(file.string(), kCreate, policy);
  db.exec("CREATE TABLE t(v TEXT NOT NULL)");
  CHECK_THROWS_WITH(sqlite::Statement(db, "SELECT v FROM nowhere"),
                    Catch::StartsWith(file.string() + ": -: no such table"));
  sqlite::Statement s(db, "INSERT INTO t(v) VALUES(?1)");
  s.bind_null(1);
  CHECK_THROWS_WITH(s.step("saving"), Catch::Contains(": saving: NOT NULL constraint failed"));
  s.bind(1, "ok");
  CHECK_FALSE(s.step());  // the statement runs again after a failure
  CHECK_THROWS_AS(db.exec("NOT SQL"), IoError);
  CHECK(calls == std::vector{sqlite::Call::prepare, sqlite::Call::step, sqlite::Call::exec});
  CHECK(db.last_insert_rowid() == 1);
  CHECK(db.has_table("t"));
  CHECK_FALSE(db.has_table("u"));
  db.exec("PRAGMA user_version = 7");
  CHECK(db.user_version() == 7);
}
