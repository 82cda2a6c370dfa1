#include "hobos/plan/free_space.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hobos::plan {

bool LazyPrmConfig::isValid(std::string* error) const {
  auto fail = [error](const char* why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!bounds_min_m.allFinite() || !bounds_max_m.allFinite()) return fail("bounds must be finite");
  const int dims = use_3d ? 3 : 2;
  for (int i = 0; i < dims; ++i) {
    if (!(bounds_max_m[i] > bounds_min_m[i])) return fail("bounds_max must exceed bounds_min");
  }
  if (!std::isfinite(plane_height_m)) return fail("plane_height_m must be finite");
  if (!(check_resolution_m > 0.0) || !std::isfinite(check_resolution_m)) {
    return fail("check_resolution_m must be positive");
  }
  if (!(robot_obstacle_radius_m >= 0.0) || !std::isfinite(robot_obstacle_radius_m)) {
    return fail("robot_obstacle_radius_m must be non-negative");
  }
  if (max_roadmap_vertices < 10) return fail("max_roadmap_vertices must be at least 10");
  if (!(goal_tolerance_m > 0.0) || !std::isfinite(goal_tolerance_m)) {
    return fail("goal_tolerance_m must be positive");
  }
  return true;
}

double polylineLength(const std::vector<Vec3d>& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

FreeSpace::FreeSpace(const LazyPrmConfig& config, PositionValidityFn validity) : config_(config) {
  std::string error;
  if (!config.isValid(&error)) throw std::invalid_argument("LazyPrmConfig: " + error);
  setValidity(std::move(validity));
}

void FreeSpace::setValidity(PositionValidityFn validity) {
  if (!validity) throw std::invalid_argument("planner: empty validity function");
  validity_ = std::move(validity);
}

bool FreeSpace::isFree(const Vec3d& p_world) const {
  if (!p_world.allFinite()) return false;
  const Vec3d p = project(p_world);
  for (int i = 0; i < dimensions(); ++i) {
    if (p[i] < config_.bounds_min_m[i] || p[i] > config_.bounds_max_m[i]) return false;
  }
  const double r2 = config_.robot_obstacle_radius_m * config_.robot_obstacle_radius_m;
  for (const Vec3d& robot : robots_) {
    if ((p - project(robot)).squaredNorm() < r2) return false;
  }
  return validity_(p);
}

bool FreeSpace::isMotionFree(const Vec3d& a, const Vec3d& b) const {
  const double length = (b - a).norm();
  if (!std::isfinite(length)) return false;
  const int n = std::max(1, static_cast<int>(std::ceil(length / config_.check_resolution_m)));
  for (int i = 0; i <= n; ++i) {
    if (!isFree(a + (b - a) * (static_cast<double>(i) / n))) return false;
  }
  return true;
}

}  // namespace hobos::plan
