#pragma once
// A co-localization landmark (paper 000, Section V-A: "a cube of AprilTag with known relative
// poses between its sides ... any other strategy could be employed"): a marker with a known
// pose in the common frame. A camera that sees it (in range, within its field of view, not
// hidden) measures the marker's pose in the camera frame with the errors of a tag detector,
// which grow with distance.

#include <cstdint>
#include <optional>
#include <string>

#include "hobos/core/types.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/sim/world.h"

namespace hobos::sim {

struct LandmarkSensorConfig {
  double max_range_m = 4.0;
  double half_fov_rad = 0.5;  // from the optical axis (z of the camera frame)
  // Errors per axis, each standard deviation = base + per_metre * distance.
  double translation_sigma_m = 0.005;
  double translation_sigma_per_m = 0.005;
  double rotation_sigma_rad = 0.004;  // about 0.25 degrees
  double rotation_sigma_per_m = 0.003;
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

// T_camera_landmark as measured, or nothing when the camera does not see the landmark. The
// noise of draw `draw` is a pure function of (seed, draw).
[[nodiscard]] std::optional<Transform> observeLandmark(const RayCaster& caster,
                                                       const Transform& T_world_camera,
                                                       const Landmark& landmark,
                                                       const LandmarkSensorConfig& config,
                                                       std::uint64_t seed, std::uint64_t draw);

}  // namespace hobos::sim
