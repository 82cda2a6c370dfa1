#include "hobos/align/trajectory_correction.h"

namespace hobos::align {

void PatchCorrections::record(const AlignmentRecord& alignment) {
  corrections_[alignment.candidate] =
      alignment.T_world_patch_after * alignment.T_world_patch_before.inverse();
}

Transform PatchCorrections::of(const PatchKey& key, const Transform& fallback) const {
  const auto it = corrections_.find(key);
  return it == corrections_.end() ? fallback : it->second;
}

}  // namespace hobos::align
