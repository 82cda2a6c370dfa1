#include "hobos/sim/occupancy_slice.h"

#include <cassert>
#include <cmath>

#include "hobos/sim/occupancy_truth.h"

namespace hobos::sim {

OccupancySlice occupancySlice(const WorldMesh& mesh, const Aabb& box, double cell_m, double z_min_m,
                              double z_max_m) {
  assert(cell_m > 0.0 && z_min_m < z_max_m && !box.empty());
  OccupancySlice slice;
  slice.origin_x_m = box.min.x();
  slice.origin_y_m = box.min.y();
  slice.cell_m = cell_m;
  slice.width = std::max(1, int(std::ceil((box.max.x() - box.min.x()) / cell_m - 1e-9)));
  slice.height = std::max(1, int(std::ceil((box.max.y() - box.min.y()) / cell_m - 1e-9)));
  slice.blocked.assign(std::size_t(slice.width) * std::size_t(slice.height), 0);
  // Each triangle against the columns under its bounding box: the exact triangle/box test
  // with the column's box from z_min to z_max.
  const double z0 = box.min.z() + z_min_m, z1 = box.min.z() + z_max_m;
  for (const auto& t : mesh.triangles) {
    const Vec3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
                c = mesh.vertices[t[2]].cast<double>();
    const Vec3d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
    if (hi.z() < z0 || lo.z() > z1) continue;
    const int x_begin = std::max(0, int(std::floor((lo.x() - slice.origin_x_m) / cell_m)));
    const int y_begin = std::max(0, int(std::floor((lo.y() - slice.origin_y_m) / cell_m)));
    const int x_end =
        std::min(slice.width - 1, int(std::floor((hi.x() - slice.origin_x_m) / cell_m)));
    const int y_end =
        std::min(slice.height - 1, int(std::floor((hi.y() - slice.origin_y_m) / cell_m)));
    for (int y = y_begin; y <= y_end; ++y)
      for (int x = x_begin; x <= x_end; ++x) {
        std::uint8_t& cell =
            slice.blocked[std::size_t(y) * std::size_t(slice.width) + std::size_t(x)];
        if (cell) continue;
        Aabb column;
        column.min = Vec3d(slice.origin_x_m + x * cell_m, slice.origin_y_m + y * cell_m, z0);
        column.max = Vec3d(column.min.x() + cell_m, column.min.y() + cell_m, z1);
        cell = triangleIntersectsBox(a, b, c, column);
      }
  }
  return slice;
}

}  // namespace hobos::sim
