#pragma once
// Ground-truth occupancy of a world mesh: a dense voxel grid over an AABB in which a voxel is
// occupied when any triangle intersects it (the surface, not the solid inside). The test is
// the exact triangle/box separating-axis test (Akenine-Moeller 2001) on closed boxes, so a
// triangle lying exactly on a face between two voxels occupies both.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hobos/core/aabb.h"
#include "hobos/core/types.h"
#include "hobos/sim/world_mesh.h"

namespace hobos::sim {

// Voxel (i, j, k) covers origin_world + resolution_m * [i, i+1] x [j, j+1] x [k, k+1].
struct OccupancyGrid {
  Vec3d origin_world = Vec3d::Zero();  // min corner of voxel (0, 0, 0)
  double resolution_m = 0.0;
  Vec3i size = Vec3i::Zero();          // voxels along x, y, z
  std::vector<std::uint8_t> occupied;  // 1 if occupied; x fastest, then y, then z

  [[nodiscard]] std::size_t voxelCount() const {
    return std::size_t(size.x()) * std::size_t(size.y()) * std::size_t(size.z());
  }
  [[nodiscard]] bool inside(const Vec3i& v) const {
    return (v.array() >= 0).all() && (v.array() < size.array()).all();
  }
  [[nodiscard]] std::size_t index(const Vec3i& v) const {
    return (std::size_t(v.z()) * std::size_t(size.y()) + std::size_t(v.y())) *
               std::size_t(size.x()) +
           std::size_t(v.x());
  }
  [[nodiscard]] Vec3i voxel(std::size_t index) const {
    const std::size_t sx = std::size_t(size.x()), sy = std::size_t(size.y());
    return Vec3i(int(index % sx), int((index / sx) % sy), int(index / (sx * sy)));
  }
  // The voxel containing a point (it may lie outside the grid: check with inside()).
  [[nodiscard]] Vec3i voxelOf(const Vec3d& p_world) const {
    const Vec3d q = ((p_world - origin_world) / resolution_m).array().floor();
    return q.cast<int>();
  }
  [[nodiscard]] Vec3d center(const Vec3i& v) const {
    return origin_world + resolution_m * (v.cast<double>() + Vec3d::Constant(0.5));
  }
  [[nodiscard]] Aabb voxelBox(const Vec3i& v) const {
    Aabb box;
    box.min = origin_world + resolution_m * v.cast<double>();
    box.max = box.min + Vec3d::Constant(resolution_m);
    return box;
  }
  [[nodiscard]] bool isOccupied(const Vec3i& v) const {
    return inside(v) && occupied[index(v)] != 0;
  }
  [[nodiscard]] std::size_t occupiedCount() const;
};

// Exact overlap of a triangle with a closed axis-aligned box (separating axis theorem).
[[nodiscard]] bool triangleIntersectsBox(const Vec3d& a, const Vec3d& b, const Vec3d& c,
                                         const Aabb& box);

// Voxelizes the mesh's surface over `bounds` (the grid starts at bounds.min and has
// ceil(extent / resolution) voxels per axis, so it covers bounds). Each triangle is tested
// against the voxels of its own bounding box only. Requires resolution_m > 0 and non-empty
// bounds (asserted).
[[nodiscard]] OccupancyGrid voxelizeSurface(const WorldMesh& mesh, const Aabb& bounds,
                                            double resolution_m);

}  // namespace hobos::sim
