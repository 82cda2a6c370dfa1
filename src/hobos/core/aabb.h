#pragma once
// Axis-aligned bounding box in metres.

#include <algorithm>
#include <limits>

#include "hobos/core/types.h"

namespace hobos {

struct Aabb {
  Vec3d min = Vec3d::Constant(std::numeric_limits<double>::infinity());
  Vec3d max = Vec3d::Constant(-std::numeric_limits<double>::infinity());

  [[nodiscard]] bool empty() const { return (min.array() > max.array()).any(); }
  [[nodiscard]] bool contains(const Vec3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  void extend(const Vec3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Aabb& other) {
    if (other.empty()) return;
    extend(other.min);
    extend(other.max);
  }
  // Box of this box's eight corners moved by T_b_a (this box is in frame a).
  [[nodiscard]] Aabb transformed(const Transform& T_b_a) const {
    Aabb out;
    if (empty()) return out;
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3d p((corner & 1) ? max.x() : min.x(), (corner & 2) ? max.y() : min.y(),
                    (corner & 4) ? max.z() : min.z());
      out.extend(T_b_a * p);
    }
    return out;
  }
  [[nodiscard]] Aabb intersection(const Aabb& other) const {
    Aabb out;
    out.min = min.cwiseMax(other.min);
    out.max = max.cwiseMin(other.max);
    return out;
  }
  [[nodiscard]] double volume() const { return empty() ? 0.0 : (max - min).prod(); }
};

}  // namespace hobos
