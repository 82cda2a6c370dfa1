#include "hobos/explore/grid_merge.h"

#include "hobos/core/error.h"

namespace hobos::explore {
namespace {

void checkGeometry(const ExplorationGrid& local, const ExplorationGridConfig& received) {
  if (local.sameGeometry(received)) return;
  const Vec3d& o = received.box_world.min;
  throw InputError("exploration grid merge: the received grid (origin " + std::to_string(o.x()) +
                   ", " + std::to_string(o.y()) + ", " + std::to_string(o.z()) + " m, cell " +
                   std::to_string(received.cell_size_m) +
                   " m) does not have the local grid's geometry");
}

}  // namespace

MergeSummary mergeGrid(ExplorationGrid& local, const ExplorationGrid& received) {
  checkGeometry(local, received.config());
  MergeSummary summary;
  const std::span<const std::uint32_t> statuses = received.statuses();
  for (CellId id = 0; id < statuses.size(); ++id)
    if ((statuses[id] & kSharedMask) != 0u && local.mergeStatus(id, statuses[id]))
      ++summary.cells_changed;
  for (const auto& [robot, set] : received.intentions())
    if (local.mergeIntentions(robot, set.epoch, set.cells)) ++summary.intention_sets_changed;
  return summary;
}

MergeSummary applyDelta(ExplorationGrid& local, const GridDelta& delta) {
  checkGeometry(local, delta.geometry);
  const std::size_t n = local.numCells();
  for (const CellStatus& cell : delta.cells)
    if (cell.id >= n)
      throw InputError("grid delta names cell " + std::to_string(cell.id) +
                       " outside the grid of " + std::to_string(n) + " cells");
  for (const RobotIntentions& set : delta.intentions)
    for (const CellId id : set.cells)
      if (id >= n)
        throw InputError("grid delta: intention of robot " + std::to_string(set.robot) +
                         " names cell " + std::to_string(id) + " outside the grid");
  MergeSummary summary;
  for (const CellStatus& cell : delta.cells)
    if (local.mergeStatus(cell.id, cell.status)) ++summary.cells_changed;
  for (const RobotIntentions& set : delta.intentions)
    if (local.mergeIntentions(set.robot, set.epoch, set.cells)) ++summary.intention_sets_changed;
  return summary;
}

}  // namespace hobos::explore
