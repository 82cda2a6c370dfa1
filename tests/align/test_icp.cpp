#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "align/align_scenes.h"
#include "hobos/align/icp.h"
#include "support/scenes.h"

namespace hobos::align {
namespace {

using test::randomRigid;
using test::rotationErrorRad;

constexpr double kDeg = M_PI / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Stated accuracy on the furnished room for offsets up to 20 cm and 10 degrees.
constexpr double kMaxTranslationError_m = 0.01;
constexpr double kMaxRotationError_rad = 0.5 * kDeg;

bool sameTransform(const Transform& a, const Transform& b) { return a.matrix() == b.matrix(); }

// ---------------------------------------------------------------------------------------------
// The k-d tree

TEST(IcpTargetTest, NearestMatchesBruteForce) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  PointCloud cloud;
  for (int i = 0; i < 3000; ++i) {
    cloud.points.emplace_back(coordinate(rng), coordinate(rng), 0.3 * coordinate(rng));
    cloud.normals.push_back(Vec3d::UnitZ());
  }
  const IcpTarget target(cloud);
  ASSERT_EQ(target.size(), cloud.size());
  int found = 0;
  for (int q = 0; q < 2000; ++q) {
    const Vec3d p(1.2 * coordinate(rng), 1.2 * coordinate(rng), 0.6 * coordinate(rng));
    const double radius = 0.02 + 0.1 * (q % 5);
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3d& t : cloud.points) best = std::min(best, (t - p).norm());
    const auto neighbour = target.nearest(p, radius);
    if (best < radius) {
      ASSERT_TRUE(neighbour.has_value()) << "query " << q;
      EXPECT_NEAR(neighbour->distance_m, best, 1e-12);
      EXPECT_NEAR((cloud.points[neighbour->index] - p).norm(), best, 1e-12);
      ++found;
    } else {
      EXPECT_FALSE(neighbour.has_value()) << "query " << q;
    }
  }
  EXPECT_GT(found, 500);
  EXPECT_FALSE(target.nearest(Vec3d(kNaN, 0.0, 0.0), 1.0).has_value());
  EXPECT_FALSE(target.nearest(Vec3d::Zero(), -1.0).has_value());
}

TEST(IcpTargetTest, DropsInvalidPointsAndNormalisesNormals) {
  PointCloud cloud;
  cloud.points = {Vec3d(0, 0, 0), Vec3d(kNaN, 0, 0), Vec3d(1, 0, 0), Vec3d(2, 0, 0),
                  Vec3d(3, 0, 0)};
  cloud.normals = {Vec3d(0, 0, 2), Vec3d(0, 0, 1), Vec3d(0, 0, 0), Vec3d(kNaN, 0, 1),
                   Vec3d(0, 3, 0)};
  IcpTarget target(cloud);
  ASSERT_EQ(target.size(), 2u);
  EXPECT_EQ(target.cloud().points[0], Vec3d(0, 0, 0));
  EXPECT_EQ(target.cloud().normals[0], Vec3d(0, 0, 1));
  EXPECT_EQ(target.cloud().points[1], Vec3d(3, 0, 0));
  EXPECT_EQ(target.cloud().normals[1], Vec3d(0, 1, 0));
  EXPECT_FALSE(target.nearest(Vec3d(1, 0, 0), 0.5).has_value());  // the dropped point
  // Moves keep the tree working (it refers to storage that does not move).
  IcpTarget moved = std::move(target);
  EXPECT_EQ(moved.nearest(Vec3d(2.9, 0, 0), 0.5)->index, 1u);
}

TEST(IcpTargetTest, ATargetNeedsOneNormalPerPoint) {
  PointCloud cloud;
  cloud.points = {Vec3d::Zero(), Vec3d::UnitX()};
  EXPECT_THROW(IcpTarget{cloud}, std::invalid_argument);
  cloud.normals = {Vec3d::UnitZ()};
  EXPECT_THROW(IcpTarget{cloud}, std::invalid_argument);
  EXPECT_EQ(IcpTarget(PointCloud{}).size(), 0u);  // empty is fine
}

