// A query's one parse: a question is parsed once, with its asker, where it arrives; the parse
// travels with the query, and the descriptors come from it.
#include <catch2/catch.hpp>

#include "example_scene.hpp"
#include "qaview/base/query.hpp"
#include "qaview/core/error.hpp"

using namespace qaview;

TEST_CASE("a question is parsed with its asker: 'my office' is the asker's office") {
  const auto q = base::parse_query(test::example_scene(), base::Query::ask("Is my office empty?", "Michael Chung"));
  REQUIRE(q.parse);
  INFO(q.parse->reason);
  REQUIRE(q.parse->valid);
  CHECK(q.parse->asker == "Michael Chung");
  const auto d = base::query_descriptors(q);
  REQUIRE_FALSE(d.empty());
  CHECK(d.front().location == "cse101");
  CHECK(d.front().target == "empty");

  // Without the asker, "my" refers to nobody: not a question one viewpoint can answer.
  const auto nobody = base::parse_query(test::example_scene(), base::Query::ask("Is my office empty?"));
  REQUIRE(nobody.parse);
  CHECK_FALSE(nobody.parse->valid);
  CHECK(base::query_descriptors(nobody).empty());
}

TEST_CASE("a parsed query is never parsed again") {
  auto q = base::parse_query(test::example_scene(), base::Query::ask("Is my office empty?", "Michael Chung"));
  REQUIRE(q.resolved());
  // Whatever the text or asker say now, the parse that travels with the query is the one used.
  q.asker.clear();
  const auto again = base::parse_query(test::example_scene(), q);
  REQUIRE(again.parse);
  CHECK(again.parse->valid);
  CHECK(base::query_descriptors(again).front().location == "cse101");
}

TEST_CASE("a descriptor needs no parse, and an unparsed question or an empty query is refused with the field") {
  const auto z = base::Query::about({"kitchen", "food"});
  CHECK(z.resolved());
  const auto d = base::query_descriptors(base::parse_query(test::example_scene(), z));
  REQUIRE(d.size() == 1);
  CHECK(d.front().score == 1.0);
  CHECK_THROWS_WITH(base::query_descriptors(base::Query::ask("Is there food in the kitchen?")),
                    Catch::Contains("Query::parse"));
  CHECK_THROWS_AS(base::query_descriptors(base::Query{}), InvalidArgument);
  CHECK_THROWS_AS(base::parse_query(test::example_scene(), base::Query{}), InvalidArgument);
}
