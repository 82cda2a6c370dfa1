// Exploration missions in two small rooms joined by a door: two robots reach 90% grid coverage
// within a bound, without collisions, sharing patches, grids and positions; the ground
// truth agrees; the nearest-frontier baseline runs too; bad worlds give clear errors or a
// mission that ends with its reason.

#include <gtest/gtest.h>

#include "hobos/core/error.h"
#include "hobos/mission/explore_mission.h"
#include "hobos/sim/mesh_shapes.h"
#include "support/two_rooms.h"

namespace hobos::mission {
namespace {

// Two rooms, a pillar in the first; both robots start in the first room, facing its back wall.
sim::World pillarRoom() {
  return test::twoRooms({{"r1", Vec3d(1.2, 1.2, 0), M_PI}, {"r2", Vec3d(1.2, 3.8, 0), M_PI}});
}

ExploreMissionConfig smallConfig(int robots) {
  ExploreMissionConfig config;
  config.robots = robots;
  config.camera.width_px = 160;
  config.camera.height_px = 128;
  config.agent.map.voxel_size_m = 0.1f;
  config.agent.map.integrator.truncation_m = 0.3f;
  config.agent.visible.pixel_stride = 2;
  config.agent.marking = explore::ViewMode::kVisibility;
  config.stop_on_truth = false;
  config.max_time_s = 300.0;
  return config;
}

TEST(ExploreMission, TwoRobotsCoverASmallRoom) {
  const ExploreMissionResult r = runExploreMission(pillarRoom(), smallConfig(2));
  std::printf("  %s after %.1f s (wall %.1f s): grid %.3f, truth %.3f; distances %.1f m, %.1f m\n",
              r.end_reason.c_str(), r.sim_time_s, r.wall_time_s, r.coverage.back().grid,
              r.coverage.back().truth, r.robots[0].distance_m, r.robots[1].distance_m);
  ASSERT_GE(r.stop_time_s, 0.0) << r.end_reason;
  EXPECT_LT(r.stop_time_s, 200.0);
  EXPECT_GE(r.coverage.back().grid, 0.9);
  // Visibility marking: the grid counts only what the cameras saw; the truth, measured
  // with the true poses, sees at least most of the observable space too.
  EXPECT_GT(r.coverage.back().truth, 0.75);
  EXPECT_LT(r.observable_cells, r.box_cells);  // the pillar is solid
  for (const ExplorerRun& run : r.robots) {
    EXPECT_FALSE(run.collided) << run.name;
    EXPECT_GT(run.distance_m, 0.5) << run.name;
    EXPECT_GT(run.views_planned, 0) << run.name;
    EXPECT_EQ(run.dropped_messages, 0U);
  }
  EXPECT_GT(r.messages[std::size_t(agent::MessageKind::kGrid)], 1U);
  EXPECT_GT(r.messages[std::size_t(agent::MessageKind::kPosition)], 100U);
  // Coverage never decreases.
  for (std::size_t i = 1; i < r.coverage.size(); ++i)
    EXPECT_GE(r.coverage[i].grid, r.coverage[i - 1].grid);
}

// HOBOSnet over ideal links hands every agent the same messages at the same steps as the
// in-process link: the missions are identical, to the bit.
TEST(ExploreMission, IdealRadioGivesTheInProcessResultsExactly) {
  ExploreMissionConfig config = smallConfig(2);
  config.radio = RadioMode::kInProcess;
  const ExploreMissionResult direct = runExploreMission(pillarRoom(), config);
  config.radio = RadioMode::kIdeal;
  const ExploreMissionResult ideal = runExploreMission(pillarRoom(), config);
  EXPECT_EQ(ideal.end_reason, direct.end_reason);
  EXPECT_EQ(ideal.stop_time_s, direct.stop_time_s);
  ASSERT_EQ(ideal.coverage.size(), direct.coverage.size());
  for (std::size_t k = 0; k < direct.coverage.size(); ++k) {
    EXPECT_EQ(ideal.coverage[k].grid, direct.coverage[k].grid) << k;
    EXPECT_EQ(ideal.coverage[k].truth, direct.coverage[k].truth) << k;
  }
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(ideal.messages[k], direct.messages[k]);
  EXPECT_EQ(ideal.message_bytes, direct.message_bytes);
  ASSERT_EQ(ideal.robots.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const ExplorerRun& a = ideal.robots[i];
    const ExplorerRun& b = direct.robots[i];
    EXPECT_EQ(a.distance_m, b.distance_m) << i;
    EXPECT_EQ(a.views_planned, b.views_planned) << i;
    ASSERT_EQ(a.true_trajectory.size(), b.true_trajectory.size());
    for (std::size_t k = 0; k < a.true_trajectory.size(); k += 50)
      EXPECT_TRUE(a.true_trajectory[k].T_world_robot.matrix() ==
                  b.true_trajectory[k].T_world_robot.matrix())
          << i << " " << k;
    // Its whole map (own patches and the public ones received), vertex for vertex.
    ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size()) << i;
    EXPECT_TRUE(a.mesh.vertices == b.mesh.vertices) << i;
    EXPECT_FALSE(b.network.has_value());
    ASSERT_TRUE(a.network.has_value());
    // Every patch version and grid of the other robot arrived, once.
    const NetworkRun& mine = *a.network;
    const NetworkRun& theirs = *ideal.robots[1 - i].network;
    EXPECT_EQ(mine.link.patch_versions_received, theirs.link.patch_versions_published) << i;
    EXPECT_EQ(mine.link.grids_received, theirs.link.grids_published) << i;
    EXPECT_EQ(mine.link.duplicates, 0u);
    EXPECT_EQ(mine.node.fleet_duplicates, 0u);
    EXPECT_EQ(mine.radio.frames_lost, 0u);
    EXPECT_GT(mine.link.patch_versions_published, 0u);
  }
  EXPECT_EQ(ideal.robots[0].network->link.patch_bytes_published +
                ideal.robots[1].network->link.patch_bytes_published,
            ideal.patches.update_bytes);
}

// The simulated radio with walls that stop it (60 dB per surface): the robots lose each other
// when the wall or the pillar is between them. The mission replays exactly for a seed, and
// nothing reaches an agent twice.
TEST(ExploreMission, RangeRadioReplaysExactlyAndDeliversNothingTwice) {
  ExploreMissionConfig config = smallConfig(2);
  config.radio = RadioMode::kRange;
  config.radio_model.surface_loss_db = 60.0;
  config.max_time_s = 120.0;
  const ExploreMissionResult first = runExploreMission(pillarRoom(), config);
  const ExploreMissionResult again = runExploreMission(pillarRoom(), config);
  std::printf("  range radio: %s after %.1f s, grid %.3f\n", first.end_reason.c_str(),
              first.sim_time_s, first.coverage.back().grid);
  EXPECT_EQ(first.stop_time_s, again.stop_time_s);
  EXPECT_EQ(first.coverage.back().grid, again.coverage.back().grid);
  std::uint64_t lost = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const NetworkRun& a = *first.robots[i].network;
    const NetworkRun& b = *again.robots[i].network;
    std::printf("  robot %zu: %llu frames (%llu bytes) sent, %llu lost, %llu patch versions in\n",
                i, (unsigned long long)a.node.frames_sent, (unsigned long long)a.node.bytes_sent,
                (unsigned long long)a.radio.frames_lost,
                (unsigned long long)a.link.patch_versions_received);
    EXPECT_EQ(a.node.frames_sent, b.node.frames_sent) << i;
    EXPECT_EQ(a.node.bytes_sent, b.node.bytes_sent) << i;
    EXPECT_EQ(a.radio.frames_received, b.radio.frames_received) << i;
    EXPECT_EQ(a.radio.frames_lost, b.radio.frames_lost) << i;
    EXPECT_EQ(a.radio.airtime_s, b.radio.airtime_s) << i;
    EXPECT_EQ(a.link.patch_versions_received, b.link.patch_versions_received) << i;
    EXPECT_TRUE(first.robots[i].mesh.vertices == again.robots[i].mesh.vertices) << i;
    const NetworkRun& theirs = *first.robots[1 - i].network;
    EXPECT_LE(a.link.patch_versions_received + a.versions_waiting,
              theirs.link.patch_versions_published);
    EXPECT_EQ(a.link.duplicates, 0u);
    EXPECT_EQ(a.node.fleet_duplicates, 0u);
    EXPECT_EQ(first.robots[i].dropped_messages, 0u);
    lost += a.radio.frames_lost;
  }
  EXPECT_GT(lost, 0u);  // the robots did lose each other
  EXPECT_GT(first.partitioned_fraction, 0.0);
  EXPECT_EQ(first.max_partitions, 2);
  EXPECT_LT(first.links_up_fraction, 1.0);
  EXPECT_EQ(first.links_up_fraction, again.links_up_fraction);
}