TEST(IcpTargetTest, SmoothedNormalsAverageTheNeighbours) {
  // A noisy floor: normals of 5 degrees of noise on z = 0, and a bent sheet beside it.
  std::mt19937 rng(12);
  std::normal_distribution<double> noise(0.0, 0.05);
  PointCloud cloud;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) {
      cloud.points.emplace_back(0.035 * x, 0.035 * y, 0.0);
      cloud.normals.push_back(
          (Vec3d::UnitZ() + Vec3d(noise(rng), noise(rng), noise(rng))).normalized());
    }
  cloud.points.emplace_back(0.7, 0.7, 0.001);
  cloud.normals.push_back(-cloud.normals[0]);  // a flipped normal: flipped back in the mean
  const IcpTarget target(cloud);
  double raw = 0.0, smoothed = 0.0;
  for (std::size_t i = 0; i + 1 < target.size(); ++i) {
    raw += std::acos(std::min(1.0, target.cloud().normals[i].z()));
    smoothed += std::acos(std::min(1.0, target.smoothedNormal(i, 16).z()));
  }
  // About 1/sqrt(16) of the noise remains.
  EXPECT_LT(smoothed, 0.4 * raw);
  const std::size_t last = target.size() - 1;
  EXPECT_LT(target.smoothedNormal(last, 16).z(), -0.99);
  EXPECT_NEAR(target.smoothedNormal(last, 16).norm(), 1.0, 1e-12);
  EXPECT_EQ(target.smoothedNormal(3, 1), target.cloud().normals[3]);
  EXPECT_THROW((void)target.smoothedNormal(target.size(), 16), std::out_of_range);
}

// ---------------------------------------------------------------------------------------------
// Accuracy on the furnished room

class RoomIcpTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new sim::AnalyticScene(test::furnishedRoom());
    target_ =
        new IcpTarget(test::analyticSamples(*scene_, Transform::Identity(), test::roomRegion()));
  }
  static void TearDownTestSuite() {
    delete target_;
    delete scene_;
  }

  struct Errors {
    int failures = 0, trials = 0;
    double max_translation_m = 0.0, max_rotation_rad = 0.0;
  };

  // For each of `patches` source patches at a random pose T_world_source (their own voxel
  // grid), `offsets` random initial guesses offset * T_world_source with offsets up to 20 cm
  // and 10 degrees; `corrupt` alters the source cloud (noise, outliers).
  template <typename Corrupt>
  static Errors run(std::uint32_t seed, int patches, int offsets, const IcpConfig& config,
                    const SurfaceSamplingConfig& sampling, Corrupt&& corrupt) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Errors errors;
    for (int s = 0; s < patches; ++s) {
      const Transform T_world_source = randomRigid(rng, 0.2, 0.3);
      PointCloud source =
          test::analyticSamples(*scene_, T_world_source, test::roomRegion(), sampling);
      corrupt(source, T_world_source, rng);
      for (int k = 0; k < offsets; ++k) {
        const double translation_m = 0.2 * unit(rng), angle_rad = 10.0 * kDeg * unit(rng);
        const Transform initial = randomRigid(rng, translation_m, angle_rad) * T_world_source;
        const IcpResult result = alignPointToPlane(source, *target_, initial, config);
        const double t_error =
            (result.T_target_source.translation() - T_world_source.translation()).norm();
        const double r_error = rotationErrorRad(result.T_target_source, T_world_source);
        ++errors.trials;
        if (!result.ok()) {
          ++errors.failures;
          ADD_FAILURE() << "patch " << s << " offset " << k << ": " << result.failure;
          continue;
        }
        errors.max_translation_m = std::max(errors.max_translation_m, t_error);
        errors.max_rotation_rad = std::max(errors.max_rotation_rad, r_error);
        EXPECT_TRUE(result.converged);
        EXPECT_TRUE(result.failure.empty());
        EXPECT_GT(result.eigenvalue_ratio, config.min_eigenvalue_ratio);
      }
    }
    ::testing::Test::RecordProperty("max_translation_error_mm",
                                    std::to_string(1e3 * errors.max_translation_m));
    ::testing::Test::RecordProperty("max_rotation_error_deg",
                                    std::to_string(errors.max_rotation_rad / kDeg));
    return errors;
  }

  static sim::AnalyticScene* scene_;
  static IcpTarget* target_;
};

sim::AnalyticScene* RoomIcpTest::scene_ = nullptr;
IcpTarget* RoomIcpTest::target_ = nullptr;

void noCorruption(PointCloud&, const Transform&, std::mt19937&) {}

TEST_F(RoomIcpTest, RecoversRandomOffsets) {
  const Errors e = run(7, 4, 8, IcpConfig{}, SurfaceSamplingConfig{}, noCorruption);
  EXPECT_EQ(e.failures, 0);
  // Measured: 0.05 mm and 0.002 degrees (both patches hold the exact SDF).
  EXPECT_LT(e.max_translation_m, kMaxTranslationError_m);
  EXPECT_LT(e.max_rotation_rad, kMaxRotationError_rad);
  EXPECT_LT(e.max_translation_m, 0.002);
}

