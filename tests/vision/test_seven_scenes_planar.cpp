// The planar essential matrix (HOBOS paper, Eqs. 5-6) on real image pairs with known poses:
// 7-Scenes "redkitchen" colour frames, SIFT matches, RANSAC over 4-point samples, against the
// relative motion of the recorded (KinectFusion) camera poses.
//
// The kitchen camera is handheld and tilted ~25 degrees down, so its motion is not planar in
// its own frame: the relative rotations turn about axes up to 40 degrees from the camera's y
// axis. A ground robot's camera is level. Both cameras are therefore levelled first with the
// dataset's gravity direction (camera_levelling.h, as an IMU would), which makes the recorded
// relative rotation a rotation about gravity (to 0.0003 deg); the pairs below were chosen
// from the poses alone for a baseline of 0.13-0.37 m and a vertical motion under 0.5% of it.
//
// Measured on these 8 pairs (levelled): theta error median 1.7 deg, worst 3.7 deg; translation
// direction median 7.5 deg, two pairs beyond 15 deg. OpenCV's general five-point essential
// matrix on the same levelled points: theta error median 1.9 deg, translation median 14 deg.
// The limits are the data's: the poses are the depth camera's, the colour frames are neither
// registered nor synchronized with it (README), and 35-120 matches survive the 0.6 ratio.
// Without levelling the planar model does not hold: theta error median 11.3 deg.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <vector>

#include "hobos/io/image_file.h"
#include "hobos/vision/camera_levelling.h"
#include "hobos/vision/feature_matching.h"
#include "hobos/vision/planar_essential.h"
#include "hobos/vision/view_offset.h"
#include "vision_test_data.h"

