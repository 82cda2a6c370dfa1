// Simulated missions against ground truth: a small room with a pillar, one or two robots.
#include <gtest/gtest.h>

#include "hobos/core/error.h"
#include "hobos/mission/sim_mission.h"
#include "hobos/sim/mesh_shapes.h"
#include "support/small_room.h"

namespace hobos::mission {
namespace {

using test::smallRoom;

SimMissionConfig exactConfig() {
  SimMissionConfig config;
  config.camera.width_px = 160;
  config.camera.height_px = 128;
  config.camera.disparity_sigma_px = 0.0;  // exact depth
  config.odometry = sim::OdometryConfig::exact();
  config.map.integrator.truncation_m = 0.2f;
  config.saved_frames = {3};
  return config;
}

TEST(SimMission, ExactSensingMapsTheRoomOnItsSurfaces) {
  const sim::World world = smallRoom();
  const SimMissionResult result = runSimMission(world, exactConfig());
  ASSERT_EQ(result.robots.size(), 1u);
  const RobotRun& run = result.robots[0];
  EXPECT_TRUE(run.finished);
  EXPECT_FALSE(run.collided);
  EXPECT_NEAR(run.trajectory.length_m, 2 * (5.0 + 2.6), 1.0);  // the loop, with its corners
  EXPECT_LT(run.trajectory.rmse_m, 1e-6);                      // exact odometry
  EXPECT_GT(run.depth_frames, 50);
  EXPECT_GT(run.map->privateMap().size(), 1u);  // more than 3 m: several patches
  EXPECT_LT(run.accuracy.mean_error_m, 0.01);
  EXPECT_GT(run.accuracy.completeness, 0.9);
  EXPECT_EQ(result.saved.size(), 1u);
}

TEST(SimMission, ObjectsToFindAreSeenAndMapped) {
  sim::World world = smallRoom();
  world.objects = {{"crate", Vec3d(4.0, 0.45, 0.2), Vec3d(0.4, 0.3, 0.4), 0.3}};
  const SimMissionResult result = runSimMission(world, exactConfig());
  // Mesh vertices on the crate: within its box grown by 2 cm, above the floor.
  std::size_t on_crate = 0;
  for (const Vec3f& v : result.robots[0].mesh.vertices)
    on_crate +=
        std::abs(v.x() - 4.0) < 0.3 && std::abs(v.y() - 0.45) < 0.3 && v.z() > 0.05 && v.z() < 0.42;
  EXPECT_GT(on_crate, 20u);
  EXPECT_LT(result.robots[0].accuracy.mean_error_m, 0.01);  // against the world with the crate
}

TEST(SimMission, DriftingOdometryBendsTheMapAndIsMeasured) {
  const sim::World world = smallRoom();
  SimMissionConfig config = exactConfig();
  config.odometry = sim::OdometryConfig{};
  config.odometry.drift_percent = 5.0;
  config.odometry.yaw_walk_deg_per_sqrt_m = 2.0;
  const SimMissionResult drifting = runSimMission(world, config);
  const SimMissionResult exact = runSimMission(world, exactConfig());
  EXPECT_GT(drifting.robots[0].trajectory.rmse_m, 0.02);
  EXPECT_GT(drifting.robots[0].accuracy.mean_error_m, exact.robots[0].accuracy.mean_error_m);
}

TEST(SimMission, SameSeedSameRunBitForBit) {
  const sim::World world = smallRoom();
  SimMissionConfig config = exactConfig();
  config.robots = 2;
  config.camera.disparity_sigma_px = 0.25;  // noise on
  config.odometry = sim::OdometryConfig{};
  const SimMissionResult a = runSimMission(world, config), b = runSimMission(world, config);
  for (std::size_t r = 0; r < 2; ++r) {
    ASSERT_EQ(a.robots[r].true_trajectory.size(), b.robots[r].true_trajectory.size());
    for (std::size_t i = 0; i < a.robots[r].true_trajectory.size(); ++i) {
      ASSERT_EQ(a.robots[r].true_trajectory[i].T_world_robot.matrix(),
                b.robots[r].true_trajectory[i].T_world_robot.matrix());
      ASSERT_EQ(a.robots[r].estimated_trajectory[i].T_world_robot.matrix(),
                b.robots[r].estimated_trajectory[i].T_world_robot.matrix());
    }
  }
  ASSERT_EQ(a.saved.size(), b.saved.size());
  for (std::size_t i = 0; i < a.saved.size(); ++i)
    EXPECT_EQ(a.saved[i].depth.depth_m, b.saved[i].depth.depth_m);
}

TEST(SimMission, RouteThroughAWallOrARobotInsideGeometryIsRefused) {
  sim::World world = smallRoom();
  world.routes[0].waypoints_world[1] = Eigen::Vector2d(6.5, 2.5);  // leg 1 now hits the pillar
  try {
    (void)runSimMission(world, exactConfig());
    FAIL() << "accepted a route through the pillar";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("segment 1"), std::string::npos) << message;
    EXPECT_NE(message.find("pillar"), std::string::npos) << message;
  }
  world = smallRoom();
  world.robot_starts[0].position_world = Vec3d(4.1, 2.5, 0.0);  // inside the pillar
  EXPECT_THROW((void)runSimMission(world, exactConfig()), InputError);
  SimMissionConfig config = exactConfig();
  config.route = "figure_eight";
  EXPECT_THROW((void)runSimMission(smallRoom(), config), InputError);
}

TEST(MapAccuracy, MatchesAKnownOffsetAndCoverage) {
  sim::WorldMesh plane = sim::boxMesh(Vec3d(0, 0, -1), Vec3d(4, 4, 0), "slab");
  TriangleMesh mesh;  // vertices 2 cm above the slab's top face, over half of it
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 40; ++j) mesh.vertices.emplace_back(0.5 + 0.05 * i, 0.5 + 0.05 * j, 0.02f);
  std::vector<Vec3d> seen;  // the top face seen over twice that area
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) seen.emplace_back(0.5 + 0.05 * i, 0.5 + 0.05 * j, 0.0);
  const MapAccuracy a = mapAccuracy(mesh, plane, seen, 0.05);
  EXPECT_NEAR(a.mean_error_m, 0.02, 1e-6);
  EXPECT_NEAR(a.median_error_m, 0.02, 1e-6);
  EXPECT_NEAR(a.completeness, 0.5, 1e-9);  // the next column is 5.4 cm from the nearest vertex
}

