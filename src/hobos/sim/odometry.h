#pragma once
// The odometry an agent sees: the robot's true motion, step by step, corrupted like visual
// odometry (paper 000 Section V: eVO at 20 Hz, under 2% drift), so that the estimate drifts
// away from the truth. The estimate depends only on the true increments fed to it and on its
// own seeded random numbers; it never reads the true pose.
//
// The model. Each update k receives the true increment (dx_k, dy_k, dtheta_k) in the robot
// frame at the step's start, with travelled distance delta_k = hypot(dx_k, dy_k), and with
// independent standard normals n:
//   scale error      eps_k = eps_{k-1} + sigma_sw sqrt(delta_k) n,   eps_0 ~ N(0, sigma_s^2)
//   heading error    eta_k = sigma_yw sqrt(delta_k) n + sigma_r n     (only when moving)
//   estimate         dx^ = (1 + eps_k) dx_k + sigma_t n,  dy^ = (1 + eps_k) dy_k + sigma_t n
//                    dtheta^ = dtheta_k + eta_k
//   pose             P^_k = P^_{k-1} (+) (dx^, dy^, dtheta^)
// with sigma_s = drift_percent / 100, sigma_sw = scale_walk_per_sqrt_m,
// sigma_yw = yaw_walk_deg_per_sqrt_m (in radians), sigma_r = step_yaw_noise_rad and
// sigma_t = step_noise_m (the translation noise applies only when delta_k > 0). The yaw
// error is a random walk in distance (plus per-step noise), the scale error a random walk
// around a per-run bias: the drift of visual odometry.
//
// Expected statistics (first order in the heading error). Driving N equal steps of
// delta = L / N in a straight line from a start known exactly, the end-point error
// e = (along, across) has zero mean and
//   E[along^2]  = sigma_s^2 L^2 + sigma_sw^2 delta^3 N (N + 1) (2N + 1) / 6 + N sigma_t^2
//   E[across^2] = (sigma_yw^2 delta + sigma_r^2) delta^2 (N - 1) N (2N - 1) / 6 + N sigma_t^2
// (continuous limits: sigma_sw^2 L^3 / 3 and sigma_yw^2 L^3 / 3). expectedStraightLineMse()
// computes E[|e|^2]. With only drift_percent set, the RMS end-point error is exactly
// drift_percent / 100 * L. Defaults (1% scale bias, small walks and noise), at 20 Hz and
// 0.4 m/s: an RMS error of 1.06% of the distance after 20 m, 1.24% after the paper's 104 m
// loop (they saw about 1 m).

#include <cstdint>
#include <string>

#include "hobos/core/types.h"
#include "hobos/sim/counter_rng.h"
#include "hobos/sim/pose2d.h"

namespace hobos::sim {

struct OdometryConfig {
  double drift_percent = 1.0;             // sigma_s: per-run scale error, % of distance
  double scale_walk_per_sqrt_m = 0.0005;  // sigma_sw: scale error random walk, 1 / sqrt(m)
  double yaw_walk_deg_per_sqrt_m = 0.05;  // sigma_yw: heading random walk, deg / sqrt(m)
  double step_noise_m = 0.0005;           // sigma_t: white noise per step and axis
  double step_yaw_noise_rad = 1e-4;       // sigma_r: white noise per step

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
  // All sources off: the estimate follows the true increments exactly.
  [[nodiscard]] static OdometryConfig exact() { return {0.0, 0.0, 0.0, 0.0, 0.0}; }
};

// E[|e|^2] of the end point after N equal straight steps covering L metres (see above).
[[nodiscard]] double expectedStraightLineMse(const OdometryConfig& config, double length_m,
                                             int steps);

class DriftingOdometry {
 public:
  // The estimate starts at `start` (what the agent is told its start pose is).
  DriftingOdometry(const OdometryConfig& config, std::uint64_t seed, const Pose2d& start = {});

  // Feeds the true motion of one step, in the robot frame at the step's start (for example
  // StepResult::delta); returns the new estimate.
  const Pose2d& update(const Pose2d& true_delta);

  [[nodiscard]] const Pose2d& estimate() const { return estimate_; }
  // The estimated robot frame (x forward, y left, z up) lifted to `z_m` (the floor height
  // plus a mount height): the T_world_robot the mapping receives.
  [[nodiscard]] Transform T_world_robot(double z_m) const { return toTransform(estimate_, z_m); }
  // Distance the robot has travelled, as measured by the odometry (sum of the increments).
  [[nodiscard]] double distance_m() const { return distance_m_; }
  [[nodiscard]] std::uint64_t updates() const { return updates_; }
  [[nodiscard]] const OdometryConfig& config() const { return config_; }

 private:
  OdometryConfig config_;
  CounterRng rng_;
  Pose2d estimate_;
  double scale_error_ = 0.0;
  double distance_m_ = 0.0;
  std::uint64_t updates_ = 0;
};

}  // namespace hobos::sim
