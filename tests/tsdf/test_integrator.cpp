#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "hobos/tsdf/integrator.h"
#include "support/scenes.h"

namespace hobos::tsdf {
namespace {

TEST(Eq1, FusesValueByValue) {
  Voxel voxel;
  const float d[] = {0.1f, -0.05f, 0.2f, 0.0f};
  const float w[] = {1.0f, 0.5f, 2.0f, 0.25f};
  double D = 0.0, W = 0.0;  // direct computation of Eq. (1)
  for (int i = 0; i < 4; ++i) {
    fuseMeasurement(voxel, d[i], w[i], 0.0f);
    D = (D * W + double(d[i]) * w[i]) / (W + w[i]);
    W += w[i];
    EXPECT_NEAR(voxel.distance_m, D, 1e-7);
    EXPECT_NEAR(voxel.weight, W, 1e-7);
  }
  fuseMeasurement(voxel, 0.0f, 10.0f, 5.0f);
  EXPECT_FLOAT_EQ(voxel.weight, 5.0f);  // capped when a cap is set
}

TEST(Weight, QuadraticDecayAndConstant) {
  const float trunc = 0.5f, eps = 0.05f;
  for (float depth : {0.6f, 1.0f, 2.5f, 4.9f}) {
    EXPECT_FLOAT_EQ(measurementWeight(WeightMode::kQuadraticDecay, trunc, eps, depth, 0.3f),
                    1.0f / (depth * depth));
    EXPECT_FLOAT_EQ(measurementWeight(WeightMode::kQuadraticDecay, trunc, eps, depth, -eps),
                    1.0f / (depth * depth));
    // Linear drop-off behind the surface: half-way between -eps and -trunc gives half.
    const float mid = -(eps + trunc) / 2.0f;
    EXPECT_NEAR(measurementWeight(WeightMode::kQuadraticDecay, trunc, eps, depth, mid),
                0.5f / (depth * depth), 1e-6f);
    EXPECT_FLOAT_EQ(measurementWeight(WeightMode::kQuadraticDecay, trunc, eps, depth, -trunc),
                    0.0f);
    EXPECT_FLOAT_EQ(measurementWeight(WeightMode::kConstant, trunc, eps, depth, -0.4f), 1.0f);
  }
}

// Reference integration of one frame: every voxel of a box, projected in double precision.
struct ReferenceVoxel {
  VoxelIndex index;
  double distance_m, weight;
};

std::vector<ReferenceVoxel> referenceIntegration(const DepthImage& depth,
                                                 const PinholeIntrinsics& K,
                                                 const Transform& T_world_camera,
                                                 const IntegratorConfig& config, float voxel_m,
                                                 const Aabb& region) {
  std::vector<ReferenceVoxel> out;
  const Transform T_camera_world = T_world_camera.inverse();
  const VoxelIndex lo = (region.min / voxel_m).array().floor().cast<int>();
  const VoxelIndex hi = (region.max / voxel_m).array().ceil().cast<int>();
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Vec3d center = (Vec3d(x, y, z).array() + 0.5) * voxel_m;
        const Vec3d p = T_camera_world * center;
        if (p.z() < 1e-3) continue;
        const double u = K.fx_px * p.x() / p.z() + K.cx_px, v = K.fy_px * p.y() / p.z() + K.cy_px;
        const int ui = int(std::floor(u + 0.5)), vi = int(std::floor(v + 0.5));
        if (ui < 0 || vi < 0 || ui >= K.width_px || vi >= K.height_px) continue;
        const double z_m = depth.at(ui, vi);
        if (!(z_m >= config.min_range_m && z_m <= config.max_range_m)) continue;
        const double d = z_m - p.z();
        if (std::abs(d) > config.truncation_m) continue;
        double w = 1.0 / (z_m * z_m);
        if (d < -voxel_m) w *= (config.truncation_m + d) / (config.truncation_m - voxel_m);
        if (w <= 0.0) continue;
        out.push_back({VoxelIndex(x, y, z), d, w});
      }
  return out;
}

TEST(Integrator, MatchesBruteForceReferenceOnOneFrame) {
  const auto scene = test::sphereScene();
  const auto K = test::smallCamera(64, 48);
  const Transform T_world_camera = sim::lookAt(Vec3d(1.6, 0.7, 0.4), Vec3d::Zero());
  const DepthImage depth = scene.renderDepth(K, T_world_camera);
  IntegratorConfig config;
  config.truncation_m = 0.2f;
  config.min_range_m = 0.1f;
  config.max_incidence_rad = 0.0f;  // the reference integrates every pixel
  config.num_threads = 1;
  const float voxel = 0.04f;
  TsdfLayer layer(voxel);
  const auto stats = TsdfIntegrator(config).integrateDepth(layer, depth, K, T_world_camera);

  Aabb region;
  region.extend(Vec3d::Constant(-1.0));
  region.extend(Vec3d::Constant(2.0));
  const auto reference = referenceIntegration(depth, K, T_world_camera, config, voxel, region);
  ASSERT_GT(reference.size(), 1000u);
  std::size_t mismatched = 0;  // pixel-boundary rounding may differ between float and double
  for (const ReferenceVoxel& ref : reference) {
    const Voxel* voxel_ptr = layer.findVoxel(ref.index);
    if (!voxel_ptr || voxel_ptr->weight == 0.0f) {
      ++mismatched;
      continue;
    }

    if (std::abs(voxel_ptr->distance_m - ref.distance_m) > 1e-4 ||
        std::abs(voxel_ptr->weight - ref.weight) > 1e-5)
      ++mismatched;
  }
  EXPECT_LE(mismatched, reference.size() / 1000);
  EXPECT_NEAR(double(layer.numObservedVoxels()), double(reference.size()),
              reference.size() / 1000.0);
  EXPECT_EQ(stats.updated_voxels, layer.numObservedVoxels());
  // Only blocks that received a measurement are allocated.
  for (const auto& [index, block] : layer.blocks()) EXPECT_TRUE(block->anyObserved());
}

TEST(Integrator, FrontoParallelPlaneIsExactInTheBand) {
  sim::AnalyticScene scene;
  scene.add(sim::Plane{Vec3d(0, 0, -1), -2.0});  // the plane z = 2, free side towards z < 2
  const auto K = test::smallCamera();
  const Transform T_world_camera = Transform::Identity();  // looking along +z
  IntegratorConfig config;
  config.truncation_m = 0.3f;
  TsdfLayer layer(0.05f);
  TsdfIntegrator(config).integrateDepth(layer, scene.renderDepth(K, T_world_camera), K,
                                        T_world_camera);
  ASSERT_GT(layer.numObservedVoxels(), 1000u);
  for (const auto& [index, block] : layer.blocks())
    for (int i = 0; i < kVoxelsPerBlock; ++i) {
      const Voxel& v = block->voxels[i];
      if (v.weight == 0.0f) continue;
      const Vec3d center = layer.voxelCenter(globalVoxelIndex(index, i));
      EXPECT_NEAR(v.distance_m, scene.signedDistance(center), 1e-5);
      EXPECT_LE(std::abs(v.distance_m), config.truncation_m + 1e-6);
    }
}

TEST(Integrator, RejectsPixelsSeenAtGrazingIncidence) {
  const auto K = test::smallCamera(80, 60);
  for (double tilt_deg : {60.0, 80.0}) {
    // A wall through (0, 0, 2) whose normal is tilted from the optical axis by tilt_deg.
    const double tilt = tilt_deg * M_PI / 180.0;
    const Vec3d normal(std::sin(tilt), 0.0, -std::cos(tilt));
    sim::AnalyticScene scene;
    scene.add(sim::Plane{normal, normal.dot(Vec3d(0, 0, 2))});
    IntegratorConfig config;
    config.max_incidence_rad = 75.0 * M_PI / 180.0;
    TsdfLayer layer(0.05f);
    TsdfIntegrator(config).integrateDepth(layer, scene.renderDepth(K, Transform::Identity()), K,
                                          Transform::Identity());
    // The centre pixel sees the wall at exactly tilt_deg.
    const bool integrated = layer.findVoxel(VoxelIndex(0, 0, 39)) != nullptr;
    EXPECT_EQ(integrated, tilt_deg < 75.0) << tilt_deg;
  }
}

TEST(Integrator, IgnoresInvalidAndOutOfRangeDepth) {
  const auto K = test::smallCamera(32, 24);
  DepthImage depth(K.width_px, K.height_px);
  for (float& z : depth.depth_m) z = std::numeric_limits<float>::quiet_NaN();
  depth.at(3, 3) = 0.0f;
  depth.at(4, 4) = 0.3f;  // under min range
  depth.at(5, 5) = 7.0f;  // over max range
  depth.at(6, 6) = std::numeric_limits<float>::infinity();
  TsdfLayer layer(0.05f);
  const auto stats =
      TsdfIntegrator(IntegratorConfig{}).integrateDepth(layer, depth, K, Transform::Identity());
  EXPECT_EQ(layer.numBlocks(), 0u);
  EXPECT_EQ(stats.updated_voxels, 0u);
}

TEST(Integrator, ThreadsGiveTheSameLayerAsOneThread) {
  const auto scene = test::sphereScene();
  const auto K = test::smallCamera();
  IntegratorConfig one;
  one.truncation_m = 0.15f;
  one.num_threads = 1;
  IntegratorConfig many = one;
  many.num_threads = 2;
  TsdfLayer a(0.03f), b(0.03f);
  for (const Transform& T : test::orbit(6, 1.8)) {
    const DepthImage depth = scene.renderDepth(K, T);
    TsdfIntegrator(one).integrateDepth(a, depth, K, T);
    TsdfIntegrator(many).integrateDepth(b, depth, K, T);
  }
  ASSERT_EQ(a.numBlocks(), b.numBlocks());
  for (const auto& [index, block] : a.blocks()) {
    const Block* other = b.findBlock(index);
    ASSERT_NE(other, nullptr);
    for (int i = 0; i < kVoxelsPerBlock; ++i) {
      EXPECT_EQ(block->voxels[i].distance_m, other->voxels[i].distance_m);
      EXPECT_EQ(block->voxels[i].weight, other->voxels[i].weight);
    }
  }
}

// Zero crossings between observed neighbours, linearly interpolated, in world coordinates.
std::vector<Vec3d> zeroCrossings(const TsdfLayer& layer) {
  std::vector<Vec3d> points;
  for (const auto& [index, block] : layer.blocks())
    for (int i = 0; i < kVoxelsPerBlock; ++i) {
      const Voxel& v = block->voxels[i];
      if (v.weight == 0.0f) continue;
      const VoxelIndex voxel = globalVoxelIndex(index, i);
      for (int axis = 0; axis < 3; ++axis) {
        const Voxel* n = layer.findVoxel(voxel + VoxelIndex::Unit(axis));
        if (!n || n->weight == 0.0f || (v.distance_m > 0.0f) == (n->distance_m > 0.0f)) continue;
        const double t = v.distance_m / (v.distance_m - n->distance_m);
        points.push_back(layer.voxelCenter(voxel) + t * layer.voxelSize() * Vec3d::Unit(axis));
      }
    }
  return points;
}

double percentile(std::vector<double> values, double fraction) {
  std::sort(values.begin(), values.end());
  return values[std::size_t(fraction * double(values.size() - 1))];
}

struct SphereErrors {
  std::vector<double> surface_voxels;  // |true distance| at the zero crossings
  std::vector<double> band_voxels;     // |stored - true| where |true| < 1 voxel
};

// A noise-free sphere seen from 40 cameras all around it.
SphereErrors reconstructSphere(DistanceMode mode) {
  const auto scene = test::sphereScene();
  const auto K = test::smallCamera(320, 240);
  const float voxel = 0.02f;
  IntegratorConfig config;
  config.truncation_m = 4 * voxel;
  config.distance_mode = mode;
  config.max_incidence_rad = 75.0 * M_PI / 180.0;
  TsdfLayer layer(voxel);
  for (const Transform& T : test::viewsAround(40, 1.6))
    TsdfIntegrator(config).integrateDepth(layer, scene.renderDepth(K, T), K, T);
  SphereErrors errors;
  for (const Vec3d& p : zeroCrossings(layer))
    errors.surface_voxels.push_back(std::abs(scene.signedDistance(p)) / voxel);
  for (const auto& [index, block] : layer.blocks())
    for (int i = 0; i < kVoxelsPerBlock; ++i) {
      const Voxel& v = block->voxels[i];
      if (v.weight == 0.0f) continue;
      const VoxelIndex idx = globalVoxelIndex(index, i);
      const double truth = scene.signedDistance(layer.voxelCenter(idx));
      if (std::abs(truth) < voxel)
        errors.band_voxels.push_back(std::abs(v.distance_m - truth) / voxel);
    }
  return errors;
}

// Measured (40 views, 2 cm voxels, d_max 8 cm): projective surface median 0.01, p95 0.06,
// max 0.18 voxel; point-to-plane band median 0.03, p95 0.3, max 1.2 voxel.
TEST(Integrator, NoiseFreeSphereSurfaceWithinATenthOfAVoxel) {
  const SphereErrors projective = reconstructSphere(DistanceMode::kProjective);
  ASSERT_GT(projective.surface_voxels.size(), 5000u);
  EXPECT_LT(percentile(projective.surface_voxels, 0.5), 0.05);
  EXPECT_LT(percentile(projective.surface_voxels, 0.95), 0.1);
  EXPECT_LT(percentile(projective.surface_voxels, 1.0), 0.25);  // at grazing views
}

TEST(Integrator, PointToPlaneDistancesMatchTheTruthInTheBand) {
  const SphereErrors plane = reconstructSphere(DistanceMode::kPointToPlane);
  const SphereErrors projective = reconstructSphere(DistanceMode::kProjective);
  ASSERT_GT(plane.band_voxels.size(), 5000u);
  EXPECT_LT(percentile(plane.band_voxels, 0.5), 0.1);
  EXPECT_LT(percentile(plane.band_voxels, 0.95), 0.5);
  // The projective rule overestimates |d| by 1/cos(incidence): much worse away from zero.
  EXPECT_GT(percentile(projective.band_voxels, 0.5), 3.0 * percentile(plane.band_voxels, 0.5));
  EXPECT_LT(percentile(plane.surface_voxels, 0.95), 0.2);
}

TEST(Integrator, CarvingClearsAMovedSurfaceThePaperRuleKeepsIt) {
  const auto K = test::smallCamera(80, 60);
  sim::AnalyticScene near_wall, far_wall;
  near_wall.add(sim::Plane{Vec3d(0, 0, -1), -2.0});
  far_wall.add(sim::Plane{Vec3d(0, 0, -1), -3.0});
  const Transform T = Transform::Identity();
  for (bool carve : {false, true}) {
    IntegratorConfig config;
    config.truncation_m = 0.2f;
    config.carve_free_space = carve;
    TsdfLayer layer(0.05f);
    TsdfIntegrator integrator(config);
    integrator.integrateDepth(layer, near_wall.renderDepth(K, T), K, T);
    for (int i = 0; i < 5; ++i) integrator.integrateDepth(layer, far_wall.renderDepth(K, T), K, T);
    const Voxel* behind_old_wall = layer.findVoxel(VoxelIndex(0, 0, 41));  // z = 2.075 m
    ASSERT_NE(behind_old_wall, nullptr);
    if (carve)
      EXPECT_GT(behind_old_wall->distance_m, 0.0f);  // now free space
    else
      EXPECT_LT(behind_old_wall->distance_m, 0.0f);  // untouched: |d| > d_max not integrated
  }
}

TEST(IntegratorConfig, ValidatorNamesTheProblem) {
  IntegratorConfig config;
  std::string error;
  EXPECT_TRUE(config.isValid(&error));
  config.truncation_m = -1.0f;
  EXPECT_FALSE(config.isValid(&error));
  EXPECT_NE(error.find("truncation"), std::string::npos);
  config = IntegratorConfig{};
  config.distance_mode = DistanceMode::kPointToPlane;
  EXPECT_FALSE(config.isValid(&error));
  EXPECT_NE(error.find("incidence"), std::string::npos);
}

}  // namespace
}  // namespace hobos::tsdf
