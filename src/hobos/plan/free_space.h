#pragma once
// The position space of the roadmap planners: a box (2-D at a fixed height, or 3-D), a
// validity function, and discs (balls in 3-D) around other robots that block it.

#include <string>
#include <vector>

#include "hobos/plan/path_planner.h"

namespace hobos::plan {

struct LazyPrmConfig {
  Vec3d bounds_min_m = Vec3d(-5.0, -5.0, 0.0);
  Vec3d bounds_max_m = Vec3d(5.0, 5.0, 2.0);
  bool use_3d = false;                   // plan x, y, z; otherwise x, y at `plane_height_m`
  double plane_height_m = 0.3;           // z of every state in 2-D mode
  double check_resolution_m = 0.02;      // spacing of validity checks along an edge
  double robot_obstacle_radius_m = 0.6;  // other robots block a disc (ball in 3-D) this big
  double goal_tolerance_m = 1e-6;        // a goal is reached at this distance (OMPL)
  bool simplify = true;                  // also report the path after shortcutting
  // Milestones of the roadmap. OMPL: its growth stops here, since LazyPRM's inner search
  // does not poll the termination condition. HOBOS: the number of valid milestones grown.
  int max_roadmap_vertices = 1500;
  std::uint64_t seed = 1;  // HOBOS's sampler (OMPL's seed is process-wide: ompl::RNG)
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

class FreeSpace {
 public:
  FreeSpace(const LazyPrmConfig& config, PositionValidityFn validity);

  // In the bounds, valid for the function and clear of other robots; z is replaced by the
  // plane height in 2-D mode.
  [[nodiscard]] bool isFree(const Vec3d& p_world) const;
  // Whether the straight motion a -> b is free at check_resolution_m spacing (both ends
  // included).
  [[nodiscard]] bool isMotionFree(const Vec3d& a, const Vec3d& b) const;
  [[nodiscard]] Vec3d project(const Vec3d& p) const {
    return config_.use_3d ? p : Vec3d(p.x(), p.y(), config_.plane_height_m);
  }
  [[nodiscard]] int dimensions() const { return config_.use_3d ? 3 : 2; }

  void setValidity(PositionValidityFn validity);
  void setOtherRobots(std::vector<Vec3d> positions) { robots_ = std::move(positions); }

 private:
  LazyPrmConfig config_;
  PositionValidityFn validity_;
  std::vector<Vec3d> robots_;
};

}  // namespace hobos::plan
