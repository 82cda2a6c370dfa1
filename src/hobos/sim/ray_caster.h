#pragma once
// Ray casting against a world mesh with Embree 3: the one place the simulator's sensors,
// collisions and radio see geometry. Thread-safe for queries once built; move-only.

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>

#include "hobos/sim/world_mesh.h"

namespace hobos::sim {

struct RayHit {
  double distance_m = 0.0;     // along the unit direction
  std::uint32_t triangle = 0;  // index into WorldMesh::triangles
  Vec3d normal_world;          // unit geometric normal, facing the ray's origin
};

// One ray of a batch (see RayCaster::castRays): a unit direction searched over (min_m, max_m).
struct BatchRay {
  Vec3f origin_world = Vec3f::Zero();
  Vec3f direction_world = Vec3f::UnitZ();
  float min_m = 0.0f;
  float max_m = std::numeric_limits<float>::infinity();
};

// The first hit of a batch ray; distance_m is +infinity when nothing was hit.
struct BatchHit {
  float distance_m = std::numeric_limits<float>::infinity();
  std::uint32_t triangle = 0;          // index into WorldMesh::triangles
  std::uint32_t surface_id = 0;        // WorldMesh::surface_ids of that triangle
  Vec3f normal_world = Vec3f::Zero();  // unit geometric normal, facing the ray's origin
  [[nodiscard]] bool hit() const { return distance_m < std::numeric_limits<float>::infinity(); }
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
                                              const Vec3d& direction_world, double max_m = 1e30,
                                              double min_m = 0.0) const;
  // Whether anything blocks the segment from a to b.
  [[nodiscard]] bool occluded(const Vec3d& a_world, const Vec3d& b_world) const;
  // Number of surfaces the segment from a to b crosses (e.g. walls between two radios).
  [[nodiscard]] int countCrossings(const Vec3d& a_world, const Vec3d& b_world,
                                   int max_count = 64) const;

  // Casts many rays at once in packets of 16 (Embree rtcIntersect16): several times faster
  // than castRay per ray when consecutive rays are coherent (e.g. a 4x4 tile of pixels per
  // packet). hits.size() must equal rays.size(); hits[i] answers rays[i].
  void castRays(std::span<const BatchRay> rays, std::span<BatchHit> hits) const;
  // The surface (WorldMesh::surface_ids) a triangle belongs to.
  [[nodiscard]] std::uint32_t surfaceOf(std::uint32_t triangle) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hobos::sim
