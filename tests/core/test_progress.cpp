// Progress callbacks and the cancel flag.
#include <catch2/catch.hpp>

#include <atomic>
#include <string>
#include <vector>

#include "qaview/core/error.hpp"
#include "qaview/core/progress.hpp"
#include "qaview/core/stopwatch.hpp"

using namespace qaview;

TEST_CASE("a default Progress does nothing and never cancels") {
  const Progress p;
  p("stage", 0.5);
  CHECK_FALSE(p.cancelled());
  CHECK_NOTHROW(p.throw_if_cancelled());
}

TEST_CASE("Progress forwards reports and throws Cancelled once the flag is set") {
  std::vector<std::pair<std::string, double>> seen;
  std::atomic<bool> cancel{false};
  Progress p;
  p.report = [&](std::string_view stage, double f) { seen.emplace_back(std::string(stage), f); };
  p.cancel = &cancel;
  p("fields", 0.25);
  p("fields", 1.0);
  REQUIRE(seen.size() == 2);
  CHECK(seen[0].first == "fields");
  CHECK(seen[1].second == 1.0);
  CHECK_NOTHROW(p.throw_if_cancelled());
  cancel = true;
  CHECK(p.cancelled());
  CHECK_THROWS_AS(p.throw_if_cancelled(), Cancelled);
}

TEST_CASE("Stopwatch counts up and restarts") {
  Stopwatch w;
  const double a = w.seconds();
  CHECK(a >= 0);
  CHECK(w.seconds() >= a);
  const double lap = w.restart();
  CHECK(lap >= a);
  CHECK(w.seconds() <= lap + 1.0);
}
