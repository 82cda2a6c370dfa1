#include "hobos/explore/sensor_frustum.h"

namespace hobos::explore {

bool SensorFrustum::isValid(std::string* error) const {
  auto fail = [error](const char* message) {
    if (error) *error = std::string("sensor frustum: ") + message;
    return false;
  };
  if (!(horizontal_fov_rad > 0.0 && horizontal_fov_rad < M_PI))
    return fail("horizontal_fov_rad must be in (0, pi)");
  if (!(vertical_fov_rad > 0.0 && vertical_fov_rad < M_PI))
    return fail("vertical_fov_rad must be in (0, pi)");
  if (!(min_range_m >= 0.0 && max_range_m > min_range_m && std::isfinite(max_range_m)))
    return fail("ranges must satisfy 0 <= min_range_m < max_range_m < infinity");
  return true;
}

std::array<Vec3d, 8> SensorFrustum::corners_sensor() const {
  const double tx = std::tan(0.5 * horizontal_fov_rad), ty = std::tan(0.5 * vertical_fov_rad);
  std::array<Vec3d, 8> corners;
  for (int i = 0; i < 8; ++i) {
    const double z = (i & 4) ? max_range_m : min_range_m;
    corners[i] = Vec3d((i & 1) ? tx * z : -tx * z, (i & 2) ? ty * z : -ty * z, z);
  }
  return corners;
}

Transform viewPose(const Vec3d& position_world, double yaw_rad) {
  // Camera axes in the robot frame (x forward, y left, z up): z_c = x_r, x_c = -y_r, y_c = -z_r.
  Mat3d R_robot_sensor;
  R_robot_sensor << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Transform T = Transform::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Vec3d::UnitZ()).toRotationMatrix() * R_robot_sensor;
  T.translation() = position_world;
  return T;
}

}  // namespace hobos::explore
