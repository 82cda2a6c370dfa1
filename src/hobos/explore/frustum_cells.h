#pragma once
// The grid cells whose centre lies inside a sensor frustum at a pose: the cells of the
// frustum's bounding box, each centre tested against the pyramid (paper 000, Section V-C).

#include <algorithm>
#include <cmath>

#include "hobos/explore/exploration_grid.h"
#include "hobos/explore/sensor_frustum.h"

namespace hobos::explore {

// Calls f(CellId) for every in-range cell whose centre is in the frustum at T_world_sensor,
// in increasing id order. Nothing for a pose that is not finite.
template <typename F>
void forEachCellInFrustum(const ExplorationGrid& grid, const Transform& T_world_sensor,
                          const SensorFrustum& frustum, F&& f) {
  if (!T_world_sensor.matrix().allFinite()) return;
  Aabb box_world;
  for (const Vec3d& corner : frustum.corners_sensor()) box_world.extend(T_world_sensor * corner);
  const Vec3d lo = grid.toGridUnits(box_world.min), hi = grid.toGridUnits(box_world.max);
  const Vec3d limit = (grid.dims().array() - 1).cast<double>();
  if ((hi.array() < 0.0).any() || (lo.array() > limit.array() + 1.0).any()) return;
  // Cells whose centre (i + 0.5) can be in [lo, hi].
  const Vec3i first = (lo.array() - 0.5).ceil().max(0.0).cast<int>().matrix();
  const Vec3i last = (hi.array() - 0.5).floor().min(limit.array()).cast<int>().matrix();
  const Transform T_sensor_world = T_world_sensor.inverse();
  const FrustumTest test(frustum);
  for (int z = first.z(); z <= last.z(); ++z)
    for (int y = first.y(); y <= last.y(); ++y)
      for (int x = first.x(); x <= last.x(); ++x) {
        const Vec3i cell(x, y, z);
        if (test.contains(T_sensor_world * grid.centerOf(cell))) f(grid.idOf(cell));
      }
}

}  // namespace hobos::explore
