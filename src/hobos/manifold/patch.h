#pragma once
// A patch: a local TSDF sub-map with its own pose T_W<-i (paper 000, Section III-B).

#include <cstddef>

#include "hobos/core/aabb.h"
#include "hobos/core/ids.h"
#include "hobos/tsdf/tsdf_layer.h"

namespace hobos::manifold {

struct PatchLifetime {
  std::size_t frames = 0;          // depth maps integrated
  double max_translation_m = 0.0;  // largest sensor displacement from the patch origin
  double max_rotation_rad = 0.0;   // largest sensor rotation from the patch origin
  double first_time_s = 0.0, last_time_s = 0.0;
};

struct Patch {
  Patch(PatchKey key_in, const Transform& T_world_patch_in, float voxel_size_m)
      : key(key_in), T_world_patch(T_world_patch_in), tsdf(voxel_size_m) {}

  PatchKey key;
  Transform T_world_patch;  // fixed while active; may be moved once terminated
  tsdf::TsdfLayer tsdf;     // in the patch frame
  bool active = true;
  PatchLifetime lifetime;
  Aabb bounds_patch;  // allocated blocks, in the patch frame (kept by the managers)

  [[nodiscard]] Aabb worldBounds() const { return bounds_patch.transformed(T_world_patch); }
};

}  // namespace hobos::manifold
