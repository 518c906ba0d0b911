// CSV import of a knowledge base (`qaview-kb import`): three RFC 4180 files with header rows.
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "qaview/core/error.hpp"
#include "qaview/world/knowledge_base.hpp"
#include "world/detail/csv.hpp"
#include "world/detail/knowledge_base_rules.hpp"

namespace qaview::world {
namespace {

using detail::csv_position;
using detail::CsvRecord;
using Header = std::array<std::string_view, 3>;

constexpr Header kLocationsHeader = {"symbol", "category", "names"};
constexpr Header kTargetsHeader = {"symbol", "kind", "names"};
constexpr Header kPeopleHeader = {"name", "aliases", "office"};

/// The data rows of one CSV file, each with exactly three fields.
struct CsvTable {
  std::string file;
  std::vector<CsvRecord> rows;
};

std::string header_text(const Header& header) {
  return std::string(header[0]) + "," + std::string(header[1]) + "," + std::string(header[2]);
}

CsvTable read_table(const std::filesystem::path& path, const Header& header) {
  CsvTable table{path.string(), detail::read_csv_file(path)};
  const std::string expected = header_text(header);
  if (table.rows.empty()) throw FormatError(table.file, "line 1", "missing the header row '" + expected + "'");
  const CsvRecord& head = table.rows.front();
  bool matches = head.fields.size() == header.size();
  std::string got;
  for (std::size_t i = 0; i < head.fields.size(); ++i) {
    got += (i ? "," : "") + head.fields[i].value;
    matches = matches && detail::kb_trim(head.fields[i].value) == header[i];
  }
  if (!matches)
    throw FormatError(table.file, "line " + std::to_string(head.line),
                      "the header row must be '" + expected + "' (got '" + got + "')");
  table.rows.erase(table.rows.begin());
  for (const CsvRecord& row : table.rows) {
    if (row.fields.size() == header.size()) continue;
    const std::string what = "expected 3 fields (" + expected + "), got " + std::to_string(row.fields.size());
    if (row.fields.size() < header.size()) throw FormatError(table.file, "line " + std::to_string(row.line), what);
    const auto& extra = row.fields[header.size()];
    throw FormatError(table.file, csv_position(extra.line, extra.column), what);
  }
  return table;
}

std::string field_text(const CsvRecord& row, std::size_t column) {
  return std::string(detail::kb_trim(row.fields[column].value));
}

/// Splits a `;`-separated list, trimming items and dropping empty ones.
std::vector<std::string> split_list(std::string_view text) {
  std::vector<std::string> items;
  for (;;) {
    const auto end = text.find(';');
    const auto item = detail::kb_trim(text.substr(0, end));
    if (!item.empty()) items.emplace_back(item);
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
  return items;
}

}  // namespace

KnowledgeBaseContents read_knowledge_base_csv(const std::filesystem::path& people_csv,
                                              const std::filesystem::path& locations_csv,
                                              const std::filesystem::path& targets_csv) {
  const CsvTable locations = read_table(locations_csv, kLocationsHeader);
  const CsvTable targets = read_table(targets_csv, kTargetsHeader);
  const CsvTable people = read_table(people_csv, kPeopleHeader);

  KnowledgeBaseContents contents;
  for (const CsvRecord& row : locations.rows)
    contents.locations.push_back({field_text(row, 0), field_text(row, 1), split_list(row.fields[2].value)});
  for (const CsvRecord& row : targets.rows) {
    const std::string kind_name = field_text(row, 1);
    const auto kind = target_kind_from_string(kind_name);
    if (!kind)
      throw FormatError(targets.file, csv_position(row.fields[1].line, row.fields[1].column),
                        "kind: unknown kind '" + kind_name + "' (expected person, object or state)");
    contents.targets.push_back({field_text(row, 0), *kind, split_list(row.fields[2].value)});
  }
  for (const CsvRecord& row : people.rows) {
    std::string office = field_text(row, 2);
    contents.people.push_back({field_text(row, 0), split_list(row.fields[1].value),
                               office.empty() ? std::nullopt : std::optional<std::string>(std::move(office))});
  }

  const auto table_of = [&](detail::KbTable t) -> const CsvTable& {
    switch (t) {
      case detail::KbTable::Locations:
        return locations;
      case detail::KbTable::Targets:
        return targets;
      case detail::KbTable::People:
        break;
    }
    return people;
  };
  const auto problem = detail::find_kb_problem(
      contents, [&](detail::KbTable t, std::size_t i) { return "line " + std::to_string(table_of(t).rows[i].line); });
  if (problem) {
    const CsvTable& table = table_of(problem->table);
    const auto& field = table.rows[problem->index].fields[static_cast<std::size_t>(problem->column)];
    std::string what = problem->field + ": " + problem->message;
    if (problem->field == "office") what += " in " + locations.file;
    throw FormatError(table.file, csv_position(field.line, field.column), what);
  }
  return contents;
}

}  // namespace qaview::world
