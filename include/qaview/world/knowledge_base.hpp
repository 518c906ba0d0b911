#pragma once
/// @file
/// D: the relational knowledge base (SQLite) of locations, targets and people.
///
/// Every way in (CSV import, from_contents, write_knowledge_base, open) checks the same
/// consistency rules: symbols and names well-formed and unique, names compared ignoring ASCII
/// case; the list items (location and target names, aliases) without `;`, while a person's full
/// name may contain it; an office is the symbol of a location. The SQLite schema (version 1),
/// the rules field by field and the CSV import are specified in docs/formats/knowledge-base.md.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "qaview/core/validation.hpp"

namespace qaview::world {

/// Kind of a target symbol.
enum class TargetKind { Person, Object, State };

/// A location symbol and its names.
struct LocationEntry {
  std::string symbol;              ///< e.g. `cse101`
  std::string category;            ///< e.g. `office`
  std::vector<std::string> names;  ///< e.g. {"room 101", "the robotics lab"}

  bool operator==(const LocationEntry&) const = default;
};

/// A target symbol and its names and synonyms.
struct TargetEntry {
  std::string symbol;  ///< e.g. `food`
  TargetKind kind = TargetKind::Object;
  std::vector<std::string> names;  ///< e.g. {"food", "snacks", "pizza"}

  bool operator==(const TargetEntry&) const = default;
};

/// A person with aliases and assignments to locations.
struct Person {
  std::string name;                   ///< full name, e.g. "Mike Chung"
  std::vector<std::string> aliases;   ///< e.g. {"Mike", "Michael"}
  std::optional<std::string> office;  ///< location symbol of the `office` assignment, if any

  bool operator==(const Person&) const = default;
};

/// Everything in a knowledge base, as plain values (what the CSV importer writes).
struct KnowledgeBaseContents {
  std::vector<LocationEntry> locations;
  std::vector<TargetEntry> targets;
  std::vector<Person> people;

  /// std::nullopt when the contents follow the consistency rules (see the file comment), else the
  /// entry and field at fault and why: field `people[2].office`, reason `'cse999' is not a location`.
  Validation validate() const;

  bool operator==(const KnowledgeBaseContents&) const = default;
};

/// Read-only access to a qaview knowledge base. Queries use bound parameters only.
/// Thread-compatible: const member functions may be called concurrently.
class KnowledgeBase {
public:
  /// Opens `path` read-only (the file is never modified, no journal or lock file is made),
  /// checks that it is a qaview knowledge base of a supported version, loads it completely
  /// into memory and closes it. Throws IoError (missing or unreadable file) or FormatError
  /// naming the file (not SQLite, corrupt, SQLite but not qaview, unsupported version,
  /// contents breaking the consistency rules).
  static KnowledgeBase open(const std::filesystem::path& path);
  /// A knowledge base held in memory (for tests and embedding without files), with the same
  /// validation as open(); entries are sorted as the accessors document. Throws InvalidArgument
  /// naming the entry (e.g. `contents.locations[3].symbol`) when contents.validate() fails.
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
/// into place, filled in one transaction with bound parameters), replacing any file there.
/// Throws InvalidArgument on inconsistent contents (duplicate symbols, an office that is not a
/// location, an unknown target kind: see KnowledgeBaseContents::validate) before touching the
/// file system, and IoError on write failure.
void write_knowledge_base(const KnowledgeBaseContents& contents, const std::filesystem::path& path);

/// Reads the three CSV files of `qaview-kb import` (RFC 4180, header row required; the format is
/// in docs/formats/knowledge-base.md): people.csv `name,aliases,office`, locations.csv
/// `symbol,category,names`, targets.csv `symbol,kind,names`, lists separated by `;`. Throws
/// IoError (missing file) or FormatError naming the file, line and column at fault (bad quoting,
/// missing or wrong header, wrong field count, unknown kind, an office that is not a location, a
/// duplicate symbol or name, ...). Entries keep the files' order.
KnowledgeBaseContents read_knowledge_base_csv(const std::filesystem::path& people_csv,
                                              const std::filesystem::path& locations_csv,
                                              const std::filesystem::path& targets_csv);

/// Name of a target kind: `person`, `object`, `state`.
std::string_view to_string(TargetKind kind) noexcept;

/// The target kind named `name` (`person`, `object`, `state`; exact), or nullopt.
std::optional<TargetKind> target_kind_from_string(std::string_view name) noexcept;

}  // namespace qaview::world
