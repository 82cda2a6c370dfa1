#include <gtest/gtest.h>

#include <algorithm>

#include "hobos/core/error.h"
#include "hobos/manifold/manifold_map.h"
#include "hobos/tsdf/marching_cubes.h"
#include "support/scenes.h"

namespace hobos::manifold {
namespace {

// A 10 m x 4 m x 3 m room with a box; the camera slides along x looking at the +y wall.
sim::AnalyticScene roomScene() {
  sim::AnalyticScene scene;
  scene.add(sim::Room{Vec3d(-1, -2, 0), Vec3d(9, 2, 3)});
  scene.add(sim::Box{Vec3d(2.0, 1.0, 0.0), Vec3d(2.6, 1.6, 1.0)});
  return scene;
}

Transform slidingPose(double x_m, double yaw_rad = 0.0) {
  const Vec3d eye(x_m, 0.0, 1.5);
  return sim::lookAt(eye, eye + Vec3d(-std::sin(yaw_rad), std::cos(yaw_rad), 0.0));
}

PrivateMapConfig testConfig() {
  PrivateMapConfig config;
  config.voxel_size_m = 0.05f;
  config.integrator.truncation_m = 0.2f;
  return config;
}

struct Fixture : ::testing::Test {
  FrameResult integrate(ManifoldMap& map, const Transform& T_world_sensor, double t = 0.0) {
    const DepthImage depth = scene.renderDepth(K, T_world_sensor);
    return map.privateMap().integrate(DepthFrame{depth, K, T_world_sensor, t});
  }
  sim::AnalyticScene scene = roomScene();
  PinholeIntrinsics K = test::smallCamera(80, 60);
};

using PrivateManager = Fixture;

TEST_F(PrivateManager, NewPatchAfterThreeMetresWithThePoseOfItsFirstFrame) {
  ManifoldMap map(7, testConfig());
  std::vector<PatchKey> keys;
  for (int i = 0; i <= 20; ++i) {
    const FrameResult r = integrate(map, slidingPose(0.25 * i), i);
    keys.push_back(r.patch);
    EXPECT_EQ(r.terminated.has_value(), i == 13) << i;  // 13 * 0.25 m > 3 m
  }
  EXPECT_EQ(keys.front(), (PatchKey{7, 0}));
  EXPECT_EQ(keys.back(), (PatchKey{7, 1}));
  const Patch* second = map.privateMap().find({7, 1});
  ASSERT_NE(second, nullptr);
  EXPECT_TRUE(second->T_world_patch.isApprox(slidingPose(0.25 * 13)));  // T_W<-i = T_W<-DM
  EXPECT_TRUE(second->active);
  EXPECT_FALSE(map.privateMap().find({7, 0})->active);
  EXPECT_EQ(map.privateMap().find({7, 0})->lifetime.frames, 13u);
}

TEST_F(PrivateManager, NewPatchAfterNinetyDegreesOrNFrames) {
  ManifoldMap map(1, testConfig());
  int terminations = 0;
  for (int i = 0; i <= 12; ++i)  // 10 degrees per frame
    terminations +=
        integrate(map, slidingPose(1.0, i * 10.0 * M_PI / 180.0)).terminated.has_value();
  EXPECT_EQ(terminations, 1);  // at 100 degrees
  EXPECT_EQ(map.privateMap().find({1, 1})->lifetime.frames, 3u);

  PrivateMapConfig config = testConfig();
  config.lifetime.max_frames = 4;
  ManifoldMap by_frames(1, config);
  for (int i = 0; i < 10; ++i) integrate(by_frames, slidingPose(0.0));
  EXPECT_EQ(by_frames.privateMap().size(), 3u);  // 4 + 4 + 2 frames
}

TEST_F(PrivateManager, PatchFrameFollowsEquationTwo) {
  // The TSDF of each patch is in its own frame: through its pose it must sit on the walls.
  ManifoldMap map(0, testConfig());
  for (int i = 0; i <= 16; ++i) integrate(map, slidingPose(0.25 * i));
  ASSERT_EQ(map.privateMap().size(), 2u);
  std::vector<double> errors_m;
  for (const auto& [key, patch] : map.privateMap().patches()) {
    const TriangleMesh mesh = worldMesh(*patch);
    ASSERT_FALSE(mesh.empty());
    for (const Vec3f& v : mesh.vertices) {
      errors_m.push_back(std::abs(scene.signedDistance(v.cast<double>())));
      EXPECT_LE(errors_m.back(), 0.05);  // a voxel, reached only at the box's edges
    }
  }
  ASSERT_GT(errors_m.size(), 1000u);
  std::sort(errors_m.begin(), errors_m.end());
  EXPECT_LT(errors_m[errors_m.size() / 2], 0.005);
  EXPECT_LT(errors_m[errors_m.size() * 95 / 100], 0.02);
  // On the wall y = 2 in front of the first pose, the map's distance is ~0 and ~0.1 m in front.
  const auto on_wall = map.sample(Vec3d(0.5, 2.0, 1.5));
  const auto in_front = map.sample(Vec3d(0.5, 1.9, 1.5));
  ASSERT_TRUE(on_wall && in_front);
  EXPECT_NEAR(on_wall->distance_m, 0.0, 0.01);
  EXPECT_NEAR(in_front->distance_m, 0.1, 0.02);
}

TEST_F(PrivateManager, MovingATerminatedPatchMovesOnlyItsMeshAndQueries) {
  ManifoldMap map(0, testConfig());
  for (int i = 0; i <= 16; ++i) integrate(map, slidingPose(0.25 * i));
  const PatchKey old_key{0, 0}, active_key{0, 1};
  const TriangleMesh old_before = worldMesh(*map.privateMap().find(old_key));
  const TriangleMesh active_before = worldMesh(*map.privateMap().find(active_key));
  const Vec3d probe(0.5, 1.9, 1.5);
  const float distance_before =
      tsdf::interpolate(map.privateMap().find(old_key)->tsdf,
                        map.privateMap().find(old_key)->T_world_patch.inverse() * probe)
          ->distance_m;

  Transform shift = Transform::Identity();
  shift.translation() = Vec3d(0.0, 0.0, 0.3);
  shift.rotate(Eigen::AngleAxisd(0.05, Vec3d::UnitZ()));
  const Transform moved = shift * map.privateMap().find(old_key)->T_world_patch;
  EXPECT_FALSE(map.privateMap().movePatch(active_key, moved));  // active: fixed
  ASSERT_TRUE(map.privateMap().movePatch(old_key, moved));

  const TriangleMesh old_after = worldMesh(*map.privateMap().find(old_key));
  ASSERT_EQ(old_after.vertices.size(), old_before.vertices.size());
  for (std::size_t i = 0; i < old_after.vertices.size(); ++i)
    EXPECT_LT((old_after.vertices[i].cast<double>() - shift * old_before.vertices[i].cast<double>())
                  .norm(),
              1e-5);
  const TriangleMesh active_after = worldMesh(*map.privateMap().find(active_key));
  ASSERT_EQ(active_after.vertices.size(), active_before.vertices.size());
  for (std::size_t i = 0; i < active_after.vertices.size(); ++i)
    EXPECT_EQ(active_after.vertices[i], active_before.vertices[i]);
  // The query at the moved point gives what the old point gave.
  const Patch& old_patch = *map.privateMap().find(old_key);
  const auto moved_sample =
      tsdf::interpolate(old_patch.tsdf, old_patch.T_world_patch.inverse() * (shift * probe));
  ASSERT_TRUE(moved_sample.has_value());
  EXPECT_NEAR(moved_sample->distance_m, distance_before, 1e-5);
}

TEST_F(PrivateManager, TerminationFiltersByWeight) {
  PrivateMapConfig config = testConfig();
  config.filter_min_weight = 1e9f;  // everything is too light
  ManifoldMap map(0, config);
  integrate(map, slidingPose(0.0));
  EXPECT_GT(map.privateMap().find({0, 0})->tsdf.numBlocks(), 0u);
  const auto event = map.privateMap().terminateActive();
  ASSERT_TRUE(event.has_value());
  EXPECT_GT(event->filtered.removed_voxels, 0u);
  EXPECT_EQ(map.privateMap().find({0, 0})->tsdf.numBlocks(), 0u);
  EXPECT_FALSE(map.privateMap().terminateActive().has_value());
}

using PublicManager = Fixture;

TEST_F(PublicManager, NewKeyCreatesKnownKeyUpdatesAndWeightsCombine) {
  ManifoldMap robot_a(1, testConfig()), robot_b(2, testConfig());
  integrate(robot_a, slidingPose(0.0));
  const Patch& patch_a = *robot_a.privateMap().find({1, 0});
  const auto first = encodePatchUpdate(makePatchUpdate(patch_a, 0));
  robot_b.publicMap().apply(first, "from robot 1");
  ASSERT_EQ(robot_b.publicMap().size(), 1u);
  const std::uint64_t sent = patch_a.tsdf.generation();

  // Turned 50 degrees, the camera sees mostly new wall: only the blocks it touched travel.
  integrate(robot_a, slidingPose(0.0, 50.0 * M_PI / 180.0));
  const PatchUpdate delta = makePatchUpdate(patch_a, sent);
  const PatchUpdate full = makePatchUpdate(patch_a, 0);
  const std::size_t untouched = full.delta.blocks.size() - delta.delta.blocks.size();
  EXPECT_GT(untouched, full.delta.blocks.size() / 4) << full.delta.blocks.size();
  const auto second = encodePatchUpdate(delta);
  EXPECT_LT(second.size(), encodePatchUpdate(full).size());
  robot_b.publicMap().apply(second, "from robot 1");
  ASSERT_EQ(robot_b.publicMap().size(), 1u);
  const Patch& copy = *robot_b.publicMap().find({1, 0});
  EXPECT_EQ(copy.tsdf.numObservedVoxels(), patch_a.tsdf.numObservedVoxels());
  EXPECT_TRUE(copy.T_world_patch.isApprox(patch_a.T_world_patch));

  // Robot 2 maps the same wall itself: the union query is the weighted mean of both.
  integrate(robot_b, slidingPose(0.1));
  const Vec3d p(0.3, 1.93, 1.4);
  const Patch& own = *robot_b.privateMap().find({2, 0});
  const auto a = tsdf::interpolate(copy.tsdf, copy.T_world_patch.inverse() * p);
  const auto b = tsdf::interpolate(own.tsdf, own.T_world_patch.inverse() * p);
  const auto both = robot_b.sample(p);
  ASSERT_TRUE(a && b && both);
  EXPECT_NEAR(both->weight, a->weight + b->weight, 1e-5);
  EXPECT_NEAR(both->distance_m,
              (a->weight * a->distance_m + b->weight * b->distance_m) / (a->weight + b->weight),
              1e-6);
  const TriangleMesh mesh = robot_b.mesh();
  bool has_both_colours = false;
  for (const Rgb8& c : mesh.colors)
    if (c.r == robotColor(1).r && c.g == robotColor(1).g) has_both_colours = true;
  EXPECT_TRUE(has_both_colours);
}

TEST_F(PublicManager, DamagedUpdateChangesNothing) {
  ManifoldMap robot_a(1, testConfig()), robot_b(2, testConfig());
  integrate(robot_a, slidingPose(0.0));
  auto bytes = encodePatchUpdate(makePatchUpdate(*robot_a.privateMap().find({1, 0}), 0));
  bytes[20] ^= 0x40;  // inside the pose
  EXPECT_THROW(robot_b.publicMap().apply(bytes, "from robot 1"), InputError);
  EXPECT_EQ(robot_b.publicMap().size(), 0u);
  bytes[20] ^= 0x40;
  bytes.resize(bytes.size() - 5);
  EXPECT_THROW(robot_b.publicMap().apply(bytes, "from robot 1"), InputError);
  EXPECT_EQ(robot_b.publicMap().size(), 0u);
}

}  // namespace
}  // namespace hobos::manifold
