#pragma once
// Posterior trajectory correction (paper 000, Section V-B, Fig. 4): a pose estimated while a
// patch was active is moved by the correction that Algorithm 1 applied to that patch, the
// pre-correction by T_corr and the ICP correction together, T_W<-W' = T_after T_before^-1.
// A pose whose patch was never aligned (still active, say) gets the running T_corr, the best
// prediction of its correction.

#include <map>

#include "hobos/align/patch_aligner.h"

namespace hobos::align {

class PatchCorrections {
 public:
  // Keeps the correction of the record's candidate (fused ones too: their data moved by it).
  void record(const AlignmentRecord& alignment);
  // The correction of a patch, or `fallback` for a patch never aligned.
  [[nodiscard]] Transform of(const PatchKey& key, const Transform& fallback) const;
  [[nodiscard]] std::size_t size() const { return corrections_.size(); }

 private:
  std::map<PatchKey, Transform> corrections_;
};

}  // namespace hobos::align
