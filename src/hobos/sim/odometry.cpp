#include "hobos/sim/odometry.h"

#include <cassert>
#include <cmath>

namespace hobos::sim {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

}  // namespace

bool OdometryConfig::isValid(std::string* error) const {
  auto fail = [&](const char* message) {
    if (error) *error = message;
    return false;
  };
  auto ok = [](double x) { return std::isfinite(x) && x >= 0.0; };
  if (!ok(drift_percent)) return fail("odometry drift_percent must be finite and >= 0");
  if (!ok(scale_walk_per_sqrt_m)) return fail("odometry scale_walk_per_sqrt_m must be >= 0");
  if (!ok(yaw_walk_deg_per_sqrt_m)) return fail("odometry yaw_walk_deg_per_sqrt_m must be >= 0");
  if (!ok(step_noise_m)) return fail("odometry step_noise_m must be >= 0");
  if (!ok(step_yaw_noise_rad)) return fail("odometry step_yaw_noise_rad must be >= 0");
  return true;
}

double expectedStraightLineMse(const OdometryConfig& config, double length_m, int steps) {
  assert(steps >= 1 && length_m >= 0.0);
  const double n = steps;
  const double delta = length_m / n;
  const double sigma_s = config.drift_percent / 100.0;
  const double sigma_sw = config.scale_walk_per_sqrt_m;
  const double sigma_yw = config.yaw_walk_deg_per_sqrt_m * kDegToRad;
  const double sigma_r = config.step_yaw_noise_rad;
  const double sigma_t = config.step_noise_m;
  const double along = sigma_s * sigma_s * length_m * length_m +
                       sigma_sw * sigma_sw * delta * delta * delta * n * (n + 1) * (2 * n + 1) / 6 +
                       n * sigma_t * sigma_t;
  const double across = (sigma_yw * sigma_yw * delta + sigma_r * sigma_r) * delta * delta *
                            (n - 1) * n * (2 * n - 1) / 6 +
                        n * sigma_t * sigma_t;
  return along + across;
}

DriftingOdometry::DriftingOdometry(const OdometryConfig& config, std::uint64_t seed,
                                   const Pose2d& start)
    : config_(config), rng_(seed), estimate_{start.x_m, start.y_m, wrapAngle(start.yaw_rad)} {
  assert(config.isValid());
  scale_error_ = config_.drift_percent / 100.0 * rng_.normal();  // eps_0, the run's bias
}

const Pose2d& DriftingOdometry::update(const Pose2d& true_delta) {
  // Five draws per update whatever the motion, so the random streams of two runs stay
  // aligned step for step.
  const double n_scale = rng_.normal();
  const double n_yaw_walk = rng_.normal();
  const double n_yaw_step = rng_.normal();
  const double n_x = rng_.normal();
  const double n_y = rng_.normal();
  ++updates_;

  const double delta = std::hypot(true_delta.x_m, true_delta.y_m);
  const bool translating = delta > 0.0;
  const bool moving = translating || true_delta.yaw_rad != 0.0;
  if (!moving) return estimate_;  // a robot at rest sees no drift
  const double sqrt_delta = std::sqrt(delta);

  // Scale error: a random walk in distance around the run's bias.
  scale_error_ += config_.scale_walk_per_sqrt_m * sqrt_delta * n_scale;
  // Heading error of this step: a random walk in distance plus per-step noise.
  const double yaw_error = config_.yaw_walk_deg_per_sqrt_m * kDegToRad * sqrt_delta * n_yaw_walk +
                           config_.step_yaw_noise_rad * n_yaw_step;
  Pose2d measured;
  measured.x_m = (1.0 + scale_error_) * true_delta.x_m;
  measured.y_m = (1.0 + scale_error_) * true_delta.y_m;
  if (translating) {
    measured.x_m += config_.step_noise_m * n_x;
    measured.y_m += config_.step_noise_m * n_y;
  }
  measured.yaw_rad = true_delta.yaw_rad + yaw_error;
  estimate_ = compose(estimate_, measured);
  distance_m_ += std::hypot(measured.x_m, measured.y_m);
  return estimate_;
}

}  // namespace hobos::sim
