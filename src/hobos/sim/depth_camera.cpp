#include "hobos/sim/depth_camera.h"

#include <cassert>
#include <cmath>
#include <vector>

#include "hobos/sim/counter_rng.h"
#include "hobos/sim/gaussian_noise.h"
#include "hobos/sim/pixel_rays.h"

namespace hobos::sim {
namespace {

// Stream tags, so that the depth noise never repeats another sensor's draws.
constexpr std::uint64_t kNoiseTag = 0xD3E7'0001;
constexpr std::uint64_t kDropoutTag = 0xD3E7'0002;

}  // namespace

bool DepthCameraConfig::isValid(std::string* error) const {
  auto fail = [error](const char* message) {
    if (error) *error = std::string("depth camera: ") + message;
    return false;
  };
  if (width_px <= 0 || height_px <= 0) return fail("width_px and height_px must be positive");
  if (!(horizontal_fov_rad > 0.0 && horizontal_fov_rad < M_PI))
    return fail("horizontal_fov_rad must be in (0, pi)");
  if (!(min_range_m >= 0.0 && max_range_m > min_range_m && std::isfinite(max_range_m)))
    return fail("ranges must satisfy 0 <= min_range_m < max_range_m < infinity");
  if (!(baseline_m > 0.0 && std::isfinite(baseline_m))) return fail("baseline_m must be positive");
  if (!(disparity_sigma_px >= 0.0 && std::isfinite(disparity_sigma_px)))
    return fail("disparity_sigma_px must be zero or positive");
  if (!(max_incidence_rad > 0.0 && max_incidence_rad <= 0.5 * M_PI))
    return fail("max_incidence_rad must be in (0, pi/2]");
  if (!(dropout_probability >= 0.0 && dropout_probability <= 1.0))
    return fail("dropout_probability must be in [0, 1]");
  return true;
}

PinholeIntrinsics DepthCameraConfig::intrinsics() const {
  return centredIntrinsics(width_px, height_px, horizontal_fov_rad);
}

double DepthCameraConfig::noiseCoefficientPerM() const {
  // z = f b / d, so dz/dd = -z^2 / (f b) and sigma_z = z^2 sigma_d / (f b).
  return disparity_sigma_px / (intrinsics().fx_px * baseline_m);
}

DepthCamera::DepthCamera(const DepthCameraConfig& config)
    : config_(config), intrinsics_(config.intrinsics()) {
  assert(config.isValid(nullptr));
}

DepthImage DepthCamera::render(const RayCaster& caster, const Transform& T_world_camera,
                               std::uint64_t frame_seed) const {
  const PinholeIntrinsics& K = intrinsics_;
  DepthImage image(K.width_px, K.height_px);
  const auto k = float(config_.noiseCoefficientPerM());
  // Surfaces up to five sigma beyond the range can still be measured inside it.
  const double max_search_m = config_.max_range_m + 5.0 * config_.depthSigmaM(config_.max_range_m);
  const auto cos_max_incidence = float(std::cos(config_.max_incidence_rad));
  const auto min_depth = float(config_.min_range_m), max_depth = float(config_.max_range_m);
  const std::uint64_t noise_stream = streamKey(config_.seed, frame_seed, kNoiseTag);
  const std::uint64_t dropout_stream = streamKey(config_.seed, frame_seed, kDropoutTag);
  const bool with_noise = k > 0.0f, with_dropouts = config_.dropout_probability > 0.0;
  const auto dropout_probability = float(config_.dropout_probability);
  std::vector<float> normals, uniforms;  // per pixel of a band, row-major
  const Vec3f optical_axis_world = T_world_camera.linear().col(2).cast<float>();

  castPixelRays(caster, K, T_world_camera, max_search_m, [&](const PixelRayBand& band) {
    const std::size_t first_pixel = std::size_t(band.first_row) * K.width_px;
    const std::size_t band_pixels = std::size_t(band.rows) * K.width_px;
    if (with_noise) {
      normals.resize(band_pixels);
      fillStandardNormals(noise_stream, first_pixel, normals);
    }
    if (with_dropouts) {
      uniforms.resize(band_pixels);
      fillUniforms(dropout_stream, first_pixel, uniforms);
    }
    float* depth_row = image.depth_m.data() + first_pixel;
    for (std::size_t i = 0; i < band.hits.size(); ++i) {
      const BatchHit& hit = band.hits[i];
      if (!hit.hit()) continue;
      const Vec3f& direction = band.rays[i].direction_world;
      // The hit normal faces the camera: the incidence angle is the one with the reversed ray.
      if (-hit.normal_world.dot(direction) < cos_max_incidence) continue;
      const std::uint32_t offset = band.pixel_offsets[i];
      float depth = hit.distance_m * optical_axis_world.dot(direction);
      if (with_noise) depth += k * depth * depth * normals[offset];  // sigma_z = k z^2
      if (depth < min_depth || depth > max_depth) continue;
      if (with_dropouts && uniforms[offset] < dropout_probability) continue;
      depth_row[offset] = depth;
    }
  });
  return image;
}

}  // namespace hobos::sim