TEST_F(RoomIcpTest, FitnessRmseAndCorrespondencesDescribeTheSolution) {
  std::mt19937 rng(5);
  const Transform T_world_source = randomRigid(rng, 0.2, 0.3);
  const PointCloud source = test::analyticSamples(*scene_, T_world_source, test::roomRegion());
  const IcpResult result =
      alignPointToPlane(source, *target_, randomRigid(rng, 0.15, 8.0 * kDeg) * T_world_source);
  ASSERT_TRUE(result.ok()) << result.failure;
  EXPECT_EQ(result.num_source_points, source.size());
  // Reference: the same statistics computed here at the returned transform.
  std::size_t inliers = 0;
  double sum_squared = 0.0;
  for (std::size_t i = 0; i < source.size(); ++i) {
    const Vec3d q = result.T_target_source * source.points[i];
    const auto nn = target_->nearest(q, IcpConfig{}.min_correspondence_m);
    if (!nn) continue;
    const Vec3d n_source = result.T_target_source.linear() * source.normals[i];
    if (std::abs(n_source.dot(target_->cloud().normals[nn->index])) <
        std::cos(IcpConfig{}.max_normal_angle_rad))
      continue;
    ++inliers;
    const double r =
        target_->cloud().normals[nn->index].dot(q - target_->cloud().points[nn->index]);
    sum_squared += r * r;
  }
  EXPECT_EQ(result.num_correspondences, inliers);
  EXPECT_DOUBLE_EQ(result.fitness, double(inliers) / double(source.size()));
  EXPECT_NEAR(result.inlier_rmse_m, std::sqrt(sum_squared / double(inliers)), 1e-12);
  EXPECT_GT(result.fitness, 0.95);
  EXPECT_LT(result.inlier_rmse_m, 0.005);
  EXPECT_GT(result.iterations, 1);
  EXPECT_LE(result.iterations, IcpConfig{}.max_iterations);
}

TEST_F(RoomIcpTest, RecoversRandomOffsetsWithNoise) {
  SurfaceSamplingConfig sampling;
  sampling.downsample_cell_m = 0.05;
  const Errors e = run(8, 3, 8, IcpConfig{}, sampling,
                       [](PointCloud& source, const Transform&, std::mt19937& rng) {
                         std::normal_distribution<double> noise(0.0, 0.01);  // 1 cm per axis
                         for (Vec3d& p : source.points)
                           p += Vec3d(noise(rng), noise(rng), noise(rng));
                       });
  EXPECT_EQ(e.failures, 0);
  EXPECT_LT(e.max_translation_m, kMaxTranslationError_m);
  EXPECT_LT(e.max_rotation_rad, kMaxRotationError_rad);
}

// 30% of the source points are outliers spread uniformly through the room; the source has
// no normals, so only the correspondence distance and the kernel deal with them.
void addOutliers(PointCloud& source, const Transform& T_world_source, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  source.normals.clear();
  const std::size_t count = source.size() * 3 / 7;  // 30% of the result
  for (std::size_t i = 0; i < count; ++i) {
    const Vec3d p_world(-2.0 + 4.0 * unit(rng), -1.5 + 3.0 * unit(rng), 2.5 * unit(rng));
    source.points.push_back(T_world_source.inverse() * p_world);
  }
}

TEST_F(RoomIcpTest, RecoversRandomOffsetsWithNoiseAnd30PercentOutliers) {
  SurfaceSamplingConfig sampling;
  sampling.downsample_cell_m = 0.05;
  const Errors e = run(9, 3, 8, IcpConfig{}, sampling,
                       [](PointCloud& source, const Transform& T_world_source, std::mt19937& rng) {
                         std::normal_distribution<double> noise(0.0, 0.01);
                         for (Vec3d& p : source.points)
                           p += Vec3d(noise(rng), noise(rng), noise(rng));
                         addOutliers(source, T_world_source, rng);
                       });
  EXPECT_EQ(e.failures, 0);
  EXPECT_LT(e.max_translation_m, kMaxTranslationError_m);
  EXPECT_LT(e.max_rotation_rad, kMaxRotationError_rad);
}

