#include "hobos/sim/proximity_sensors.h"

#include <cassert>
#include <cmath>

#include "hobos/sim/counter_rng.h"

namespace hobos::sim {
namespace {

constexpr std::uint64_t kProximityTag = 0x1F00'0001;
constexpr std::uint64_t kLaserTag = 0x1A5E'0001;

// Standard normal draw `counter` of a stream (Box-Muller on two counter draws).
double counterNormal(std::uint64_t stream, std::uint64_t counter) {
  const double u1 = 1.0 - counterUniform(stream, 2 * counter);  // (0, 1]
  const double u2 = counterUniform(stream, 2 * counter + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

bool validRanges(double min_m, double max_m) {
  return min_m >= 0.0 && max_m > min_m && std::isfinite(max_m);
}

}  // namespace

bool ProximitySensorConfig::isValid(std::string* error) const {
  auto fail = [error](const char* message) {
    if (error) *error = std::string("proximity sensor: ") + message;
    return false;
  };
  if (!validRanges(min_range_m, max_range_m))
    return fail("ranges must satisfy 0 <= min_range_m < max_range_m < infinity");
  if (!(cone_half_angle_rad >= 0.0 && cone_half_angle_rad < 0.5 * M_PI))
    return fail("cone_half_angle_rad must be in [0, pi/2)");
  if (cone_rays < 0) return fail("cone_rays must not be negative");
  if (!(noise_sigma_m >= 0.0 && noise_sigma_per_m >= 0.0))
    return fail("noise sigmas must be zero or positive");
  if (!T_robot_sensor.matrix().allFinite()) return fail("T_robot_sensor must be finite");
  return true;
}

ProximitySensor::ProximitySensor(const ProximitySensorConfig& config) : config_(config) {
  assert(config.isValid(nullptr));
}

std::optional<double> ProximitySensor::read(const RayCaster& caster, const Transform& T_world_robot,
                                            std::uint64_t seed) const {
  const Transform T_world_sensor = T_world_robot * config_.T_robot_sensor;
  const Vec3d origin = T_world_sensor.translation();
  const Mat3d R = T_world_sensor.linear();
  // Beyond this, no ray's hit can be read inside the range, even with 5 sigma of noise.
  const double sigma_max = config_.noise_sigma_m + config_.noise_sigma_per_m * config_.max_range_m;
  const double search_m =
      (config_.max_range_m + 5.0 * sigma_max) / std::cos(config_.cone_half_angle_rad);
  std::optional<double> nearest;  // along the axis
  for (int ray = 0; ray <= config_.cone_rays; ++ray) {
    Vec3d direction_sensor = Vec3d::UnitX();
    if (ray > 0) {
      const double around = 2.0 * M_PI * (ray - 1) / config_.cone_rays;
      const double a = config_.cone_half_angle_rad;
      direction_sensor =
          Vec3d(std::cos(a), std::sin(a) * std::cos(around), std::sin(a) * std::sin(around));
    }
    const auto hit = caster.castRay(origin, R * direction_sensor, search_m);
    if (!hit) continue;
    const double along_axis = hit->distance_m * direction_sensor.x();
    if (!nearest || along_axis < *nearest) nearest = along_axis;
  }
  if (!nearest) return std::nullopt;
  const std::uint64_t stream = streamKey(config_.seed, seed, kProximityTag);
  const double sigma = config_.noise_sigma_m + config_.noise_sigma_per_m * *nearest;
  const double measured = *nearest + sigma * counterNormal(stream, 0);
  if (measured < config_.min_range_m || measured > config_.max_range_m) return std::nullopt;
  return measured;
}

std::array<ProximitySensorConfig, 2> hobosInfraredPair(double height_m, double forward_m,
                                                       double side_m, double splay_rad) {
  std::array<ProximitySensorConfig, 2> pair;
  for (int i = 0; i < 2; ++i) {
    const double sign = i == 0 ? 1.0 : -1.0;  // left (+y) first
    Transform T = Transform::Identity();
    T.translation() = Vec3d(forward_m, sign * side_m, height_m);
    T.linear() = Eigen::AngleAxisd(sign * splay_rad, Vec3d::UnitZ()).toRotationMatrix();
    pair[i].T_robot_sensor = T;
    pair[i].seed = std::uint64_t(i);
  }
  return pair;
}

bool LaserScanConfig::isValid(std::string* error) const {
  auto fail = [error](const char* message) {
    if (error) *error = std::string("laser scan: ") + message;
    return false;
  };
  if (num_beams <= 0) return fail("num_beams must be positive");
  if (!std::isfinite(angle_min_rad) || !std::isfinite(angle_increment_rad))
    return fail("angles must be finite");
  if (!validRanges(min_range_m, max_range_m))
    return fail("ranges must satisfy 0 <= min_range_m < max_range_m < infinity");
  if (!(noise_sigma_m >= 0.0)) return fail("noise_sigma_m must be zero or positive");
  if (!T_robot_sensor.matrix().allFinite()) return fail("T_robot_sensor must be finite");
  return true;
}

LaserScanner::LaserScanner(const LaserScanConfig& config) : config_(config) {
  assert(config.isValid(nullptr));
}

LaserScan LaserScanner::scan(const RayCaster& caster, const Transform& T_world_robot,
                             std::uint64_t seed) const {
  const Transform T_world_sensor = T_world_robot * config_.T_robot_sensor;
  const auto n = std::size_t(config_.num_beams);
  std::vector<BatchRay> rays(n);
  const auto search_m = float(config_.max_range_m + 5.0 * config_.noise_sigma_m);
  for (std::size_t i = 0; i < n; ++i) {
    const double angle = config_.angle_min_rad + double(i) * config_.angle_increment_rad;
    rays[i].origin_world = T_world_sensor.translation().cast<float>();
    rays[i].direction_world =
        (T_world_sensor.linear() * Vec3d(std::cos(angle), std::sin(angle), 0.0)).cast<float>();
    rays[i].max_m = search_m;
  }
  std::vector<BatchHit> hits(n);
  caster.castRays(rays, hits);

  LaserScan scan;
  scan.angle_min_rad = config_.angle_min_rad;
  scan.angle_increment_rad = config_.angle_increment_rad;
  scan.ranges_m.assign(n, 0.0f);
  const std::uint64_t stream = streamKey(config_.seed, seed, kLaserTag);
  for (std::size_t i = 0; i < n; ++i) {
    if (!hits[i].hit()) continue;
    const double range = hits[i].distance_m + config_.noise_sigma_m * counterNormal(stream, i);
    if (range < config_.min_range_m || range > config_.max_range_m) continue;
    scan.ranges_m[i] = float(range);
  }
  return scan;
}

}  // namespace hobos::sim
