#include "hobos/manifold/public_patch_manager.h"

namespace hobos::manifold {

Patch& PublicPatchManager::apply(const PatchUpdate& update) {
  Patch* patch = find(update.key);
  if (!patch) {
    patch = &insert(
        std::make_unique<Patch>(update.key, update.T_world_patch, update.delta.voxel_size_m));
  }
  tsdf::applyDelta(patch->tsdf, update.delta);
  patch->T_world_patch = update.T_world_patch;
  patch->active = update.active;
  patch->lifetime = update.lifetime;
  patch->bounds_patch = patch->tsdf.bounds();
  return *patch;
}

Patch& PublicPatchManager::apply(std::span<const std::uint8_t> bytes, const std::string& source) {
  return apply(decodePatchUpdate(bytes, source));
}

}  // namespace hobos::manifold
