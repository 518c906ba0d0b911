// The shared YAML field reader: one wording for every loader.
#include <catch2/catch.hpp>

#include "core/detail/yaml_fields.hpp"
#include "qaview/core/error.hpp"

using namespace qaview;
using qaview::detail::YamlFields;

namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const FormatError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("numbers must be finite numbers") {
  const YamlFields r("f.yaml");
  CHECK(r.number(YAML::Load("2.5"), "key 'x'") == 2.5);
  CHECK(message_of([&] { r.number(YAML::Load("abc"), "key 'x'"); }) == "f.yaml: key 'x': must be a number (got 'abc')");
  CHECK(message_of([&] { r.number(YAML::Load(".inf"), "key 'x'"); }) == "f.yaml: key 'x': must be finite (got '.inf')");
  CHECK(message_of([&] { r.number(YAML::Load("[1]"), "key 'x'"); }) ==
        "f.yaml: key 'x': must be a number (got a sequence)");
}

TEST_CASE("integers are whole and within their range") {
  const YamlFields r("f.yaml");
  CHECK(r.integer(YAML::Load("42"), "id", 0, 100) == 42);
  CHECK(r.integer(YAML::Load("3.0"), "id", 0, 100) == 3);
  CHECK(r.integer(YAML::Load("+7"), "id", 0, 100) == 7);
  CHECK_THAT(message_of([&] { r.integer(YAML::Load("1.5"), "id", 0, 100); }), Catch::Contains("must be an integer"));
  CHECK_THAT(message_of([&] { r.integer(YAML::Load("-1"), "id", 0, 100); }), Catch::Contains("must be in [0, 100]"));
  CHECK_THAT(message_of([&] { r.integer(YAML::Load("2147483648"), "id", 0, 2147483647); }),
             Catch::Contains("must be in [0, 2147483647]"));
  CHECK_THAT(message_of([&] { r.integer(YAML::Load("99999999999999999999999"), "id", 0, 10); }),
             Catch::Contains("must be in [0, 10]"));
  CHECK_THAT(message_of([&] { r.integer(YAML::Load("1e300"), "id", 0, 10); }), Catch::Contains("must be in"));
}

TEST_CASE("mapping entries come in order and a repeated key is an error") {
  const YamlFields r("f.yaml");
  const auto e = r.entries(YAML::Load("{b: 1, a: 2}"), "document");
  REQUIRE(e.size() == 2);
  CHECK(e[0].first == "b");
  CHECK(message_of([&] { r.entries(YAML::Load("a: 1\na: 2\n"), "document", "camera."); }) ==
        "f.yaml: key 'camera.a': given twice");
  CHECK(message_of([&] { r.required(YAML::Load("{a: 1}"), "b", "key 'b'"); }) == "f.yaml: key 'b': missing");
  CHECK(r.text(YAML::Load("hello"), "k") == "hello");
  CHECK_THAT(message_of([&] { r.text(YAML::Load("{a: 1}"), "k"); }), Catch::Contains("must be a scalar"));
}
