#include "hobos/explore/sensor_marking.h"

#include <cmath>

#include "hobos/core/error.h"
#include "hobos/explore/frustum_cells.h"
#include "hobos/explore/voxel_traversal.h"

namespace hobos::explore {

std::size_t markFrustum(ExplorationGrid& grid, const Transform& T_world_sensor,
                        const SensorFrustum& frustum) {
  std::string error;
  if (!frustum.isValid(&error)) throw InputError(error);
  std::size_t newly_explored = 0;
  // "Cells ... are set as explored if they are located inside the polyhedral model of the
  // embedded sensor (e.g. a square pyramid) located at the current pose".
  forEachCellInFrustum(grid, T_world_sensor, frustum, [&](CellId id) {
    if (grid.markExplored(id)) ++newly_explored;
  });
  return newly_explored;
}

bool VisibleMarkingConfig::isValid(std::string* error) const {
  auto fail = [error](const char* message) {
    if (error) *error = std::string("visible marking: ") + message;
    return false;
  };
  if (pixel_stride < 1) return fail("pixel_stride must be at least 1");
  if (!(min_depth_m >= 0.0 && max_depth_m > min_depth_m && std::isfinite(max_depth_m)))
    return fail("depths must satisfy 0 <= min_depth_m < max_depth_m < infinity");
  return true;
}

VisibleMarkingSummary markVisible(ExplorationGrid& grid, const DepthImage& depth,
                                  const PinholeIntrinsics& intrinsics,
                                  const Transform& T_world_sensor,
                                  const VisibleMarkingConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw InputError(error);
  if (!intrinsics.isValid(&error)) throw InputError("visible marking: intrinsics: " + error);
  if (depth.width_px != intrinsics.width_px || depth.height_px != intrinsics.height_px ||
      depth.depth_m.size() != std::size_t(depth.width_px) * std::size_t(depth.height_px))
    throw InputError("visible marking: the depth image is " + std::to_string(depth.width_px) + "x" +
                     std::to_string(depth.height_px) + " px, the intrinsics say " +
                     std::to_string(intrinsics.width_px) + "x" +
                     std::to_string(intrinsics.height_px));
  VisibleMarkingSummary summary;
  if (!T_world_sensor.matrix().allFinite()) return summary;

  const Vec3d origin_grid = grid.toGridUnits(T_world_sensor.translation());
  const Vec3d grid_hi = grid.dims().cast<double>();
  const std::size_t occupied_before = grid.numOccupied();
  const std::size_t explored_before = grid.numExplored();
  for (int v = 0; v < depth.height_px; v += config.pixel_stride) {
    for (int u = 0; u < depth.width_px; u += config.pixel_stride) {
      const double d = depth.at(u, v);
      if (!(d >= config.min_depth_m && d <= config.max_depth_m)) continue;  // also NaN
      ++summary.rays;
      const Vec3d p_sensor((u - intrinsics.cx_px) / intrinsics.fx_px * d,
                           (v - intrinsics.cy_px) / intrinsics.fy_px * d, d);
      const Vec3d hit_grid = grid.toGridUnits(T_world_sensor * p_sensor);
      double t0 = 0.0, t1 = 1.0;
      if (!clipSegment(origin_grid, hit_grid, Vec3d::Zero(), grid_hi, &t0, &t1)) continue;
      const Vec3d a = t0 > 0.0 ? Vec3d(origin_grid + t0 * (hit_grid - origin_grid)) : origin_grid;
      const bool hit_inside = t1 >= 1.0;
      const Vec3d b = hit_inside ? hit_grid : Vec3d(origin_grid + t1 * (hit_grid - origin_grid));
      const Vec3i hit_cell = hit_grid.array().floor().cast<int>().matrix();
      walkSegment(a, b, [&](const Vec3i& cell) {
        if (!grid.contains(cell)) return true;
        if (hit_inside && cell == hit_cell) {
          // The measured surface.
          if (config.mark_hits_occupied) {
            grid.setOccupied(cell, true);
          } else {
            grid.markExplored(cell);
          }
        } else {
          grid.markExplored(cell);  // free space between the sensor and the surface
        }
        return true;
      });
    }
  }
  summary.newly_explored = grid.numExplored() - explored_before;
  summary.newly_occupied = grid.numOccupied() - occupied_before;
  return summary;
}

}  // namespace hobos::explore
