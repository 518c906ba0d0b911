// The typed errors, the validation struct, and the small shared helpers of core.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "qaview/core/angles.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/strings.hpp"
#include "qaview/core/validation.hpp"

using namespace qaview;

TEST_CASE("errors name the file, the place and the parameter") {
  const FormatError f("map.yaml", "key 'resolution'", "must be > 0 (got -1)");
  CHECK(std::string(f.what()) == "map.yaml: key 'resolution': must be > 0 (got -1)");
  CHECK(f.path() == "map.yaml");
  CHECK(f.where() == "key 'resolution'");
  const IoError io("x.bt", "file not found");
  CHECK(std::string(io.what()) == "x.bt: file not found");
  CHECK(io.path() == "x.bt");
  const InvalidArgument a("GibbsOptions::sweeps", "must be > 0");
  CHECK(a.parameter() == "GibbsOptions::sweeps");
  // Every one is a qaview::Error.
  CHECK_THROWS_AS(throw Cancelled(), Error);
  CHECK_THROWS_AS(throw f, Error);
}

TEST_CASE("Validation carries the field and the reason, throw_if_invalid names Owner::field") {
  CHECK_NOTHROW(throw_if_invalid(std::nullopt, "Opts"));
  const Validation v = invalid("sweeps", "must be > 0 (got 0)");
  REQUIRE(v);
  CHECK(v->message() == "sweeps: must be > 0 (got 0)");
  const Validation n = nested("gibbs", v);
  CHECK(n->field == "gibbs.sweeps");
  CHECK_FALSE(nested("gibbs", std::nullopt));
  try {
    throw_if_invalid(n, "TopomapOptions");
    FAIL("must throw");
  } catch (const InvalidArgument& e) {
    CHECK(e.parameter() == "TopomapOptions::gibbs.sweeps");
    CHECK(std::string(e.what()) == "TopomapOptions::gibbs.sweeps: must be > 0 (got 0)");
  }
}

TEST_CASE("join, radians and wrap_pi") {
  CHECK(join({"a", "b", "c"}, ", ") == "a, b, c");
  CHECK(join({}, ", ").empty());
  CHECK(join({"x"}) == "x");
  CHECK(radians(180) == Approx(std::numbers::pi));
  // Degrees times the constant, to the bit (callers' scores depend on it).
  CHECK(radians(97.0) == 97.0 * (std::numbers::pi / 180.0));
  CHECK(radians(-10.0) == -10.0 * kRadiansPerDegree);
  CHECK(wrap_pi(3 * std::numbers::pi) == Approx(-std::numbers::pi));
  CHECK(wrap_pi(-0.5) == Approx(-0.5));
  CHECK(wrap_pi(2 * std::numbers::pi + 0.25) == Approx(0.25));
}

TEST_CASE("in_quotes and ascii_lower") {
  CHECK(in_quotes(std::string_view("a\0b\n\x7f", 5)) == "'a\\x00b\\x0a\\x7f'");
  CHECK(in_quotes("Zoë") == "'Zoë'");  // UTF-8 stays as it is
  CHECK(in_quotes("a b") == "'a b'");
  CHECK(in_quotes("") == "''");
  CHECK(ascii_lower("Kitchen.BT") == "kitchen.bt");
  CHECK(ascii_lower("caf\xC3\x89 9_Z") == "caf\xC3\x89 9_z");  // only A-Z change
}

TEST_CASE("wrap_pi maps angles into -pi (included) .. pi (excluded)") {
  constexpr double kPi = std::numbers::pi;
  CHECK(wrap_pi(0.0) == 0.0);
  CHECK(wrap_pi(3 * kPi / 2) == Approx(-kPi / 2));
  CHECK(wrap_pi(-3 * kPi / 2) == Approx(kPi / 2));
  CHECK(wrap_pi(kPi) == Approx(-kPi));
  CHECK(wrap_pi(7 * kPi + 0.25) == Approx(-kPi + 0.25));
  for (double a = -20; a < 20; a += 0.37) {
    const double w = wrap_pi(a);
    CHECK(w >= -kPi);
    CHECK(w < kPi);
    CHECK(std::remainder(a - w, 2 * kPi) == Approx(0.0).margin(1e-9));
  }
}
