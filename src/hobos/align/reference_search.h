#pragma once
// The reference of a terminated patch (paper 000, Section IV-C, Algorithm 1: "Find the best
// reference patch P_j with AABB"): among the other robots' patches (the public map) and this
// robot's own older patches (a self-revisit), the one whose world box overlaps the
// candidate's world box the most.
//
// Own patches made just before the candidate overlap it because the sensor sees ahead of and
// behind the robot, not because a place is revisited; they are skipped unless at least
// min_own_patch_gap patches are between them (3 m patches: a gap of 3 is 9 m or more of
// travel or a turn of 270 degrees).

#include <optional>
#include <vector>

#include "hobos/manifold/manifold_map.h"

namespace hobos::align {

struct ReferenceSearchConfig {
  bool search_public = true;          // the other robots' patches
  bool search_own = true;             // this robot's older patches
  int min_own_patch_gap = 3;          // own patches with id > candidate id - gap are skipped
  double min_overlap_m3 = 1.0;        // smaller overlaps are no reference
  double min_overlap_fraction = 0.1;  // of the smaller of the two boxes' volumes
};

struct ReferenceMatch {
  PatchKey key;
  bool own = false;    // in the private map
  Aabb overlap_world;  // intersection of the two world boxes
  double overlap_m3 = 0.0;
  double overlap_fraction = 0.0;  // overlap over the smaller box's volume
};

// Every patch that overlaps `candidate` enough, the largest overlap first (stable: private
// before public, then by key).
[[nodiscard]] std::vector<ReferenceMatch> findOverlappingPatches(
    const manifold::ManifoldMap& map, const manifold::Patch& candidate,
    const ReferenceSearchConfig& config = {});

// The best reference of `candidate` (a terminated patch of `map`, with its current pose), or
// nothing when no patch overlaps it enough. Active patches are never references. Ties go to
// own patches, then to the smaller key (deterministic).
[[nodiscard]] std::optional<ReferenceMatch> findReferencePatch(
    const manifold::ManifoldMap& map, const manifold::Patch& candidate,
    const ReferenceSearchConfig& config = {});

}  // namespace hobos::align
