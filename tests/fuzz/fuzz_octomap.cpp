// libFuzzer target for the OctoMap (.bt / .ot) reader of M3D, VoxelMap::parse().
//
// The whole input is the file, parsed with a limit of 2^20 occupied voxels. Only qaview::Error may
// escape; a parsed map must respect the limit, iterating its occupied voxels must agree with
// occupied_count(), and it must survive a save to its format and a parse of the result.

#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>

#include "qaview/core/error.hpp"
#include "qaview/world/voxel_map.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  std::optional<qaview::world::VoxelMap> map;
  try {
    map.emplace(qaview::world::VoxelMap::parse(bytes, "fuzz.bt", std::uint64_t{1} << 20));  // bounded work
  } catch (const qaview::Error&) {
    return 0;
  }
  const std::size_t count = map->occupied_count();
  if (count > (std::size_t{1} << 20)) std::abort();  // the limit holds
  std::size_t visited = 0;
  map->for_each_occupied([&](const octomap::OcTreeKey&, const Eigen::Vector3d&) { ++visited; });
  if (visited != count) std::abort();
  const bool binary = bytes.rfind("# Octomap OcTree binary file", 0) == 0;
  const auto path = std::filesystem::temp_directory_path() /
                    ("qaview-fuzz-octomap-" + std::to_string(::getpid()) + (binary ? ".bt" : ".ot"));
  map->save(path);
  std::ifstream in(path, std::ios::binary);
  const std::string saved((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(path);
  const auto again = qaview::world::VoxelMap::parse(saved, "saved");  // must not throw
  if (again.octree().size() != map->octree().size() || again.occupied_count() != count) std::abort();
  return 0;
}
