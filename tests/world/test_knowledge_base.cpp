// D: CSV import, in-memory validation, the SQLite file format and its error cases.
#include <catch2/catch.hpp>

#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "qaview/core/error.hpp"
#include "qaview/world/knowledge_base.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace qaview::world;
using qaview::FormatError;
using qaview::InvalidArgument;
using qaview::IoError;

namespace {

void write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  REQUIRE(out.good());
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename().string());
  return names;
}

/// Runs constant SQL on a database file with the SQLite API (to make foreign or damaged files).
void run_sql(const fs::path& db, const char* sql) {
  sqlite3* handle = nullptr;
  REQUIRE(sqlite3_open(db.c_str(), &handle) == SQLITE_OK);
  char* message = nullptr;
  const int rc = sqlite3_exec(handle, sql, nullptr, nullptr, &message);
  const std::string text = message ? message : "";
  sqlite3_free(message);
  sqlite3_close(handle);
  INFO(text);
  REQUIRE(rc == SQLITE_OK);
}

// Good CSV files exercising quoting, trimming, a BOM, CRLF and empty fields.
const std::string kLocationsCsv =
    "symbol,category,names\n"
    "cse101,office,\"room 101; office 101\"\n"
    "robotics_lab,lab,\"robotics lab;the lab, upstairs;room 150\"\n"
    "kitchen,kitchen,\n";
const std::string kTargetsCsv =
    "\xEF\xBB\xBFsymbol,kind,names\r\n"
    "person,person,person;someone\r\n"
    "food,object,\"food;\"\"fresh\"\" pizza\"\r\n"
    "occupied,state,occupied;busy\r\n";
const std::string kPeopleCsv =
    "name,aliases,office\n"
    "Michael Chung,Mike;Michael;Dr. Chung,cse101\n"
    "\"O'Brien, James\",Jim; Jimmy ;,robotics_lab\n"
    "Anna Kim,,\n";

struct CsvFiles {
  qaview::test::TempDir dir;
  fs::path people = dir / "people.csv";
  fs::path locations = dir / "locations.csv";
  fs::path targets = dir / "targets.csv";
  CsvFiles() {
    write_file(people, kPeopleCsv);
    write_file(locations, kLocationsCsv);
    write_file(targets, kTargetsCsv);
  }
  KnowledgeBaseContents read() const { return read_knowledge_base_csv(people, locations, targets); }
};

KnowledgeBaseContents sample_contents() {
  KnowledgeBaseContents c;
  c.locations = {{"kitchen", "kitchen", {"kitchen", "coffee room"}},
                 {"cse101", "office", {"room 101", "Büro 101"}},
                 {"closet", "", {}}};
  c.targets = {{"stapler", TargetKind::Object, {"stapler", "staple gun"}},
               {"person", TargetKind::Person, {"person", "someone"}},
               {"occupied", TargetKind::State, {"occupied"}}};
  c.people = {{"Robert'); DROP TABLE people; --", {"Bobby \"Tables\""}, std::string("kitchen")},
              {"José Álvarez", {"Pepe", "Jose"}, std::string("cse101")},
              {"Anna Kim", {}, std::nullopt}};
  return c;
}

/// Contents with enough rows to fill several database pages.
KnowledgeBaseContents large_contents() {
  KnowledgeBaseContents c;
  for (int i = 0; i < 300; ++i) {
    const std::string n = std::to_string(i);
    c.locations.push_back({"room" + n, "office", {"room number " + n, "office number " + n}});
    c.people.push_back({"Person " + n, {"alias a" + n, "alias b" + n}, "room" + n});
  }
  c.targets.push_back({"food", TargetKind::Object, {"food"}});
  return c;
}

/// Expects `open` to throw a FormatError naming `path`; returns its where().
std::string open_format_error(const fs::path& path) {
  try {
    KnowledgeBase::open(path);
  } catch (const FormatError& e) {
    CHECK(e.path() == path.string());
    CHECK(std::string(e.what()).find(path.string()) == 0);
    return e.where();
  }
  FAIL("no FormatError for " << path);
  return {};
}

}  // namespace

