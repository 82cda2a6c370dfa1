#pragma once
// Exact distance from points to a world mesh (closest point on its triangles), with an
// Embree BVH: the ground truth for map-accuracy metrics. Thread-safe once built; move-only.

#include <memory>
#include <optional>

#include "hobos/sim/world_mesh.h"

namespace hobos::sim {

struct ClosestPoint {
  Vec3d point_world;
  double distance_m = 0.0;
  std::uint32_t triangle = 0;
};

// Closest point to p on the triangle (a, b, c), by the Voronoi regions of its features.
[[nodiscard]] Vec3d closestPointOnTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b,
                                           const Vec3d& c);

class MeshDistance {
 public:
  explicit MeshDistance(const WorldMesh& mesh);
  ~MeshDistance();
  MeshDistance(MeshDistance&&) noexcept;
  MeshDistance& operator=(MeshDistance&&) noexcept;

  // The closest point of the mesh within max_m of p, if any.
  [[nodiscard]] std::optional<ClosestPoint> closest(const Vec3d& p_world,
                                                    double max_m = 1e30) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hobos::sim
