#pragma once
// Marking the cells a sensor observed (paper 000, Section V-C: "at a fixed frequency [10 Hz]:
// update newly explored cells in the grid using current pose and sensor geometry").
//
// Two models:
// - markFrustum, the paper's rule: every cell whose centre is inside the sensor's pyramid at
//   the pose becomes explored, whatever the scene (cells behind walls included).
// - markVisible, what the sensor really saw: the rays of a subsample of the depth image's
//   pixels are walked through the grid (3-D DDA, voxel_traversal.h) from the sensor to the
//   measured point; the cells before the point are explored (free space), the cell holding
//   the point is explored and, optionally, occupied. Pixels without a depth in range mark
//   nothing (a miss and a failed match look the same).

#include <cstddef>
#include <string>

#include "hobos/core/camera.h"
#include "hobos/explore/exploration_grid.h"
#include "hobos/explore/sensor_frustum.h"

namespace hobos::explore {

// Returns the number of newly explored cells; throws InputError for an invalid frustum; marks
// nothing for a pose that is not finite.
std::size_t markFrustum(ExplorationGrid& grid, const Transform& T_world_sensor,
                        const SensorFrustum& frustum);

struct VisibleMarkingConfig {
  int pixel_stride = 4;      // one pixel in `pixel_stride` along u and along v
  double min_depth_m = 0.5;  // depths outside [min, max] are no measurement (the camera's
  double max_depth_m = 5.0;  // range filter)
  bool mark_hits_occupied = true;

  [[nodiscard]] bool isValid(std::string* error) const;
};

struct VisibleMarkingSummary {
  std::size_t rays = 0;  // pixels with a depth in range
  std::size_t newly_explored = 0;
  std::size_t newly_occupied = 0;
};

// Throws InputError for invalid intrinsics or config, or an image whose size differs from the
// intrinsics'; marks nothing for a pose that is not finite. Depth is along the optical axis:
// pixel (u, v) with depth d is the point ((u - cx) / fx d, (v - cy) / fy d, d) of the sensor.
VisibleMarkingSummary markVisible(ExplorationGrid& grid, const DepthImage& depth,
                                  const PinholeIntrinsics& intrinsics,
                                  const Transform& T_world_sensor,
                                  const VisibleMarkingConfig& config = {});

}  // namespace hobos::explore