TEST_CASE("kb csv: import reads quoted, trimmed, BOM and CRLF files in file order") {
  CsvFiles files;
  const KnowledgeBaseContents c = files.read();
  const std::vector<LocationEntry> locations = {
      {"cse101", "office", {"room 101", "office 101"}},
      {"robotics_lab", "lab", {"robotics lab", "the lab, upstairs", "room 150"}},
      {"kitchen", "kitchen", {}}};
  const std::vector<TargetEntry> targets = {{"person", TargetKind::Person, {"person", "someone"}},
                                            {"food", TargetKind::Object, {"food", "\"fresh\" pizza"}},
                                            {"occupied", TargetKind::State, {"occupied", "busy"}}};
  const std::vector<Person> people = {{"Michael Chung", {"Mike", "Michael", "Dr. Chung"}, std::string("cse101")},
                                      {"O'Brien, James", {"Jim", "Jimmy"}, std::string("robotics_lab")},
                                      {"Anna Kim", {}, std::nullopt}};
  CHECK(c.locations == locations);
  CHECK(c.targets == targets);
  CHECK(c.people == people);
}

TEST_CASE("kb csv: every error names the file, the line and the column") {
  struct Case {
    const char* name;
    char file;  // 'p'eople, 'l'ocations, 't'argets
    std::string text;
    std::string where;
    std::string what;
  };
  const std::vector<Case> cases = {
      {"too few fields", 'p', "name,aliases,office\nAnna Kim,Anna\n", "line 2", "expected 3 fields"},
      {"too many fields", 'p', "name,aliases,office\nAnna Kim,Anna,cse101,extra\n", "line 2, column 22",
       "expected 3 fields (name,aliases,office), got 4"},
      {"field count after a multi-line field", 'l',
       "symbol,category,names\ncse101,office,\"room\n101\"\ncse102,office\n", "line 4", "got 2"},
      {"empty file", 'p', "", "line 1", "missing the header row 'name,aliases,office'"},
      {"wrong header", 'p', "name,office,aliases\nAnna Kim,,\n", "line 1",
       "header row must be 'name,aliases,office' (got 'name,office,aliases')"},
      {"header with a missing column", 't', "symbol,kind\nfood,object\n", "line 1", "header row must be"},
      {"unknown kind", 't', "symbol,kind,names\nfood,thing,food\n", "line 2, column 6", "unknown kind 'thing'"},
      {"office not a location", 'p', "name,aliases,office\nAnna Kim,,cse999\n", "line 2, column 11",
       "office: 'cse999' is not a location"},
      {"duplicate location symbol", 'l', "symbol,category,names\ncse101,office,a\nkitchen,kitchen,b\ncse101,office,c\n",
       "line 4, column 1", "duplicate 'cse101' (first at line 2)"},
      {"duplicate location name", 'l', "symbol,category,names\ncse101,office,room 101\ncse102,office,x;Room 101\n",
       "line 3, column 15", "names[1]: duplicate 'Room 101' (also of location 'cse101', line 2)"},
      {"duplicate target symbol", 't', "symbol,kind,names\nfood,object,food\nfood,object,snacks\n", "line 3, column 1",
       "duplicate 'food' (first at line 2)"},
      {"duplicate target name", 't', "symbol,kind,names\nfood,object,food\nsnack,object,Food\n", "line 3, column 14",
       "duplicate 'Food'"},
      {"duplicate person ignoring case", 'p', "name,aliases,office\nAnna Kim,,\nanna kim,,\n", "line 3, column 1",
       "duplicate 'anna kim' (first at line 2)"},
      {"alias listed twice", 'p', "name,aliases,office\nAnna Kim,Anna;anna,\n", "line 2, column 10",
       "aliases[1]: 'anna' is listed twice"},
      {"symbol with a space", 'l', "symbol,category,names\ncse 101,office,x\n", "line 2, column 1", "white space"},
      {"empty symbol", 't', "symbol,kind,names\n,object,x\n", "line 2, column 1", "symbol: is empty"},
      {"empty person name", 'p', "name,aliases,office\n  ,Anna,\n", "line 2, column 1", "name: is empty"},
      {"quote inside an unquoted field", 'p', "name,aliases,office\nAnna \"K\" Kim,,\n", "line 2, column 6",
       "inside an unquoted field"},
      {"unterminated quoted field", 't', "symbol,kind,names\nfood,object,\"food\n", "line 2, column 13",
       "not terminated"},
  };
  for (const Case& c : cases) {
    SECTION(c.name) {
      CsvFiles files;
      const fs::path& bad = c.file == 'p' ? files.people : c.file == 'l' ? files.locations : files.targets;
      write_file(bad, c.text);
      try {
        files.read();
        FAIL("no FormatError");
      } catch (const FormatError& e) {
        CHECK(e.path() == bad.string());
        CHECK(e.where() == c.where);
        CHECK_THAT(e.what(), Catch::Contains(c.what));
        CHECK_THAT(e.what(), Catch::StartsWith(bad.string() + ": " + c.where + ": "));
      }
    }
  }
}

