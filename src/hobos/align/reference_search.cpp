#include "hobos/align/reference_search.h"

#include <algorithm>
#include <vector>

namespace hobos::align {

namespace {

bool skipped(const manifold::Patch& other, const manifold::Patch& candidate, bool own,
             const ReferenceSearchConfig& config) {
  if (other.active || other.key == candidate.key) return true;
  if (!own) return !config.search_public;
  if (!config.search_own) return true;
  // Only older own patches, at least `gap` ids before the candidate.
  return std::int64_t(other.key.patch) >
         std::int64_t(candidate.key.patch) - config.min_own_patch_gap;
}

}  // namespace

std::vector<ReferenceMatch> findOverlappingPatches(const manifold::ManifoldMap& map,
                                                   const manifold::Patch& candidate,
                                                   const ReferenceSearchConfig& config) {
  const Aabb box = candidate.worldBounds();
  std::vector<ReferenceMatch> matches;
  auto consider = [&](const manifold::Patch& other, bool own) {
    if (skipped(other, candidate, own, config)) return;
    const Aabb other_box = other.worldBounds();
    const Aabb overlap = box.intersection(other_box);
    const double volume = overlap.volume();
    const double smaller = std::min(box.volume(), other_box.volume());
    const double fraction = smaller > 0.0 ? volume / smaller : 0.0;
    if (volume < config.min_overlap_m3 || fraction < config.min_overlap_fraction) return;
    matches.push_back(ReferenceMatch{other.key, own, overlap, volume, fraction});
  };
  for (const auto& [key, patch] : map.privateMap().patches()) consider(*patch, true);
  for (const auto& [key, patch] : map.publicMap().patches()) consider(*patch, false);
  std::stable_sort(
      matches.begin(), matches.end(),
      [](const ReferenceMatch& a, const ReferenceMatch& b) { return a.overlap_m3 > b.overlap_m3; });
  return matches;
}

std::optional<ReferenceMatch> findReferencePatch(const manifold::ManifoldMap& map,
                                                 const manifold::Patch& candidate,
                                                 const ReferenceSearchConfig& config) {
  std::vector<ReferenceMatch> matches = findOverlappingPatches(map, candidate, config);
  if (matches.empty()) return std::nullopt;
  return matches.front();
}

}  // namespace hobos::align
