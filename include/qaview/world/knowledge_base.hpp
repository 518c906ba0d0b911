#pragma once
/// @file
/// D: the relational knowledge base (SQLite) of locations, targets and people.
///
/// Schema (version 1, `PRAGMA user_version = 1`, table `qaview_meta(key, value)` with
/// `format = qaview-kb`); documented in the README ("Knowledge base"):
///   locations(symbol TEXT PRIMARY KEY, category TEXT)
///   location_names(symbol TEXT REFERENCES locations, name TEXT)
///   targets(symbol TEXT PRIMARY KEY, kind TEXT CHECK(kind IN ('person','object','state')))
///   target_names(symbol TEXT REFERENCES targets, name TEXT)
///   people(id INTEGER PRIMARY KEY, name TEXT UNIQUE)
///   person_aliases(person INTEGER REFERENCES people, alias TEXT)
///   assignments(person INTEGER REFERENCES people, role TEXT, location TEXT REFERENCES locations)
/// A person is a target of kind `person` for the descriptor (instances are not distinguished).

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace qaview::world {

/// Kind of a target symbol.
enum class TargetKind { Person, Object, State };

/// A location symbol and its names.
struct LocationEntry {
  std::string symbol;              ///< e.g. `cse101`
  std::string category;            ///< e.g. `office`
  std::vector<std::string> names;  ///< e.g. {"room 101", "the robotics lab"}
};

/// A target symbol and its names and synonyms.
struct TargetEntry {
  std::string symbol;              ///< e.g. `food`
  TargetKind kind = TargetKind::Object;
  std::vector<std::string> names;  ///< e.g. {"food", "snacks", "pizza"}
};

/// A person with aliases and assignments to locations.
struct Person {
  std::string name;                  ///< full name, e.g. "Mike Chung"
  std::vector<std::string> aliases;  ///< e.g. {"Mike", "Michael"}
  std::optional<std::string> office; ///< location symbol of the `office` assignment, if any
};

/// Everything in a knowledge base, as plain values (what the CSV importer writes).
struct KnowledgeBaseContents {
  std::vector<LocationEntry> locations;
  std::vector<TargetEntry> targets;
  std::vector<Person> people;
};

/// Read-only access to a qaview knowledge base. Queries use bound parameters only.
/// Thread-compatible: const member functions may be called concurrently.
class KnowledgeBase {
public:
  /// Opens `path` read-only and checks that it is a qaview knowledge base of a supported
  /// version. Throws IoError (missing file) or FormatError (corrupt, not SQLite, not qaview).
  static KnowledgeBase open(const std::filesystem::path& path);
  /// A knowledge base held in memory (for tests and embedding without files).
  static KnowledgeBase from_contents(KnowledgeBaseContents contents);

  KnowledgeBase(KnowledgeBase&&) noexcept;
  KnowledgeBase& operator=(KnowledgeBase&&) noexcept;
  ~KnowledgeBase();

  /// All locations, sorted by symbol.
  const std::vector<LocationEntry>& locations() const noexcept;
  /// All targets (people excluded), sorted by symbol.
  const std::vector<TargetEntry>& targets() const noexcept;
  /// All people, sorted by name.
  const std::vector<Person>& people() const noexcept;
  /// The location with this symbol, or nullptr.
  const LocationEntry* find_location(std::string_view symbol) const noexcept;
  /// The target with this symbol, or nullptr.
  const TargetEntry* find_target(std::string_view symbol) const noexcept;
  /// The person with this exact full name, or nullptr.
  const Person* find_person(std::string_view name) const noexcept;
  /// The whole contents.
  const KnowledgeBaseContents& contents() const noexcept;

private:
  struct Impl;
  explicit KnowledgeBase(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Writes `contents` as a new SQLite knowledge base at `path` (atomically: a temp file renamed
/// into place). Throws InvalidArgument on inconsistent contents (duplicate symbols, an office
/// that is not a location, an unknown target kind) and IoError on write failure.
void write_knowledge_base(const KnowledgeBaseContents& contents, const std::filesystem::path& path);

/// Reads the three CSV files of `qaview-kb import` (RFC 4180, header row required):
/// people.csv `name,aliases,office` (aliases separated by `;`), locations.csv
/// `symbol,category,names`, targets.csv `symbol,kind,names`. Throws FormatError naming the
/// file, line and column at fault.
KnowledgeBaseContents read_knowledge_base_csv(const std::filesystem::path& people_csv,
                                              const std::filesystem::path& locations_csv,
                                              const std::filesystem::path& targets_csv);

/// Name of a target kind: `person`, `object`, `state`.
std::string_view to_string(TargetKind kind) noexcept;

}  // namespace qaview::world
