// Exploration missions in two small rooms joined by a door: two robots reach 90% grid coverage
// within a bound, without collisions, sharing patches, grids and positions; the ground
// truth agrees; the nearest-frontier baseline runs too; bad worlds give clear errors or a
// mission that ends with its reason.

#include <gtest/gtest.h>

#include "hobos/core/error.h"
#include "hobos/mission/explore_mission.h"
#include "hobos/sim/mesh_shapes.h"

namespace hobos::mission {
namespace {

// 12 m x 5 m, a wall across at x = 6 with a 1.4 m door, a pillar in the first room; both
// robots start in the first room, facing its back wall.
sim::World pillarRoom() {
  sim::World world;
  world.name = "two_rooms";
  world.mesh = sim::boxMesh(Vec3d(0, 0, 0), Vec3d(12, 5, 1.6), "rooms", /*inward=*/true);
  world.mesh.append(sim::boxMesh(Vec3d(5.9, 0, 0), Vec3d(6.1, 1.8, 1.6), "wall_south"));
  world.mesh.append(sim::boxMesh(Vec3d(5.9, 3.2, 0), Vec3d(6.1, 5, 1.6), "wall_north"));
  world.mesh.append(sim::boxMesh(Vec3d(3.0, 2.0, 0), Vec3d(3.6, 2.6, 1.6), "pillar"));
  world.explore_box.extend(Vec3d(0, 0, 0));
  world.explore_box.extend(Vec3d(12, 5, 1.6));
  world.robot_starts = {{"r1", Vec3d(1.2, 1.2, 0), M_PI}, {"r2", Vec3d(1.2, 3.8, 0), M_PI}};
  return world;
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