TEST_F(RoomIcpTest, TukeyKernelAlsoHandlesOutliers) {
  IcpConfig config;
  config.kernel = RobustKernel::kTukey;
  config.kernel_scale_m = 0.2;
  SurfaceSamplingConfig sampling;
  sampling.downsample_cell_m = 0.05;
  const Errors e = run(10, 2, 6, config, sampling, addOutliers);
  EXPECT_EQ(e.failures, 0);
  EXPECT_LT(e.max_translation_m, kMaxTranslationError_m);
  EXPECT_LT(e.max_rotation_rad, kMaxRotationError_rad);
}

TEST_F(RoomIcpTest, SameAnswerWithThreadsAndWithAReusedTarget) {
  std::mt19937 rng(12);
  const Transform T_world_source = randomRigid(rng, 0.2, 0.3);
  const PointCloud source = test::analyticSamples(*scene_, T_world_source, test::roomRegion());
  const Transform initial = randomRigid(rng, 0.1, 5.0 * kDeg) * T_world_source;
  const IcpResult once = alignPointToPlane(source, *target_, initial);
  ASSERT_TRUE(once.ok()) << once.failure;
  IcpConfig threaded;
  threaded.num_threads = 2;
  const IcpResult parallel = alignPointToPlane(source, *target_, initial, threaded);
  EXPECT_TRUE(sameTransform(parallel.T_target_source, once.T_target_source));
  EXPECT_EQ(parallel.iterations, once.iterations);
  threaded.num_threads = 0;
  EXPECT_TRUE(sameTransform(alignPointToPlane(source, *target_, initial, threaded).T_target_source,
                            once.T_target_source));
  const IcpResult rebuilt = alignPointToPlane(source, target_->cloud(), initial);
  EXPECT_TRUE(sameTransform(rebuilt.T_target_source, once.T_target_source));
}

TEST_F(RoomIcpTest, AStepBeyondTheTrustRegionIsRejected) {
  std::mt19937 rng(13);
  const Transform T_world_source = randomRigid(rng, 0.2, 0.3);
  const PointCloud source = test::analyticSamples(*scene_, T_world_source, test::roomRegion());
  Transform offset = Transform::Identity();
  offset.translation() = Vec3d(0.15, -0.1, 0.05);
  const Transform initial = offset * T_world_source;
  IcpConfig config;
  config.max_translation_m = 0.05;  // the true correction is 0.19 m away
  const IcpResult result = alignPointToPlane(source, *target_, initial, config);
  EXPECT_EQ(result.status, IcpStatus::kDiverged);
  EXPECT_FALSE(result.ok());
  EXPECT_NE(result.failure.find("initial guess"), std::string::npos) << result.failure;
  EXPECT_TRUE(sameTransform(result.T_target_source, initial));
  config = {};
  config.max_rotation_rad = 0.5 * kDeg;
  offset.linear() = Eigen::AngleAxisd(3.0 * kDeg, Vec3d::UnitZ()).matrix();
  const IcpResult turned = alignPointToPlane(source, *target_, offset * T_world_source, config);
  EXPECT_EQ(turned.status, IcpStatus::kDiverged);
  EXPECT_TRUE(sameTransform(turned.T_target_source, offset * T_world_source));
}

TEST_F(RoomIcpTest, NotConvergingIsAFailure) {
  std::mt19937 rng(14);
  const Transform T_world_source = randomRigid(rng, 0.2, 0.3);
  const PointCloud source = test::analyticSamples(*scene_, T_world_source, test::roomRegion());
  const Transform initial = randomRigid(rng, 0.15, 8.0 * kDeg) * T_world_source;
  IcpConfig config;
  config.max_iterations = 2;
  const IcpResult result = alignPointToPlane(source, *target_, initial, config);
  EXPECT_EQ(result.status, IcpStatus::kNotConverged);
  EXPECT_FALSE(result.converged);
  EXPECT_EQ(result.iterations, 2);
  EXPECT_TRUE(sameTransform(result.T_target_source, initial));
}

