#pragma once
// A set of patches keyed by (robot, patch) (paper 000, Section IV-B). The private manager
// (own patches, integration) and the public one (everyone else's, updated by deltas) both
// build on it.

#include <map>
#include <memory>
#include <vector>

#include "hobos/manifold/patch.h"

namespace hobos::manifold {

class PatchManager {
 public:
  using PatchMap = std::map<PatchKey, std::unique_ptr<Patch>>;

  [[nodiscard]] Patch* find(const PatchKey& key);
  [[nodiscard]] const Patch* find(const PatchKey& key) const;
  [[nodiscard]] const PatchMap& patches() const { return patches_; }
  [[nodiscard]] std::size_t size() const { return patches_.size(); }
  bool erase(const PatchKey& key) { return patches_.erase(key) > 0; }
  // Takes a patch (replacing one with the same key); used by map loading and fusion.
  Patch& insert(std::unique_ptr<Patch> patch);

  // Moves a terminated patch (posterior correction) without touching any other.
  // Returns false if the patch is unknown or still active.
  [[nodiscard]] bool movePatch(const PatchKey& key, const Transform& T_world_patch);

  // Patches whose world box holds a point.
  [[nodiscard]] std::vector<const Patch*> patchesContaining(const Vec3d& p_world) const;

 protected:
  PatchMap patches_;
};

}  // namespace hobos::manifold
