#include "hobos/sim/occupancy_truth.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace hobos::sim {

std::size_t OccupancyGrid::occupiedCount() const {
  return std::size_t(
      std::count_if(occupied.begin(), occupied.end(), [](std::uint8_t o) { return o != 0; }));
}

namespace {

// Whether the projections of the triangle (v0, v1, v2) and of the box (centred at the
// origin, half extents h) onto `axis` are disjoint.
bool separatedOn(const Vec3d& axis, const Vec3d& v0, const Vec3d& v1, const Vec3d& v2,
                 const Vec3d& h) {
  const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
  const double r =
      h.x() * std::abs(axis.x()) + h.y() * std::abs(axis.y()) + h.z() * std::abs(axis.z());
  return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
}

}  // namespace

bool triangleIntersectsBox(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Aabb& box) {
  // In the box's frame: centre at the origin, half extents h.
  const Vec3d center = 0.5 * (box.min + box.max);
  const Vec3d h = 0.5 * (box.max - box.min);
  const Vec3d v0 = a - center, v1 = b - center, v2 = c - center;

  // The three box face normals: the triangle's bounding box against the box.
  for (int axis = 0; axis < 3; ++axis) {
    if (std::min({v0[axis], v1[axis], v2[axis]}) > h[axis]) return false;
    if (std::max({v0[axis], v1[axis], v2[axis]}) < -h[axis]) return false;
  }
  // The triangle's plane against the box.
  const Vec3d e0 = v1 - v0, e1 = v2 - v1, e2 = v0 - v2;
  const Vec3d normal = e0.cross(e1);
  const double r =
      h.x() * std::abs(normal.x()) + h.y() * std::abs(normal.y()) + h.z() * std::abs(normal.z());
  if (std::abs(normal.dot(v0)) > r) return false;
  // The nine cross products of a triangle edge with a box axis. For a degenerate triangle
  // (a segment or a point) these and the face normals are still a complete set of axes.
  for (const Vec3d& edge : {e0, e1, e2}) {
    for (int axis = 0; axis < 3; ++axis) {
      const Vec3d separating = edge.cross(Vec3d::Unit(axis));
      if (separatedOn(separating, v0, v1, v2, h)) return false;
    }
  }
  return true;
}

OccupancyGrid voxelizeSurface(const WorldMesh& mesh, const Aabb& bounds, double resolution_m) {
  assert(resolution_m > 0.0 && !bounds.empty());
  OccupancyGrid grid;
  grid.origin_world = bounds.min;
  grid.resolution_m = resolution_m;
  const Vec3d extent = (bounds.max - bounds.min) / resolution_m;
  for (int axis = 0; axis < 3; ++axis)
    grid.size[axis] = std::max(1, int(std::ceil(extent[axis] - 1e-9)));
  grid.occupied.assign(grid.voxelCount(), 0);

  for (const auto& triangle : mesh.triangles) {
    const Vec3d a = mesh.vertices[triangle[0]].cast<double>();
    const Vec3d b = mesh.vertices[triangle[1]].cast<double>();
    const Vec3d c = mesh.vertices[triangle[2]].cast<double>();
    // Voxels whose closed box can touch the triangle's bounding box:
    // i * res <= max and (i + 1) * res >= min.
    const Vec3d low = (a.cwiseMin(b).cwiseMin(c) - grid.origin_world) / resolution_m;
    const Vec3d high = (a.cwiseMax(b).cwiseMax(c) - grid.origin_world) / resolution_m;
    Vec3i first, last;
    bool outside = false;
    for (int axis = 0; axis < 3; ++axis) {
      const double lo = std::max(std::ceil(low[axis]) - 1.0, 0.0);
      const double hi = std::min(std::floor(high[axis]), double(grid.size[axis] - 1));
      if (lo > hi) outside = true;
      first[axis] = int(lo);
      last[axis] = int(hi);
    }
    if (outside) continue;
    for (int z = first.z(); z <= last.z(); ++z) {
      for (int y = first.y(); y <= last.y(); ++y) {
        for (int x = first.x(); x <= last.x(); ++x) {
          const Vec3i v(x, y, z);
          const std::size_t i = grid.index(v);
          if (grid.occupied[i]) continue;
          if (triangleIntersectsBox(a, b, c, grid.voxelBox(v))) grid.occupied[i] = 1;
        }
      }
    }
  }
  return grid;
}

}  // namespace hobos::sim
