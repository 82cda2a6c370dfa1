#include "hobos/explore/view_utility.h"

#include <algorithm>
#include <cmath>

#include "hobos/core/error.h"
#include "hobos/explore/frustum_cells.h"
#include "hobos/explore/voxel_traversal.h"

namespace hobos::explore {
namespace {

// The cells a view would observe that are unexplored and not intended by another robot
// ("considering the intentions of the other robots as already explored"), each once.
template <typename F>
void forEachUnexploredVisible(const ExplorationGrid& grid, const Vec3d& position_world,
                              double yaw_rad, const SensorFrustum& frustum, RobotId robot,
                              ViewMode mode, F&& f) {
  std::string error;
  if (!frustum.isValid(&error)) throw InputError(error);
  if (!position_world.allFinite() || !std::isfinite(yaw_rad)) return;
  const Transform T_world_sensor = viewPose(position_world, yaw_rad);
  auto counts = [&](CellId id) {
    return !(grid.status(id) & kExploredBit) && !grid.hasIntentionOfOthers(id, robot);
  };
  if (mode == ViewMode::kFrustum) {
    forEachCellInFrustum(grid, T_world_sensor, frustum, [&](CellId id) {
      if (counts(id)) f(id);
    });
    return;
  }

  // kVisibility. Visited cells are kept in a bitmap over the cells of the rays' bounding box.
  const Vec3d origin_grid = grid.toGridUnits(position_world);
  Aabb box_grid;
  box_grid.extend(origin_grid);
  for (const Vec3d& corner : frustum.corners_sensor())
    box_grid.extend(grid.toGridUnits(T_world_sensor * corner));
  const Vec3d grid_hi = grid.dims().cast<double>();
  if ((box_grid.max.array() < 0.0).any() || (box_grid.min.array() > grid_hi.array()).any()) return;
  const Vec3i lo = (box_grid.min.array().floor() - 1.0).max(0.0).cast<int>().matrix();
  const Vec3i hi = (box_grid.max.array().floor() + 1.0)
                       .min((grid.dims().array() - 1).cast<double>())
                       .cast<int>()
                       .matrix();
  const Vec3i span = hi - lo + Vec3i::Ones();
  std::vector<bool> visited(std::size_t(span.x()) * span.y() * span.z(), false);

  const FrustumTest test(frustum);
  const double R = frustum.max_range_m;
  const double step_tan = 0.5 * grid.cellSize() / R;  // half a cell apart at the maximum range
  const int columns = int(std::ceil(2.0 * test.tan_half_h / step_tan)) + 1;
  const int rows = int(std::ceil(2.0 * test.tan_half_v / step_tan)) + 1;
  for (int r = 0; r < rows; ++r) {
    const double b = -test.tan_half_v + 2.0 * test.tan_half_v * r / (rows - 1);
    for (int c = 0; c < columns; ++c) {
      const double a = -test.tan_half_h + 2.0 * test.tan_half_h * c / (columns - 1);
      const Vec3d end_grid = grid.toGridUnits(T_world_sensor * Vec3d(a * R, b * R, R));
      double t0 = 0.0, t1 = 1.0;
      if (!clipSegment(origin_grid, end_grid, Vec3d::Zero(), grid_hi, &t0, &t1)) continue;
      const Vec3d d = end_grid - origin_grid;
      walkSegment(Vec3d(origin_grid + t0 * d), Vec3d(origin_grid + t1 * d), [&](const Vec3i& cell) {
        if (!grid.contains(cell)) return true;
        const CellId id = grid.idOf(cell);
        if (grid.status(id) & kOccupiedBit) return false;  // the ray stops at known obstacles
        const Vec3i local = cell - lo;
        if ((local.array() < 0).any() || (local.array() >= span.array()).any()) return true;
        const std::size_t v =
            std::size_t(local.x()) +
            std::size_t(span.x()) * (local.y() + std::size_t(span.y()) * local.z());
        if (!visited[v]) {
          visited[v] = true;
          if (counts(id)) f(id);
        }
        return true;
      });
    }
  }
}

}  // namespace

std::size_t countUnexploredVisible(const ExplorationGrid& grid, const Vec3d& position_world,
                                   double yaw_rad, const SensorFrustum& frustum, RobotId robot,
                                   ViewMode mode) {
  std::size_t count = 0;
  forEachUnexploredVisible(grid, position_world, yaw_rad, frustum, robot, mode,
                           [&](CellId) { ++count; });
  return count;
}

std::vector<Vec3i> cellsVisibleFrom(const ExplorationGrid& grid, const Vec3d& position_world,
                                    double yaw_rad, const SensorFrustum& frustum, RobotId robot,
                                    ViewMode mode) {
  std::vector<CellId> ids;
  forEachUnexploredVisible(grid, position_world, yaw_rad, frustum, robot, mode,
                           [&](CellId id) { ids.push_back(id); });
  std::sort(ids.begin(), ids.end());
  std::vector<Vec3i> cells;
  cells.reserve(ids.size());
  for (const CellId id : ids) cells.push_back(grid.cellAt(id));
  return cells;
}

}  // namespace hobos::explore
