#pragma once
// Brute-force references for the exploration grid tests: Border bits recomputed from the
// definition (paper 000, Section V-C), and whole-grid comparisons.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "hobos/explore/exploration_grid.h"

namespace hobos::explore::test {

// Bit 1 + k for neighbour (dx, dy, dz), k from n = 9 (dz+1) + 3 (dy+1) + (dx+1) skipping 13:
// computed here from the documented formula, not from kNeighbourOffsets.
inline std::uint32_t referenceBorderBits(const ExplorationGrid& grid, const Vec3i& cell) {
  const std::uint32_t s = grid.status(cell);
  if (!(s & kExploredBit) || (s & kOccupiedBit)) return 0u;
  std::uint32_t bits = 0u;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int n = 9 * (dz + 1) + 3 * (dy + 1) + (dx + 1);
        if (n == 13) continue;
        const int k = n < 13 ? n : n - 1;
        const Vec3i neighbour = cell + Vec3i(dx, dy, dz);
        if (grid.contains(neighbour) && !(grid.status(neighbour) & kExploredBit))
          bits |= 1u << (1 + k);
      }
  return bits;
}

// Every cell's Border bits, the border list and the counts equal a recomputation.
inline void expectConsistentWithBruteForce(const ExplorationGrid& grid) {
  std::set<CellId> border;
  std::size_t explored = 0, occupied = 0;
  for (CellId id = 0; id < grid.numCells(); ++id) {
    const Vec3i cell = grid.cellAt(id);
    const std::uint32_t s = grid.status(id);
    ASSERT_EQ(s & kBorderMask, referenceBorderBits(grid, cell))
        << "cell " << cell.transpose() << " status " << std::hex << s;
    if (s & kOccupiedBit) {
      ASSERT_TRUE(s & kExploredBit) << "occupied but not explored";
    }
    if (s & kBorderMask) border.insert(id);
    explored += (s & kExploredBit) ? 1 : 0;
    occupied += (s & kOccupiedBit) ? 1 : 0;
  }
  const std::vector<CellId>& list = grid.borderCells();
  EXPECT_EQ(std::set<CellId>(list.begin(), list.end()), border);
  EXPECT_EQ(list.size(), border.size()) << "a border cell is listed twice";
  EXPECT_EQ(grid.numBorder(), border.size());
  EXPECT_EQ(grid.numExplored(), explored);
  EXPECT_EQ(grid.numOccupied(), occupied);
}

// Same statuses (all 32 bits) and the same intention sets (epochs and cells).
inline void expectSameGrid(const ExplorationGrid& a, const ExplorationGrid& b) {
  ASSERT_TRUE(a.sameGeometry(b));
  const auto sa = a.statuses(), sb = b.statuses();
  ASSERT_TRUE(std::equal(sa.begin(), sa.end(), sb.begin(), sb.end()));
  ASSERT_EQ(a.intentions().size(), b.intentions().size());
  for (const auto& [robot, set] : a.intentions()) {
    ASSERT_TRUE(b.intentions().count(robot)) << "robot " << robot;
    EXPECT_EQ(set.epoch, b.intentions().at(robot).epoch) << "robot " << robot;
    EXPECT_EQ(set.cells, b.intentions().at(robot).cells) << "robot " << robot;
  }
}

inline Vec3i randomCell(const ExplorationGrid& grid, std::mt19937& rng) {
  return {int(rng() % grid.dims().x()), int(rng() % grid.dims().y()), int(rng() % grid.dims().z())};
}

// Random explored blobs (so that there are interiors and frontiers), occupied cells and, unless
// `grow_only`, a few cleared ones (a cleared Occupied bit does not travel by merges).
inline void randomOperations(ExplorationGrid& grid, std::mt19937& rng, int count,
                             bool grow_only = false) {
  for (int i = 0; i < count; ++i) {
    const Vec3i c = randomCell(grid, rng);
    switch (rng() % (grow_only ? 5 : 6)) {
      case 0:
      case 1:
        grid.markExplored(c);
        break;
      case 2:  // a small blob
        for (int k = 0; k < 27; ++k)
          grid.markExplored(c + Vec3i(k % 3 - 1, (k / 3) % 3 - 1, k / 9 - 1));
        break;
      case 3:
      case 4:
        grid.setOccupied(c, true);
        break;
      default:
        grid.setOccupied(c, false);
        break;
    }
  }
}

inline std::vector<Vec3i> randomCells(const ExplorationGrid& grid, std::mt19937& rng, int count) {
  std::vector<Vec3i> cells;
  for (int i = 0; i < count; ++i) cells.push_back(randomCell(grid, rng));
  return cells;
}

inline ExplorationGridConfig boxConfig(const Vec3d& min, const Vec3d& max, double cell_m = 0.2) {
  ExplorationGridConfig config;
  config.box_world.min = min;
  config.box_world.max = max;
  config.cell_size_m = cell_m;
  return config;
}

}  // namespace hobos::explore::test
