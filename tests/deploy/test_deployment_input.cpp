// deployAgents on bad input (empty and blocked plans, bad agent counts, disconnected free
// space) and on a plan whose free space is in several parts.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/deploy/deployment.h"
#include "hobos/deploy/partition_metrics.h"

namespace hobos::deploy {
namespace {

std::string inputErrorOf(const FloorPlan& plan, int agents, const DeploymentConfig& config = {}) {
  try {
    (void)deployAgents(plan, agents, config);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Two rooms of 6 and 3 squares, apart.
FloorPlan twoRooms() {
  return FloorPlan::fromRows(std::vector<std::string>{"...#..", "...##.", "######"});
}

TEST(DeploymentInput, BadPlansAndAgentCountsAreInputErrors) {
  EXPECT_TRUE(contains(inputErrorOf(FloorPlan(), 2), "empty"));
  EXPECT_TRUE(contains(inputErrorOf(FloorPlan(4, 4, false), 2), "no free square"));
  const FloorPlan plan(3, 3);
  EXPECT_TRUE(contains(inputErrorOf(plan, 0), "at least one agent"));
  EXPECT_TRUE(contains(inputErrorOf(plan, -3), "at least one agent"));
  EXPECT_TRUE(contains(inputErrorOf(plan, 10), "10 agents but only 9 free squares"));
  EXPECT_EQ(inputErrorOf(plan, 9), "");
  DeploymentConfig bad;
  bad.potts.low_temperature_sweeps = -1;
  EXPECT_TRUE(contains(inputErrorOf(plan, 2, bad), "low_temperature_sweeps"));
}

TEST(DeploymentInput, DisconnectedFreeSpace) {
  const FloorPlan plan = twoRooms();
  DeploymentConfig reject;
  reject.disconnected = DisconnectedFreeSpace::kReject;
  EXPECT_TRUE(contains(inputErrorOf(plan, 2, reject), "2 disconnected parts"));
  // The largest part (6 squares) cannot hold 7 agents, though the plan has 9 free squares.
  EXPECT_TRUE(contains(inputErrorOf(plan, 7), "fewer than the 7 agents"));
  const Deployment d = deployAgents(plan, 3);
  EXPECT_EQ(d.region.freeCount(), 6);
  EXPECT_EQ(d.unreachable_free_squares, 3);
  const PartitionMetrics m = measurePartition(d.region, d.equalized);
  EXPECT_EQ(m.areas, (std::vector<int>{2, 2, 2}));
  EXPECT_TRUE(m.contiguous);
  EXPECT_EQ(m.unclaimed_free_squares, 0);
}

TEST(DeploymentInput, AsManyAgentsAsSquaresGivesOneSquareEach) {
  const FloorPlan plan(4, 3);
  const Deployment d = deployAgents(plan, 12);
  EXPECT_EQ(d.equalized.areas(), std::vector<int>(12, 1));
}

}  // namespace
}  // namespace hobos::deploy
