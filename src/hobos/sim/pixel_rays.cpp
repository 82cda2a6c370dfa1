#include "hobos/sim/pixel_rays.h"

#include <algorithm>
#include <vector>

namespace hobos::sim {

void castPixelRays(const RayCaster& caster, const PinholeIntrinsics& K,
                   const Transform& T_world_camera, double max_depth_m,
                   const PixelBandConsumer& consume) {
  const int width = K.width_px;
  const std::size_t band_size = std::size_t(width) * kPixelBandRows;
  std::vector<BatchRay> rays(band_size);
  std::vector<BatchHit> hits(band_size);
  std::vector<std::uint32_t> pixel_offsets(band_size);
  std::vector<float> column_x(width);  // camera-frame ray (x, y, 1) of each column and row
  for (int u = 0; u < width; ++u) column_x[u] = float((u - K.cx_px) / K.fx_px);
  const Eigen::Matrix3f R_world_camera = T_world_camera.linear().cast<float>();
  const Vec3f origin_world = T_world_camera.translation().cast<float>();
  const auto max_depth = float(max_depth_m);
  for (int first_row = 0; first_row < K.height_px; first_row += kPixelBandRows) {
    const int rows = std::min(kPixelBandRows, K.height_px - first_row);
    // Rays in 4x4 tiles, left to right, so that each packet of 16 is one tile.
    std::size_t count = 0;
    for (int tile_u = 0; tile_u < width; tile_u += 4) {
      const int tile_end = std::min(tile_u + 4, width);
      for (int dv = 0; dv < rows; ++dv) {
        const auto y = float((first_row + dv - K.cy_px) / K.fy_px);
        const Vec3f row_part = y * R_world_camera.col(1) + R_world_camera.col(2);
        for (int u = tile_u; u < tile_end; ++u) {
          const float x = column_x[u];
          const float inverse_norm = 1.0f / std::sqrt(x * x + y * y + 1.0f);
          BatchRay& ray = rays[count];
          ray.origin_world = origin_world;
          ray.direction_world = (x * R_world_camera.col(0) + row_part) * inverse_norm;
          ray.min_m = 0.0f;
          ray.max_m = max_depth / inverse_norm;
          pixel_offsets[count] = std::uint32_t(dv * width + u);
          ++count;
        }
      }
    }
    caster.castRays(std::span<const BatchRay>(rays.data(), count),
                    std::span<BatchHit>(hits.data(), count));
    consume(PixelRayBand{first_row, rows,
                         std::span<const std::uint32_t>(pixel_offsets.data(), count),
                         std::span<const BatchRay>(rays.data(), count),
                         std::span<const BatchHit>(hits.data(), count)});
  }
}

PinholeIntrinsics centredIntrinsics(int width_px, int height_px, double horizontal_fov_rad) {
  PinholeIntrinsics K;
  K.width_px = width_px;
  K.height_px = height_px;
  K.fx_px = K.fy_px = 0.5 * width_px / std::tan(0.5 * horizontal_fov_rad);
  K.cx_px = 0.5 * (width_px - 1);
  K.cy_px = 0.5 * (height_px - 1);
  return K;
}

}  // namespace hobos::sim
