// The distributed deployment over HOBOSnet (mission/distributed_deployment.h): robots at their
// starts divide a floor plan among themselves on ideal links and on the simulator's radio;
// every robot holds the same partition, contiguous, of the centralized model's quality
// (deploy::deployAgents on the same plan and seed).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/deploy/deployment.h"
#include "hobos/deploy/paper_floor_plans.h"
#include "hobos/deploy/partition_metrics.h"
#include "hobos/mission/distributed_deployment.h"
#include "hobos/sim/occupancy_slice.h"
#include "hobos/sim/ray_caster.h"
#include "support/two_rooms.h"

namespace hobos::mission {
namespace {

// The checks of every case: all robots hold one partition, the fleet's, contiguous and
// balanced as the centralized model's on the same plan and seed.
void expectCentralizedQuality(const deploy::FloorPlan& plan, int robots, std::uint64_t seed,
                              const DistributedDeploymentResult& r) {
  ASSERT_TRUE(r.agreed) << r.sim_time_s << " s";
  ASSERT_EQ(r.held.size(), std::size_t(robots));
  for (const deploy::Partition& p : r.held) EXPECT_EQ(p.label, r.partition.label);
  EXPECT_EQ(r.messages_rejected, 0u);
  deploy::DeploymentConfig config;
  config.seed = seed;
  const deploy::Deployment c = deploy::deployAgents(plan, robots, config);
  EXPECT_EQ(r.start.agent_squares, c.agent_squares);
  const deploy::PartitionMetrics dm = deploy::measurePartition(r.start.region, r.partition);
  const deploy::PartitionMetrics cm = deploy::measurePartition(c.region, c.equalized);
  EXPECT_TRUE(dm.contiguous);
  EXPECT_EQ(dm.unclaimed_free_squares, 0);
  EXPECT_LE(dm.imbalance, 1.25);
  EXPECT_LE(dm.max_area - dm.min_area, cm.max_area - cm.min_area + 3);
  // Something crossed the radio, and it took simulated time.
  EXPECT_GT(r.frames_sent, 0u);
  EXPECT_GT(r.sim_time_s, 0.0);
  std::printf(
      "%d robots: agreed after %.1f s (%d rounds), %llu frames, %llu bytes; %llu offers "
      "and replies, %llu states, %llu message bytes; imbalance %.3f (centralized %.3f), "
      "boundary %d (%d)\n",
      robots, r.sim_time_s, r.rounds, static_cast<unsigned long long>(r.frames_sent),
      static_cast<unsigned long long>(r.bytes_sent),
      static_cast<unsigned long long>(r.offers_and_replies),
      static_cast<unsigned long long>(r.states_published),
      static_cast<unsigned long long>(r.potts_bytes), dm.imbalance, cm.imbalance,
      dm.boundary_length, cm.boundary_length);
}

TEST(DistributedDeployment, IdealLinksOnThePaperUMap) {
  const deploy::FloorPlan plan = deploy::uShapedFloorPlan();
  deploy::DeploymentConfig deployment;
  deployment.seed = 4;
  SimFleetNetworkConfig network;
  network.radio = RadioMode::kIdeal;
  const DistributedDeploymentResult r =
      runDistributedDeployment(plan, 5, deployment, DistributedDeploymentConfig{}, network);
  expectCentralizedQuality(plan, 5, 4, r);
  // One round per round period, on the simulated clock.
  EXPECT_NEAR(r.sim_time_s, r.rounds * DistributedDeploymentConfig{}.round_period_s, 0.2);
}

TEST(DistributedDeployment, RangeRadioInTwoRooms) {
  const sim::World world = test::twoRooms(
      {{"a", Vec3d(1, 1, 0), 0.0}, {"b", Vec3d(1, 4, 0), 0.0}, {"c", Vec3d(11, 2.5, 0), M_PI}});
  const sim::OccupancySlice slice =
      sim::occupancySlice(world.mesh, world.explore_box, 0.25, 0.05, 1.2);
  deploy::FloorPlan plan(slice.width, slice.height);
  for (int y = 0; y < slice.height; ++y)
    for (int x = 0; x < slice.width; ++x) plan.setFree(x, y, !slice.isBlocked(x, y));
  const sim::RayCaster caster(world.mesh);
  std::vector<Transform> T_world_base;
  for (const sim::RobotStart& s : world.robot_starts)
    T_world_base.push_back(Eigen::Translation3d(s.position_world) *
                           Eigen::AngleAxisd(s.yaw_rad, Vec3d::UnitZ()));
  deploy::DeploymentConfig deployment;
  deployment.seed = 2;
  SimFleetNetworkConfig network;
  network.radio = RadioMode::kRange;
  const DistributedDeploymentResult r = runDistributedDeployment(
      plan, 3, deployment, DistributedDeploymentConfig{}, network, T_world_base, &caster);
  expectCentralizedQuality(plan, 3, 2, r);
  // A range radio without the world to compute its links is refused.
  EXPECT_THROW((void)runDistributedDeployment(plan, 3, deployment, {}, network), InputError);
}

}  // namespace
}  // namespace hobos::mission
