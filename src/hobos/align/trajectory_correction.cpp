#include "hobos/align/trajectory_correction.h"

namespace hobos::align {

Transform PatchCorrections::of(const PatchKey& key, const Transform& fallback) const {
  const auto it = corrections_.find(key);
  return it == corrections_.end() ? fallback : it->second;
}

void PatchCorrections::changeFrame(const Transform& T_new_old) {
  const Transform T_old_new = T_new_old.inverse();
  for (auto& [key, correction] : corrections_) correction = T_new_old * correction * T_old_new;
}

}  // namespace hobos::align
