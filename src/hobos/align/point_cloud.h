#pragma once
// Points with optional unit normals, the input of ICP (plain data; the frame is named by the
// owner: `samples_patch`, `cloud_world`).

#include <cstddef>
#include <vector>

#include "hobos/core/types.h"

namespace hobos::align {

struct PointCloud {
  std::vector<Vec3d> points;   // metres
  std::vector<Vec3d> normals;  // unit, one per point, or empty

  [[nodiscard]] std::size_t size() const { return points.size(); }
  [[nodiscard]] bool empty() const { return points.empty(); }
  [[nodiscard]] bool hasNormals() const {
    return !points.empty() && normals.size() == points.size();
  }
};

// The cloud of frame a expressed in frame b: points moved by T_b_a, normals rotated.
[[nodiscard]] inline PointCloud transformed(const PointCloud& cloud_a, const Transform& T_b_a) {
  PointCloud out;
  out.points.reserve(cloud_a.points.size());
  for (const Vec3d& p : cloud_a.points) out.points.push_back(T_b_a * p);
  out.normals.reserve(cloud_a.normals.size());
  for (const Vec3d& n : cloud_a.normals) out.normals.push_back(T_b_a.linear() * n);
  return out;
}

}  // namespace hobos::align