TEST_F(RoomIcpTest, LowFitnessIsAFailure) {
  std::mt19937 rng(15);
  const Transform T_world_source = randomRigid(rng, 0.2, 0.3);
  PointCloud source = test::analyticSamples(*scene_, T_world_source, test::roomRegion());
  // Four times as many points again, far outside the room: 20% can match at best.
  const std::size_t surface_points = source.size();
  for (std::size_t i = 0; i < 4 * surface_points; ++i) {
    source.points.push_back(source.points[i % surface_points] + Vec3d(0.0, 0.0, 20.0));
    source.normals.push_back(source.normals[i % surface_points]);
  }
  const Transform initial = randomRigid(rng, 0.05, 2.0 * kDeg) * T_world_source;
  IcpConfig config;
  config.min_fitness = 0.3;
  const IcpResult result = alignPointToPlane(source, *target_, initial, config);
  EXPECT_EQ(result.status, IcpStatus::kLowFitness) << result.failure;
  EXPECT_TRUE(result.converged);
  EXPECT_LT(result.fitness, 0.2 + 1e-9);
  EXPECT_TRUE(sameTransform(result.T_target_source, initial));
}

// ---------------------------------------------------------------------------------------------
// Degenerate scenes: reported as failures, with the initial guess returned.

struct DegenerateCase {
  const char* name;
  sim::AnalyticScene scene;
  int free_directions;  // eigenvalues of H0 that vanish
};

IcpResult alignDegenerate(const sim::AnalyticScene& scene, std::uint32_t seed, Transform* initial,
                          bool noisy) {
  std::mt19937 rng(seed);
  const Aabb region = test::box(Vec3d(-1.3, -2.0, -0.3), Vec3d(1.3, 2.0, 2.0));
  PointCloud target = test::analyticSamples(scene, Transform::Identity(), region);
  const Transform T_world_source = randomRigid(rng, 0.1, 0.2);
  PointCloud source = test::analyticSamples(scene, T_world_source, region);
  if (noisy) {  // 1 cm on the source points, ~5 degrees on the target normals
    std::normal_distribution<double> noise(0.0, 1.0);
    for (Vec3d& p : source.points) p += 0.01 * Vec3d(noise(rng), noise(rng), noise(rng));
    for (Vec3d& n : target.normals)
      n = (n + 0.05 * Vec3d(noise(rng), noise(rng), noise(rng))).normalized();
  }
  *initial = randomRigid(rng, 0.1, 5.0 * kDeg) * T_world_source;
  return alignPointToPlane(source, target, *initial);
}

TEST(IcpDegeneracyTest, PlaneAndCorridorsAreReportedAsUnderConstrained) {
  const std::vector<DegenerateCase> cases = {{"a single plane", test::singlePlane(), 3},
                                             {"two parallel walls", test::corridor(false), 3},
                                             {"a corridor with a floor", test::corridor(true), 1}};
  for (const DegenerateCase& c : cases) {
    for (const bool noisy : {false, true}) {
      SCOPED_TRACE(std::string(c.name) + (noisy ? ", noisy" : ""));
      Transform initial;
      const IcpResult result = alignDegenerate(c.scene, 21, &initial, noisy);
      EXPECT_EQ(result.status, IcpStatus::kDegenerate) << result.failure;
      EXPECT_FALSE(result.ok());
      EXPECT_NE(result.failure.find("under-constrained"), std::string::npos) << result.failure;
      EXPECT_TRUE(sameTransform(result.T_target_source, initial));
      EXPECT_TRUE(result.T_target_source.matrix().allFinite());
      EXPECT_LT(result.eigenvalue_ratio, IcpConfig{}.min_eigenvalue_ratio);
      const auto& lambda = result.hessian_eigenvalues;
      // Exactly free directions without noise; below 1% of the largest with it.
      for (int k = 0; k < c.free_directions; ++k)
        EXPECT_LT(lambda[k], (noisy ? 1e-2 : 1e-9) * lambda[5]) << "eigenvalue " << k;
      EXPECT_GT(lambda[c.free_directions], 0.1 * lambda[5]);
    }
  }
}

TEST(IcpDegeneracyTest, AveragedNormalsKeepNoiseFromPassingForConstraints) {
  // With 5 degrees of noise on the target normals, a bare corridor's ratio is 2e-4 with
  // averaged normals and 4e-3 with the raw ones: 40% of the threshold instead of 2%.
  Transform initial;
  const IcpResult averaged = alignDegenerate(test::corridor(true), 24, &initial, true);
  EXPECT_EQ(averaged.status, IcpStatus::kDegenerate);
  EXPECT_LT(averaged.eigenvalue_ratio, 1e-3);
  // The same alignment judged with the raw normals (degeneracy_neighbours 1).
  std::mt19937 rng(24);
  const Aabb region = test::box(Vec3d(-1.3, -2.0, -0.3), Vec3d(1.3, 2.0, 2.0));
  PointCloud target = test::analyticSamples(test::corridor(true), Transform::Identity(), region);
  const Transform T_world_source = randomRigid(rng, 0.1, 0.2);
  PointCloud source = test::analyticSamples(test::corridor(true), T_world_source, region);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (Vec3d& p : source.points) p += 0.01 * Vec3d(noise(rng), noise(rng), noise(rng));
  for (Vec3d& n : target.normals)
    n = (n + 0.05 * Vec3d(noise(rng), noise(rng), noise(rng))).normalized();
  IcpConfig raw;
  raw.degeneracy_neighbours = 1;
  const IcpResult with_raw = alignPointToPlane(source, target, initial, raw);
  EXPECT_GT(with_raw.eigenvalue_ratio, 5.0 * averaged.eigenvalue_ratio);
}