TEST(ExploreMission, NearestFrontierBaselineAlsoCovers) {
  ExploreMissionConfig config = smallConfig(1);
  config.agent.nbv.strategy = explore::ExploreStrategy::kNearestFrontier;
  const ExploreMissionResult r = runExploreMission(pillarRoom(), config);
  EXPECT_EQ(r.strategy, "nearest");
  std::printf("  nearest frontier: %s after %.1f s: grid %.3f; %.1f m, %d views; %s\n",
              r.end_reason.c_str(), r.sim_time_s, r.coverage.back().grid, r.robots[0].distance_m,
              r.robots[0].views_planned, r.robots[0].done_reason.c_str());
  EXPECT_GT(r.coverage.back().grid, 0.6) << r.end_reason;
  EXPECT_FALSE(r.robots[0].collided);
}

TEST(ExploreMission, BadWorldsAreRefusedOrEndWithAReason) {
  sim::World outside = pillarRoom();
  outside.robot_starts[0].position_world = Vec3d(13.0, 1.0, 0.0);
  EXPECT_THROW((void)runExploreMission(outside, smallConfig(1)), InputError);
  sim::World in_pillar = pillarRoom();
  in_pillar.robot_starts[0].position_world = Vec3d(3.1, 2.3, 0.0);  // touching the pillar
  EXPECT_THROW((void)runExploreMission(in_pillar, smallConfig(1)), InputError);
  EXPECT_THROW((void)runExploreMission(pillarRoom(), smallConfig(3)), InputError);  // 2 starts
  // A robot shut in a closet of 1.4 m: its frontier is unreachable beyond the closet walls,
  // so it stops and says why, long before the time limit.
  sim::World closet = pillarRoom();
  closet.mesh.append(sim::boxMesh(Vec3d(0.5, 0.5, 0), Vec3d(1.9, 1.9, 1.6), "closet", true));
  ExploreMissionConfig config = smallConfig(1);
  config.agent.max_failed_views = 3;
  const ExploreMissionResult r = runExploreMission(closet, config);
  EXPECT_LT(r.stop_time_s, 0.0);
  EXPECT_EQ(r.end_reason, "every robot stopped exploring");
  EXPECT_FALSE(r.robots[0].done_reason.empty());
  std::printf("  closet: %s; robot: %s after %.1f s\n", r.end_reason.c_str(),
              r.robots[0].done_reason.c_str(), r.sim_time_s);
  EXPECT_LT(r.sim_time_s, config.max_time_s);
}

}  // namespace
}  // namespace hobos::mission
