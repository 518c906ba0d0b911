// libFuzzer target for the map_server YAML + image loader (M2D).
//
// Input layout: the YAML text, one NUL byte, then the image bytes (PGM P5/P2 or PNG). Without a
// NUL the whole input is the YAML and the image is empty. Both are fed to
// qaview::world::parse_occupancy_map() with each pixel flavor (nav2, ROS 1); only qaview::Error
// may escape, and a loaded map must be self-consistent.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string_view>

#include "qaview/core/error.hpp"
#include "qaview/world/occupancy_map.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace qaview::world;
  const std::span<const std::uint8_t> input(data, size);
  std::size_t split = 0;
  while (split < size && data[split] != 0) ++split;
  const std::string_view yaml(reinterpret_cast<const char*>(data), split);
  const auto image = split < size ? input.subspan(split + 1) : std::span<const std::uint8_t>();

  for (const auto flavor : {MapServerFlavor::Nav2, MapServerFlavor::Ros1}) {
    MapLoadOptions options;
    options.max_cells = 1 << 20;  // keep the fuzzer's memory bounded
    options.flavor = flavor;
    try {
      const auto map = parse_occupancy_map(yaml, image, options, "fuzz.yaml", "fuzz.img");
      const auto& g = map.geometry();
      if (g.width <= 0 || g.height <= 0 || map.values().size() != g.size() || !(g.resolution > 0.0)) std::abort();
      // Every cell centre maps back to its cell.
      const auto last = g.world_to_cell(g.cell_center(g.width - 1, g.height - 1));
      if (!g.contains(last.x(), last.y())) std::abort();
      (void)map.state(0, 0);
    } catch (const qaview::Error&) {
      // Expected for malformed input.
    }
  }
  return 0;
}
