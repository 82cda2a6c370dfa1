#pragma once
// Ray casting against a world mesh with Embree 3: the one place the simulator's sensors,
// collisions and radio see geometry. Thread-safe for queries once built; move-only.

#include <cstdint>
#include <memory>
#include <optional>

#include "hobos/sim/world_mesh.h"

namespace hobos::sim {

struct RayHit {
  double distance_m = 0.0;    // along the unit direction
  std::uint32_t triangle = 0;  // index into WorldMesh::triangles
  Vec3d normal_world;          // unit geometric normal, facing the ray's origin
};

class RayCaster {
 public:
  explicit RayCaster(const WorldMesh& mesh);  // copies the geometry it needs
  ~RayCaster();
  RayCaster(RayCaster&&) noexcept;
  RayCaster& operator=(RayCaster&&) noexcept;
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // First hit along a unit direction within (min_m, max_m).
  [[nodiscard]] std::optional<RayHit> castRay(const Vec3d& origin_world,
                                              const Vec3d& direction_world,
                                              double max_m = 1e30, double min_m = 0.0) const;
  // Whether anything blocks the segment from a to b.
  [[nodiscard]] bool occluded(const Vec3d& a_world, const Vec3d& b_world) const;
  // Number of surfaces the segment from a to b crosses (e.g. walls between two radios).
  [[nodiscard]] int countCrossings(const Vec3d& a_world, const Vec3d& b_world,
                                   int max_count = 64) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hobos::sim
