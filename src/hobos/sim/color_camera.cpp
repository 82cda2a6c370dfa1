#include "hobos/sim/color_camera.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "hobos/sim/counter_rng.h"
#include "hobos/sim/gaussian_noise.h"
#include "hobos/sim/mesh_shapes.h"
#include "hobos/sim/pixel_rays.h"

namespace hobos::sim {
namespace {

constexpr std::uint64_t kPixelNoiseTag = 0xC010'0001;

// Bilinear sample (RGB in [0, 1]) of the quad's image at a point on its rectangle; points
// off the rectangle take the nearest edge.
Vec3f sampleQuad(const TexturedQuad& quad, const Vec3f& p_world) {
  const ColorImage& image = quad.image;
  if (image.width_px <= 0 || image.height_px <= 0) return Vec3f::Constant(0.5f);
  const Vec3d offset = p_world.cast<double>() - quad.corner_world;
  const double a = offset.dot(quad.u_axis_world) / quad.u_axis_world.squaredNorm();
  const double b = offset.dot(quad.v_axis_world) / quad.v_axis_world.squaredNorm();
  // Pixel centres sit at (i + 0.5) / width along the axis.
  const double x = std::clamp(a * image.width_px - 0.5, 0.0, image.width_px - 1.0);
  const double y = std::clamp(b * image.height_px - 0.5, 0.0, image.height_px - 1.0);
  const int x0 = std::min(int(x), image.width_px - 1), y0 = std::min(int(y), image.height_px - 1);
  const int x1 = std::min(x0 + 1, image.width_px - 1), y1 = std::min(y0 + 1, image.height_px - 1);
  const auto fx = float(x - x0), fy = float(y - y0);
  Vec3f color;
  for (int c = 0; c < 3; ++c) {
    const float top = image.at(x0, y0)[c] + fx * (image.at(x1, y0)[c] - image.at(x0, y0)[c]);
    const float bottom = image.at(x0, y1)[c] + fx * (image.at(x1, y1)[c] - image.at(x0, y1)[c]);
    color[c] = (top + fy * (bottom - top)) / 255.0f;
  }
  return color;
}

}  // namespace

void SurfaceImages::add(std::uint32_t surface_id, TexturedQuad quad) {
  quads_[surface_id] = std::move(quad);
}

std::uint32_t SurfaceImages::place(TexturedQuad quad, const std::string& name, WorldMesh* world) {
  assert(world);
  const auto surface_id = std::uint32_t(world->surface_names.size());
  world->append(quadMesh(quad.corner_world, quad.u_axis_world, quad.v_axis_world, name));
  add(surface_id, std::move(quad));
  return surface_id;
}

const TexturedQuad* SurfaceImages::find(std::uint32_t surface_id) const {
  const auto it = quads_.find(surface_id);
  return it == quads_.end() ? nullptr : &it->second;
}

bool ColorCameraConfig::isValid(std::string* error) const {
  auto fail = [error](const char* message) {
    if (error) *error = std::string("color camera: ") + message;
    return false;
  };
  if (width_px <= 0 || height_px <= 0) return fail("width_px and height_px must be positive");
  if (!(horizontal_fov_rad > 0.0 && horizontal_fov_rad < M_PI))
    return fail("horizontal_fov_rad must be in (0, pi)");
  if (!(max_range_m > 0.0)) return fail("max_range_m must be positive");
  if (!light_direction_world.allFinite() || light_direction_world.norm() < 1e-9)
    return fail("light_direction_world must be a finite non-zero vector");
  if (!(ambient >= 0.0 && ambient <= 1.0)) return fail("ambient must be in [0, 1]");
  if (!(pixel_noise_sigma >= 0.0 && std::isfinite(pixel_noise_sigma)))
    return fail("pixel_noise_sigma must be zero or positive");
  return true;
}

PinholeIntrinsics ColorCameraConfig::intrinsics() const {
  return centredIntrinsics(width_px, height_px, horizontal_fov_rad);
}

ColorCamera::ColorCamera(const ColorCameraConfig& config)
    : config_(config), intrinsics_(config.intrinsics()), texture_(config.texture_seed) {
  assert(config.isValid(nullptr));
}

ColorImage ColorCamera::render(const RayCaster& caster, const Transform& T_world_camera,
                               std::uint64_t frame_seed) const {
  return render(caster, SurfaceImages{}, T_world_camera, frame_seed);
}

ColorImage ColorCamera::render(const RayCaster& caster, const SurfaceImages& images,
                               const Transform& T_world_camera, std::uint64_t frame_seed) const {
  const PinholeIntrinsics& K = intrinsics_;
  ColorImage image(K.width_px, K.height_px);
  const Vec3f light = config_.light_direction_world.normalized().cast<float>();
  const auto ambient = float(config_.ambient);
  const Vec3f origin = T_world_camera.translation().cast<float>();
  const auto pixel_angle = float(1.0 / K.fx_px);  // radians per pixel near the centre
  const std::uint64_t noise_stream = streamKey(config_.seed, frame_seed, kPixelNoiseTag);
  const auto noise_sigma = float(config_.pixel_noise_sigma);
  std::vector<float> noise;

  castPixelRays(caster, K, T_world_camera, config_.max_range_m, [&](const PixelRayBand& band) {
    const std::size_t first_pixel = std::size_t(band.first_row) * K.width_px;
    if (noise_sigma > 0.0f) {
      noise.resize(std::size_t(band.rows) * K.width_px * 3);
      fillStandardNormals(noise_stream, first_pixel * 3, noise);
    }
    std::uint8_t* band_rgb = image.rgb.data() + first_pixel * 3;
    for (std::size_t i = 0; i < band.hits.size(); ++i) {
      const BatchHit& hit = band.hits[i];
      const std::uint32_t offset = band.pixel_offsets[i];
      Vec3f radiance = Vec3f::Zero();  // black where nothing is hit
      if (hit.hit()) {
        const Vec3f& direction = band.rays[i].direction_world;
        const Vec3f p_world = origin + hit.distance_m * direction;
        const float cos_incidence = std::max(-hit.normal_world.dot(direction), 0.2f);
        const float footprint_m = hit.distance_m * pixel_angle / cos_incidence;
        const TexturedQuad* quad = images.empty() ? nullptr : images.find(hit.surface_id);
        const Vec3f albedo = quad ? sampleQuad(*quad, p_world)
                                  : texture_.albedo(p_world, hit.surface_id, footprint_m);
        // Lambert: the normal faces the camera, so surfaces lit from behind get ambient only.
        const float lambert = std::max(hit.normal_world.dot(light), 0.0f);
        radiance = albedo * (ambient + (1.0f - ambient) * lambert);
      }
      for (int c = 0; c < 3; ++c) {
        float level = 255.0f * radiance[c];
        if (noise_sigma > 0.0f) level += noise_sigma * noise[3 * offset + c];
        band_rgb[3 * offset + c] = std::uint8_t(std::clamp(level + 0.5f, 0.0f, 255.0f));
      }
    }
  });
  return image;
}

}  // namespace hobos::sim
