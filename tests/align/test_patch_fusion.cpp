// Fusion of a patch into another by Eq. (3) and Eq. (1): into an identical patch (distances
// unchanged, weights added), across different poses (values agree with the analytic SDF,
// and nothing of the source is lost), and the weight cap.

#include <gtest/gtest.h>

#include <cmath>

#include "hobos/align/patch_fusion.h"
#include "hobos/tsdf/interpolation.h"
#include "query/query_scene.h"

namespace hobos::align {
namespace {

constexpr float kVoxel = 0.05f, kTruncation = 0.3f;

Aabb box(const Vec3d& lo, const Vec3d& hi) {
  Aabb b;
  b.min = lo;
  b.max = hi;
  return b;
}

Transform rotatedPose() {
  Transform T = Transform::Identity();
  T.linear() = (Eigen::AngleAxisd(0.5, Vec3d::UnitZ()) * Eigen::AngleAxisd(0.2, Vec3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Vec3d(0.013, 0.31, -0.07);
  return T;
}

TEST(PatchFusionTest, IntoAnIdenticalPatchKeepsDistancesAndAddsWeights) {
  const sim::AnalyticScene scene = test::sphereAndWall();
  const Aabb region = box(Vec3d(-1.0, -1.0, -0.6), Vec3d(1.4, 1.0, 0.6));
  auto target = test::analyticPatch(scene, {1, 0}, rotatedPose(), region, kVoxel, kTruncation);
  const auto source =
      test::analyticPatch(scene, {2, 0}, rotatedPose(), region, kVoxel, kTruncation);
  const auto before = std::make_unique<manifold::Patch>(*target);
  const FusionStats stats = fusePatch(*source, *target);
  EXPECT_EQ(stats.voxels_added, 0U);
  EXPECT_EQ(stats.blocks_added, 0U);
  EXPECT_EQ(stats.voxels_fused, stats.source_voxels);
  std::size_t checked = 0;
  for (const auto& [index, block] : before->tsdf.blocks()) {
    const tsdf::Block* fused = target->tsdf.findBlock(index);
    ASSERT_NE(fused, nullptr);
    for (int i = 0; i < tsdf::kVoxelsPerBlock; ++i) {
      const tsdf::Voxel& a = block->voxels[i];
      const tsdf::Voxel& b = fused->voxels[i];
      if (a.weight <= 0.0f) {
        EXPECT_EQ(b.weight, 0.0f);
        continue;
      }
      EXPECT_NEAR(b.distance_m, a.distance_m, 1e-6f);
      EXPECT_FLOAT_EQ(b.weight, 2.0f * a.weight);
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000U);
}

TEST(PatchFusionTest, AcrossPosesMatchesTheSceneAndLosesNothing) {
  const sim::AnalyticScene scene = test::sphereAndWall();
  // The target covers x < 0.2 at the identity; the source x > -0.2 at another pose.
  auto target =
      test::analyticPatch(scene, {1, 0}, Transform::Identity(),
                          box(Vec3d(-1.2, -1.0, -0.6), Vec3d(0.2, 1.0, 0.6)), kVoxel, kTruncation);
  const auto source =
      test::analyticPatch(scene, {2, 0}, rotatedPose(),
                          box(Vec3d(-0.2, -1.0, -0.6), Vec3d(1.4, 1.0, 0.6)), kVoxel, kTruncation);
  const FusionStats stats = fusePatch(*source, *target);
  EXPECT_GT(stats.voxels_fused, 1000U);  // the overlap, x in [-0.2, 0.2]
  EXPECT_GT(stats.voxels_added, 10000U);
  EXPECT_GT(stats.blocks_added, 10U);
  // Every observed target voxel agrees with the clamped analytic SDF: trilinear interpolation
  // of a linear field is exact and the sphere's curvature costs millimetres; at the source's
  // edges, the renormalized corners are up to a voxel's diagonal away.
  double worst = 0.0, sum = 0.0;
  std::size_t count = 0;
  for (const auto& [index, block] : target->tsdf.blocks())
    for (int i = 0; i < tsdf::kVoxelsPerBlock; ++i) {
      const tsdf::Voxel& v = block->voxels[i];
      if (v.weight <= 0.0f) continue;
      const Vec3d c = target->tsdf.voxelCenter(tsdf::globalVoxelIndex(index, i));
      const double d =
          std::clamp(scene.signedDistance(c), -double(kTruncation), double(kTruncation));
      worst = std::max(worst, std::abs(double(v.distance_m) - d));
      sum += std::abs(double(v.distance_m) - d);
      ++count;
    }
  EXPECT_LT(worst, std::sqrt(3.0) * kVoxel);
  EXPECT_LT(sum / double(count), 0.05 * kVoxel);
  // Nothing of the source is lost: at every observed source voxel centre the target has a
  // value, within a voxel of the source's.
  std::size_t missing = 0, compared = 0;
  for (const auto& [index, block] : source->tsdf.blocks())
    for (int i = 0; i < tsdf::kVoxelsPerBlock; ++i) {
      const tsdf::Voxel& v = block->voxels[i];
      if (v.weight <= 0.0f) continue;
      const Vec3d c_world =
          source->T_world_patch * source->tsdf.voxelCenter(tsdf::globalVoxelIndex(index, i));
      const auto s = tsdf::nearestVoxel(target->tsdf, target->T_world_patch.inverse() * c_world);
      ++compared;
      if (!s) {
        ++missing;
        continue;
      }
      EXPECT_NEAR(s->distance_m, v.distance_m, kVoxel);
    }
  EXPECT_EQ(missing, 0U) << "of " << compared;
  // The target's box grew to hold the source.
  EXPECT_GT(target->bounds_patch.max.x(), 1.2);
}

TEST(PatchFusionTest, WeightsAreCapped) {
  const sim::AnalyticScene scene = test::sphereAndWall();
  const Aabb region = box(Vec3d(-0.5, -0.5, -0.3), Vec3d(0.5, 0.5, 0.3));
  auto target =
      test::analyticPatch(scene, {1, 0}, Transform::Identity(), region, kVoxel, kTruncation);
  const auto source =
      test::analyticPatch(scene, {2, 0}, Transform::Identity(), region, kVoxel, kTruncation);
  FusionConfig config;
  config.max_weight = 1.5f;
  (void)fusePatch(*source, *target, config);
  for (const auto& [index, block] : target->tsdf.blocks())
    for (const tsdf::Voxel& v : block->voxels)
      if (v.weight > 0.0f) {
        EXPECT_FLOAT_EQ(v.weight, 1.5f);
      }
}

}  // namespace
}  // namespace hobos::align
