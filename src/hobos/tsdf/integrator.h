#pragma once
// Projective integration of a depth image into a TSDF layer (paper 000, Section III-A,
// Eq. (1)), with the quadratic-decay weight of voxblox.

#include <cstddef>
#include <memory>
#include <string>

#include "hobos/core/camera.h"
#include "hobos/core/types.h"
#include "hobos/tsdf/tsdf_layer.h"

namespace hobos::tsdf {

enum class WeightMode {
  kQuadraticDecay,  // w = 1/z^2 in front, dropping linearly to 0 at -d_max behind (voxblox)
  kConstant,        // w = 1
};

enum class DistanceMode {
  kProjective,    // depth difference along the optical axis (KinectFusion, Open3D)
  kPointToPlane,  // depth difference scaled to the distance to the surface's tangent plane
};

struct IntegratorConfig {
  float truncation_m = 0.5f;  // d_max (paper: 50 cm)
  float min_range_m = 0.5f;   // measurements outside [min, max] range are ignored (paper: 0.5-5 m)
  float max_range_m = 5.0f;
  WeightMode weight_mode = WeightMode::kQuadraticDecay;
  // Start of the linear drop-off behind the surface; <= 0 means one voxel.
  float dropoff_epsilon_m = 0.0f;
  // Paper rule: a voxel with |d| > d_max is not integrated. With carving, voxels in front
  // of the surface beyond d_max are integrated with d = d_max (free space), in blocks that
  // already exist or are allocated for the band.
  bool carve_free_space = false;
  // How d of Eq. (1) is measured. Projective is the classic rule; point-to-plane (normal
  // from the neighbouring pixels) matches the true signed distance away from the surface
  // far better where surfaces are seen obliquely (tests/tsdf/test_integrator.cpp).
  DistanceMode distance_mode = DistanceMode::kProjective;
  // Pixels that see their surface at more than this angle from its normal are not
  // integrated (they sit on depth edges or graze the surface). <= 0: keep all (the classic
  // rule); point-to-plane needs a limit, e.g. 1.3 (75 degrees).
  float max_incidence_rad = 0.0f;
  float max_weight = 0.0f;  // cap of w(v); <= 0 means no cap (Eq. (1) as written)
  int tile_px = 8;          // pixel tile used to find the blocks a frame touches
  int num_threads = 0;      // 0: all cores (oneTBB), 1: single thread

  [[nodiscard]] bool isValid(std::string* error) const;
};

struct IntegrationStats {
  std::size_t candidate_blocks = 0;  // blocks whose slab the frame crosses
  std::size_t updated_blocks = 0;    // blocks with at least one voxel updated
  std::size_t new_blocks = 0;        // of which newly allocated
  std::size_t updated_voxels = 0;
};

// The weight w of Eq. (1) for a voxel at signed distance d_m (|d_m| <= truncation_m) from a
// surface measured at depth depth_m: 1/z^2 in front, then a linear drop-off from -epsilon_m
// to zero at -truncation_m (voxblox's quadratic decay), or 1 in constant mode.
[[nodiscard]] inline float measurementWeight(WeightMode mode, float truncation_m, float epsilon_m,
                                             float depth_m, float d_m) {
  if (mode == WeightMode::kConstant) return 1.0f;
  float w = 1.0f / (depth_m * depth_m);
  if (d_m < -epsilon_m) w *= (truncation_m + d_m) / (truncation_m - epsilon_m);
  return w > 0.0f ? w : 0.0f;
}

// One step of Eq. (1) on a voxel.
inline void fuseMeasurement(Voxel& voxel, float d_m, float w, float max_weight) {
  const float new_weight = voxel.weight + w;
  voxel.distance_m = (voxel.distance_m * voxel.weight + d_m * w) / new_weight;
  voxel.weight = (max_weight > 0.0f && new_weight > max_weight) ? max_weight : new_weight;
}

class TsdfIntegrator {
 public:
  explicit TsdfIntegrator(IntegratorConfig config);
  ~TsdfIntegrator();
  TsdfIntegrator(const TsdfIntegrator&);
  TsdfIntegrator& operator=(const TsdfIntegrator&);

  [[nodiscard]] const IntegratorConfig& config() const { return config_; }

  // Integrates depth taken by a pinhole camera at pose T_layer_sensor (camera frame: x right,
  // y down, z forward). Only blocks where a voxel is updated are allocated.
  IntegrationStats integrateDepth(TsdfLayer& layer, const DepthImage& depth,
                                  const PinholeIntrinsics& intrinsics,
                                  const Transform& T_layer_sensor) const;

 private:
  IntegratorConfig config_;
  struct Threads;  // the oneTBB arena, made once
  std::shared_ptr<Threads> threads_;
};

}  // namespace hobos::tsdf
