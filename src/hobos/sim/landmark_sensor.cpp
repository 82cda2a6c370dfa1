#include "hobos/sim/landmark_sensor.h"

#include <cmath>

#include "hobos/sim/counter_rng.h"

namespace hobos::sim {

bool LandmarkSensorConfig::isValid(std::string* error) const {
  const bool ok = max_range_m > 0.0 && half_fov_rad > 0.0 && half_fov_rad < M_PI / 2 &&
                  translation_sigma_m >= 0.0 && translation_sigma_per_m >= 0.0 &&
                  rotation_sigma_rad >= 0.0 && rotation_sigma_per_m >= 0.0;
  if (!ok && error)
    *error = "landmark sensor: range > 0, field of view in (0, 90) degrees, errors >= 0";
  return ok;
}

std::optional<Transform> observeLandmark(const RayCaster& caster, const Transform& T_world_camera,
                                         const Landmark& landmark,
                                         const LandmarkSensorConfig& config, std::uint64_t seed,
                                         std::uint64_t draw) {
  const Vec3d eye = T_world_camera.translation();
  const Vec3d target = landmark.T_world_landmark.translation();
  const Vec3d p_camera = T_world_camera.inverse() * target;
  const double distance = p_camera.norm();
  if (!(distance > 1e-6) || distance > config.max_range_m) return std::nullopt;
  if (std::acos(std::clamp(p_camera.z() / distance, -1.0, 1.0)) > config.half_fov_rad)
    return std::nullopt;
  // Hidden when something lies between the camera and the marker (a 5 cm margin for the
  // surface the marker is fixed on).
  if (const auto hit = caster.castRay(eye, (target - eye) / distance, distance)) {
    if (hit->distance_m < distance - 0.05) return std::nullopt;
  }
  CounterRng rng(streamKey(seed, 0x1a4d, draw));
  const double sigma_t = config.translation_sigma_m + config.translation_sigma_per_m * distance;
  const double sigma_r = config.rotation_sigma_rad + config.rotation_sigma_per_m * distance;
  const Vec3d dt(sigma_t * rng.normal(), sigma_t * rng.normal(), sigma_t * rng.normal());
  const Vec3d dr(sigma_r * rng.normal(), sigma_r * rng.normal(), sigma_r * rng.normal());
  Transform error = Transform::Identity();
  if (dr.norm() > 0.0)
    error.linear() = Eigen::AngleAxisd(dr.norm(), dr.normalized()).toRotationMatrix();
  error.translation() = dt;
  return error * (T_world_camera.inverse() * landmark.T_world_landmark);
}

}  // namespace hobos::sim
