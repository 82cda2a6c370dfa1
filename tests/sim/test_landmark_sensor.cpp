// The co-localization landmark sensor (landmark_sensor.h): what it sees, and its errors.
#include <gtest/gtest.h>

#include <cmath>

#include "hobos/sim/landmark_sensor.h"
#include "hobos/sim/mesh_shapes.h"

namespace hobos::sim {
namespace {

// A camera at `eye` looking along +x (camera z forward, x right, y down).
Transform cameraLookingAlongX(const Vec3d& eye) {
  Transform T = Transform::Identity();
  T.linear() << Vec3d(0, -1, 0), Vec3d(0, 0, -1), Vec3d(1, 0, 0);
  T.translation() = eye;
  return T;
}

class LandmarkSensorTest : public ::testing::Test {
 protected:
  LandmarkSensorTest()
      : caster_([] {
          WorldMesh mesh = boxMesh(Vec3d(0, 0, 0), Vec3d(10, 6, 3), "room", /*inward=*/true);
          mesh.append(boxMesh(Vec3d(4.0, 3.5, 0), Vec3d(4.5, 4.5, 3), "pillar"));
          return mesh;
        }()) {
    landmark_.T_world_landmark.translation() = Vec3d(9.9, 2.0, 1.0);
    exact_.translation_sigma_m = exact_.translation_sigma_per_m = 0.0;
    exact_.rotation_sigma_rad = exact_.rotation_sigma_per_m = 0.0;
  }
  RayCaster caster_;
  Landmark landmark_;
  LandmarkSensorConfig exact_;
};

TEST_F(LandmarkSensorTest, ASeenLandmarkGivesItsPoseInTheCameraFrame) {
  const Transform T_world_camera = cameraLookingAlongX(Vec3d(7.0, 2.3, 1.0));
  const auto T_camera_landmark = observeLandmark(caster_, T_world_camera, landmark_, exact_, 1, 0);
  ASSERT_TRUE(T_camera_landmark.has_value());
  EXPECT_TRUE((T_world_camera * *T_camera_landmark).isApprox(landmark_.T_world_landmark, 1e-12));
}

TEST_F(LandmarkSensorTest, FarBehindOrHiddenLandmarksAreNotSeen) {
  EXPECT_FALSE(observeLandmark(caster_, cameraLookingAlongX(Vec3d(2.0, 2.0, 1.0)), landmark_,
                               exact_, 1, 0));  // 7.9 m away, beyond 4 m
  Transform backwards = cameraLookingAlongX(Vec3d(7.0, 2.0, 1.0));
  backwards.linear() = backwards.linear() * Eigen::AngleAxisd(M_PI, Vec3d::UnitY());
  EXPECT_FALSE(observeLandmark(caster_, backwards, landmark_, exact_, 1, 0));
  // Behind the pillar.
  Landmark hidden;
  hidden.T_world_landmark.translation() = Vec3d(5.5, 4.0, 1.0);
  EXPECT_FALSE(
      observeLandmark(caster_, cameraLookingAlongX(Vec3d(2.5, 4.0, 1.0)), hidden, exact_, 1, 0));
  EXPECT_TRUE(
      observeLandmark(caster_, cameraLookingAlongX(Vec3d(2.5, 2.5, 1.0)), hidden, exact_, 1, 0));
}

TEST_F(LandmarkSensorTest, ErrorsHaveTheConfiguredSpreadAndAreRepeatable) {
  const LandmarkSensorConfig noisy;  // defaults: 0.5 cm + 0.5 cm/m, 0.004 + 0.003 rad/m
  const Transform T_world_camera = cameraLookingAlongX(Vec3d(7.9, 2.0, 1.0));  // 2 m away
  const Transform truth = T_world_camera.inverse() * landmark_.T_world_landmark;
  double sum_t2 = 0.0, sum_r2 = 0.0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const auto m = observeLandmark(caster_, T_world_camera, landmark_, noisy, 7, k);
    ASSERT_TRUE(m.has_value());
    const Transform error = *m * truth.inverse();
    sum_t2 += error.translation().squaredNorm();
    sum_r2 += std::pow(Eigen::AngleAxisd(error.linear()).angle(), 2);
  }
  const double sigma_t = 0.005 + 0.005 * 2.0, sigma_r = 0.004 + 0.003 * 2.0;
  EXPECT_NEAR(std::sqrt(sum_t2 / n), std::sqrt(3.0) * sigma_t, 0.1 * sigma_t);
  EXPECT_NEAR(std::sqrt(sum_r2 / n), std::sqrt(3.0) * sigma_r, 0.1 * sigma_r);
  const auto a = observeLandmark(caster_, T_world_camera, landmark_, noisy, 7, 3);
  const auto b = observeLandmark(caster_, T_world_camera, landmark_, noisy, 7, 3);
  EXPECT_EQ(a->matrix(), b->matrix());
}

TEST(LandmarkSensorConfigTest, InvalidConfigsAreRejected) {
  LandmarkSensorConfig config;
  EXPECT_TRUE(config.isValid());
  config.half_fov_rad = 2.0;
  std::string error;
  EXPECT_FALSE(config.isValid(&error));
  EXPECT_NE(error.find("field of view"), std::string::npos);
}

}  // namespace
}  // namespace hobos::sim
