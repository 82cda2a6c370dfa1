#pragma once
// Planar poses of ground robots on the floor (x, y in metres, yaw in radians about +z),
// with composition and the lift to a 3-D Transform at a given height.

#include <cmath>

#include "hobos/core/types.h"

namespace hobos::sim {

struct Pose2d {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;  // in (-pi, pi] after any operation below
};

// The angle in (-pi, pi].
[[nodiscard]] inline double wrapAngle(double angle_rad) {
  double wrapped = std::remainder(angle_rad, 2.0 * M_PI);  // [-pi, pi]
  if (wrapped <= -M_PI) wrapped += 2.0 * M_PI;
  return wrapped;
}

// a (+) b: the pose b, given in the frame of a, expressed in a's parent frame.
[[nodiscard]] inline Pose2d compose(const Pose2d& a, const Pose2d& b) {
  const double c = std::cos(a.yaw_rad);
  const double s = std::sin(a.yaw_rad);
  return {a.x_m + c * b.x_m - s * b.y_m, a.y_m + s * b.x_m + c * b.y_m,
          wrapAngle(a.yaw_rad + b.yaw_rad)};
}

// a^-1 (+) b: the pose b expressed in the frame of a (the increment from a to b).
[[nodiscard]] inline Pose2d between(const Pose2d& a, const Pose2d& b) {
  const double c = std::cos(a.yaw_rad);
  const double s = std::sin(a.yaw_rad);
  const double dx = b.x_m - a.x_m;
  const double dy = b.y_m - a.y_m;
  return {c * dx + s * dy, -s * dx + c * dy, wrapAngle(b.yaw_rad - a.yaw_rad)};
}

// The robot frame (x forward, y left, z up) at height z_m above the world origin: the
// T_world_robot that maps points from the robot frame to the world.
[[nodiscard]] inline Transform toTransform(const Pose2d& pose, double z_m) {
  Transform T = Transform::Identity();
  T.linear() = Eigen::AngleAxisd(pose.yaw_rad, Vec3d::UnitZ()).toRotationMatrix();
  T.translation() = Vec3d(pose.x_m, pose.y_m, z_m);
  return T;
}

}  // namespace hobos::sim
