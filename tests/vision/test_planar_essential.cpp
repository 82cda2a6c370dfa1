// The planar-motion essential matrix (HOBOS paper, Eqs. 5-6) against synthetic ground truth:
// random 3-D points seen by two calibrated cameras related by known planar motions.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/vision/camera_levelling.h"
#include "hobos/vision/planar_essential.h"
#include "hobos/vision/view_offset.h"

namespace hobos::vision {
namespace {

constexpr double kDeg = M_PI / 180.0;

Mat3d rotationAboutY(double theta_rad) {
  return Eigen::AngleAxisd(theta_rad, Vec3d::UnitY()).toRotationMatrix();
}

// A planar motion: X_second = R_y(theta) X_first + t, t = baseline (sin(phi), 0, cos(phi)).
struct PlanarTruth {
  double theta_rad = 0.0;
  double direction_rad = 0.0;  // of t in the x-z plane, from z towards x
  double baseline_m = 0.5;
  [[nodiscard]] Vec3d t() const {
    return baseline_m * Vec3d(std::sin(direction_rad), 0.0, std::cos(direction_rad));
  }
};

constexpr double kFocalPx = 500.0;

// Points in front of both cameras (depth 2-12 m), projected with Gaussian pixel noise.
std::vector<NormalizedCorrespondence> syntheticCorrespondences(const PlanarTruth& truth, int count,
                                                               double noise_px,
                                                               std::mt19937_64& rng,
                                                               double depth_scale = 1.0) {
  std::uniform_real_distribution<double> lateral(-4.0, 4.0), height(-1.0, 1.5), depth(2.0, 12.0);
  std::normal_distribution<double> noise(0.0, noise_px / kFocalPx);
  const Mat3d R = rotationAboutY(truth.theta_rad);
  const Vec3d t = truth.t();
  std::vector<NormalizedCorrespondence> points;
  while (int(points.size()) < count) {
    const Vec3d X_first = depth_scale * Vec3d(lateral(rng), height(rng), depth(rng));
    const Vec3d X_second = R * X_first + t;
    if (X_second.z() < 1.0) continue;
    const Eigen::Vector2d x1 = X_first.head<2>() / X_first.z(),
                          x2 = X_second.head<2>() / X_second.z();
    if (x1.cwiseAbs().maxCoeff() > 0.8 || x2.cwiseAbs().maxCoeff() > 0.8) continue;  // in view
    points.push_back({x1 + Eigen::Vector2d(noise(rng), noise(rng)),
                      x2 + Eigen::Vector2d(noise(rng), noise(rng))});
  }
  return points;
}

double angleBetween(const Vec3d& a, const Vec3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

TEST(PlanarEssentialTest, ExactDataGivesTheMotionExactly) {
  std::mt19937_64 rng(1);
  const PlanarTruth truth{20.0 * kDeg, 30.0 * kDeg, 0.5};
  const auto points = syntheticCorrespondences(truth, 30, 0.0, rng);
  const PlanarMotion motion = estimatePlanarMotion(points);
  ASSERT_TRUE(motion.translation_observable);
  EXPECT_NEAR(motion.theta_rad, truth.theta_rad, 1e-9);
  EXPECT_LT(angleBetween(motion.t_second_first_unit, truth.t()), 1e-9);
  EXPECT_TRUE(motion.R_second_first.isApprox(rotationAboutY(truth.theta_rad), 1e-9));
  EXPECT_EQ(motion.points_in_front, 30);
  EXPECT_LT(motion.rms_sampson_distance, 1e-12);
  // Eq. (6) against T^ R built from the truth (both unit norm, same sign).
  const Vec3d t = truth.t();
  Mat3d t_hat;
  t_hat << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  EXPECT_TRUE(motion.E.isApprox((t_hat * rotationAboutY(truth.theta_rad)).normalized(), 1e-9));
}

// Several rotations and translation directions (forward, sideways, backward, oblique), with
// 0.5 px noise at f = 500 px and 60 points at 2-12 m, 0.6 m baseline. Tolerances from 840 such
// draws (worst theta error 1.04 deg, worst t 4.1 deg; RMS theta 0.18 deg refined, 0.24 deg by
// the paper's least squares alone): each case theta within 1.2 deg and t within 6 deg, RMS
// theta under 0.3 deg; the paper's least squares alone within twice that.
TEST(PlanarEssentialTest, RecoversKnownPlanarMotionsUnderNoise) {
  std::mt19937_64 rng(7);
  for (const bool refine : {true, false}) {
    PlanarMotionConfig config;
    config.refine_by_sampson = refine;
    const double tolerance = refine ? 1.0 : 2.0;
    double sum_sq_theta_error = 0.0;
    int cases = 0;
    for (const double theta_deg : {-30.0, -10.0, 0.0, 5.0, 20.0, 40.0})
      for (const double direction_deg : {0.0, 45.0, 90.0, 150.0, 180.0, -60.0, -90.0}) {
        const PlanarTruth truth{theta_deg * kDeg, direction_deg * kDeg, 0.6};
        const auto points = syntheticCorrespondences(truth, 60, 0.5, rng);
        const PlanarMotion motion = estimatePlanarMotion(points, config);
        SCOPED_TRACE("theta " + std::to_string(theta_deg) + " deg, t direction " +
                     std::to_string(direction_deg) + " deg, refined " + std::to_string(refine));
        ASSERT_TRUE(motion.translation_observable);
        EXPECT_NEAR(motion.theta_rad, truth.theta_rad, tolerance * 1.2 * kDeg);
        EXPECT_LT(angleBetween(motion.t_second_first_unit, truth.t()), tolerance * 6.0 * kDeg);
        EXPECT_EQ(motion.t_second_first_unit.y(), 0.0);
        // The offset from the first view: the second camera's centre, -R^T t.
        const Vec3d centre = -(rotationAboutY(truth.theta_rad).transpose() * truth.t());
        EXPECT_LT(angleBetween(motion.secondCentreDirectionInFirst(), centre),
                  tolerance * 6.0 * kDeg);
        sum_sq_theta_error += std::pow(motion.theta_rad - truth.theta_rad, 2);
        ++cases;
      }
    EXPECT_EQ(cases, 42);
    EXPECT_LT(std::sqrt(sum_sq_theta_error / cases), tolerance * 0.3 * kDeg) << refine;
  }
}

// The positive depth constraint picks the true solution among the four: it alone has (nearly)
// every point in front of both cameras; its sign flip and the twisted pair have fewer.
TEST(PlanarEssentialTest, PositiveDepthPicksTheTrueSolutionOfFour) {
  std::mt19937_64 rng(3);
  for (const PlanarTruth truth :
       {PlanarTruth{15.0 * kDeg, 20.0 * kDeg, 0.5}, PlanarTruth{-25.0 * kDeg, 170.0 * kDeg, 0.5},
        PlanarTruth{5.0 * kDeg, -90.0 * kDeg, 0.5}}) {
    const auto points = syntheticCorrespondences(truth, 50, 0.3, rng);
    const PlanarMotion motion = estimatePlanarMotion(points);
    ASSERT_GE(motion.chosen_candidate, 0);
    const PlanarMotionCandidate& chosen = motion.candidates[std::size_t(motion.chosen_candidate)];
    EXPECT_FALSE(chosen.twisted);
    EXPECT_GE(chosen.points_in_front, 48);
    int closest = -1;
    double closest_error = 1e9;
    for (int i = 0; i < 4; ++i) {
      const PlanarMotionCandidate& c = motion.candidates[std::size_t(i)];
      const double error =
          Eigen::AngleAxisd(c.R_second_first.transpose() * rotationAboutY(truth.theta_rad))
              .angle() +
          angleBetween(c.t_second_first_unit, truth.t());
      if (error < closest_error) {
        closest_error = error;
        closest = i;
      }
      if (i != motion.chosen_candidate) {
        EXPECT_LT(c.points_in_front, chosen.points_in_front / 2);
      }
    }
    EXPECT_EQ(closest, motion.chosen_candidate);
    // The twisted pair flips the camera's y axis: not a planar motion.
    for (const PlanarMotionCandidate& c : motion.candidates)
      if (c.twisted) {
        EXPECT_LT(c.R_second_first(1, 1), -0.9);
      }
  }
}

TEST(PlanarEssentialTest, FewerThanFourOrNonFiniteCorrespondencesAreRefused) {
  std::mt19937_64 rng(5);
  auto points = syntheticCorrespondences(PlanarTruth{0.1, 0.2, 0.5}, 3, 0.0, rng);
  try {
    (void)estimatePlanarMotion(points);
    FAIL() << "3 correspondences accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at least 4"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)estimatePlanarMotionRansac(points), InputError);
  points = syntheticCorrespondences(PlanarTruth{0.1, 0.2, 0.5}, 6, 0.0, rng);
  points[2].second.x() = std::nan("");
  EXPECT_THROW((void)estimatePlanarMotion(points), InputError);
}

// No translation, or every point at infinity: Eq. (5) holds for any t. The result says the
// translation is not observable and still gives theta from the rotation alone.
TEST(PlanarEssentialTest, NoParallaxIsFlaggedAndStillGivesTheRotation) {
  std::mt19937_64 rng(11);
  const auto pure_rotation =
      syntheticCorrespondences(PlanarTruth{12.0 * kDeg, 0.0, 0.0}, 40, 0.3, rng);
  const auto far_points =
      syntheticCorrespondences(PlanarTruth{-8.0 * kDeg, 0.5, 0.5}, 40, 0.3, rng, 1e5);
  for (const auto& [points, theta] :
       {std::pair{pure_rotation, 12.0 * kDeg}, std::pair{far_points, -8.0 * kDeg}}) {
    const PlanarMotion motion = estimatePlanarMotion(points);
    EXPECT_FALSE(motion.translation_observable);
    EXPECT_EQ(motion.t_second_first_unit, Vec3d::Zero());
    EXPECT_NEAR(motion.theta_rad, theta, 0.1 * kDeg);
    EXPECT_LT(motion.median_parallax_rad, PlanarMotionConfig{}.min_parallax_rad);
  }
  // A purely vertical motion is not planar: no planar E fits, which shows in the residual and in
  // the points left in front, not as NaN.
  std::vector<NormalizedCorrespondence> vertical;
  std::uniform_real_distribution<double> lateral(-3.0, 3.0), depth(2.0, 8.0);
  while (vertical.size() < 30) {
    const Vec3d X(lateral(rng), lateral(rng) / 3.0, depth(rng));
    const Vec3d X2 = X + Vec3d(0.0, 0.4, 0.0);
    vertical.push_back({X.head<2>() / X.z(), X2.head<2>() / X2.z()});
  }
  const PlanarMotion up = estimatePlanarMotion(vertical);
  EXPECT_TRUE(std::isfinite(up.theta_rad));
  // Measured: 0.060 (35 px at 585 px) and 15 of 30 points in front.
  EXPECT_GT(up.rms_sampson_distance, 0.01);
  EXPECT_LT(up.points_in_front, 24);
}

// RANSAC over 4-point samples against 30% wrong matches; the plain least squares is thrown off.
TEST(PlanarEssentialTest, RansacRejectsWrongMatches) {
  std::mt19937_64 rng(13);
  const PlanarTruth truth{-15.0 * kDeg, 60.0 * kDeg, 0.5};
  auto points = syntheticCorrespondences(truth, 140, 0.5, rng);
  std::uniform_real_distribution<double> anywhere(-0.7, 0.7);
  std::vector<bool> is_outlier(points.size(), false);
  for (std::size_t k = 0; k < points.size(); k += 3) {
    points[k].second = Eigen::Vector2d(anywhere(rng), anywhere(rng));
    is_outlier[k] = true;
  }
  const PlanarRansacResult robust = estimatePlanarMotionRansac(points);
  ASSERT_TRUE(robust.found);
  EXPECT_NEAR(robust.motion.theta_rad, truth.theta_rad, 0.5 * kDeg);
  EXPECT_LT(angleBetween(robust.motion.t_second_first_unit, truth.t()), 5.0 * kDeg);
  int wrong_kept = 0, right_dropped = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (is_outlier[k] && robust.inliers[k]) ++wrong_kept;
    if (!is_outlier[k] && !robust.inliers[k]) ++right_dropped;
  }
  EXPECT_LE(wrong_kept, 3);  // a random match may fall near its epipolar line
  EXPECT_LE(right_dropped, 5);
  const PlanarMotion plain = estimatePlanarMotion(points);
  EXPECT_GT(std::abs(plain.theta_rad - truth.theta_rad) +
                angleBetween(plain.t_second_first_unit, truth.t()),
            2.0 * kDeg);
}

// A camera pitched 25 degrees down on a robot that drives on a floor: its motion is planar in the
// robot's frame but not in the camera's. Levelled with the known gravity direction, the planar
// essential matrix recovers it; unlevelled, it does not.
TEST(CameraLevellingTest, APitchedCameraIsLevelledBeforeThePlanarModel) {
  std::mt19937_64 rng(23);
  const PlanarTruth truth{15.0 * kDeg, 35.0 * kDeg, 0.5};  // in the level frame
  // R_level_camera for a camera pitched down by 25 degrees: its y axis tilts towards +z.
  const Mat3d R_level_camera(Eigen::AngleAxisd(25.0 * kDeg, Vec3d::UnitX()));
  const Vec3d gravity_camera = R_level_camera.transpose() * Vec3d::UnitY();
  EXPECT_TRUE(levellingRotation(gravity_camera).isApprox(R_level_camera, 1e-12));
  EXPECT_TRUE(levellingRotation(3.0 * Vec3d::UnitY()).isApprox(Mat3d::Identity(), 1e-12));
  // Points seen by the level frames, then expressed in the pitched cameras.
  const auto level = syntheticCorrespondences(truth, 60, 0.0, rng);
  std::vector<NormalizedCorrespondence> pitched;
  const Mat3d R_camera_level = R_level_camera.transpose();
  for (const NormalizedCorrespondence& c : level) {
    auto tilt = [&](const Eigen::Vector2d& x) {
      const Vec3d b = R_camera_level * Vec3d(x.x(), x.y(), 1.0);
      return Eigen::Vector2d(b.head<2>() / b.z());
    };
    pitched.push_back({tilt(c.first), tilt(c.second)});
  }
  const PlanarMotion unlevelled = estimatePlanarMotion(pitched);
  EXPECT_GT(std::abs(unlevelled.theta_rad - truth.theta_rad) +
                angleBetween(unlevelled.t_second_first_unit, truth.t()),
            3.0 * kDeg);
  std::vector<NormalizedCorrespondence> relevelled;
  for (const NormalizedCorrespondence& c : pitched)
    relevelled.push_back(levelled(c, R_level_camera, R_level_camera));
  const PlanarMotion motion = estimatePlanarMotion(relevelled);
  EXPECT_NEAR(motion.theta_rad, truth.theta_rad, 1e-6);
  EXPECT_LT(angleBetween(motion.t_second_first_unit, truth.t()), 1e-6);
}

// The offset from a view end to end: keypoints of random 3-D points, each with its own random
// descriptor, projected with intrinsics into the view and the current camera; a tenth of the
// current keypoints carry a wrong descriptor's position.
TEST(ViewOffsetTest, RecoversTheOffsetFromMatchedKeypoints) {
  std::mt19937_64 rng(17);
  const PinholeIntrinsics K{640, 480, 500.0, 500.0, 320.0, 240.0};
  const PlanarTruth truth{-12.0 * kDeg, 110.0 * kDeg, 0.5};
  const Mat3d R = rotationAboutY(truth.theta_rad);
  std::uniform_real_distribution<double> lateral(-4.0, 4.0), height(-1.0, 1.5), depth(2.0, 12.0);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::normal_distribution<double> noise_px(0.0, 0.5);
  ImageFeatures view, current;
  while (view.size() < 150) {
    const Vec3d X1(lateral(rng), height(rng), depth(rng));
    const Vec3d X2 = R * X1 + truth.t();
    if (X2.z() < 1.0) continue;
    const double u1 = K.fx_px * X1.x() / X1.z() + K.cx_px, v1 = K.fy_px * X1.y() / X1.z() + K.cy_px;
    const double u2 = K.fx_px * X2.x() / X2.z() + K.cx_px, v2 = K.fy_px * X2.y() / X2.z() + K.cy_px;
    if (u1 < 0 || u1 > 639 || v1 < 0 || v1 > 479 || u2 < 0 || u2 > 639 || v2 < 0 || v2 > 479)
      continue;
    const bool wrong = view.size() % 10 == 0;
    view.keypoints.push_back({float(u1 + noise_px(rng)), float(v1 + noise_px(rng)), 2, 0, 1, 0});
    current.keypoints.push_back({wrong ? float(640 * unit(rng)) : float(u2 + noise_px(rng)),
                                 wrong ? float(480 * unit(rng)) : float(v2 + noise_px(rng)), 2, 0,
                                 1, 0});
    for (int k = 0; k < kSiftDescriptorLength; ++k) {
      const float d = unit(rng);
      view.descriptors.push_back(d);
      current.descriptors.push_back(d);
    }
  }
  const PlanarRansacResult offset = estimateOffsetFromView(view, current, K);
  ASSERT_TRUE(offset.found);
  EXPECT_GE(offset.inlier_count, 125);
  EXPECT_LE(offset.inlier_count, 138);  // 135 right matches; a wrong one may fit by chance
  EXPECT_NEAR(offset.motion.theta_rad, truth.theta_rad, 1.0 * kDeg);
  EXPECT_LT(angleBetween(offset.motion.t_second_first_unit, truth.t()), 6.0 * kDeg);

  // Fewer than four matches: a clear error.
  ImageFeatures unrelated = current;
  for (float& d : unrelated.descriptors) d = unit(rng);
  try {
    (void)estimateOffsetFromView(view, unrelated, K);
    FAIL() << "an offset from no matches";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at least 4"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)viewCorrespondences(view, current, PinholeIntrinsics{}), InputError);
}

}  // namespace
}  // namespace hobos::vision
