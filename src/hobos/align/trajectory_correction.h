#pragma once
// Posterior trajectory correction (paper 000, Section V-B, Fig. 4): a pose estimated while a
// patch was active is moved by the correction that alignment applied to that patch,
// C = T_world_patch_after T_world_patch_before^-1 (the pre-correction by T_corr and the ICP
// correction together, or where the pose graph puts the patch now). A pose whose patch was
// never aligned (still active, say) gets the running T_corr, the best prediction of its
// correction.

#include <map>

#include "hobos/core/ids.h"
#include "hobos/core/types.h"

namespace hobos::align {

class PatchCorrections {
 public:
  void set(const PatchKey& key, const Transform& correction) { corrections_[key] = correction; }
  // The correction of a patch, or `fallback` for a patch never aligned.
  [[nodiscard]] Transform of(const PatchKey& key, const Transform& fallback) const;
  // Corrections are re-expressed in another frame: C <- T_new_old C T_new_old^-1.
  void changeFrame(const Transform& T_new_old);
  [[nodiscard]] std::size_t size() const { return corrections_.size(); }

 private:
  std::map<PatchKey, Transform> corrections_;
};

}  // namespace hobos::align
