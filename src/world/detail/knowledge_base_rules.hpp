#pragma once
/// @file
/// The consistency rules of a knowledge base, shared by the CSV import, from_contents, the
/// writer and open() so that each reports the same problems in its own terms (line numbers,
/// `contents.people[2]`, database rows).

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "qaview/world/knowledge_base.hpp"

namespace qaview::world::detail {

/// The three entry lists of KnowledgeBaseContents (and the three CSV files).
enum class KbTable { Locations, Targets, People };

/// `locations`, `targets` or `people`.
std::string_view kb_table_name(KbTable table) noexcept;

/// The first rule an entry breaks.
struct KbProblem {
  KbTable table = KbTable::Locations;
  std::size_t index = 0;  ///< entry index in its list
  int column = 0;         ///< 0, 1 or 2: the field's column in the CSV file (e.g. people: name, aliases, office)
  std::string field;      ///< e.g. `symbol`, `names[1]`, `office`
  std::string message;    ///< e.g. `duplicate 'cse101' (first at line 3)`
};

/// Describes an entry for a message about a clash with it, e.g. `line 3` or `locations[1]`.
using KbLocate = std::function<std::string(KbTable table, std::size_t index)>;

/// The first problem in `contents` (locations, then targets, then people, each in order), or
/// nullopt when the contents follow every rule.
std::optional<KbProblem> find_kb_problem(const KnowledgeBaseContents& contents, const KbLocate& locate);

/// Trims ASCII white space from both ends.
std::string_view kb_trim(std::string_view text) noexcept;

}  // namespace qaview::world::detail
