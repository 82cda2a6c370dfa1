#include "hobos/manifold/patch_manager.h"

namespace hobos::manifold {

Patch* PatchManager::find(const PatchKey& key) {
  const auto it = patches_.find(key);
  return it == patches_.end() ? nullptr : it->second.get();
}

const Patch* PatchManager::find(const PatchKey& key) const {
  const auto it = patches_.find(key);
  return it == patches_.end() ? nullptr : it->second.get();
}

Patch& PatchManager::insert(std::unique_ptr<Patch> patch) {
  patch->bounds_patch = patch->tsdf.bounds();
  auto& slot = patches_[patch->key];
  slot = std::move(patch);
  return *slot;
}

bool PatchManager::movePatch(const PatchKey& key, const Transform& T_world_patch) {
  Patch* patch = find(key);
  if (!patch || patch->active) return false;
  patch->T_world_patch = T_world_patch;
  return true;
}

std::vector<const Patch*> PatchManager::patchesContaining(const Vec3d& p_world) const {
  std::vector<const Patch*> out;
  for (const auto& [key, patch] : patches_)
    if (patch->worldBounds().contains(p_world)) out.push_back(patch.get());
  return out;
}

}  // namespace hobos::manifold
