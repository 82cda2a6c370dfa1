#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <vector>

#include "align/align_scenes.h"
#include "hobos/align/surface_samples.h"
#include "support/scenes.h"

namespace hobos::align {
namespace {

constexpr double kVoxel = 0.05;  // analyticSamples' voxel size
constexpr double kDeg = M_PI / 180.0;

const Vec3d kSphereCenter(0.03, -0.02, 0.01);  // test::sphereScene()

double angleRad(const Vec3d& a, const Vec3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

// Central-difference gradient of the analytic SDF.
Vec3d sdfGradient(const sim::AnalyticScene& scene, const Vec3d& p, double h = 1e-4) {
  Vec3d g;
  for (int k = 0; k < 3; ++k) {
    Vec3d e = Vec3d::Zero();
    e[k] = h;
    g[k] = (scene.signedDistance(p + e) - scene.signedDistance(p - e)) / (2.0 * h);
  }
  return g;
}

// Points as sortable arrays, for comparing clouds as sets.
std::vector<std::array<double, 3>> sortedPoints(const PointCloud& cloud) {
  std::vector<std::array<double, 3>> out;
  for (const Vec3d& p : cloud.points) out.push_back({p.x(), p.y(), p.z()});
  std::sort(out.begin(), out.end());
  return out;
}

PointCloud subsetWhere(const PointCloud& cloud, const std::function<bool(const Vec3d&)>& keep) {
  PointCloud out;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (keep(cloud.points[i])) {
      out.points.push_back(cloud.points[i]);
      out.normals.push_back(cloud.normals[i]);
    }
  return out;
}

Aabb sphereRegion() { return test::box(Vec3d::Constant(-0.8), Vec3d::Constant(0.8)); }

TEST(SurfaceSamplesTest, SphereSamplesLieOnTheSurfaceWithItsNormals) {
  const sim::AnalyticScene scene = test::sphereScene();
  const PointCloud samples = test::analyticSamples(scene, Transform::Identity(), sphereRegion());
  // About the sphere's area over the area per vertex (~ voxel^2 / 1.5).
  ASSERT_GT(samples.size(), 1500u);
  ASSERT_EQ(samples.normals.size(), samples.size());
  double max_distance = 0.0, max_angle = 0.0, sum_angle = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    max_distance = std::max(max_distance, std::abs(scene.signedDistance(samples.points[i])));
    EXPECT_NEAR(samples.normals[i].norm(), 1.0, 1e-9);
    const double angle = angleRad(samples.normals[i], samples.points[i] - kSphereCenter);
    max_angle = std::max(max_angle, angle);
    sum_angle += angle;
  }
  // Measured: 0.6 mm, 4.7 degrees at most, 1.9 degrees on average.
  EXPECT_LT(max_distance, 0.5 * kVoxel);
  EXPECT_LT(max_distance, 0.1 * kVoxel);
  EXPECT_LT(max_angle, 6.0 * kDeg);
  EXPECT_LT(sum_angle / double(samples.size()), 2.5 * kDeg);
}

TEST(SurfaceSamplesTest, FurnishedRoomSamplesInARotatedPatch) {
  const sim::AnalyticScene scene = test::furnishedRoom();
  Transform T_world_patch = Transform::Identity();
  T_world_patch.linear() = Eigen::AngleAxisd(0.4, Vec3d(0.2, -0.3, 1.0).normalized()).matrix();
  T_world_patch.translation() = Vec3d(0.11, -0.27, 0.05);
  const PointCloud samples_patch = test::analyticSamples(scene, T_world_patch, test::roomRegion());
  ASSERT_GT(samples_patch.size(), 20000u);
  const PointCloud samples_world = transformed(samples_patch, T_world_patch);
  ASSERT_EQ(samples_world.size(), samples_patch.size());
  std::size_t on_faces = 0, agreeing = 0;
  double max_distance = 0.0, max_face_angle = 0.0;
  for (std::size_t i = 0; i < samples_world.size(); ++i) {
    const Vec3d& p = samples_world.points[i];
    EXPECT_NEAR(
        (samples_world.normals[i] - T_world_patch.linear() * samples_patch.normals[i]).norm(), 0.0,
        1e-12);
    max_distance = std::max(max_distance, std::abs(scene.signedDistance(p)));
    // Compared where the gradient is defined and constant over the marching-cubes stencil:
    // unit length, and the same 1.5 voxels away along the surface in four directions (vertex
    // normals next to an edge blend the triangles of both faces).
    const Vec3d g = sdfGradient(scene, p);
    if (std::abs(g.norm() - 1.0) > 1e-3) continue;
    const Vec3d u = g.unitOrthogonal(), v = g.cross(u).normalized();
    bool flat = true;
    for (const Vec3d& step : {Vec3d(u), Vec3d(-u), Vec3d(v), Vec3d(-v)})
      flat = flat && angleRad(g, sdfGradient(scene, p + 1.5 * kVoxel * step)) < 1e-3;
    if (!flat) continue;
    ++on_faces;
    const double angle = angleRad(samples_world.normals[i], g);
    max_face_angle = std::max(max_face_angle, angle);
    agreeing += angle < 1.0 * kDeg;
  }
  EXPECT_LT(max_distance, 0.5 * kVoxel);
  EXPECT_GT(on_faces, samples_world.size() / 2);
  // Measured: 99.6% within 1 degree (the rest are within a voxel or two of an edge the
  // four probes missed).
  EXPECT_GT(double(agreeing), 0.99 * double(on_faces));
  EXPECT_LT(max_face_angle, 30.0 * kDeg);
}

TEST(SurfaceSamplesTest, BoxSamplesAreTheFullSamplesInTheBox) {
  const sim::AnalyticScene scene = test::furnishedRoom();
  const auto patch =
      test::analyticPatch(scene, {1, 0}, Transform::Identity(), test::roomRegion(), 0.05f, 0.3f);
  const PointCloud all = surfaceSamples(*patch);
  // A box that cuts blocks, walls, the table and the ball.
  const Aabb box = test::box(Vec3d(-0.73, -0.41, 0.33), Vec3d(1.91, 1.62, 1.37));
  const PointCloud inside = surfaceSamples(patch->tsdf, box);
  ASSERT_GT(inside.size(), 1000u);
  for (const Vec3d& p : inside.points) EXPECT_TRUE(box.contains(p));
  EXPECT_EQ(sortedPoints(inside),
            sortedPoints(subsetWhere(all, [&](const Vec3d& p) { return box.contains(p); })));
}

TEST(SurfaceSamplesTest, WorldBoxSamplesOfAMovedPatch) {
  const sim::AnalyticScene scene = test::furnishedRoom();
  Transform T_world_patch = Transform::Identity();
  T_world_patch.linear() = Eigen::AngleAxisd(-0.6, Vec3d::UnitZ()).matrix();
  T_world_patch.translation() = Vec3d(0.3, 0.1, 0.0);
  const auto patch =
      test::analyticPatch(scene, {1, 0}, T_world_patch, test::roomRegion(), 0.05f, 0.3f);
  const PointCloud all_patch = surfaceSamples(*patch);
  const Aabb box_world = test::box(Vec3d(-2.5, -0.2, -1.0), Vec3d(0.4, 2.0, 1.0));
  const PointCloud inside_patch = surfaceSamplesInWorldBox(*patch, box_world);
  ASSERT_GT(inside_patch.size(), 1000u);
  for (const Vec3d& p : inside_patch.points) EXPECT_TRUE(box_world.contains(T_world_patch * p));
  EXPECT_EQ(sortedPoints(inside_patch), sortedPoints(subsetWhere(all_patch, [&](const Vec3d& p) {
              return box_world.contains(T_world_patch * p);
            })));
  // An unbounded world box keeps everything.
  Aabb everything;
  everything.min = Vec3d::Constant(-std::numeric_limits<double>::infinity());
  everything.max = Vec3d::Constant(std::numeric_limits<double>::infinity());
  EXPECT_EQ(surfaceSamplesInWorldBox(*patch, everything).size(), all_patch.size());
}

TEST(SurfaceSamplesTest, EmptyInputsGiveNoSamples) {
  const tsdf::TsdfLayer empty_layer(0.05f);
  EXPECT_TRUE(surfaceSamples(empty_layer).empty());
  const auto patch = test::analyticPatch(test::sphereScene(), {1, 0}, Transform::Identity(),
                                         sphereRegion(), 0.05f, 0.3f);
  EXPECT_TRUE(surfaceSamples(patch->tsdf, Aabb{}).empty());  // empty box
  Aabb nan_box = test::box(Vec3d::Constant(-1.0), Vec3d::Constant(1.0));
  nan_box.max.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(surfaceSamples(patch->tsdf, nan_box).empty());
  EXPECT_TRUE(surfaceSamplesInWorldBox(*patch, nan_box).empty());
  // A box away from the surface.
  EXPECT_TRUE(
      surfaceSamples(patch->tsdf, test::box(Vec3d::Constant(-0.1), Vec3d::Constant(0.1))).empty());
}

TEST(SurfaceSamplesTest, DownsamplingKeepsTheVertexNearestEachCellMean) {
  const sim::AnalyticScene scene = test::sphereScene();
  const PointCloud all = test::analyticSamples(scene, Transform::Identity(), sphereRegion());
  const double cell_m = 0.1;
  SurfaceSamplingConfig config;
  config.downsample_cell_m = cell_m;
  const PointCloud down =
      test::analyticSamples(scene, Transform::Identity(), sphereRegion(), config);
  ASSERT_EQ(down.normals.size(), down.size());

  // Reference: cells by brute force.
  auto cellOf = [&](const Vec3d& p) {
    const Vec3i c = (p / cell_m).array().floor().cast<int>();
    return std::array<int, 3>{c.x(), c.y(), c.z()};
  };
  std::map<std::array<int, 3>, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < all.size(); ++i) cells[cellOf(all.points[i])].push_back(i);
  ASSERT_EQ(down.size(), cells.size());
  std::map<std::array<int, 3>, int> seen;
  for (std::size_t k = 0; k < down.size(); ++k) {
    const auto key = cellOf(down.points[k]);
    ASSERT_EQ(++seen[key], 1) << "two points in one cell";
    const std::vector<std::size_t>& members = cells.at(key);
    Vec3d mean = Vec3d::Zero();
    for (std::size_t i : members) mean += all.points[i];
    mean /= double(members.size());
    std::size_t best = members.front();
    for (std::size_t i : members)
      if ((all.points[i] - mean).squaredNorm() < (all.points[best] - mean).squaredNorm()) best = i;
    EXPECT_EQ(down.points[k], all.points[best]);
    EXPECT_EQ(down.normals[k], all.normals[best]);
  }
  // Still on the sphere.
  for (const Vec3d& p : down.points) EXPECT_LT(std::abs(scene.signedDistance(p)), 0.5 * kVoxel);
}

TEST(SurfaceSamplesTest, DownsamplingDropsNonFinitePointsAndKeepsNormalFreeClouds) {
  PointCloud cloud;
  cloud.points = {Vec3d(0.01, 0.01, 0.01), Vec3d(0.02, 0.03, 0.01),
                  Vec3d(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0), Vec3d(0.51, 0.0, 0.0),
                  Vec3d(1e12, 0.0, 0.0)};
  const PointCloud down = voxelDownsample(cloud, 0.1);
  ASSERT_EQ(down.size(), 2u);  // the NaN and the point beyond 1e9 cells are dropped
  EXPECT_TRUE(down.normals.empty());
  EXPECT_EQ(down.points[1], Vec3d(0.51, 0.0, 0.0));
  EXPECT_THROW((void)voxelDownsample(cloud, 0.0), std::invalid_argument);
  EXPECT_THROW((void)voxelDownsample(cloud, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
}

TEST(SurfaceSamplesTest, InvalidConfigIsRejected) {
  std::string error;
  EXPECT_TRUE(SurfaceSamplingConfig{}.isValid(&error));
  SurfaceSamplingConfig bad;
  bad.downsample_cell_m = -0.1;
  EXPECT_FALSE(bad.isValid(&error));
  EXPECT_NE(error.find("downsample_cell_m"), std::string::npos) << error;
  const tsdf::TsdfLayer layer(0.05f);
  EXPECT_THROW((void)surfaceSamples(layer, bad), std::invalid_argument);
  bad = {};
  bad.min_weight = 0.0f;
  EXPECT_FALSE(bad.isValid(&error));
  EXPECT_NE(error.find("min_weight"), std::string::npos) << error;
  bad = {};
  bad.num_threads = -1;
  EXPECT_FALSE(bad.isValid(nullptr));
  EXPECT_THROW((void)surfaceSamples(layer, Aabb{}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace hobos::align
