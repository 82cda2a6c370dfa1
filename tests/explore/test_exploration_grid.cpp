// ExplorationGrid: the paper's bit layout, indexing, the incremental border set against a
// brute-force recomputation, intentions of any robot id, change tracking, bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "explore/grid_reference.h"
#include "hobos/core/error.h"
#include "hobos/explore/exploration_grid.h"

namespace hobos::explore {
namespace {

using test::boxConfig;

ExplorationGrid smallGrid(const Vec3i& dims, double cell_m = 0.2) {
  return ExplorationGrid(boxConfig(Vec3d::Zero(), dims.cast<double>() * cell_m, cell_m));
}

TEST(CellStatus, BitsAreThePapersTable) {
  EXPECT_EQ(kExploredBit, 0x0000'0001u);
  EXPECT_EQ(kBorderMask, 0x07FF'FFFEu);     // bits 1..26
  EXPECT_EQ(kIntentionMask, 0x7800'0000u);  // bits 27..30
  EXPECT_EQ(kOccupiedBit, 0x8000'0000u);
  for (int robot = 0; robot < 4; ++robot) EXPECT_EQ(intentionBit(robot), 1u << (27 + robot));
  EXPECT_EQ(borderBit(0), 1u << 1);
  EXPECT_EQ(borderBit(25), 1u << 26);
}

TEST(CellStatus, NeighbourOrderIsLexicographicInZYX) {
  EXPECT_EQ(neighbourOffset(0), Vec3i(-1, -1, -1));
  EXPECT_EQ(neighbourOffset(1), Vec3i(0, -1, -1));
  EXPECT_EQ(neighbourOffset(3), Vec3i(-1, 0, -1));
  EXPECT_EQ(neighbourOffset(12), Vec3i(-1, 0, 0));
  EXPECT_EQ(neighbourOffset(13), Vec3i(1, 0, 0));
  EXPECT_EQ(neighbourOffset(25), Vec3i(1, 1, 1));
  std::set<std::array<int, 3>> distinct;
  for (int k = 0; k < kNumNeighbours; ++k) {
    distinct.insert(kNeighbourOffsets[k]);
    EXPECT_EQ(neighbourOffset(oppositeDirection(k)), -neighbourOffset(k)) << k;
  }
  EXPECT_EQ(distinct.size(), 26u);
}

TEST(ExplorationGrid, StatusWordsOfHandMadeCells) {
  ExplorationGrid grid = smallGrid({5, 5, 5});
  const Vec3i c(2, 2, 2);
  EXPECT_EQ(grid.status(c), 0u);
  ASSERT_TRUE(grid.markExplored(c));
  EXPECT_FALSE(grid.markExplored(c));
  // Alone in unexplored space: explored and all 26 Border bits.
  EXPECT_EQ(grid.status(c), 0x07FF'FFFFu);
  EXPECT_TRUE(grid.isBorder(c));
  // Explore the 3x3x3 block except the +x neighbour: only direction 13 (1, 0, 0) is left.
  for (int k = 0; k < kNumNeighbours; ++k)
    if (k != 13) grid.markExplored(c + neighbourOffset(k));
  EXPECT_EQ(grid.status(c), kExploredBit | (1u << 14));
  grid.markExplored(c + Vec3i(1, 0, 0));
  EXPECT_EQ(grid.status(c), kExploredBit);
  EXPECT_FALSE(grid.isBorder(c));
  // Occupied: bit 31, and never a border cell.
  const Vec3i wall(0, 2, 2);
  ASSERT_TRUE(grid.setOccupied(wall, true));
  EXPECT_EQ(grid.status(wall), kExploredBit | kOccupiedBit);
  EXPECT_TRUE(grid.isExplored(wall));
  ASSERT_TRUE(grid.setOccupied(wall, false));
  EXPECT_TRUE(grid.isBorder(wall));  // free again, beside unexplored cells
  EXPECT_EQ(grid.status(wall) & kOccupiedBit, 0u);
  test::expectConsistentWithBruteForce(grid);
}

TEST(ExplorationGrid, NeighboursOutsideTheBoxAreNotUnexplored) {
  ExplorationGrid grid = smallGrid({3, 3, 3});
  grid.markExplored(Vec3i(0, 0, 0));
  // The corner cell has 7 neighbours in the grid, all unexplored: directions with no negative
  // component, n = 9 (dz+1) + 3 (dy+1) + (dx+1) for d in {0, 1}^3 \ 0.
  std::uint32_t expected = kExploredBit;
  for (int k = 0; k < kNumNeighbours; ++k)
    if ((neighbourOffset(k).array() >= 0).all()) expected |= borderBit(k);
  EXPECT_EQ(grid.status(Vec3i(0, 0, 0)), expected);
  EXPECT_EQ(__builtin_popcount(expected & kBorderMask), 7);
  // A fully explored grid has no frontier at all.
  for (CellId id = 0; id < grid.numCells(); ++id) grid.markExplored(id);
  EXPECT_EQ(grid.numBorder(), 0u);
  EXPECT_EQ(grid.numExplored(), 27u);
}

TEST(ExplorationGrid, IndexingFromWorldPoints) {
  // Quarter-metre cells keep the arithmetic exact. 2.6 m / 0.25 m = 10.4: 11 cells, the last
  // one sticks out of the box, up to x = 1.75 m.
  ExplorationGrid grid(boxConfig(Vec3d(-1.0, 2.0, 0.5), Vec3d(1.6, 3.0, 1.25), 0.25));
  EXPECT_EQ(grid.dims(), Vec3i(11, 4, 3));
  EXPECT_EQ(grid.numCells(), 132u);
  EXPECT_EQ(grid.cellOf(Vec3d(-1.0, 2.0, 0.5)), Vec3i(0, 0, 0));
  EXPECT_EQ(grid.cellOf(Vec3d(-0.74, 2.26, 0.76)), Vec3i(1, 1, 1));
  EXPECT_EQ(grid.cellOf(Vec3d(-0.76, 2.24, 0.74)), Vec3i(0, 0, 0));
  // The upper face belongs to the last cell; beyond it and NaN are outside.
  EXPECT_EQ(grid.cellOf(Vec3d(1.75, 3.0, 1.25)), Vec3i(10, 3, 2));
  EXPECT_FALSE(grid.cellOf(Vec3d(1.76, 2.5, 0.8)).has_value());
  EXPECT_FALSE(grid.cellOf(Vec3d(-1.01, 2.5, 0.8)).has_value());
  EXPECT_FALSE(grid.cellOf(Vec3d(0.0, std::nan(""), 0.8)).has_value());
  EXPECT_FALSE(grid.containsPoint(Vec3d(0.0, std::numeric_limits<double>::infinity(), 0.8)));
  EXPECT_EQ(grid.centerOf(Vec3i(0, 0, 0)), Vec3d(-0.875, 2.125, 0.625));
  EXPECT_EQ(grid.centerOf(Vec3i(10, 3, 2)), Vec3d(1.625, 2.875, 1.125));
  EXPECT_EQ(grid.centerOf(Vec3i(-1, 0, 0)), Vec3d(-1.125, 2.125, 0.625));  // outside too
  EXPECT_TRUE(grid.contains(Vec3i(10, 3, 2)));
  EXPECT_FALSE(grid.contains(Vec3i(11, 0, 0)));
  EXPECT_FALSE(grid.contains(Vec3i(0, -1, 0)));
  for (CellId id = 0; id < grid.numCells(); ++id) {
    const Vec3i cell = grid.cellAt(id);
    ASSERT_EQ(grid.idOf(cell), id);
    ASSERT_EQ(grid.cellOf(grid.centerOf(cell)), cell);
  }
  // Extents that are multiples of 0.2 m gain no cell by rounding.
  EXPECT_EQ(ExplorationGrid(boxConfig(Vec3d(0.1, 0, 0), Vec3d(2.1, 1.0, 0.6))).dims(),
            Vec3i(10, 5, 3));
}

TEST(ExplorationGrid, InvalidConfigsAreRefusedWithAMessage) {
  const double nan = std::nan("");
  std::string error;
  EXPECT_FALSE(ExplorationGridConfig{}.isValid(&error));  // the default box is empty
  EXPECT_NE(error.find("box"), std::string::npos);
  for (const ExplorationGridConfig& config :
       {boxConfig(Vec3d(0, 0, 0), Vec3d(1, 1, 1), 0.0),
        boxConfig(Vec3d(0, 0, 0), Vec3d(1, 1, 1), -0.2),
        boxConfig(Vec3d(0, 0, 0), Vec3d(1, 1, 1), nan),
        boxConfig(Vec3d(0, 0, 0), Vec3d(1, 0, 1)),  // flat
        boxConfig(Vec3d(0, 0, 0), Vec3d(1, -1, 1)), boxConfig(Vec3d(0, nan, 0), Vec3d(1, 1, 1)),
        boxConfig(Vec3d(0, 0, 0), Vec3d(1000, 1000, 1000), 0.05)}) {  // 8e12 cells
    EXPECT_FALSE(config.isValid(&error));
    EXPECT_THROW(ExplorationGrid{config}, InputError);
    try {
      ExplorationGrid grid(config);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("exploration grid"), std::string::npos);
    }
  }
}

TEST(ExplorationGrid, OutOfRangeCellsGetDefinedAnswers) {
  ExplorationGrid grid = smallGrid({4, 4, 4});
  const Vec3i outside(4, 0, 0), negative(-1, 2, 2);
  EXPECT_EQ(grid.status(outside), 0u);
  EXPECT_FALSE(grid.markExplored(outside));
  EXPECT_FALSE(grid.setOccupied(negative, true));
  EXPECT_FALSE(grid.hasIntention(outside, 0));
  EXPECT_FALSE(grid.hasIntentionOfOthers(negative, 0));
  const std::vector<Vec3i> cells = {outside, negative, Vec3i(1, 1, 1)};
  grid.setIntentions(2, cells);
  EXPECT_EQ(grid.intentionsOf(2), std::vector<Vec3i>{Vec3i(1, 1, 1)});
  const CellId past_end = CellId(grid.numCells());
  EXPECT_EQ(grid.status(past_end), 0u);
  EXPECT_FALSE(grid.markExplored(past_end));
  EXPECT_FALSE(grid.setOccupied(past_end, true));
  EXPECT_FALSE(grid.mergeStatus(past_end, kExploredBit));
  EXPECT_FALSE(grid.hasIntention(past_end, 2));
  EXPECT_FALSE(grid.hasIntentionOfOthers(past_end, 0));
  EXPECT_THROW(grid.mergeIntentions(3, 1, std::vector<CellId>{past_end}), InputError);
  EXPECT_EQ(grid.numExplored(), 0u);
}

TEST(ExplorationGrid, BorderSetEqualsBruteForceAfterRandomOperations) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    ExplorationGrid grid = smallGrid({24, 20, 10});
    for (int round = 0; round < 16; ++round) {
      test::randomOperations(grid, rng, 80);
      test::expectConsistentWithBruteForce(grid);
    }
    EXPECT_GT(grid.numBorder(), 0u);
    EXPECT_GT(grid.numOccupied(), 0u);
  }
}

TEST(ExplorationGrid, IntentionsOfTheFirstFourRobotsUseThePapersBits) {
  ExplorationGrid grid = smallGrid({6, 6, 6});
  const std::vector<Vec3i> first = {{1, 1, 1}, {2, 1, 1}, {2, 1, 1}};
  const std::vector<Vec3i> second = {{2, 1, 1}, {3, 3, 3}};
  EXPECT_EQ(grid.setIntentions(1, first), 1u);
  EXPECT_EQ(grid.status(Vec3i(1, 1, 1)), intentionBit(1));
  EXPECT_EQ(grid.status(Vec3i(2, 1, 1)), intentionBit(1));
  EXPECT_EQ(grid.intentionsOf(1), (std::vector<Vec3i>{{1, 1, 1}, {2, 1, 1}}));
  // Replacing: the old ones are cleaned, the new ones set.
  EXPECT_EQ(grid.setIntentions(1, second), 2u);
  EXPECT_EQ(grid.status(Vec3i(1, 1, 1)), 0u);
  EXPECT_EQ(grid.status(Vec3i(2, 1, 1)), intentionBit(1));
  EXPECT_EQ(grid.status(Vec3i(3, 3, 3)), intentionBit(1));
  grid.setIntentions(3, first);
  EXPECT_EQ(grid.status(Vec3i(2, 1, 1)), intentionBit(1) | intentionBit(3));
  EXPECT_TRUE(grid.hasIntentionOfOthers(Vec3i(3, 3, 3), 0));
  EXPECT_FALSE(grid.hasIntentionOfOthers(Vec3i(3, 3, 3), 1));
  EXPECT_TRUE(grid.hasIntentionOfOthers(Vec3i(2, 1, 1), 1));  // robot 3's
  EXPECT_EQ(grid.intentionEpoch(1), 2u);
  EXPECT_EQ(grid.intentionEpoch(0), 0u);
  // Intentions leave the exploration bits alone.
  EXPECT_EQ(grid.numExplored(), 0u);
  EXPECT_EQ(grid.numBorder(), 0u);
}

TEST(ExplorationGrid, IntentionsOfAnyRobotIdMatchABruteForceQuery) {
  std::mt19937 rng(11);
  ExplorationGrid grid = smallGrid({8, 7, 5});
  const std::vector<RobotId> robots = {0, 1, 3, 4, 5, 9, 17, 1000, 4294967295u};
  for (int round = 0; round < 30; ++round) {
    const RobotId robot = robots[rng() % robots.size()];
    grid.setIntentions(robot, test::randomCells(grid, rng, int(rng() % 60)));
    test::randomOperations(grid, rng, 20);
    for (CellId id = 0; id < grid.numCells(); ++id) {
      const Vec3i cell = grid.cellAt(id);
      for (const RobotId asking : robots) {
        bool others = false;
        for (const RobotId owner : robots) {
          const std::vector<Vec3i> mine = grid.intentionsOf(owner);
          const bool has = std::find(mine.begin(), mine.end(), cell) != mine.end();
          ASSERT_EQ(grid.hasIntention(id, owner), has);
          others |= has && owner != asking;
        }
        ASSERT_EQ(grid.hasIntentionOfOthers(id, asking), others)
            << "cell " << cell.transpose() << " robot " << asking;
      }
      // Only robots 0..3 appear in the status word.
      std::uint32_t bits = 0u;
      for (RobotId r = 0; r < 4; ++r)
        if (grid.hasIntention(id, r)) bits |= intentionBit(int(r));
      ASSERT_EQ(grid.status(id) & kIntentionMask, bits);
    }
  }
  // Clearing every robot's intentions leaves no trace.
  for (const RobotId robot : robots) grid.setIntentions(robot, {});
  for (CellId id = 0; id < grid.numCells(); ++id) {
    ASSERT_EQ(grid.status(id) & kIntentionMask, 0u);
    ASSERT_FALSE(grid.hasIntentionOfOthers(id, 12345));
  }
  test::expectConsistentWithBruteForce(grid);
}

TEST(ExplorationGrid, ChangedCellsAreTrackedByGeneration) {
  std::mt19937 rng(5);
  ExplorationGrid grid = smallGrid({20, 17, 9});  // blocks of 8: 3 x 3 x 2, partial at edges
  test::randomOperations(grid, rng, 300);
  const std::uint64_t g = grid.generation();
  const std::vector<std::uint32_t> before(grid.statuses().begin(), grid.statuses().end());
  EXPECT_TRUE(grid.cellsChangedSince(g).empty());
  grid.markExplored(Vec3i(19, 16, 8));
  grid.setOccupied(Vec3i(3, 2, 1), true);
  grid.setOccupied(Vec3i(3, 2, 1), false);
  EXPECT_GT(grid.generation(), g);
  const std::vector<CellId> changed = grid.cellsChangedSince(g);
  EXPECT_TRUE(std::is_sorted(changed.begin(), changed.end()));
  std::set<Vec3i, decltype([](const Vec3i& a, const Vec3i& b) {
             return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
           })>
      blocks;
  for (const CellId id : changed) blocks.insert(grid.cellAt(id) / 8);
  // Exactly the two blocks touched, with all their cells (the corner block is 4 x 1 x 1).
  EXPECT_EQ(blocks.size(), 2u);
  EXPECT_EQ(changed.size(), 8u * 8 * 8 + 4u * 1 * 1);
  for (CellId id = 0; id < grid.numCells(); ++id)
    if ((grid.status(id) & kSharedMask) != (before[id] & kSharedMask)) {
      EXPECT_TRUE(std::binary_search(changed.begin(), changed.end(), id));
    }
  EXPECT_EQ(grid.cellsChangedSince(0).size(), grid.numCells());
  // Intentions are stamped too, not the cells.
  const std::uint64_t g2 = grid.generation();
  grid.setIntentions(7, std::vector<Vec3i>{{1, 1, 1}});
  EXPECT_TRUE(grid.cellsChangedSince(g2).empty());
  EXPECT_GT(grid.intentions().at(7).changed_generation, g2);
}

}  // namespace
}  // namespace hobos::explore