// The paper's double loop (Section V-B) in the small room: lap-2 patches are aligned to
// lap-1 patches, and the end of the corrected trajectory is closer to the truth.
TEST(SimMission, AligningTheSecondLapCorrectsTheDrift) {
  const sim::World world = smallRoom();
  SimMissionConfig config = exactConfig();
  config.laps = 2;
  config.odometry = sim::OdometryConfig{};
  config.odometry.drift_percent = 0.0;  // heading drift, which grows from lap to lap
  config.odometry.yaw_walk_deg_per_sqrt_m = 0.5;
  config.seed = 2;
  config.align_patches = true;
  config.align_mode = align::AlignMode::kSynchronous;
  const SimMissionResult result = runSimMission(world, config);
  const RobotRun& run = result.robots[0];
  const AlignmentSummary summary = summarizeAlignments(run.alignments);
  EXPECT_EQ(summary.patches, run.map->privateMap().size() + summary.fused);
  EXPECT_GT(summary.corrected + summary.fused, 2u);
  // Over the second lap (where the map has references), the corrected poses are closer to
  // the truth. (At the very end the odometry's scale error cancels on the closed loop, while
  // the corrected pose keeps the error of the first lap's patch it was aligned to.)
  ASSERT_EQ(run.corrected_trajectory.size(), run.estimated_trajectory.size());
  const std::size_t half = run.true_trajectory.size() / 2;
  const auto lap2 = [&](const std::vector<StampedPose>& poses) {
    return trajectoryError(
        std::vector<StampedPose>(run.true_trajectory.begin() + half, run.true_trajectory.end()),
        std::vector<StampedPose>(poses.begin() + half, poses.end()));
  };
  const double odometry_rmse = lap2(run.estimated_trajectory).rmse_m;
  const double corrected_rmse = lap2(run.corrected_trajectory).rmse_m;
  EXPECT_GT(odometry_rmse, 0.05);
  EXPECT_LT(corrected_rmse, 0.7 * odometry_rmse) << odometry_rmse;

  // The same mission in the background gives the same alignments.
  config.align_mode = align::AlignMode::kBackground;
  const SimMissionResult background = runSimMission(world, config);
  ASSERT_EQ(background.robots[0].alignments.size(), run.alignments.size());
  for (std::size_t k = 0; k < run.alignments.size(); ++k)
    EXPECT_EQ(background.robots[0].alignments[k].T_world_patch_after.matrix(),
              run.alignments[k].T_world_patch_after.matrix());
}

// The paper's co-localization (Section V-A): two robots start in their own frames and join
// the common frame when they see the marker; with exact sensing, their maps and trajectories
// are then those of the world, and each holds the other's patches.
TEST(SimMission, RobotsInTheirOwnFramesJoinTheCommonFrameAtTheLandmark) {
  sim::World world = smallRoom();
  Transform T_world_tag = Transform::Identity();
  T_world_tag.translation() = Vec3d(7.9, 1.2, 0.45);  // ahead of the loop's east-bound leg
  world.landmarks = {{"tag", T_world_tag}};
  SimMissionConfig config = exactConfig();
  config.robots = 2;
  config.start_in_own_frames = true;
  config.share_patches = true;
  config.landmark_sensor.translation_sigma_m = config.landmark_sensor.translation_sigma_per_m = 0;
  config.landmark_sensor.rotation_sigma_rad = config.landmark_sensor.rotation_sigma_per_m = 0;
  const SimMissionResult result = runSimMission(world, config);
  for (std::size_t r = 0; r < 2; ++r) {
    const RobotRun& run = result.robots[r];
    ASSERT_TRUE(run.colocalized_at_s.has_value()) << run.name;
    EXPECT_GT(*run.colocalized_at_s, 0.0);
    EXPECT_LT(run.trajectory.rmse_m, 1e-6) << run.name;  // re-expressed from the start
    EXPECT_LT(run.accuracy.mean_error_m, 0.01) << run.name;
    const RobotRun& other = result.robots[1 - r];
    std::size_t shared = 0;
    for (const auto& [key, patch] : other.map->privateMap().patches()) {
      const manifold::Patch* copy = run.map->publicMap().find(key);
      ASSERT_NE(copy, nullptr) << run.name << " lacks patch " << key.patch;
      EXPECT_TRUE(copy->T_world_patch.isApprox(patch->T_world_patch, 1e-12));
      ++shared;
    }
    EXPECT_GT(shared, 2u);
  }
  // Without a landmark the mission is refused.
  world.landmarks.clear();
  EXPECT_THROW((void)runSimMission(world, config), InputError);
}

}  // namespace
}  // namespace hobos::mission
