// libFuzzer target for the GeoJSON semantic-map loader: any input either parses (and then
// formats and re-parses to an equal map) or throws a qaview::Error; anything else escaping,
// a crash or a sanitizer report is a bug.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "qaview/core/error.hpp"
#include "qaview/world/semantic_map.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  qaview::world::SemanticMap map;
  try {
    map = qaview::world::parse_semantic_map(text, "fuzz.geojson");
  } catch (const qaview::Error&) {
    return 0;
  }
  // A map that loaded must save and load back equal.
  const qaview::world::SemanticMap again = qaview::world::parse_semantic_map(qaview::world::format_semantic_map(map));
  if (!(again == map)) std::abort();
  return 0;
}
