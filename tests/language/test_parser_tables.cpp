// detail::ParserTables: what the parser builds once from D (names, vocabularies, synonyms of
// states, offices named after their occupants) and grounding of a phrase in those names.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "stage_support.hpp"

using namespace qaview;
using language::detail::Candidate;
using language::detail::ParserTables;

namespace {

template <class Entries>
std::string symbol_of(const Entries& entries, const Candidate& c) {
  if constexpr (requires { entries[c.index].symbol; })
    return entries[c.index].symbol;
  else
    return entries[c.index].name;
}

bool has_name(const std::vector<language::detail::Name>& names, const std::string& joined) {
  return std::any_of(names.begin(), names.end(), [&](const auto& n) { return n.joined == joined; });
}

}  // namespace

TEST_CASE("tables hold every entity of D with its names, the symbol and occupants' offices") {
  const ParserTables& t = test::small_tables();
  REQUIRE(t.locations.size() == 6);
  REQUIRE(t.targets.size() == 7);
  REQUIRE(t.people.size() == 3);
  const auto location = [&](const std::string& symbol) -> const language::detail::LocationEntry& {
    const auto it =
        std::find_if(t.locations.begin(), t.locations.end(), [&](const auto& l) { return l.symbol == symbol; });
    REQUIRE(it != t.locations.end());
    return *it;
  };
  const auto& r10 = location("r10");
  CHECK(has_name(r10.names, "room 10"));
  CHECK(has_name(r10.names, "r10"));               // the symbol is a name too
  CHECK(has_name(r10.names, "ada quist office"));  // named after its occupant
  CHECK(has_name(r10.names, "ada office"));
  CHECK_FALSE(has_name(location("r11").names, "ada office"));  // r11 is Bruno's
  // People: full name, aliases, first and last name, alias + last name.
  const auto bruno_it =
      std::find_if(t.people.begin(), t.people.end(), [](const auto& p) { return p.name == "Bruno Vale"; });
  REQUIRE(bruno_it != t.people.end());
  const auto& bruno = *bruno_it;
  CHECK(bruno.office == std::optional<std::string>("r11"));
  for (const char* n : {"bruno vale", "bruno", "bru", "vale", "bru vale"}) CHECK(has_name(bruno.names, n));
  CHECK(t.person_tokens.contains("quist"));
  CHECK_FALSE(t.person_tokens.contains("kitchen"));
  CHECK(t.location_vocabulary.contains("pantry"));
  CHECK_FALSE(t.location_vocabulary.contains("stapler"));
  CHECK(t.kb_vocabulary.contains("stapler"));
  CHECK(t.lexicon.at("was").second);  // a past form
  CHECK(t.lexicon.at("is").first == language::detail::WordClass::Be);
}

TEST_CASE("state names are extended with English synonyms, and their words are known") {
  const ParserTables& t = test::small_tables();
  const auto empty =
      std::find_if(t.targets.begin(), t.targets.end(), [](const auto& x) { return x.symbol == "empty"; });
  REQUIRE(empty != t.targets.end());
  CHECK(has_name(empty->names, "vacant"));  // kStateSynonyms: vacant → empty
  const auto occupied =
      std::find_if(t.targets.begin(), t.targets.end(), [](const auto& x) { return x.symbol == "occupied"; });
  CHECK(has_name(occupied->names, "being used"));  // being used → in use
  const auto food = std::find_if(t.targets.begin(), t.targets.end(), [](const auto& x) { return x.symbol == "food"; });
  CHECK_FALSE(has_name(food->names, "vacant"));  // objects get no state synonyms
  CHECK(t.state_words.contains("vacant"));
  CHECK(t.state_words.contains("use"));
  CHECK_FALSE(t.state_words.contains("food"));
  const bool in_use = std::any_of(t.state_phrases.begin(), t.state_phrases.end(), [](const auto& p) {
    return p == std::vector<std::string>{"in", "use"};
  });
  CHECK(in_use);
}

TEST_CASE("grounding: best first, typos tolerated, threshold respected, states filtered") {
  const ParserTables& t = test::small_tables();
  auto locations = t.ground_locations({"pantry"});
  REQUIRE_FALSE(locations.empty());
  CHECK(symbol_of(t.locations, locations.front()) == "kitchen");
  CHECK(locations.front().similarity == Approx(1.0));
  locations = t.ground_locations({"kitchn"});
  REQUIRE_FALSE(locations.empty());
  CHECK(symbol_of(t.locations, locations.front()) == "kitchen");
  CHECK(locations.front().similarity < 1.0);
  CHECK(locations.front().similarity >= t.min_location_similarity);
  CHECK(t.ground_locations({"garage"}).empty());
  CHECK(t.ground_locations({}).empty());
  // Room numbers must match exactly.
  locations = t.ground_locations({"room", "11"});
  REQUIRE_FALSE(locations.empty());
  CHECK(symbol_of(t.locations, locations.front()) == "r11");
  const auto people = t.ground_people({"bru"});
  REQUIRE(people.size() >= 1);
  CHECK(symbol_of(t.people, people.front()) == "Bruno Vale");
  const auto states = t.ground_targets({"free"}, true);
  REQUIRE_FALSE(states.empty());
  CHECK(symbol_of(t.targets, states.front()) == "empty");
  CHECK(t.ground_targets({"snacks"}, true).empty());  // an object, not a state
  const auto objects = t.ground_targets({"snacks"}, false);
  REQUIRE_FALSE(objects.empty());
  CHECK(symbol_of(t.targets, objects.front()) == "food");
  for (std::size_t i = 1; i < objects.size(); ++i) CHECK(objects[i - 1].similarity >= objects[i].similarity);
}

TEST_CASE("grounding thresholds come from the options") {
  const auto kb = test::small_kb();
  language::ParserOptions strict;
  strict.min_location_similarity = 1.0;
  const ParserTables t(kb, strict);
  CHECK(t.min_location_similarity == 1.0);
  CHECK(t.ground_locations({"kitchn"}).empty());
  CHECK_FALSE(t.ground_locations({"kitchen"}).empty());
}