TEST_CASE("kb csv: a missing file is an IoError naming it") {
  CsvFiles files;
  fs::remove(files.targets);
  try {
    files.read();
    FAIL("no IoError");
  } catch (const IoError& e) {
    CHECK(e.path() == files.targets.string());
  }
}

TEST_CASE("kb: from_contents sorts and finds entries") {
  const KnowledgeBase kb = KnowledgeBase::from_contents(sample_contents());
  REQUIRE(kb.locations().size() == 3);
  CHECK(kb.locations()[0].symbol == "closet");
  CHECK(kb.locations()[1].symbol == "cse101");
  CHECK(kb.locations()[2].symbol == "kitchen");
  CHECK(kb.targets()[0].symbol == "occupied");
  CHECK(kb.targets()[2].symbol == "stapler");
  CHECK(kb.people()[0].name == "Anna Kim");
  CHECK(kb.people()[2].name == "Robert'); DROP TABLE people; --");

  REQUIRE(kb.find_location("kitchen"));
  CHECK(kb.find_location("kitchen")->names == std::vector<std::string>{"kitchen", "coffee room"});
  CHECK(kb.find_location("kitche") == nullptr);
  CHECK(kb.find_location("zzz") == nullptr);
  REQUIRE(kb.find_target("person"));
  CHECK(kb.find_target("person")->kind == TargetKind::Person);
  CHECK(kb.find_target("food") == nullptr);
  REQUIRE(kb.find_person("José Álvarez"));
  CHECK(kb.find_person("José Álvarez")->office == std::optional<std::string>("cse101"));
  CHECK(kb.find_person("Pepe") == nullptr);  // aliases are not full names
  CHECK(&kb.contents().people == &kb.people());
}

TEST_CASE("kb: inconsistent contents are rejected naming the entry") {
  CHECK_FALSE(sample_contents().validate());
  struct Case {
    const char* name;
    std::function<void(KnowledgeBaseContents&)> damage;
    std::string parameter;
    std::string what;
  };
  const std::vector<Case> cases = {
      {"unknown office", [](auto& c) { c.people[2].office = "cse999"; }, "contents.people[2].office",
       "'cse999' is not a location"},
      {"empty office", [](auto& c) { c.people[2].office = ""; }, "contents.people[2].office", "is empty"},
      {"duplicate location", [](auto& c) { c.locations[2].symbol = "kitchen"; }, "contents.locations[2].symbol",
       "duplicate 'kitchen' (first at locations[0])"},
      {"unknown kind", [](auto& c) { c.targets[1].kind = static_cast<TargetKind>(7); }, "contents.targets[1].kind",
       "unknown target kind"},
      {"name with a separator", [](auto& c) { c.targets[0].names[1] = "staple;gun"; }, "contents.targets[0].names[1]",
       "contains ';'"},
      {"untrimmed alias", [](auto& c) { c.people[1].aliases[0] = " Pepe"; }, "contents.people[1].aliases[0]",
       "leading or trailing white space"},
      {"duplicate person ignoring case", [](auto& c) { c.people[0].name = "ANNA KIM"; }, "contents.people[2].name",
       "duplicate 'Anna Kim' (first at people[0])"},
  };
  for (const Case& c : cases) {
    SECTION(c.name) {
      KnowledgeBaseContents contents = sample_contents();
      c.damage(contents);
      const qaview::Validation why = contents.validate();
      REQUIRE(why);
      CHECK(why->field == c.parameter.substr(std::string("contents.").size()));
      CHECK_THAT(why->reason, Catch::Contains(c.what));
      try {
        KnowledgeBase::from_contents(contents);
        FAIL("no InvalidArgument");
      } catch (const InvalidArgument& e) {
        CHECK(e.parameter() == c.parameter);
        CHECK_THAT(e.what(), Catch::Contains(c.what));
      }
      qaview::test::TempDir dir;
      CHECK_THROWS_AS(write_knowledge_base(contents, dir / "kb.sqlite"), InvalidArgument);
      CHECK(listing(dir.path()).empty());  // nothing written
    }
  }
}

