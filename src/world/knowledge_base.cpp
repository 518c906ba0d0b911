#include "qaview/world/knowledge_base.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <map>
#include <system_error>
#include <unordered_map>
#include <utility>

#include "core/detail/sqlite.hpp"
#include "core/detail/text_input.hpp"
#include "qaview/core/atomic_file.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/strings.hpp"
#include "world/detail/knowledge_base_rules.hpp"

namespace qaview::world {

// ---------------------------------------------------------------------------------------------
// Kinds and consistency rules

std::string_view to_string(TargetKind kind) noexcept {
  switch (kind) {
    case TargetKind::Person:
      return "person";
    case TargetKind::Object:
      return "object";
    case TargetKind::State:
      return "state";
  }
  return "unknown";
}

std::optional<TargetKind> target_kind_from_string(std::string_view name) noexcept {
  for (const TargetKind kind : {TargetKind::Person, TargetKind::Object, TargetKind::State})
    if (name == to_string(kind)) return kind;
  return std::nullopt;
}

namespace detail {
namespace {

bool is_space(char c) noexcept {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}
bool is_control(char c) noexcept {
  return static_cast<unsigned char>(c) < 0x20U || c == 0x7F;
}

/// Why `symbol` is not a valid symbol, or empty.
std::string symbol_problem(std::string_view symbol) {
  if (symbol.empty()) return "is empty";
  for (const char c : symbol)
    if (is_space(c) || is_control(c)) return in_quotes(symbol) + " contains white space or a control character";
  return {};
}

/// Why `name` is not a valid name or alias, or empty. List items (names, aliases) may not
/// contain the CSV list separator `;`; a person's full name may.
std::string name_problem(std::string_view name, bool list_item = true) {
  if (name.empty()) return "is empty";
  if (kb_trim(name) != name) return in_quotes(name) + " has leading or trailing white space";
  for (const char c : name) {
    if (c == ';' && list_item) return in_quotes(name) + " contains ';' (the list separator)";
    if (is_control(c)) return in_quotes(name) + " contains a control character";
  }
  return {};
}

/// Checks a list of names against the names already seen in the same table (folded name →
/// owning entry) and records them.
std::optional<KbProblem> check_names(KbTable table, std::size_t index, int column, std::string_view list_name,
                                     const std::vector<std::string>& names,
                                     std::unordered_map<std::string, std::size_t>& seen, std::string_view entry_noun,
                                     const std::function<std::string(std::size_t)>& entry_label,
                                     const KbLocate& locate) {
  for (std::size_t j = 0; j < names.size(); ++j) {
    const std::string field = std::string(list_name) + "[" + std::to_string(j) + "]";
    if (auto why = name_problem(names[j]); !why.empty()) return KbProblem{table, index, column, field, why};
    const auto [it, inserted] = seen.emplace(ascii_lower(names[j]), index);
    if (inserted) continue;
    if (it->second == index) return KbProblem{table, index, column, field, in_quotes(names[j]) + " is listed twice"};
    return KbProblem{table, index, column, field,
                     "duplicate " + in_quotes(names[j]) + " (also of " + std::string(entry_noun) + " " +
                         entry_label(it->second) + ", " + locate(table, it->second) + ")"};
  }
  return std::nullopt;
}

/// Checks a list of symbol entries (locations or targets): symbols valid and unique (recorded
/// in `symbols`), `extra(entry, index)`, then names unique over the list.
template <class Entry, class Extra>
std::optional<KbProblem> check_symbol_table(KbTable table, const std::vector<Entry>& entries, std::string_view noun,
                                            std::unordered_map<std::string, std::size_t>& symbols,
                                            const KbLocate& locate, const Extra& extra) {
  std::unordered_map<std::string, std::size_t> names;
  const auto label = [&](std::size_t i) { return in_quotes(entries[i].symbol); };
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string& symbol = entries[i].symbol;
    if (auto why = symbol_problem(symbol); !why.empty()) return KbProblem{table, i, 0, "symbol", why};
    if (const auto [it, inserted] = symbols.emplace(symbol, i); !inserted)
      return KbProblem{table, i, 0, "symbol",
                       "duplicate " + in_quotes(symbol) + " (first at " + locate(table, it->second) + ")"};
    if (auto p = extra(entries[i], i)) return p;
    if (auto p = check_names(table, i, 2, "names", entries[i].names, names, noun, label, locate)) return p;
  }
  return std::nullopt;
}

}  // namespace

std::string_view kb_trim(std::string_view text) noexcept {
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

std::string_view kb_table_name(KbTable table) noexcept {
  switch (table) {
    case KbTable::Locations:
      return "locations";
    case KbTable::Targets:
      return "targets";
    case KbTable::People:
      return "people";
  }
  return "unknown";
}

std::optional<KbProblem> find_kb_problem(const KnowledgeBaseContents& contents, const KbLocate& locate) {
  std::unordered_map<std::string, std::size_t> symbols;
  const auto check_category = [](const LocationEntry& l, std::size_t i) -> std::optional<KbProblem> {
    for (const char c : l.category)
      if (is_control(c)) return KbProblem{KbTable::Locations, i, 1, "category", "contains a control character"};
    return std::nullopt;
  };
  if (auto p = check_symbol_table(KbTable::Locations, contents.locations, "location", symbols, locate, check_category))
    return p;

  std::unordered_map<std::string, std::size_t> target_symbols;
  const auto check_kind = [](const TargetEntry& t, std::size_t i) -> std::optional<KbProblem> {
    if (to_string(t.kind) != "unknown") return std::nullopt;
    return KbProblem{KbTable::Targets, i, 1, "kind", "unknown target kind (expected person, object or state)"};
  };
  if (auto p = check_symbol_table(KbTable::Targets, contents.targets, "target", target_symbols, locate, check_kind))
    return p;

  std::unordered_map<std::string, std::size_t> people;
  const auto& persons = contents.people;
  for (std::size_t i = 0; i < persons.size(); ++i) {
    const auto table = KbTable::People;
    if (auto why = name_problem(persons[i].name, false); !why.empty()) return KbProblem{table, i, 0, "name", why};
    if (const auto [it, inserted] = people.emplace(ascii_lower(persons[i].name), i); !inserted)
      return KbProblem{table, i, 0, "name",
                       "duplicate " + in_quotes(persons[i].name) + " (first at " + locate(table, it->second) + ")"};
    std::unordered_map<std::string, std::size_t> aliases;  // aliases are unique per person only
    if (auto p = check_names(
            table, i, 1, "aliases", persons[i].aliases, aliases, "person",
            [&](std::size_t k) { return in_quotes(persons[k].name); }, locate))
      return p;
    if (persons[i].office) {
      const std::string& office = *persons[i].office;
      if (office.empty()) return KbProblem{table, i, 2, "office", "is empty (leave it unset for none)"};
      if (!symbols.count(office)) return KbProblem{table, i, 2, "office", in_quotes(office) + " is not a location"};
    }
  }
  return std::nullopt;
}

}  // namespace detail

namespace {

using detail::KbProblem;
using detail::KbTable;

std::string contents_where(const KbProblem& p) {
  return std::string(detail::kb_table_name(p.table)) + "[" + std::to_string(p.index) + "]." + p.field;
}

std::string contents_locate(KbTable table, std::size_t index) {
  return std::string(detail::kb_table_name(table)) + "[" + std::to_string(index) + "]";
}

void sort_contents(KnowledgeBaseContents& c) {
  std::sort(c.locations.begin(), c.locations.end(), [](const auto& a, const auto& b) { return a.symbol < b.symbol; });
  std::sort(c.targets.begin(), c.targets.end(), [](const auto& a, const auto& b) { return a.symbol < b.symbol; });
  std::sort(c.people.begin(), c.people.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
}

template <class T, class Key>
const T* find_sorted(const std::vector<T>& items, std::string_view key, Key key_of) noexcept {
  const auto it = std::lower_bound(items.begin(), items.end(), key,
                                   [&](const T& item, std::string_view k) { return key_of(item) < k; });
  return (it != items.end() && key_of(*it) == key) ? &*it : nullptr;
}

}  // namespace

Validation KnowledgeBaseContents::validate() const {
  if (const auto problem = detail::find_kb_problem(*this, contents_locate))
    return invalid(contents_where(*problem), problem->message);
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// KnowledgeBase

struct KnowledgeBase::Impl {
  KnowledgeBaseContents contents;  // sorted; never modified after construction
};

KnowledgeBase::KnowledgeBase(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
KnowledgeBase::KnowledgeBase(KnowledgeBase&&) noexcept = default;
KnowledgeBase& KnowledgeBase::operator=(KnowledgeBase&&) noexcept = default;
KnowledgeBase::~KnowledgeBase() = default;

KnowledgeBase KnowledgeBase::from_contents(KnowledgeBaseContents contents) {
  if (const auto problem = detail::find_kb_problem(contents, contents_locate))
    throw InvalidArgument("contents." + contents_where(*problem), problem->message);
  sort_contents(contents);
  auto impl = std::make_unique<Impl>();
  impl->contents = std::move(contents);
  return KnowledgeBase(std::move(impl));
}

const std::vector<LocationEntry>& KnowledgeBase::locations() const noexcept {
  return impl_->contents.locations;
}
const std::vector<TargetEntry>& KnowledgeBase::targets() const noexcept {
  return impl_->contents.targets;
}
const std::vector<Person>& KnowledgeBase::people() const noexcept {
  return impl_->contents.people;
}
const KnowledgeBaseContents& KnowledgeBase::contents() const noexcept {
  return impl_->contents;
}

const LocationEntry* KnowledgeBase::find_location(std::string_view symbol) const noexcept {
  return find_sorted(impl_->contents.locations, symbol,
                     [](const LocationEntry& e) -> const std::string& { return e.symbol; });
}
const TargetEntry* KnowledgeBase::find_target(std::string_view symbol) const noexcept {
  return find_sorted(impl_->contents.targets, symbol,
                     [](const TargetEntry& e) -> const std::string& { return e.symbol; });
}
const Person* KnowledgeBase::find_person(std::string_view name) const noexcept {
  return find_sorted(impl_->contents.people, name, [](const Person& p) -> const std::string& { return p.name; });
}

// ---------------------------------------------------------------------------------------------
// SQLite file format

namespace {

constexpr int kSchemaVersion = 1;
constexpr std::string_view kFormatName = "qaview-kb";
constexpr std::string_view kOfficeRole = "office";

/// The schema, statement by statement (constant text: no value is ever spliced into SQL).
constexpr std::array<const char*, 8> kSchema = {
    "CREATE TABLE qaview_meta(key TEXT PRIMARY KEY, value TEXT NOT NULL)",
    "CREATE TABLE locations(symbol TEXT PRIMARY KEY, category TEXT NOT NULL)",
    "CREATE TABLE location_names(symbol TEXT NOT NULL REFERENCES locations(symbol), position INTEGER NOT NULL, "
    "name TEXT NOT NULL, PRIMARY KEY(symbol, position))",
    "CREATE TABLE targets(symbol TEXT PRIMARY KEY, kind TEXT NOT NULL CHECK(kind IN ('person','object','state')))",
    "CREATE TABLE target_names(symbol TEXT NOT NULL REFERENCES targets(symbol), position INTEGER NOT NULL, "
    "name TEXT NOT NULL, PRIMARY KEY(symbol, position))",
    "CREATE TABLE people(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE)",
    "CREATE TABLE person_aliases(person INTEGER NOT NULL REFERENCES people(id), position INTEGER NOT NULL, "
    "alias TEXT NOT NULL, PRIMARY KEY(person, position))",
    "CREATE TABLE assignments(person INTEGER NOT NULL REFERENCES people(id), role TEXT NOT NULL, "
    "location TEXT NOT NULL REFERENCES locations(symbol), PRIMARY KEY(person, role))",
};

namespace sqlite = qaview::detail::sqlite;
using sqlite::Statement;

/// Writes the database to `tmp`; a failure is an IoError naming `file` (the final name).
void write_database(const KnowledgeBaseContents& c, const std::filesystem::path& tmp, const std::string& file) {
  sqlite::Connection db(tmp.string(), {SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE}, [&](const sqlite::Failure& f) {
    throw IoError(file, "cannot write knowledge base: " +
                            (f.call == sqlite::Call::close ? std::string("cannot close the database") : f.message));
  });
  // The temporary file is thrown away on failure, so no rollback journal is needed on disk.
  db.exec("PRAGMA journal_mode = MEMORY");
  db.exec("PRAGMA foreign_keys = ON");
  sqlite::Transaction tx(db);
  for (const char* sql : kSchema) db.exec(sql);
  {
    Statement meta(db, "INSERT INTO qaview_meta(key, value) VALUES (?1, ?2)");
    meta.bind(1, "format").bind(2, kFormatName).run();
    meta.bind(1, "schema_version").bind(2, std::to_string(kSchemaVersion)).run();

    Statement location(db, "INSERT INTO locations(symbol, category) VALUES (?1, ?2)");
    Statement location_name(db, "INSERT INTO location_names(symbol, position, name) VALUES (?1, ?2, ?3)");
    for (const auto& l : c.locations) {
      location.bind(1, l.symbol).bind(2, l.category).run();
      for (std::size_t j = 0; j < l.names.size(); ++j)
        location_name.bind(1, l.symbol).bind(2, static_cast<std::int64_t>(j)).bind(3, l.names[j]).run();
    }
    Statement target(db, "INSERT INTO targets(symbol, kind) VALUES (?1, ?2)");
    Statement target_name(db, "INSERT INTO target_names(symbol, position, name) VALUES (?1, ?2, ?3)");
    for (const auto& t : c.targets) {
      target.bind(1, t.symbol).bind(2, to_string(t.kind)).run();
      for (std::size_t j = 0; j < t.names.size(); ++j)
        target_name.bind(1, t.symbol).bind(2, static_cast<std::int64_t>(j)).bind(3, t.names[j]).run();
    }
    Statement person(db, "INSERT INTO people(id, name) VALUES (?1, ?2)");
    Statement alias(db, "INSERT INTO person_aliases(person, position, alias) VALUES (?1, ?2, ?3)");
    Statement assignment(db, "INSERT INTO assignments(person, role, location) VALUES (?1, ?2, ?3)");
    for (std::size_t i = 0; i < c.people.size(); ++i) {
      const auto id = static_cast<std::int64_t>(i + 1);
      const auto& p = c.people[i];
      person.bind(1, id).bind(2, p.name).run();
      for (std::size_t j = 0; j < p.aliases.size(); ++j)
        alias.bind(1, id).bind(2, static_cast<std::int64_t>(j)).bind(3, p.aliases[j]).run();
      if (p.office) assignment.bind(1, id).bind(2, kOfficeRole).bind(3, *p.office).run();
    }
  }
  static_assert(kSchemaVersion == 1, "update the user_version PRAGMA below");
  db.exec("PRAGMA user_version = 1");  // a PRAGMA cannot take a bound parameter
  tx.commit();
  db.close();
}

/// Checks the file size against the page size and page count of the SQLite header (offsets 16,
/// 28; the count is valid when the change counter at 24 equals the one at 92), so that a
/// truncated file is refused even where SQLite would read the missing bytes as zeros.
void check_database_size(const std::array<unsigned char, 100>& header, std::uintmax_t size, const std::string& file) {
  const auto be32 = [&](std::size_t at) {
    return (std::uint32_t{header[at]} << 24U) | (std::uint32_t{header[at + 1]} << 16U) |
           (std::uint32_t{header[at + 2]} << 8U) | std::uint32_t{header[at + 3]};
  };
  const std::uint32_t raw_page = (std::uint32_t{header[16]} << 8U) | header[17];
  const std::uintmax_t page = raw_page == 1 ? 65536U : raw_page;
  if (page < 512 || page > 65536 || (page & (page - 1)) != 0)
    throw FormatError(file, "file header", "invalid page size " + std::to_string(page));
  if (size % page != 0)
    throw FormatError(file, "file header",
                      "truncated or padded: " + std::to_string(size) + " bytes is not a whole number of " +
                          std::to_string(page) + "-byte pages");
  if (be32(24) == be32(92) && be32(28) != 0 && size != page * be32(28))
    throw FormatError(file, "file header",
                      "truncated or padded: " + std::to_string(size) + " bytes, the header says " +
                          std::to_string(be32(28)) + " pages of " + std::to_string(page) + " bytes");
}

/// Reads every table of the database at `path` into contents (not yet validated). A failure to
/// open is an IoError, any other a FormatError at the part being read.
KnowledgeBaseContents read_database(const std::filesystem::path& path, const std::string& file) {
  std::string where = "database";
  sqlite::Connection db(sqlite::immutable_uri(path), {SQLITE_OPEN_READONLY | SQLITE_OPEN_URI},
                        [&](const sqlite::Failure& f) {
                          if (f.call == sqlite::Call::open) throw IoError(file, "cannot open: " + f.message);
                          throw FormatError(file, where, f.message);
                        });
  const auto require_text = [&](const Statement& row, int column, const char* name) {
    if (row.type(column) != SQLITE_TEXT)
      throw FormatError(file, where, std::string("column '") + name + "' must hold text");
    return row.text(column);
  };
  const auto require_int = [&](const Statement& row, int column, const char* name) {
    if (row.type(column) != SQLITE_INTEGER)
      throw FormatError(file, where, std::string("column '") + name + "' must hold an integer");
    return row.integer(column);
  };

  if (!db.has_table("qaview_meta"))
    throw FormatError(file, "table qaview_meta", "missing: not a qaview knowledge base");
  where = "table qaview_meta";
  {
    Statement format(db, "SELECT value FROM qaview_meta WHERE key = ?1");
    format.bind(1, "format");
    const std::string value = format.step() ? format.text(0) : std::string();
    if (value != kFormatName)
      throw FormatError(file, "qaview_meta.format",
                        "is '" + value + "', expected '" + std::string(kFormatName) + "': not a qaview knowledge base");
  }
  {
    Statement schema(db, "SELECT value FROM qaview_meta WHERE key = ?1");
    schema.bind(1, "schema_version");
    const bool text = schema.step() && schema.type(0) == SQLITE_TEXT;
    const std::string value = text ? schema.text(0) : std::string();
    if (value != std::to_string(kSchemaVersion))
      throw FormatError(file, "qaview_meta.schema_version",
                        (text ? "is '" + value + "'" : std::string("is missing or not text")) + ", expected '" +
                            std::to_string(kSchemaVersion) + "'");
  }
  where = "user_version";
  if (const std::int64_t v = db.user_version(); v != kSchemaVersion)
    throw FormatError(file, "user_version",
                      "unsupported schema version " + std::to_string(v) + " (this qaview reads version " +
                          std::to_string(kSchemaVersion) + ")");
  where = "database";
  {
    Statement check(db, "PRAGMA quick_check");
    const std::string verdict = check.step() ? check.text(0) : std::string("no answer");
    if (verdict != "ok") throw FormatError(file, "database", "corrupt: " + verdict);
  }

  KnowledgeBaseContents c;
  std::map<std::string, std::size_t, std::less<>> location_index;
  where = "table locations";
  for (Statement row(db, "SELECT symbol, category FROM locations ORDER BY symbol"); row.step();) {
    c.locations.push_back({require_text(row, 0, "symbol"), require_text(row, 1, "category"), {}});
    location_index.emplace(c.locations.back().symbol, c.locations.size() - 1);
  }
  where = "table location_names";
  for (Statement row(db, "SELECT symbol, name, position FROM location_names ORDER BY symbol, position"); row.step();) {
    require_int(row, 2, "position");
    const auto it = location_index.find(require_text(row, 0, "symbol"));
    if (it == location_index.end()) throw FormatError(file, where, "a name of unknown location '" + row.text(0) + "'");
    c.locations[it->second].names.push_back(require_text(row, 1, "name"));
  }

  std::map<std::string, std::size_t, std::less<>> target_index;
  where = "table targets";
  for (Statement row(db, "SELECT symbol, kind FROM targets ORDER BY symbol"); row.step();) {
    const auto kind = target_kind_from_string(require_text(row, 1, "kind"));
    if (!kind) throw FormatError(file, where, "target '" + row.text(0) + "': unknown kind '" + row.text(1) + "'");
    c.targets.push_back({require_text(row, 0, "symbol"), *kind, {}});
    target_index.emplace(c.targets.back().symbol, c.targets.size() - 1);
  }
  where = "table target_names";
  for (Statement row(db, "SELECT symbol, name, position FROM target_names ORDER BY symbol, position"); row.step();) {
    require_int(row, 2, "position");
    const auto it = target_index.find(require_text(row, 0, "symbol"));
    if (it == target_index.end()) throw FormatError(file, where, "a name of unknown target '" + row.text(0) + "'");
    c.targets[it->second].names.push_back(require_text(row, 1, "name"));
  }

  std::map<std::int64_t, std::size_t> person_index;
  where = "table people";
  for (Statement row(db, "SELECT id, name FROM people ORDER BY name"); row.step();) {
    c.people.push_back({require_text(row, 1, "name"), {}, std::nullopt});
    person_index.emplace(require_int(row, 0, "id"), c.people.size() - 1);
  }
  where = "table person_aliases";
  for (Statement row(db, "SELECT person, alias, position FROM person_aliases ORDER BY person, position"); row.step();) {
    require_int(row, 2, "position");
    const auto it = person_index.find(require_int(row, 0, "person"));
    if (it == person_index.end()) throw FormatError(file, where, "an alias of unknown person id " + row.text(0));
    c.people[it->second].aliases.push_back(require_text(row, 1, "alias"));
  }
  where = "table assignments";
  {
    Statement row(db, "SELECT person, location FROM assignments WHERE role = ?1");
    for (row.bind(1, kOfficeRole); row.step();) {
      const auto it = person_index.find(require_int(row, 0, "person"));
      if (it == person_index.end()) throw FormatError(file, where, "an office of unknown person id " + row.text(0));
      c.people[it->second].office = require_text(row, 1, "location");
    }
  }
  return c;
}

/// `table people, name 'Mike Chung'`: where a consistency problem sits in a database.
std::string database_locate(const KnowledgeBaseContents& c, KbTable table, std::size_t index) {
  switch (table) {
    case KbTable::Locations:
      return "table locations, symbol '" + c.locations[index].symbol + "'";
    case KbTable::Targets:
      return "table targets, symbol '" + c.targets[index].symbol + "'";
    case KbTable::People:
      return "table people, name '" + c.people[index].name + "'";
  }
  return "database";
}

}  // namespace

KnowledgeBase KnowledgeBase::open(const std::filesystem::path& path) {
  const std::string file = path.string();
  qaview::detail::require_regular_file(path);
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(file, "cannot open for reading");
    std::array<unsigned char, 100> header{};
    in.read(reinterpret_cast<char*>(header.data()), header.size());
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got < 16 ||
        std::string_view(reinterpret_cast<const char*>(header.data()), 16) != std::string_view("SQLite format 3\0", 16))
      throw FormatError(file, "file header", "not a SQLite 3 database");
    if (got < header.size()) throw FormatError(file, "file header", "truncated SQLite database");
    std::error_code ec;
    check_database_size(header, std::filesystem::file_size(path, ec), file);
  }
  KnowledgeBaseContents contents = read_database(path, file);
  if (const auto problem =
          detail::find_kb_problem(contents, [&](KbTable t, std::size_t i) { return database_locate(contents, t, i); }))
    throw FormatError(file, database_locate(contents, problem->table, problem->index),
                      problem->field + ": " + problem->message);
  return from_contents(std::move(contents));
}

void write_knowledge_base(const KnowledgeBaseContents& contents, const std::filesystem::path& path) {
  if (const auto problem = detail::find_kb_problem(contents, contents_locate))
    throw InvalidArgument("contents." + contents_where(*problem), problem->message);
  KnowledgeBaseContents sorted = contents;
  sort_contents(sorted);
  const std::string file = path.string();
  write_atomically(path, [&](const std::filesystem::path& tmp) { write_database(sorted, tmp, file); });
}

}  // namespace qaview::world
