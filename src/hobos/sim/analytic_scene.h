#pragma once
// A world of analytic shapes with an exact ground-truth signed distance and exact depth
// rendering: the reference for TSDF tests and the source of the built-in demo sequence.

#include <optional>
#include <variant>
#include <vector>

#include "hobos/core/camera.h"
#include "hobos/core/types.h"

namespace hobos::sim {

struct Sphere {
  Vec3d center_m;
  double radius_m;
};
struct Box {  // solid axis-aligned box
  Vec3d min_m, max_m;
};
struct Room {  // the inside of an axis-aligned box: walls, floor and ceiling
  Vec3d min_m, max_m;
};
struct Plane {  // n . p = offset, free space on the side n points to
  Vec3d normal;
  double offset_m;
};
using Shape = std::variant<Sphere, Box, Room, Plane>;

class AnalyticScene {
 public:
  void add(const Shape& shape) { shapes_.push_back(shape); }
  [[nodiscard]] const std::vector<Shape>& shapes() const { return shapes_; }

  // Signed distance to the nearest surface, positive in free space. Exact for one shape,
  // and for disjoint shapes away from their overlaps.
  [[nodiscard]] double signedDistance(const Vec3d& p_world) const;
  // Distance along a unit direction to the first surface hit, if any.
  [[nodiscard]] std::optional<double> castRay(const Vec3d& origin_world,
                                              const Vec3d& direction_world) const;
  // Depth along the optical axis of the pixel centre rays (0 where nothing is hit).
  [[nodiscard]] DepthImage renderDepth(const PinholeIntrinsics& intrinsics,
                                       const Transform& T_world_camera) const;

 private:
  std::vector<Shape> shapes_;
};

// Camera pose at `eye` looking at `target`, with the world's z axis as "up"
// (camera frame: x right, y down, z forward).
[[nodiscard]] Transform lookAt(const Vec3d& eye_world, const Vec3d& target_world);

}  // namespace hobos::sim
