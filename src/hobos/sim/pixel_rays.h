#pragma once
// The pixel rays of a pinhole camera, cast as coherent Embree packets: shared by the depth
// and colour cameras. Pixel (u, v) looks along ((u - cx) / fx, (v - cy) / fy, 1) in the
// camera frame (x right, y down, z forward), the convention of AnalyticScene::renderDepth.

#include <cmath>
#include <cstdint>
#include <functional>
#include <span>

#include "hobos/core/camera.h"
#include "hobos/core/types.h"
#include "hobos/sim/ray_caster.h"

namespace hobos::sim {

// Rows per band handed to the consumer; packets are 4x4 pixel tiles inside a band.
inline constexpr int kPixelBandRows = 4;

// One band of image rows: the rays of its pixels (unit directions in the world) and their
// hits, in tile order; ray i belongs to pixel first_row * width + pixel_offsets[i].
struct PixelRayBand {
  int first_row = 0;
  int rows = 0;
  std::span<const std::uint32_t> pixel_offsets;
  std::span<const BatchRay> rays;
  std::span<const BatchHit> hits;
};
using PixelBandConsumer = std::function<void(const PixelRayBand& band)>;

// Casts the centre ray of every pixel, band by band from the top, searching each ray up to
// depth `max_depth_m` along the optical axis, and hands every band to `consume`.
void castPixelRays(const RayCaster& caster, const PinholeIntrinsics& intrinsics,
                   const Transform& T_world_camera, double max_depth_m,
                   const PixelBandConsumer& consume);

// Pinhole intrinsics of a width x height image with square pixels, a horizontal field of
// view across the full image width and the principal point at the image centre.
[[nodiscard]] PinholeIntrinsics centredIntrinsics(int width_px, int height_px,
                                                  double horizontal_fov_rad);

}  // namespace hobos::sim