namespace hobos::vision {
namespace {

using testing::dataDir;
using testing::sevenScenesFrame;

constexpr double kDeg = M_PI / 180.0;
constexpr std::pair<int, int> kPairs[] = {{170, 207}, {446, 478}, {59, 93},   {450, 470},
                                          {640, 666}, {646, 684}, {104, 122}, {636, 670}};

double thetaAboutY(const Mat3d& R) { return std::atan2(R(0, 2) - R(2, 0), R(0, 0) + R(2, 2)); }

double angleBetween(const Vec3d& a, const Vec3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2 - 1] / 2.0 + values[values.size() / 2] / 2.0;
}

struct PairErrors {
  double theta_rad = 0.0;
  double translation_rad = 0.0;
};

TEST(SevenScenesPlanarTest, LevelledPairsGiveTheRecordedPlanarMotion) {
  const std::filesystem::path gravity_file =
      dataDir() / "7scenes-redkitchen" / "gravity-direction.txt";
  HOBOS_SKIP_WITHOUT(gravity_file, sevenScenesFrame(170, "color.jpg"),
                     sevenScenesFrame(636, "color.jpg"), sevenScenesFrame(670, "pose.txt"));
  Vec3d gravity_world;
  std::ifstream(gravity_file) >> gravity_world.x() >> gravity_world.y() >> gravity_world.z();
  ASSERT_GT(gravity_world.norm(), 0.5);
  const PinholeIntrinsics K{640, 480, 585.0, 585.0, 320.0, 240.0};  // camera-intrinsics.txt

  std::vector<double> theta_errors, translation_errors, raw_theta_errors, general_theta_errors;
  for (const auto& [a, b] : kPairs) {
    Transform T_world_first, T_world_second;
    ASSERT_TRUE(testing::readSevenScenesPose(a, &T_world_first));
    ASSERT_TRUE(testing::readSevenScenesPose(b, &T_world_second));
    const ImageFeatures first =
        extractSiftFeatures(io::readGreyImageFile(sevenScenesFrame(a, "color.jpg")));
    const ImageFeatures second =
        extractSiftFeatures(io::readGreyImageFile(sevenScenesFrame(b, "color.jpg")));
    const std::vector<NormalizedCorrespondence> raw = viewCorrespondences(first, second, K);
    ASSERT_GE(raw.size(), 30u) << a << "-" << b;

    // The recorded relative motion X_second = R X_first + t, and the same between the levelled
    // cameras: R' = L_2 R L_1^T (about gravity), t' = L_2 t.
    const Transform T_second_first = T_world_second.inverse() * T_world_first;
    const Mat3d L_first = levellingRotation(T_world_first.linear().transpose() * gravity_world);
    const Mat3d L_second = levellingRotation(T_world_second.linear().transpose() * gravity_world);
    const Mat3d R_levelled = L_second * T_second_first.linear() * L_first.transpose();
    const Vec3d t_levelled = L_second * T_second_first.translation();
    const Mat3d R_about_gravity(Eigen::AngleAxisd(thetaAboutY(R_levelled), Vec3d::UnitY()));
    ASSERT_LT(Eigen::AngleAxisd(R_about_gravity.transpose() * R_levelled).angle(), 1e-3 * kDeg);
    ASSERT_LT(std::abs(t_levelled.y()), 0.01 * t_levelled.norm());

    ViewOffsetConfig offset;
    offset.R_level_view = L_first;
    offset.R_level_current = L_second;
    const PlanarRansacResult result = estimateOffsetFromView(first, second, K, offset);
    ASSERT_TRUE(result.found) << a << "-" << b;
    ASSERT_TRUE(result.motion.translation_observable) << a << "-" << b;
    theta_errors.push_back(std::abs(result.motion.theta_rad - thetaAboutY(R_levelled)));
    translation_errors.push_back(angleBetween(result.motion.t_second_first_unit,
                                              Vec3d(t_levelled.x(), 0.0, t_levelled.z())));
    EXPECT_LT(theta_errors.back(), 5.0 * kDeg) << a << "-" << b;

    // Without levelling: the planar model against the rotation's part about the camera's y.
    const PlanarRansacResult unlevelled = estimatePlanarMotionRansac(raw);
    raw_theta_errors.push_back(unlevelled.found ? std::abs(unlevelled.motion.theta_rad -
                                                           thetaAboutY(T_second_first.linear()))
                                                : M_PI);

    // The general five-point essential matrix (OpenCV) on the same levelled points.
    std::vector<cv::Point2d> p1, p2;
    for (const NormalizedCorrespondence& raw_c : raw) {
      const NormalizedCorrespondence c = levelled(raw_c, L_first, L_second);
      p1.emplace_back(c.first.x(), c.first.y());
      p2.emplace_back(c.second.x(), c.second.y());
    }
    cv::Mat mask, R_cv, t_cv;
    const cv::Mat E = cv::findEssentialMat(p1, p2, cv::Mat::eye(3, 3, CV_64F), cv::RANSAC, 0.999,
                                           1.0 / 585.0, mask);
    ASSERT_EQ(E.rows, 3);
    cv::recoverPose(E.rowRange(0, 3), p1, p2, cv::Mat::eye(3, 3, CV_64F), R_cv, t_cv, mask);
    Mat3d R_general;
    for (int i = 0; i < 9; ++i) R_general(i / 3, i % 3) = R_cv.at<double>(i / 3, i % 3);
    general_theta_errors.push_back(std::abs(thetaAboutY(R_general) - thetaAboutY(R_levelled)));
  }
  const double theta_median = median(theta_errors), translation_median = median(translation_errors);
  const int translations_within_20deg =
      int(std::count_if(translation_errors.begin(), translation_errors.end(),
                        [](double e) { return e < 20.0 * kDeg; }));
  RecordProperty("theta_error_median_deg", std::to_string(theta_median / kDeg));
  RecordProperty("translation_error_median_deg", std::to_string(translation_median / kDeg));
  EXPECT_LT(theta_median, 2.5 * kDeg);
  EXPECT_LT(translation_median, 12.0 * kDeg);
  EXPECT_GE(translations_within_20deg, 6);
  EXPECT_LT(theta_median, median(raw_theta_errors));
  EXPECT_LT(theta_median, median(general_theta_errors) + 1.0 * kDeg);
  std::printf(
      "levelled planar: theta median %.2f deg, t median %.1f deg; unlevelled theta median "
      "%.2f deg; general 5-point theta median %.2f deg\n",
      theta_median / kDeg, translation_median / kDeg, median(raw_theta_errors) / kDeg,
      median(general_theta_errors) / kDeg);
}

}  // namespace
}  // namespace hobos::vision
