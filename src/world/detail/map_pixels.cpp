#include "world/detail/map_pixels.hpp"

#include <cmath>
#include <limits>

namespace qaview::world::detail {
namespace {

/// The nav2 reading of an 8-bit opaque grey pixel `p`.
std::int8_t nav2_grey(const Nav2Interpreter& nav2, std::uint32_t p) {
  Pixel px;
  px.colour = {p, p, p};
  return nav2(px);
}

}  // namespace

Nav2Interpreter::Nav2Interpreter(const MapMetadata& meta, std::uint32_t maxval) : m_(meta), quantum_(maxval + 1) {
  for (std::uint32_t v = 0; v <= maxval; ++v)
    quantum_[v] = static_cast<std::uint16_t>(maxval == 65535 ? v
                                             : maxval == 255 ? v * 257
                                                             : std::lround(v * 65535.0 / maxval));
}

std::int8_t Nav2Interpreter::operator()(const Pixel& px) const {
  double sum = 0.0;
  int n = 3;
  for (const auto c : px.colour) sum += quantum_[c];
  if (m_.mode == MapMode::Trinary && px.has_alpha) {
    sum += quantum_[px.alpha];  // MaxRGB - opacity, i.e. the alpha quantum
    n = 4;
  }
  // Magick::ColorGray::scaleQuantumToDouble(const Quantum) in Q16: the mean is truncated.
  const auto mean = static_cast<std::uint16_t>(sum / n);
  const double shade = static_cast<double>(mean) / 65535.0;
  const double occ = m_.negate ? shade : 1.0 - shade;
  switch (m_.mode) {
    case MapMode::Trinary:
      if (m_.occupied_thresh < occ) return kOccupiedValue;
      if (occ < m_.free_thresh) return kFreeValue;
      return kUnknownValue;
    case MapMode::Scale:
      if (px.has_alpha && quantum_[px.alpha] != 65535) return kUnknownValue;
      if (m_.occupied_thresh < occ) return kOccupiedValue;
      if (occ < m_.free_thresh) return kFreeValue;
      return static_cast<std::int8_t>(
          std::rint((occ - m_.free_thresh) / (m_.occupied_thresh - m_.free_thresh) * 100.0));
    case MapMode::Raw: {
      const double v = std::round(shade * 255);
      if (0.0 <= v && v <= 100.0) return static_cast<std::int8_t>(v);
      return kUnknownValue;
    }
  }
  return kUnknownValue;
}

std::uint32_t Ros1Interpreter::byte(std::uint32_t v) const noexcept {
  if (maxval_ == 255) return v;
  if (maxval_ == 65535) return v >> 8;  // png_set_strip_16
  return v * 255 / maxval_;             // SDL_image's PNM loader scales small maxvals
}

std::int8_t Ros1Interpreter::operator()(const Pixel& px, int colour_channels) const {
  // SDL bytes per pixel: grey 1, grey+alpha 4 (expanded to RGBA), RGB 3, RGBA 4.
  std::array<std::uint32_t, 4> p{};
  int n = 0;
  if (colour_channels == 1 && !px.has_alpha) {
    p[n++] = byte(px.colour[0]);
  } else {
    for (const auto c : px.colour) p[n++] = byte(c);
    if (px.has_alpha) p[n++] = byte(px.alpha);
  }
  const int avg_channels = (m_.mode == MapMode::Trinary || !px.has_alpha) ? n : n - 1;
  int color_sum = 0;
  for (int k = 0; k < avg_channels; ++k) color_sum += static_cast<int>(p[k]);
  double color_avg = color_sum / static_cast<double>(avg_channels);
  const int alpha = n == 1 ? 1 : static_cast<int>(p[n - 1]);
  if (m_.negate) color_avg = 255 - color_avg;
  if (m_.mode == MapMode::Raw) return static_cast<std::int8_t>(static_cast<unsigned char>(color_avg));
  const double occ = (255 - color_avg) / 255.0;
  if (occ > m_.occupied_thresh) return kOccupiedValue;
  if (occ < m_.free_thresh) return kFreeValue;
  if (m_.mode == MapMode::Trinary || alpha < 1.0) return kUnknownValue;
  const double ratio = (occ - m_.free_thresh) / (m_.occupied_thresh - m_.free_thresh);
  return static_cast<std::int8_t>(static_cast<unsigned char>(99 * ratio));
}

std::vector<std::int8_t> interpret(const DecodedImage& img, const MapMetadata& meta, MapServerFlavor flavor) {
  const auto w = static_cast<std::size_t>(img.width);
  const auto h = static_cast<std::size_t>(img.height);
  const auto spp = static_cast<std::size_t>(img.samples_per_pixel());
  std::vector<std::int8_t> values(w * h);
  const Nav2Interpreter nav2(meta, flavor == MapServerFlavor::Nav2 ? img.maxval : 0);
  // ROS 1 reads the file's samples as 8-bit channels: map decoded samples back to the file's
  // range when it is at most 8 bit (exact for GraphicsMagick's quanta); wider ones keep the high byte.
  const std::uint32_t source = img.source_maxval == 0 ? img.maxval : img.source_maxval;
  const bool to_source = flavor == MapServerFlavor::Ros1 && source != img.maxval && source <= 255;
  const Ros1Interpreter ros1(meta, to_source ? source : img.maxval);
  const auto ros1_sample = [&](std::uint32_t s) -> std::uint32_t {
    if (!to_source) return s;
    return static_cast<std::uint32_t>(std::lround(static_cast<double>(s) * source / img.maxval));
  };
  Pixel px;
  px.has_alpha = img.has_alpha;
  for (std::size_t y = 0; y < h; ++y) {
    const std::size_t cy = h - 1 - y;  // the image's top row is the map's last row
    for (std::size_t x = 0; x < w; ++x) {
      const std::uint16_t* s = img.samples.data() + (y * w + x) * spp;
      if (img.colour_channels == 1) {
        px.colour = {s[0], s[0], s[0]};
      } else {
        px.colour = {s[0], s[1], s[2]};
      }
      if (img.has_alpha) px.alpha = s[img.colour_channels];
      if (to_source) {
        for (auto& c : px.colour) c = ros1_sample(c);
        px.alpha = ros1_sample(px.alpha);
      }
      values[cy * w + x] = flavor == MapServerFlavor::Nav2 ? nav2(px) : ros1(px, img.colour_channels);
    }
  }
  return values;
}

std::optional<std::array<int, 102>> grey_table(const MapMetadata& meta, const std::array<bool, 102>& needed) {
  const Nav2Interpreter nav2(meta, 255);
  std::array<int, 102> table{};
  table.fill(-1);
  const auto prefer = [&](int v, int p) {
    if (nav2_grey(nav2, static_cast<std::uint32_t>(p)) == v) table[static_cast<std::size_t>(v + 1)] = p;
  };
  switch (meta.mode) {
    case MapMode::Trinary:
      prefer(kFreeValue, 254);
      prefer(kOccupiedValue, 0);
      prefer(kUnknownValue, 205);
      break;
    case MapMode::Raw:
      for (int v = 0; v <= 100; ++v) prefer(v, v);
      prefer(kUnknownValue, 255);
      break;
    case MapMode::Scale: {
      prefer(kFreeValue, 254);
      prefer(kOccupiedValue, 0);
      // For the others the grey whose occ is nearest the middle of the value's interval.
      std::array<double, 102> best{};
      best.fill(std::numeric_limits<double>::infinity());
      for (int p = 0; p <= 255; ++p) {
        const int v = nav2_grey(nav2, static_cast<std::uint32_t>(p));
        if (v < 1 || v > 99) continue;
        const double occ = 1.0 - p / 255.0;
        const double target = meta.free_thresh + v / 100.0 * (meta.occupied_thresh - meta.free_thresh);
        const auto i = static_cast<std::size_t>(v + 1);
        if (std::abs(occ - target) < best[i]) {
          best[i] = std::abs(occ - target);
          table[i] = p;
        }
      }
      break;
    }
  }
  for (std::size_t i = 0; i < needed.size(); ++i)
    if (needed[i] && table[i] < 0) return std::nullopt;
  return table;
}

}  // namespace qaview::world::detail
