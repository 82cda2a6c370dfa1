// Agent placement (uniform, distinct, seeded) and region growing (round-robin breadth-first:
// every reachable square claimed, regions contiguous) against counts and a hand-worked case.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/deploy/agent_placement.h"
#include "hobos/deploy/connectivity.h"
#include "hobos/deploy/paper_floor_plans.h"
#include "hobos/deploy/partition_metrics.h"
#include "hobos/deploy/region_growing.h"

namespace hobos::deploy {
namespace {

TEST(AgentPlacement, DistinctFreeSquaresSameForASeed) {
  const FloorPlan plan = floorPlanWithHoles();
  std::mt19937_64 rng_a(7), rng_b(7), rng_c(8);
  const std::vector<int> a = sampleAgentSquares(plan, 50, rng_a);
  EXPECT_EQ(a, sampleAgentSquares(plan, 50, rng_b));
  EXPECT_NE(a, sampleAgentSquares(plan, 50, rng_c));
  EXPECT_EQ(std::set<int>(a.begin(), a.end()).size(), a.size());
  for (const int s : a) EXPECT_TRUE(plan.isFree(s));
}

TEST(AgentPlacement, EveryFreeSquareEquallyLikely) {
  // 3 of 10 free squares per draw: each square is picked with probability 0.3; over 20000
  // draws its count has standard deviation sqrt(20000 * 0.3 * 0.7) = 65, so 5 sigma is 325.
  const FloorPlan plan = FloorPlan::fromRows(std::vector<std::string>{"..#..", "#....", "..###"});
  ASSERT_EQ(plan.freeCount(), 10);
  std::vector<int> picked(static_cast<std::size_t>(plan.size()), 0);
  std::mt19937_64 rng(1);
  const int draws = 20000;
  for (int k = 0; k < draws; ++k)
    for (const int s : sampleAgentSquares(plan, 3, rng)) ++picked[static_cast<std::size_t>(s)];
  for (int s = 0; s < plan.size(); ++s) {
    if (!plan.isFree(s)) {
      EXPECT_EQ(picked[static_cast<std::size_t>(s)], 0);
      continue;
    }
    EXPECT_NEAR(picked[static_cast<std::size_t>(s)], 0.3 * draws, 325) << "square " << s;
  }
}

TEST(AgentPlacement, BadAgentCountsAreInputErrors) {
  const FloorPlan plan = FloorPlan::fromRows(std::vector<std::string>{".#.", "..."});
  std::mt19937_64 rng(1);
  EXPECT_THROW((void)sampleAgentSquares(plan, 0, rng), InputError);
  EXPECT_THROW((void)sampleAgentSquares(plan, -2, rng), InputError);
  EXPECT_THROW((void)sampleAgentSquares(plan, 6, rng), InputError);
  EXPECT_EQ(sampleAgentSquares(plan, 5, rng).size(), 5u);
}

TEST(RegionGrowing, CorridorSplitsByTurns) {
  // A 11 x 1 corridor, agents at x = 1 and x = 8. Turn by turn (worked by hand), agent 0
  // claims 2, 0, 3, 4, 5 (its search from 1 finds 2 then 0) and agent 1 claims 9, 7, 10, 6;
  // in the fifth turn agent 0 takes 5 first, so agent 1's search is exhausted.
  const FloorPlan plan(11, 1);
  const std::vector<int> agents = {1, 8};
  const Partition p = growRegions(plan, agents);
  for (int x = 0; x < 11; ++x) EXPECT_EQ(p.label[static_cast<std::size_t>(x)], x <= 5 ? 0 : 1);
}

TEST(RegionGrowing, ClaimsEveryReachableSquareInContiguousRegions) {
  for (const FloorPlan& plan : {uShapedFloorPlan(), floorPlanWithHoles()}) {
    for (const int agents : {1, 2, 7, 50, 300}) {
      std::mt19937_64 rng(static_cast<std::uint64_t>(agents));
      const std::vector<int> squares = sampleAgentSquares(plan, agents, rng);
      const Partition p = growRegions(plan, squares);
      const PartitionMetrics m = measurePartition(plan, p);
      EXPECT_EQ(m.unclaimed_free_squares, 0);
      EXPECT_TRUE(m.contiguous);
      for (std::size_t k = 0; k < squares.size(); ++k)
        EXPECT_EQ(p.label[static_cast<std::size_t>(squares[k])], static_cast<int>(k));
      int claimed = 0;
      for (const int a : m.areas) claimed += a;
      EXPECT_EQ(claimed, plan.freeCount());
    }
  }
}

TEST(RegionGrowing, LeavesUnreachableSquaresUnclaimed) {
  const FloorPlan plan = FloorPlan::fromRows(std::vector<std::string>{"...#..", "...#.."});
  const std::vector<int> agents = {0, 7};  // both in the left part
  const Partition p = growRegions(plan, agents);
  EXPECT_EQ(p.areas()[0] + p.areas()[1], 6);
  EXPECT_EQ(measurePartition(plan, p).unclaimed_free_squares, 4);
}

}  // namespace
}  // namespace hobos::deploy
