#pragma once
// Obstacle queries on the manifold map (paper 000, Section IV-D): distance and direction to
// the closest obstacle, and the ellipsoidal collision check of Eq. (4), over every patch
// (private and public).
//
// Not thread-safe against concurrent integration by itself: wrap the map in a SharedMap
// (shared_map.h), run queries inside SharedMap::read() and refresh() inside
// SharedMap::write(), after the map changed.

#include <optional>
#include <span>
#include <vector>

#include "hobos/manifold/manifold_map.h"
#include "hobos/query/occupied_index.h"

namespace hobos::query {

struct ObstacleQueryConfig {
  // Half extent of the box searched for the closest occupied voxel outside the TSDF band.
  double search_half_extent_m = 1.0;
  // A voxel is occupied if it is observed (weight >= min_weight) and its TSDF distance is
  // below this (e.g. 0, or half a voxel).
  float occupied_below_m = 0.0f;
  float min_weight = 1e-6f;
  // The TSDF truncation distance d_max; <= 0 takes the private map's integrator setting.
  float truncation_m = 0.0f;
  // Index the occupied voxel centres in world cells of index_cell_m (occupied_index.h): the
  // voxel searches (inCollision, closestObstacle beyond the band) then look at a few cells
  // instead of every overlapping patch. The index sees the map as of the last refresh():
  // call it after the map changes (it re-reads only the changed blocks). Off: every query
  // walks the patches' blocks (always current, tens of times slower).
  bool index_occupied = true;
  double index_cell_m = 0.4;
};

struct ObstacleInfo {
  // Distance to the closest obstacle; +infinity if none lies within the search box.
  double distance_m = 0.0;
  // Unit direction from the query point towards the obstacle; zero if none was found.
  // Inside an obstacle (negative TSDF), it points towards the nearest surface.
  Vec3d direction_world = Vec3d::Zero();
  // True if the query point itself has an observed TSDF value.
  bool known = false;
  bool inside_obstacle = false;  // the TSDF at the query point is negative
};

class ObstacleQuery {
 public:
  // Keeps a reference: `map` must outlive the query. Builds the index (if on).
  explicit ObstacleQuery(const manifold::ManifoldMap& map, ObstacleQueryConfig config = {});

  // Brings the occupied-voxel index up to date with the map (nothing when it is off).
  OccupiedIndexStats refresh();

  [[nodiscard]] const ObstacleQueryConfig& config() const { return config_; }

  // Distance and direction to the closest obstacle. Within the truncation band the TSDF
  // answers (|d| interpolated, direction -gradient by central differences); otherwise the
  // closest occupied voxel centre in the search box around the point. nullopt for a
  // non-finite (or absurdly far, > 1e6 m) position.
  [[nodiscard]] std::optional<ObstacleInfo> closestObstacle(const Vec3d& p_world) const;

  // Eq. (4): true if an occupied voxel centre lies inside the ellipsoid around p_world with
  // semi-axes d_des (x, y) and alpha_z * d_des (z), i.e. n^T diag(d_des^-2, d_des^-2,
  // (alpha_z d_des)^-2) n <= d_obs^-2. Unknown space is not a collision. A non-finite
  // position, or non-finite or non-positive d_des or alpha_z, is reported as a collision.
  [[nodiscard]] bool inCollision(const Vec3d& p_world, double d_des_m, double alpha_z) const;

  // inCollision at points spaced at most step_m along the segment (both ends included).
  // A non-finite or non-positive step, or more than 1e6 samples, is reported as a collision.
  [[nodiscard]] bool segmentInCollision(const Vec3d& a_world, const Vec3d& b_world, double d_des_m,
                                        double alpha_z, double step_m) const;
  // segmentInCollision along consecutive points; an empty path is not in collision.
  [[nodiscard]] bool pathInCollision(std::span<const Vec3d> points_world, double d_des_m,
                                     double alpha_z, double step_m) const;

  [[nodiscard]] bool isOccupied(const tsdf::Voxel& voxel) const {
    return voxel.weight >= config_.min_weight && voxel.distance_m < config_.occupied_below_m;
  }

 private:
  [[nodiscard]] float truncation() const;
  // Calls visit(centre_world) for every occupied voxel whose centre is in the box; stops
  // (returning true) when visit returns true.
  template <typename Visit>
  bool forEachOccupied(const Aabb& box_world, Visit&& visit) const;

  const manifold::ManifoldMap& map_;
  ObstacleQueryConfig config_;
  std::optional<OccupiedIndex> index_;
};

// True for a world point that queries accept (finite, within 1e6 m of the origin).
[[nodiscard]] bool isQueryablePoint(const Vec3d& p_world);

// Calls visit(voxel, centre_world) for every observed voxel of every patch for which
// accept(voxel) holds and whose centre lies in the world box, visiting only the blocks
// overlapping the box; stops early (and returns true) when visit returns true.
template <typename Accept, typename Visit>
bool forEachVoxelInBox(const manifold::ManifoldMap& map, const Aabb& box_world, Accept&& accept,
                       Visit&& visit);

}  // namespace hobos::query

#include "hobos/query/obstacle_query_inl.h"