TEST_CASE("kb sqlite: contents -> file -> open gives the same contents") {
  qaview::test::TempDir dir;
  const auto path = dir / "kb.sqlite";
  const KnowledgeBaseContents contents = sample_contents();
  write_knowledge_base(contents, path);
  CHECK(listing(dir.path()) == std::set<std::string>{"kb.sqlite"});  // no temporary or journal left
  const KnowledgeBase kb = KnowledgeBase::open(path);
  CHECK(kb.contents() == KnowledgeBase::from_contents(contents).contents());
  // Names keep their order; the SQL-looking name and the quotes arrived as plain text.
  REQUIRE(kb.find_person("Robert'); DROP TABLE people; --"));
  CHECK(kb.find_person("Robert'); DROP TABLE people; --")->aliases == std::vector<std::string>{"Bobby \"Tables\""});
  CHECK(kb.find_location("cse101")->names == std::vector<std::string>{"room 101", "Büro 101"});
  CHECK(kb.find_location("closet")->names.empty());
  CHECK(kb.find_person("Anna Kim")->office == std::nullopt);

  SECTION("a large knowledge base, and the CSV import of the sample files") {
    const KnowledgeBaseContents large = large_contents();
    write_knowledge_base(large, path);  // replaces the file
    CHECK(KnowledgeBase::open(path).contents() == KnowledgeBase::from_contents(large).contents());
    CsvFiles files;
    write_knowledge_base(files.read(), path);
    CHECK(KnowledgeBase::open(path).contents() == KnowledgeBase::from_contents(files.read()).contents());
    CHECK(listing(dir.path()) == std::set<std::string>{"kb.sqlite"});
  }
}

TEST_CASE("kb sqlite: writing into a missing folder is an IoError and leaves nothing") {
  qaview::test::TempDir dir;
  CHECK_THROWS_AS(write_knowledge_base(sample_contents(), dir / "no" / "kb.sqlite"), IoError);
  CHECK(listing(dir.path()).empty());
}