TEST(IcpDegeneracyTest, TheWeakestDirectionIsTheFreeMotion) {
  Transform initial;
  // Corridor along y with a floor: the free motion is a translation along y.
  const IcpResult corridor = alignDegenerate(test::corridor(true), 22, &initial, false);
  ASSERT_EQ(corridor.status, IcpStatus::kDegenerate);
  EXPECT_GT(std::abs(corridor.weakest_direction[4]), 0.999);
  // The floor: in-plane translations and the rotation about z; nothing along z, nor tilts.
  const IcpResult plane = alignDegenerate(test::singlePlane(), 22, &initial, false);
  ASSERT_EQ(plane.status, IcpStatus::kDegenerate);
  const auto& w = plane.weakest_direction;
  EXPECT_LT(Vec3d(w[0], w[1], w[5]).norm(), 1e-6);
}

TEST(IcpDegeneracyTest, ACorridorWithOneObjectIsConstrained) {
  // The same corridor with a 0.2 m ball (measured ratio 0.012) or a box (0.027): enough.
  sim::AnalyticScene with_ball = test::corridor(true);
  with_ball.add(sim::Sphere{Vec3d(0.5, 0.3, 0.5), 0.2});
  sim::AnalyticScene with_box = test::corridor(true);
  with_box.add(sim::Box{Vec3d(0.5, 0.3, -0.1), Vec3d(1.1, 0.7, 0.5)});
  for (const sim::AnalyticScene* scene : {&with_ball, &with_box}) {
    std::mt19937 rng(23);
    const Aabb region = test::box(Vec3d(-1.3, -2.0, -0.3), Vec3d(1.3, 2.0, 2.0));
    const IcpTarget target(test::analyticSamples(*scene, Transform::Identity(), region));
    for (int k = 0; k < 3; ++k) {
      const Transform T_world_source = randomRigid(rng, 0.1, 0.2);
      const PointCloud source = test::analyticSamples(*scene, T_world_source, region);
      const IcpResult result =
          alignPointToPlane(source, target, randomRigid(rng, 0.1, 5.0 * kDeg) * T_world_source);
      ASSERT_TRUE(result.ok()) << result.failure;
      EXPECT_GT(result.eigenvalue_ratio, IcpConfig{}.min_eigenvalue_ratio);
      EXPECT_LT((result.T_target_source.translation() - T_world_source.translation()).norm(),
                kMaxTranslationError_m);
      EXPECT_LT(rotationErrorRad(result.T_target_source, T_world_source), kMaxRotationError_rad);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Too little data and bad input

class SmallIcpTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const Aabb region = test::box(Vec3d::Constant(-0.8), Vec3d::Constant(0.8));
    sphere_ = test::analyticSamples(test::sphereScene(), Transform::Identity(), region);
    // A small rotation about an off-centre axis and a shift.
    initial_ = Transform::Identity();
    initial_.linear() = Eigen::AngleAxisd(2.0 * kDeg, Vec3d(1, 2, 3).normalized()).matrix();
    initial_.translation() = Vec3d(0.02, -0.01, 0.015);
  }
  PointCloud sphere_;
  Transform initial_;
};

TEST_F(SmallIcpTest, TooFewPointsAreAFailure) {
  PointCloud few;
  for (std::size_t i = 0; i < 20; ++i) {
    few.points.push_back(sphere_.points[i * 50]);
    few.normals.push_back(sphere_.normals[i * 50]);
  }
  const IcpResult result = alignPointToPlane(few, sphere_, initial_);
  EXPECT_EQ(result.status, IcpStatus::kTooFewCorrespondences);
  EXPECT_NE(result.failure.find("too few points"), std::string::npos) << result.failure;
  EXPECT_TRUE(sameTransform(result.T_target_source, initial_));
  EXPECT_EQ(result.iterations, 0);
  // The same with a tiny target.
  const IcpResult tiny_target = alignPointToPlane(sphere_, few, initial_);
  EXPECT_EQ(tiny_target.status, IcpStatus::kTooFewCorrespondences);
  EXPECT_TRUE(sameTransform(tiny_target.T_target_source, initial_));
}

TEST_F(SmallIcpTest, NoOverlapIsAFailure) {
  Transform far = initial_;
  far.translation() += Vec3d(5.0, 0.0, 0.0);
  const IcpResult result = alignPointToPlane(sphere_, sphere_, far);
  EXPECT_EQ(result.status, IcpStatus::kTooFewCorrespondences);
  EXPECT_NE(result.failure.find("correspondences within"), std::string::npos) << result.failure;
  EXPECT_TRUE(sameTransform(result.T_target_source, far));
  EXPECT_EQ(result.num_correspondences, 0u);
  EXPECT_EQ(result.fitness, 0.0);
}

TEST_F(SmallIcpTest, TheSphereAloneIsDegenerate) {
  // A sphere leaves its three rotations free: a plain reference for the criterion.
  const IcpResult result = alignPointToPlane(sphere_, sphere_, initial_);
  EXPECT_EQ(result.status, IcpStatus::kDegenerate) << result.failure;
  EXPECT_TRUE(sameTransform(result.T_target_source, initial_));
  EXPECT_LT(result.eigenvalue_ratio, IcpConfig{}.min_eigenvalue_ratio);  // measured 1.1e-3
  const auto& w = result.weakest_direction;
  EXPECT_LT(Vec3d(w[3], w[4], w[5]).norm(), 0.05);  // a rotation, not a translation
}

TEST_F(SmallIcpTest, EmptyCloudsAreAFailure) {
  const IcpResult no_source = alignPointToPlane(PointCloud{}, sphere_, initial_);
  EXPECT_EQ(no_source.status, IcpStatus::kTooFewCorrespondences);
  EXPECT_EQ(no_source.num_source_points, 0u);
  EXPECT_TRUE(sameTransform(no_source.T_target_source, initial_));
  const IcpResult no_target = alignPointToPlane(sphere_, PointCloud{}, initial_);
  EXPECT_EQ(no_target.status, IcpStatus::kTooFewCorrespondences);
  EXPECT_TRUE(sameTransform(no_target.T_target_source, initial_));
}

TEST_F(SmallIcpTest, NonFinitePointsAreIgnored) {
  // A well-constrained pair: the furnished room at 10 cm cells.
  const sim::AnalyticScene scene = test::furnishedRoom();
  SurfaceSamplingConfig sampling;
  sampling.downsample_cell_m = 0.1;
  const PointCloud target =
      test::analyticSamples(scene, Transform::Identity(), test::roomRegion(), sampling);
  std::mt19937 rng(31);
  const Transform T_world_source = randomRigid(rng, 0.2, 0.3);
  const PointCloud source =
      test::analyticSamples(scene, T_world_source, test::roomRegion(), sampling);
  const Transform initial = randomRigid(rng, 0.1, 5.0 * kDeg) * T_world_source;
  const IcpResult clean = alignPointToPlane(source, target, initial);
  ASSERT_TRUE(clean.ok()) << clean.failure;

  PointCloud dirty_source = source, dirty_target = target;
  for (std::size_t i = 0; i < 50; ++i) {
    dirty_source.points.insert(dirty_source.points.begin() + std::ptrdiff_t(i * 7),
                               Vec3d(kNaN, 0.0, std::numeric_limits<double>::infinity()));
    dirty_source.normals.insert(dirty_source.normals.begin() + std::ptrdiff_t(i * 7),
                                Vec3d::UnitZ());
    dirty_target.points.insert(dirty_target.points.begin() + std::ptrdiff_t(i * 5),
                               Vec3d(0.0, kNaN, 0.0));
    dirty_target.normals.insert(dirty_target.normals.begin() + std::ptrdiff_t(i * 5),
                                Vec3d::UnitX());
  }
  // A NaN normal drops its source point too.
  dirty_source.points.push_back(Vec3d::Zero());
  dirty_source.normals.push_back(Vec3d(kNaN, 0.0, 0.0));
  EXPECT_EQ(IcpTarget(dirty_target).size(), target.size());
  const IcpResult dirty = alignPointToPlane(dirty_source, dirty_target, initial);
  ASSERT_TRUE(dirty.ok()) << dirty.failure;
  EXPECT_EQ(dirty.num_source_points, source.size());
  EXPECT_TRUE(sameTransform(dirty.T_target_source, clean.T_target_source));
}

TEST_F(SmallIcpTest, BadInitialTransformsThrow) {
  Transform nan_initial = initial_;
  nan_initial.translation().x() = kNaN;
  EXPECT_THROW((void)alignPointToPlane(sphere_, sphere_, nan_initial), std::invalid_argument);
  Transform scaled = initial_;
  scaled.linear() *= 2.0;
  EXPECT_THROW((void)alignPointToPlane(sphere_, sphere_, scaled), std::invalid_argument);
  Transform mirrored = Transform::Identity();
  mirrored.linear().diagonal() = Vec3d(1.0, 1.0, -1.0);
  EXPECT_THROW((void)alignPointToPlane(sphere_, sphere_, mirrored), std::invalid_argument);
}

TEST(IcpConfigTest, InvalidConfigsAreRejectedWithTheirReason) {
  std::string error;
  EXPECT_TRUE(IcpConfig{}.isValid(&error)) << error;
  struct Bad {
    const char* field;
    void (*spoil)(IcpConfig&);
  };
  const std::vector<Bad> bad = {
      {"max_iterations", [](IcpConfig& c) { c.max_iterations = 0; }},
      {"min_correspondence_m", [](IcpConfig& c) { c.min_correspondence_m = 0.0; }},
      {"min_correspondence_m", [](IcpConfig& c) { c.min_correspondence_m = 1.0; }},
      {"max_correspondence_m", [](IcpConfig& c) { c.max_correspondence_m = kNaN; }},
      {"correspondence_shrink", [](IcpConfig& c) { c.correspondence_shrink = 0.0; }},
      {"correspondence_shrink", [](IcpConfig& c) { c.correspondence_shrink = 1.0; }},
      {"max_normal_angle_rad", [](IcpConfig& c) { c.max_normal_angle_rad = -0.1; }},
      {"kernel_scale_m", [](IcpConfig& c) { c.kernel_scale_m = 0.0; }},
      {"translation_tolerance_m", [](IcpConfig& c) { c.translation_tolerance_m = -1.0; }},
      {"min_correspondences", [](IcpConfig& c) { c.min_correspondences = 3; }},
      {"min_fitness", [](IcpConfig& c) { c.min_fitness = 1.5; }},
      {"min_eigenvalue_ratio", [](IcpConfig& c) { c.min_eigenvalue_ratio = 1.0; }},
      {"degeneracy_neighbours", [](IcpConfig& c) { c.degeneracy_neighbours = 0; }},
      {"max_translation_m", [](IcpConfig& c) { c.max_translation_m = 0.0; }},
      {"max_rotation_rad", [](IcpConfig& c) { c.max_rotation_rad = kNaN; }},
      {"num_threads", [](IcpConfig& c) { c.num_threads = -2; }},
  };
  PointCloud cloud;
  cloud.points.assign(100, Vec3d::Zero());
  cloud.normals.assign(100, Vec3d::UnitZ());
  for (const Bad& b : bad) {
    IcpConfig config;
    b.spoil(config);
    error.clear();
    EXPECT_FALSE(config.isValid(&error)) << b.field;
    EXPECT_NE(error.find(b.field), std::string::npos) << b.field << ": " << error;
    EXPECT_FALSE(config.isValid(nullptr));
    EXPECT_THROW((void)alignPointToPlane(cloud, cloud, Transform::Identity(), config),
                 std::invalid_argument)
        << b.field;
  }
  // A fixed correspondence distance is shrink 1 with min == max.
  IcpConfig fixed;
  fixed.correspondence_shrink = 1.0;
  fixed.min_correspondence_m = fixed.max_correspondence_m = 0.2;
  EXPECT_TRUE(fixed.isValid(&error)) << error;
}

TEST(IcpStatusTest, EveryStatusHasAName) {
  for (IcpStatus s :
       {IcpStatus::kConverged, IcpStatus::kTooFewCorrespondences, IcpStatus::kNotConverged,
        IcpStatus::kDiverged, IcpStatus::kDegenerate, IcpStatus::kLowFitness})
    EXPECT_STRNE(toString(s), "unknown");
  EXPECT_STREQ(toString(IcpStatus::kDegenerate), "degenerate");
}

}  // namespace
}  // namespace hobos::align
