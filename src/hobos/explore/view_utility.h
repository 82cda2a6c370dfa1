#pragma once
// The exploration utility U of a candidate view (paper 000, Section V-C, Eq. (5)
// J = U exp(-beta C)): "the number of unexplored voxels that can be observed (considering the
// intentions of the other robots as already explored)". The cells counted are also the ones
// the robot sets as its intentions once the view is chosen (Algorithm 2).
//
// Two view models, as for marking (sensor_marking.h):
// - kFrustum, the paper's: the cells whose centre is in the sensor pyramid at the view.
// - kVisibility: rays cast from the sensor through the grid on a regular lattice of directions
//   across the pyramid (half a cell apart at the maximum range), each up to the maximum range
//   (depth along the optical axis) or the first Occupied cell, whichever comes first: cells
//   hidden behind known obstacles are not counted. Unexplored cells are taken as transparent.
//   As markVisible, the rays start at the sensor (the space before the minimum range counts).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hobos/core/ids.h"
#include "hobos/explore/exploration_grid.h"
#include "hobos/explore/sensor_frustum.h"

namespace hobos::explore {

enum class ViewMode : std::uint8_t { kFrustum, kVisibility };

// U of the view at `position_world` with yaw `yaw_rad` (viewPose) for robot `robot`: the
// unexplored cells it would observe that no other robot intends to observe. 0 for a position
// or yaw that is not finite; throws InputError for an invalid frustum.
[[nodiscard]] std::size_t countUnexploredVisible(const ExplorationGrid& grid,
                                                 const Vec3d& position_world, double yaw_rad,
                                                 const SensorFrustum& frustum, RobotId robot,
                                                 ViewMode mode = ViewMode::kFrustum);

// The cells counted by countUnexploredVisible, in increasing id order.
[[nodiscard]] std::vector<Vec3i> cellsVisibleFrom(const ExplorationGrid& grid,
                                                  const Vec3d& position_world, double yaw_rad,
                                                  const SensorFrustum& frustum, RobotId robot,
                                                  ViewMode mode = ViewMode::kFrustum);

}  // namespace hobos::explore
