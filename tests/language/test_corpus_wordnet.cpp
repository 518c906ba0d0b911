// The development corpus on the example building with the WordNet step (skipped when the WordNet
// data is absent): every metric at or above 95 %.
#include <catch2/catch.hpp>

#include "corpus_support.hpp"

using namespace qaview;

TEST_CASE("development corpus on the example building: every metric >= 95 %") {
  const auto ev =
      test::evaluate(test::kSource / "examples/building/data", test::kSource / "examples/corpus/questions.json");
  test::require_quality(ev, 300);
}
