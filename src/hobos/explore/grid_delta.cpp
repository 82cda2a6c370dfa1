#include "hobos/explore/grid_delta.h"

namespace hobos::explore {

GridDelta collectDelta(const ExplorationGrid& grid, std::uint64_t since_generation) {
  GridDelta delta;
  delta.geometry = grid.config();
  delta.since_generation = since_generation;
  delta.generation = grid.generation();
  for (const CellId id : grid.cellsChangedSince(since_generation))
    if (const std::uint32_t shared = grid.status(id) & kSharedMask; shared != 0u)
      delta.cells.push_back({id, shared});
  for (const auto& [robot, set] : grid.intentions())
    if (set.changed_generation > since_generation)
      delta.intentions.push_back({robot, set.epoch, set.cells});
  return delta;
}

}  // namespace hobos::explore
