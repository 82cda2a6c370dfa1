#pragma once
// The public map: the patches of every other robot, in the common frame (paper 000,
// Section IV-B). An update for a known (robot, patch) key updates that patch; a new key
// creates it.

#include <span>
#include <string>

#include "hobos/manifold/patch_manager.h"
#include "hobos/manifold/patch_update.h"

namespace hobos::manifold {

class PublicPatchManager : public PatchManager {
 public:
  // Returns the updated patch. Throws InputError (and changes nothing) if the update's voxel
  // size differs from that of the patch it targets.
  Patch& apply(const PatchUpdate& update);
  // decodePatchUpdate + apply: nothing changes unless the bytes are entirely valid.
  Patch& apply(std::span<const std::uint8_t> bytes, const std::string& source = "patch update");
};

}  // namespace hobos::manifold
