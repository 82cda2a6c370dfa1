#pragma once
// Trilinear interpolation of distance and weight at any point of a layer (used by the
// manifold queries and by fusion, paper 000 Eq. (3)). There is no value where any of the
// eight neighbouring voxels is unobserved.

#include <optional>

#include "hobos/tsdf/tsdf_layer.h"

namespace hobos::tsdf {

struct TsdfSample {
  float distance_m = 0.0f;
  float weight = 0.0f;
};

[[nodiscard]] std::optional<TsdfSample> interpolate(const TsdfLayer& layer,
                                                    const Vec3d& point_layer_m);

// The voxel holding a point, if observed (no interpolation).
[[nodiscard]] std::optional<TsdfSample> nearestVoxel(const TsdfLayer& layer,
                                                     const Vec3d& point_layer_m);

}  // namespace hobos::tsdf
