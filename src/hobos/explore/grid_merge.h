#pragma once
// Merging a grid received from another robot into one's own (paper 000, Section V-C: "on
// reception of an exploration grid from another robot: merge information in its own grid").
//
// The rule, chosen so that merging is commutative, associative and idempotent (a join), so the
// grids of a team converge whatever the order, repetition or delay of the messages:
// - Explored and Occupied are ORed. What one robot has seen stays seen; a cleared Occupied bit
//   does not travel (occupancy is refreshed locally from the TSDF map by requests, Eq. (4)).
// - Border bits are recomputed incrementally from the merged Explored and Occupied bits, so
//   they equal a recomputation from scratch.
// - Intentions: each robot owns its intention set and raises its epoch on every change. Per
//   robot, the set with the higher epoch wins; equal epochs (the same set, echoed) are united.
//   For the sender R this is the paper's "R's intentions are replaced by the ones received";
//   a third robot's set relayed by R replaces the local one only if it is newer, so relays
//   help when robots are out of range of each other and stale copies never undo fresh ones.
//   One's own set always has the highest epoch (only its owner raises it), so it stays as it
//   is; a robot that restarts adopts its former set from the first grid it receives and
//   continues from that epoch.

#include <cstddef>

#include "hobos/explore/exploration_grid.h"
#include "hobos/explore/grid_delta.h"

namespace hobos::explore {

struct MergeSummary {
  std::size_t cells_changed = 0;           // cells whose Explored or Occupied bit was set
  std::size_t intention_sets_changed = 0;  // robots whose intentions were replaced or grown
};

// Throws InputError, changing nothing, if the grids differ in origin, cell size or size.
MergeSummary mergeGrid(ExplorationGrid& local, const ExplorationGrid& received);

// The same for a delta. Throws InputError, changing nothing, if its geometry differs or it
// names cells outside the grid.
MergeSummary applyDelta(ExplorationGrid& local, const GridDelta& delta);

}  // namespace hobos::explore
