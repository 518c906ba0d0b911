#include "qaview/sim/rgb_camera.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "qaview/core/angles.hpp"
#include "qaview/core/error.hpp"
#include "sim/detail/pinhole_rays.hpp"

namespace qaview::sim {
namespace {

// clang-format off
/// The palette (documented in docs/design/sim.md).
constexpr std::pair<std::string_view, render::Rgb> kPalette[] = {
    {"unlabelled",    {150, 150, 150}},
    {"wall",          {224, 216, 198}},
    {"floor",         {128, 118, 104}},
    {"door",          {132,  84,  46}},
    {"window_frame",  {238, 238, 242}},
    {"blinds",        {236, 224, 170}},
    {"desk",          {178, 130,  82}},
    {"table",         {166, 118,  74}},
    {"chair",         { 62,  62,  72}},
    {"shelf",         {110,  74,  46}},
    {"sofa",          { 64,  92, 160}},
    {"counter",       {182, 182, 178}},
    {"fridge",        {240, 240, 246}},
    {"printer",       { 72,  72,  78}},
    {"whiteboard",    {252, 252, 252}},
    {"person",        {200,  40,  40}},
    {"stapler",       {214,  28,  40}},
    {"laptop",        { 46,  46,  56}},
    {"food",          {242, 150,  36}},
    {"mail",          {250, 246, 230}},
    {"package",       {188, 140,  88}},
    {"coffee",        { 92,  56,  36}},
    {"umbrella",      { 30,  62, 146}},
    {"printer_paper", {252, 252, 250}},
};
/// A person: trousers below 0.8 m, a shirt (one of these, by instance) to 1.45 m, then the head.
constexpr render::Rgb kTrousers{44, 52, 92};
constexpr render::Rgb kShirts[] = {{200, 40, 40}, {40, 140, 72}, {222, 162, 32}, {58, 110, 200}, {150, 62, 160}};
constexpr render::Rgb kSkin{226, 176, 142};
constexpr render::Rgb kHair{62, 42, 30};
// clang-format on

/// The colour times a light factor >= 0, rounded, clamped to 255.
render::Rgb scale(render::Rgb c, float f) {
  auto ch = [f](std::uint8_t v) {
    return static_cast<std::uint8_t>(std::min(255.0f, static_cast<float>(v) * f + 0.5f));
  };
  return {ch(c.r), ch(c.g), ch(c.b)};
}

}  // namespace

render::Rgb class_colour(std::string_view class_name) noexcept {
  for (const auto& [name, colour] : kPalette)
    if (name == class_name) return colour;
  // Another class: a mid-bright colour from the name's hash.
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : class_name) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  h = detail::splitmix64(h);
  return {static_cast<std::uint8_t>(60 + (h & 0x7F)), static_cast<std::uint8_t>(60 + ((h >> 8) & 0x7F)),
          static_cast<std::uint8_t>(60 + ((h >> 16) & 0x7F))};
}

RgbCameraOptions RgbCameraOptions::from_camera(const world::CameraParameters& camera) {
  RgbCameraOptions o;
  o.hfov_deg = camera.hfov_deg;
  o.vfov_deg = camera.vfov_deg;
  o.height_m = camera.height_m;
  o.pitch_deg = camera.pitch_deg;
  return o;
}

Validation RgbCameraOptions::validate() const {
  if (auto v = detail::validate_pinhole(width, height, hfov_deg, vfov_deg, height_m, pitch_deg)) return v;
  if (!(std::isfinite(max_range_m) && max_range_m > 0)) return invalid("max_range_m", "must be finite and > 0");
  if (!(ambient >= 0 && ambient <= 1)) return invalid("ambient", "must be in [0, 1]");
  if (!(std::isfinite(attenuation_m) && attenuation_m > 0)) return invalid("attenuation_m", "must be finite and > 0");
  return std::nullopt;
}

RgbCamera::RgbCamera(const TrueWorld& truth, RgbCameraOptions options) : truth_(&truth), options_(std::move(options)) {
  throw_if_invalid(options_.validate(), "RgbCameraOptions");
  intrinsics_ =
      execution::PinholeIntrinsics::from_fov(options_.width, options_.height, options_.hfov_deg, options_.vfov_deg);
  auto rays = detail::make_pinhole_rays(intrinsics_);
  rays_ = std::move(rays.rays);
  pixel_ = std::move(rays.pixel);
  for (const auto& name : truth.labels().classes()) palette_.push_back(class_colour(name));
}

Eigen::Isometry3d RgbCamera::pose_of(const execution::Pose2D& robot) const {
  return execution::camera_pose(robot, options_.height_m, radians(options_.pitch_deg));
}

RgbFrame RgbCamera::render(const Eigen::Isometry3d& pose, double stamp) const {
  const int w = intrinsics_.width, h = intrinsics_.height;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  RgbFrame f;
  f.camera.image = render::Image(w, h, options_.background);
  f.camera.pose = pose;
  f.camera.stamp = stamp;
  f.intrinsics = intrinsics_;
  f.labels.width = w;
  f.labels.height = h;
  f.labels.instance.assign(n, 0);
  f.labels.class_id.assign(n, 0);
  f.depth_m.assign(n, 0.0f);
  f.voxels.assign(n, octomap::OcTreeKey(0, 0, 0));
  const TruthLabels& labels = truth_->labels();
  const auto person = labels.find_class("person");
  const bool labelled = truth_->has_labels();
  const float origin_z = static_cast<float>(pose.translation().z());
  const float res = static_cast<float>(truth_->resolution());
  const float ambient = static_cast<float>(options_.ambient), attenuation = static_cast<float>(options_.attenuation_m);
  render::Image& image = f.camera.image;
  const auto uw = static_cast<std::uint32_t>(w);
  // Blocks of pixels are cast and shaded in parallel (the result does not depend on it).
  detail::cast_pinhole(
      *truth_, rays_, pose, options_.max_range_m,
      [&](std::size_t first, std::span<const SurfaceHit> hits, std::span<const Eigen::Vector3f> dirs) {
        for (std::size_t k = 0; k < hits.size(); ++k) {
          const SurfaceHit& hit = hits[k];
          if (!hit.hit) continue;
          const std::size_t i = first + k;
          const std::uint32_t p = pixel_[i];
          const InstanceId inst = truth_->instance_at(hit.key);
          const ClassId cls = labels.instances()[inst].class_id;
          f.labels.instance[p] = inst;
          f.labels.class_id[p] = cls;
          f.depth_m[p] = hit.distance_m * rays_[i].z();
          f.voxels[p] = hit.key;
          const Eigen::Vector3f& dir = dirs[k];
          render::Rgb base = palette_[cls];
          float tint = 1.0f;
          if (person && cls == *person) {
            // Height above the floor of the point hit.
            const float z = origin_z + hit.distance_m * dir.z();
            base = z < 0.8f ? kTrousers : z < 1.45f ? kShirts[inst % std::size(kShirts)] : z < 1.62f ? kSkin : kHair;
          } else if (!labelled || cls == 0) {
            const float z = (static_cast<float>(hit.key[2]) - 32768.0f + 0.5f) * res;
            tint = 0.75f + 0.25f * std::clamp(z / 2.0f, 0.0f, 1.0f);
          }
          const float light = tint * (ambient + (1.0f - ambient) * std::abs(dir[hit.normal_axis])) /
                              (1.0f + hit.distance_m / attenuation);
          image.set(static_cast<int>(p % uw), static_cast<int>(p / uw), scale(base, light));
        }
      });
  return f;
}

}  // namespace qaview::sim
