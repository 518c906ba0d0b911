#pragma once
// How map_server pixels become occupancy values, and which grey each value is saved as
// (private to the library).
//
// Pixel interpretation follows nav2_map_server's map_io.cpp (loadMapFromFile, Humble..Jazzy,
// GraphicsMagick with 16-bit quanta) or, with MapServerFlavor::Ros1, ROS 1 map_server's
// image_loader.cpp (noetic, SDL_image surfaces of 8-bit channels). The differences:
//
// clang-format off
// | | nav2 | ROS 1 |
// | --- | --- | --- |
// | channel values | 16-bit quanta (8-bit v → 257·v), mean truncated to a quantum | 8-bit bytes (16-bit → high byte), mean as double |
// | grey + alpha | R = G = B = grey, plus alpha | converted to RGBA by SDL_image: same |
// | alpha in the mean | trinary only | trinary only |
// | thresholds | occupied_thresh < occ, occ < free_thresh | the same (occ > occ_th, occ < free_th) |
// | scale, unknown | alpha < max, before the thresholds | alpha == 0 (the last byte: blue for RGB without alpha), between the thresholds only |
// | scale, in between | rint(100·ratio): 0..100 | (unsigned char)(99·ratio): 0..99 |
// | raw | round(255·shade) if in 0..100, else -1; negate ignored | (unsigned char) channel mean, negated if `negate`, wrapped into int8 |
// clang-format on
//
// ROS 1 is emulated on decoded colours: SDL's palette indices (palette PNGs) and its colour key
// for a grey/RGB tRNS chunk (SDL keeps no alpha channel there) are not reproduced.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "qaview/world/occupancy_map.hpp"
#include "world/detail/image_io.hpp"

namespace qaview::world::detail {

/// One pixel's channel values, as stored by the image (0..maxval).
struct Pixel {
  std::array<std::uint32_t, 3> colour{};  ///< R, G, B (grey repeated)
  std::uint32_t alpha = 0;
  bool has_alpha = false;
};

/// nav2: GraphicsMagick Q16 quanta (MaxRGB = 65535).
class Nav2Interpreter {
public:
  /// For images of samples 0..maxval under `meta` (kept by reference).
  Nav2Interpreter(const MapMetadata& meta, std::uint32_t maxval);
  /// The occupancy value of a pixel.
  std::int8_t operator()(const Pixel& px) const;

private:
  const MapMetadata& m_;
  std::vector<std::uint16_t> quantum_;  // sample value → quantum
};

/// ROS 1: SDL surfaces of 8-bit channels.
class Ros1Interpreter {
public:
  /// For images of samples 0..maxval under `meta` (kept by reference).
  Ros1Interpreter(const MapMetadata& meta, std::uint32_t maxval) noexcept : m_(meta), maxval_(maxval) {}
  /// The occupancy value of a pixel of an image with `colour_channels` (1 grey, 3 RGB).
  std::int8_t operator()(const Pixel& px, int colour_channels) const;

private:
  std::uint32_t byte(std::uint32_t v) const noexcept;
  const MapMetadata& m_;
  std::uint32_t maxval_;
};

/// The occupancy values of a decoded image (row-major, cy = 0 = the image's bottom row first).
std::vector<std::int8_t> interpret(const DecodedImage& img, const MapMetadata& meta, MapServerFlavor flavor);

/// The 8-bit grey of every occupancy value −1..100 (index v + 1) that nav2 reads back as that
/// value under `meta` (negate off, opaque grey), or nullopt when some value in `needed` has none
/// in `meta.mode`. Trinary and scale prefer 254 free, 0 occupied, 205 unknown (as map_saver).
std::optional<std::array<int, 102>> grey_table(const MapMetadata& meta, const std::array<bool, 102>& needed);

}  // namespace qaview::world::detail
