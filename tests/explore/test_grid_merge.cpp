// Grid merge (paper 000, Section V-C): Explored and Occupied ORed, borders equal to a
// brute-force recomputation, intentions by epoch; commutative and idempotent on random grids;
// deltas reproduce whole-grid merges.

#include <gtest/gtest.h>

#include <random>

#include "explore/grid_reference.h"
#include "hobos/core/error.h"
#include "hobos/explore/grid_delta.h"
#include "hobos/explore/grid_merge.h"

namespace hobos::explore {
namespace {

ExplorationGridConfig sharedBox() {
  return test::boxConfig(Vec3d(-1.0, -2.0, 0.0), Vec3d(2.2, 1.0, 1.6));  // 16 x 15 x 8
}

// A robot's grid: random exploration, and intentions of itself and of robots it heard of.
ExplorationGrid randomRobotGrid(RobotId self, unsigned seed) {
  std::mt19937 rng(seed);
  ExplorationGrid grid(sharedBox());
  test::randomOperations(grid, rng, 150);
  for (int i = 0; i < 1 + int(rng() % 3); ++i)
    grid.setIntentions(self, test::randomCells(grid, rng, 40));
  for (const RobotId other : {RobotId(1), RobotId(6)})
    if (other != self && rng() % 2) grid.setIntentions(other, test::randomCells(grid, rng, 30));
  return grid;
}

ExplorationGrid merged(ExplorationGrid local, const ExplorationGrid& received) {
  mergeGrid(local, received);
  return local;
}

TEST(GridMerge, ExploredAndOccupiedAreOredAndBordersRecomputed) {
  const ExplorationGrid a = randomRobotGrid(0, 1), b = randomRobotGrid(2, 2);
  const ExplorationGrid ab = merged(a, b);
  for (CellId id = 0; id < ab.numCells(); ++id)
    ASSERT_EQ(ab.status(id) & kSharedMask, (a.status(id) | b.status(id)) & kSharedMask);
  test::expectConsistentWithBruteForce(ab);
  EXPECT_LT(ab.numBorder(), a.numBorder() + b.numBorder());
}

TEST(GridMerge, IsCommutativeAndIdempotentOnRandomGrids) {
  for (unsigned seed = 0; seed < 10; ++seed) {
    SCOPED_TRACE(seed);
    const ExplorationGrid local = randomRobotGrid(0, 100 + seed);
    const ExplorationGrid a = randomRobotGrid(4, 200 + seed), b = randomRobotGrid(9, 300 + seed);
    // Order of the messages: (L + A) + B == (L + B) + A, and A + B == B + A.
    const ExplorationGrid lab = merged(merged(local, a), b);
    const ExplorationGrid lba = merged(merged(local, b), a);
    test::expectSameGrid(lab, lba);
    test::expectSameGrid(merged(a, b), merged(b, a));
    // Repetition changes nothing.
    ExplorationGrid again = lab;
    const MergeSummary repeat = mergeGrid(again, a);
    EXPECT_EQ(repeat.cells_changed, 0u);
    EXPECT_EQ(repeat.intention_sets_changed, 0u);
    test::expectSameGrid(again, lab);
    test::expectSameGrid(merged(local, local), local);
    test::expectConsistentWithBruteForce(lab);
    test::expectConsistentWithBruteForce(lba);
  }
}

TEST(GridMerge, TheSendersIntentionsReplaceTheLocalCopy) {
  ExplorationGrid local(sharedBox()), sender(sharedBox());
  const std::vector<Vec3i> old_cells = {{1, 1, 1}, {2, 2, 2}}, new_cells = {{3, 3, 3}};
  sender.setIntentions(2, old_cells);
  mergeGrid(local, sender);
  EXPECT_EQ(local.intentionsOf(2), old_cells);
  sender.setIntentions(2, new_cells);  // robot 2 chose a new NBV
  const ExplorationGrid stale = [&] {
    ExplorationGrid g(sharedBox());
    g.mergeIntentions(2, 1, std::vector<CellId>{local.idOf({1, 1, 1})});
    return g;
  }();
  const MergeSummary summary = mergeGrid(local, sender);
  EXPECT_EQ(summary.intention_sets_changed, 1u);
  EXPECT_EQ(local.intentionsOf(2), new_cells);
  EXPECT_EQ(local.status(Vec3i(1, 1, 1)) & kIntentionMask, 0u);  // the old bits are cleaned
  EXPECT_EQ(local.status(Vec3i(3, 3, 3)) & kIntentionMask, intentionBit(2));
  // An older copy relayed by a third robot does not undo it.
  mergeGrid(local, stale);
  EXPECT_EQ(local.intentionsOf(2), new_cells);
  // Clearing travels too.
  sender.setIntentions(2, {});
  mergeGrid(local, sender);
  EXPECT_TRUE(local.intentionsOf(2).empty());
  EXPECT_EQ(local.intentionEpoch(2), 3u);
}

TEST(GridMerge, OwnIntentionsStayAndEqualEpochsUnite) {
  ExplorationGrid self(sharedBox()), peer(sharedBox());
  const std::vector<Vec3i> mine = {{5, 5, 5}};
  self.setIntentions(0, mine);
  mergeGrid(peer, self);
  self.setIntentions(0, std::vector<Vec3i>{{6, 6, 6}});
  mergeGrid(self, peer);  // the peer's copy of my intentions is older
  EXPECT_EQ(self.intentionsOf(0), std::vector<Vec3i>{Vec3i(6, 6, 6)});
  // Two sets with the same epoch (only if two robots used one id) merge to their union.
  ExplorationGrid x(sharedBox()), y(sharedBox());
  x.setIntentions(7, std::vector<Vec3i>{{1, 0, 0}});
  y.setIntentions(7, std::vector<Vec3i>{{0, 1, 0}});
  const ExplorationGrid xy = merged(x, y);
  EXPECT_EQ(xy.intentionsOf(7), (std::vector<Vec3i>{{1, 0, 0}, {0, 1, 0}}));
  test::expectSameGrid(xy, merged(y, x));
}

TEST(GridMerge, DifferentGeometryIsRefusedAndChangesNothing) {
  ExplorationGrid local = randomRobotGrid(0, 7);
  const ExplorationGrid before = local;
  ExplorationGridConfig shifted = sharedBox();
  shifted.box_world.min.x() += 0.1;
  ExplorationGridConfig finer = sharedBox();
  finer.cell_size_m = 0.1;
  for (const ExplorationGridConfig& config : {shifted, finer}) {
    ExplorationGrid other(config);
    other.markExplored(Vec3i(0, 0, 0));
    EXPECT_THROW(mergeGrid(local, other), InputError);
    EXPECT_THROW(applyDelta(local, collectDelta(other, 0)), InputError);
    test::expectSameGrid(local, before);
  }
  GridDelta bad = collectDelta(randomRobotGrid(1, 8), 0);
  bad.cells.push_back({CellId(local.numCells()), kExploredBit});
  EXPECT_THROW(applyDelta(local, bad), InputError);
  bad = collectDelta(randomRobotGrid(1, 8), 0);
  bad.intentions.push_back({3, 1, {CellId(local.numCells() + 5)}});
  EXPECT_THROW(applyDelta(local, bad), InputError);
  test::expectSameGrid(local, before);
}

TEST(GridMerge, DeltasReproduceTheSendersGrid) {
  std::mt19937 rng(21);
  ExplorationGrid sender(sharedBox()), receiver(sharedBox()), by_whole_grids(sharedBox());
  std::uint64_t sent = 0;
  for (int step = 0; step < 6; ++step) {
    test::randomOperations(sender, rng, 40, /*grow_only=*/true);
    sender.setIntentions(step % 2 ? 3 : 11, test::randomCells(sender, rng, 25));
    const GridDelta delta = collectDelta(sender, sent);
    EXPECT_EQ(delta.since_generation, sent);
    EXPECT_EQ(delta.generation, sender.generation());
    EXPECT_LE(delta.intentions.size(), 1u);  // only the set changed in this step
    sent = delta.generation;
    applyDelta(receiver, delta);
    mergeGrid(by_whole_grids, sender);
    SCOPED_TRACE(step);
    test::expectSameGrid(receiver, by_whole_grids);
    for (CellId id = 0; id < sender.numCells(); ++id)
      ASSERT_EQ(receiver.status(id) & kSharedMask, sender.status(id) & kSharedMask);
    test::expectConsistentWithBruteForce(receiver);
  }
  // A delta holds the shared bits only, of cells that have some.
  for (const CellStatus& cell : collectDelta(sender, 0).cells) {
    EXPECT_NE(cell.status, 0u);
    EXPECT_EQ(cell.status & ~kSharedMask, 0u);
  }
}

TEST(GridMerge, AClearedOccupiedBitDoesNotTravel) {
  ExplorationGrid sender(sharedBox()), receiver(sharedBox());
  sender.setOccupied(Vec3i(4, 4, 4), true);
  mergeGrid(receiver, sender);
  sender.setOccupied(Vec3i(4, 4, 4), false);
  const MergeSummary summary = mergeGrid(receiver, sender);
  EXPECT_EQ(summary.cells_changed, 0u);
  EXPECT_TRUE(receiver.isOccupied(Vec3i(4, 4, 4)));  // OR: refreshed locally from the TSDF map
  receiver.setOccupied(Vec3i(4, 4, 4), false);
  EXPECT_TRUE(receiver.isExplored(Vec3i(4, 4, 4)));
  test::expectConsistentWithBruteForce(receiver);
}

}  // namespace
}  // namespace hobos::explore
