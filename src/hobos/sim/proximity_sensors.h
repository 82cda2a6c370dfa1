#pragma once
// Short-range sensors of a robot, ray cast against the world: infrared proximity sensors (the
// HOBOS robots carry two) and an optional 2-D laser scanner. Frames: the robot frame has x
// forward, y left, z up; a sensor's mounting pose T_robot_sensor gives its frame in the
// robot's. Deterministic: the noise is a pure function of (config seed, call seed).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hobos/core/types.h"
#include "hobos/sim/ray_caster.h"

namespace hobos::sim {

// An infrared triangulation sensor (Sharp GP2Y0A21-like: 10-80 cm). Its beam runs along the
// sensor's +x axis (the ROS sensor_msgs/Range convention); the cone is sampled by the axis
// ray and `cone_rays` rays on the cone's rim, and the reading is the nearest of their hits
// measured along the axis. Noise: Gaussian, sigma = noise_sigma_m + noise_sigma_per_m * d.
struct ProximitySensorConfig {
  Transform T_robot_sensor = Transform::Identity();
  double min_range_m = 0.1;
  double max_range_m = 0.8;
  double cone_half_angle_rad = 3.0 * M_PI / 180.0;
  int cone_rays = 6;
  double noise_sigma_m = 0.003;
  double noise_sigma_per_m = 0.02;
  std::uint64_t seed = 0;

  [[nodiscard]] bool isValid(std::string* error) const;
};

class ProximitySensor {
 public:
  // The config must be valid (asserted; check isValid first for outside input).
  explicit ProximitySensor(const ProximitySensorConfig& config);
  [[nodiscard]] const ProximitySensorConfig& config() const { return config_; }

  // The measured distance, or nothing when the measurement is outside [min, max] range.
  [[nodiscard]] std::optional<double> read(const RayCaster& caster, const Transform& T_world_robot,
                                           std::uint64_t seed) const;

 private:
  ProximitySensorConfig config_;
};

// The two forward IR sensors of a HOBOS robot: at `height_m`, `forward_m` ahead of the robot
// origin and `side_m` to each side, turned out by `splay_rad` (left sensor first).
[[nodiscard]] std::array<ProximitySensorConfig, 2> hobosInfraredPair(
    double height_m = 0.1, double forward_m = 0.15, double side_m = 0.08,
    double splay_rad = 20.0 * M_PI / 180.0);

// A planar laser scan: beam i at angle_min_rad + i * angle_increment_rad, counter-clockwise
// about the sensor's z axis from its x axis; range 0 means no return.
struct LaserScan {
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  std::vector<float> ranges_m;
};

struct LaserScanConfig {
  Transform T_robot_sensor = Transform(Eigen::Translation3d(0.0, 0.0, 0.2));
  int num_beams = 360;
  double angle_min_rad = -M_PI;
  double angle_increment_rad = 2.0 * M_PI / 360.0;
  double min_range_m = 0.1;
  double max_range_m = 10.0;  // measured ranges outside [min, max] give no return
  double noise_sigma_m = 0.01;
  std::uint64_t seed = 0;

  [[nodiscard]] bool isValid(std::string* error) const;
};

class LaserScanner {
 public:
  // The config must be valid (asserted; check isValid first for outside input).
  explicit LaserScanner(const LaserScanConfig& config);
  [[nodiscard]] const LaserScanConfig& config() const { return config_; }

  [[nodiscard]] LaserScan scan(const RayCaster& caster, const Transform& T_world_robot,
                               std::uint64_t seed) const;

 private:
  LaserScanConfig config_;
};

}  // namespace hobos::sim
