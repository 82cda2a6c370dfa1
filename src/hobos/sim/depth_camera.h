#pragma once
// A simulated stereo depth camera: the depth map a stereo rig with dense matching (the
// paper's 26 cm rig with ELAS, 640x512 px, 0.5-5 m) would give, ray cast with Embree.
//
// Noise model: stereo measures disparity d = f b / z with roughly constant error sigma_d
// (pixels), so depth error grows with the square of depth:
//   sigma_z = k z^2,  k = sigma_d / (f b)   (first-order propagation of d -> z)
// applied as unbiased Gaussian noise on z, independent per pixel. No measurement (depth 0)
// where the ray misses, where the surface is seen at more than `max_incidence_rad` from its
// normal (matching fails on grazing surfaces), where the measured depth is outside
// [min_range_m, max_range_m] (the pipeline's range filter), and at random with
// `dropout_probability`.
//
// Deterministic: the noise of pixel i is a pure function of (config seed, frame seed, i), so
// the same inputs give bit-identical images whatever the thread or call order.

#include <cstdint>
#include <string>

#include "hobos/core/camera.h"
#include "hobos/core/types.h"
#include "hobos/sim/ray_caster.h"

namespace hobos::sim {

struct DepthCameraConfig {
  int width_px = 640;
  int height_px = 512;
  // Across the full image width; square pixels, so 640x512 at 70 deg is 58.5 deg vertically
  // (fx = 457 px): a 1/1.8" sensor behind a ~4.8 mm lens, like the paper's IDS cameras.
  double horizontal_fov_rad = 70.0 * M_PI / 180.0;
  double min_range_m = 0.5;  // depth along the optical axis
  double max_range_m = 5.0;
  double baseline_m = 0.26;
  // Sub-pixel matching error of dense stereo (ELAS-like); with the defaults k = 0.0021 / m:
  // sigma_z = 2 mm at 1 m, 8 mm at 2 m, 5.3 cm at 5 m. Zero gives exact depth.
  double disparity_sigma_px = 0.25;
  // Surfaces seen more obliquely than this (angle between the ray and the normal) give no
  // depth.
  double max_incidence_rad = 75.0 * M_PI / 180.0;
  double dropout_probability = 0.0;  // extra random holes, per pixel
  std::uint64_t seed = 0;

  [[nodiscard]] bool isValid(std::string* error) const;
  [[nodiscard]] PinholeIntrinsics intrinsics() const;
  // k of sigma_z = k z^2, in 1/m.
  [[nodiscard]] double noiseCoefficientPerM() const;
  [[nodiscard]] double depthSigmaM(double depth_m) const {
    return noiseCoefficientPerM() * depth_m * depth_m;
  }
};

class DepthCamera {
 public:
  // The config must be valid (asserted; check isValid first for outside input).
  explicit DepthCamera(const DepthCameraConfig& config);

  [[nodiscard]] const DepthCameraConfig& config() const { return config_; }
  [[nodiscard]] const PinholeIntrinsics& intrinsics() const { return intrinsics_; }

  // Depth along the optical axis of every pixel centre ray, 0 where there is no measurement.
  // Thread-safe; one core, Embree ray packets.
  [[nodiscard]] DepthImage render(const RayCaster& caster, const Transform& T_world_camera,
                                  std::uint64_t frame_seed) const;

 private:
  DepthCameraConfig config_;
  PinholeIntrinsics intrinsics_;
};

}  // namespace hobos::sim
