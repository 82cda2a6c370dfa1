#pragma once
// The sensor's polyhedral model of paper 000, Section V-C ("cells ... are set as explored if
// they are located inside the polyhedral model of the embedded sensor (e.g. a square pyramid)
// located at the current pose"): a pyramid with its apex at the sensor, cut by the range
// limits. Sensor frame: the project's camera frame, x right, y down, z forward.

#include <array>
#include <cmath>
#include <string>

#include "hobos/core/types.h"

namespace hobos::explore {

struct SensorFrustum;

// SensorFrustum::containsPoint with the tangents computed once, for loops over many points.
struct FrustumTest {
  explicit FrustumTest(const SensorFrustum& frustum);
  [[nodiscard]] bool contains(const Vec3d& p_sensor) const {
    const double z = p_sensor.z();
    return z >= min_z && z <= max_z && std::abs(p_sensor.x()) <= z * tan_half_h &&
           std::abs(p_sensor.y()) <= z * tan_half_v;
  }
  double tan_half_h, tan_half_v, min_z, max_z;
};

struct SensorFrustum {
  // Defaults: the simulator's depth camera (sim/depth_camera.h), 640x512 px with 70 degrees
  // across the width and square pixels, so 2 atan(256 / 457.0 px) = 58.5 degrees vertically;
  // range 0.5-5 m of depth along the optical axis, like the camera's range filter.
  double horizontal_fov_rad = 70.0 * M_PI / 180.0;
  double vertical_fov_rad = 1.0212294130418456;
  double min_range_m = 0.5;
  double max_range_m = 5.0;

  [[nodiscard]] bool isValid(std::string* error) const;
  // Whether a point of the sensor frame lies in the pyramid: min <= z <= max,
  // |x| <= z tan(hfov / 2), |y| <= z tan(vfov / 2).
  [[nodiscard]] bool containsPoint(const Vec3d& p_sensor) const {
    return FrustumTest(*this).contains(p_sensor);
  }
  // The corners of the cut pyramid in the sensor frame, near face first.
  [[nodiscard]] std::array<Vec3d, 8> corners_sensor() const;
};

inline FrustumTest::FrustumTest(const SensorFrustum& frustum)
    : tan_half_h(std::tan(0.5 * frustum.horizontal_fov_rad)),
      tan_half_v(std::tan(0.5 * frustum.vertical_fov_rad)),
      min_z(frustum.min_range_m),
      max_z(frustum.max_range_m) {}

// The sensor pose of a candidate view xi = [x, y, z, psi] (Eq. (5)): a level sensor at
// `position_world` looking along yaw psi about the world's +z (0: along +x). It is the robot's
// camera of mission/sim_mission.cpp (optical axis forward, x to the robot's right, y down).
[[nodiscard]] Transform viewPose(const Vec3d& position_world, double yaw_rad);

}  // namespace hobos::explore