TEST_CASE("kb sqlite: open does not modify the file") {
  qaview::test::TempDir dir;
  const auto path = dir / "kb.sqlite";
  write_knowledge_base(sample_contents(), path);
  const std::string before = read_file(path);
  const auto mtime = fs::last_write_time(path);
  fs::permissions(path, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  for (int i = 0; i < 3; ++i) CHECK(KnowledgeBase::open(path).people().size() == 3);
  CHECK(read_file(path) == before);
  CHECK(fs::last_write_time(path) == mtime);
  CHECK(listing(dir.path()) == std::set<std::string>{"kb.sqlite"});  // no -journal, -wal or -shm
}

TEST_CASE("kb sqlite: a missing file or a folder is an IoError") {
  qaview::test::TempDir dir;
  try {
    KnowledgeBase::open(dir / "missing.sqlite");
    FAIL("no IoError");
  } catch (const IoError& e) {
    CHECK(e.path() == (dir / "missing.sqlite").string());
    CHECK_THAT(e.what(), Catch::Contains("file not found"));
  }
  CHECK_THROWS_AS(KnowledgeBase::open(dir.path()), IoError);
}

TEST_CASE("kb sqlite: files that are not SQLite are FormatErrors naming the file") {
  qaview::test::TempDir dir;
  const auto path = dir / "kb.sqlite";
  SECTION("empty") {
    write_file(path, "");
    CHECK(open_format_error(path) == "file header");
  }
  SECTION("text") {
    write_file(path, "symbol,category,names\ncse101,office,room 101\n");
    CHECK(open_format_error(path) == "file header");
  }
  SECTION("random bytes") {
    std::mt19937_64 rng(42);
    std::string bytes(8192, '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 0xFFU);
    write_file(path, bytes);
    CHECK(open_format_error(path) == "file header");
    SECTION("random bytes after a SQLite header") {
      write_file(path, std::string("SQLite format 3\0", 16) + bytes);
      const std::string where = open_format_error(path);
      CHECK((where == "file header" || where == "database"));
    }
  }
}

TEST_CASE("kb sqlite: a truncated or damaged knowledge base is a FormatError") {
  qaview::test::TempDir dir;
  const auto good = dir / "good.sqlite";
  write_knowledge_base(large_contents(), good);
  const std::string bytes = read_file(good);
  REQUIRE(bytes.size() > 8 * 4096);
  const auto path = dir / "kb.sqlite";
  SECTION("truncated") {
    for (const std::size_t size : {std::size_t{50}, std::size_t{100}, std::size_t{4096}, bytes.size() / 2,
                                   bytes.size() - 4096, bytes.size() - 1}) {
      INFO("truncated to " << size << " of " << bytes.size() << " bytes");
      write_file(path, bytes.substr(0, size));
      const std::string where = open_format_error(path);
      CHECK((where == "file header" || where == "database" || where.rfind("table ", 0) == 0));
    }
  }
  SECTION("a page overwritten with garbage") {
    std::string damaged = bytes;
    for (std::size_t i = 3 * 4096; i < 4 * 4096; ++i) damaged[i] = static_cast<char>(i * 7919U);
    write_file(path, damaged);
    CHECK(open_format_error(path) != "");
  }
}

TEST_CASE("kb sqlite: SQLite files that are not qaview knowledge bases are FormatErrors") {
  struct Case {
    const char* name;
    bool start_from_kb;  // damage a good knowledge base, else start from an empty SQLite file
    const char* sql;
    std::string where;
    std::string what;
  };
  const std::vector<Case> cases = {
      {"no qaview tables", false, "CREATE TABLE people(name TEXT); INSERT INTO people VALUES ('Mike');",
       "table qaview_meta", "missing: not a qaview knowledge base"},
      {"another format in qaview_meta", false,
       "CREATE TABLE qaview_meta(key TEXT, value TEXT); INSERT INTO qaview_meta VALUES ('format', 'other');",
       "qaview_meta.format", "is 'other', expected 'qaview-kb'"},
      {"a newer schema version", true, "PRAGMA user_version = 2;", "user_version", "unsupported schema version 2"},
      {"a table missing", true, "DROP TABLE person_aliases;", "table person_aliases", "no such table"},
      {"an unknown kind", true,
       "PRAGMA ignore_check_constraints = ON; UPDATE targets SET kind = 'thing' WHERE symbol = 'stapler';",
       "table targets", "target 'stapler': unknown kind 'thing'"},
      {"rows breaking the consistency rules", true,
       "UPDATE assignments SET location = 'nowhere' WHERE person = (SELECT id FROM people WHERE name = 'José "
       "Álvarez');",
       "table people, name 'José Álvarez'", "office: 'nowhere' is not a location"},
      {"a NULL where text belongs", true,
       "CREATE TABLE t AS SELECT * FROM location_names; DROP TABLE location_names; "
       "CREATE TABLE location_names(symbol TEXT, position INTEGER, name TEXT); "
       "INSERT INTO location_names SELECT * FROM t; UPDATE location_names SET name = NULL; DROP TABLE t;",
       "table location_names", "column 'name' must hold text"},
  };
  for (const Case& c : cases) {
    SECTION(c.name) {
      qaview::test::TempDir dir;
      const auto path = dir / "kb.sqlite";
      if (c.start_from_kb) write_knowledge_base(sample_contents(), path);
      run_sql(path, c.sql);
      CHECK(open_format_error(path) == c.where);
      CHECK_THROWS_WITH(KnowledgeBase::open(path), Catch::Contains(c.what));
    }
  }
}
