#pragma once
// Fusion of one patch into another (paper 000, Section IV-C): every voxel centre of the
// target, taken into the source's frame by Eq. (3), zeta_j = T_W<-j^-1 T_W<-i zeta_i, gets
// the source's distance and weight there by trilinear interpolation, integrated by Eq. (1).
// The target first grows blocks wherever the source has observations, so that nothing of the
// source is lost when it is deleted afterwards (Algorithm 1).

#include <cstddef>

#include "hobos/manifold/patch.h"

namespace hobos::align {

struct FusionConfig {
  float max_weight = 0.0f;  // cap of the fused weight (<= 0: none), as the integrator's
  // Where some of the eight voxels around a point are unobserved (at the edge of the
  // source), interpolate over the observed ones with their trilinear weights renormalized,
  // so that no observation of the source is lost; false: only full trilinear cells.
  bool partial_at_edges = true;
};

struct FusionStats {
  std::size_t voxels_fused = 0;   // target voxels that were observed and got a value
  std::size_t voxels_added = 0;   // target voxels that were unobserved and got one
  std::size_t blocks_added = 0;   // target blocks created for the source's observations
  std::size_t source_voxels = 0;  // observed voxels of the source
};

// Fuses `source` into `target` (both with their current world poses). The source is not
// changed; the caller deletes it. Patches with different voxel sizes are fused all the same
// (the target's grid is kept).
FusionStats fusePatch(const manifold::Patch& source, manifold::Patch& target,
                      const FusionConfig& config = FusionConfig{});

}  // namespace hobos::align
