// Vision Markov localization against a first run's view map, in the simulator: a robot whose
// odometry drifts stays localized by its camera; the fix is judged against the true pose.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "hobos/agent/visual_localizer.h"
#include "hobos/core/error.h"
#include "hobos/mission/sim_mission.h"
#include "hobos/sim/color_camera.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/vision/grey_image.h"
#include "hobos/vision/sift_features.h"
#include "support/two_rooms.h"

namespace hobos::agent {
namespace {

// The scavenger's camera: 0.45 m up, pitched 15 degrees down (here at 320 x 240).
Transform robotCamera() {
  return mission::robotFromCamera(0.45) * Eigen::AngleAxisd(-15.0 * M_PI / 180.0, Vec3d::UnitX());
}

struct Scene {
  sim::World world = test::twoRooms({}, /*pillar=*/false);
  sim::RayCaster caster{world.mesh};
  sim::ColorCamera camera{[] {
    sim::ColorCameraConfig c;
    c.width_px = 320;
    c.height_px = 240;
    c.pixel_noise_sigma = 2.0;
    return c;
  }()};

  vision::ImageFeatures seen(const sim::Pose2d& pose, std::uint64_t frame) const {
    const sim::ColorImage rgb = camera.render(caster, sim::SurfaceImages{},
                                              sim::toTransform(pose, 0.0) * robotCamera(), frame);
    return vision::extractSiftFeatures(vision::greyFromRgb(rgb.width_px, rgb.height_px, rgb.rgb));
  }
};

// The first run: through the door along y = 2.2 to the far room facing +x, a turn on the
// spot, back along y = 2.9 facing -x; a view every 0.3 m and every 30 degrees of the turn.
std::shared_ptr<const vision::ViewMap> firstRun(const Scene& scene) {
  std::vector<sim::Pose2d> poses;
  for (double x = 1.0; x <= 11.0; x += 0.3) poses.push_back({x, 2.2, 0.0});
  for (int a = 1; a < 6; ++a) poses.push_back({11.0, 2.5, a * M_PI / 6.0});
  for (double x = 11.0; x >= 1.0; x -= 0.3) poses.push_back({x, 2.9, M_PI});
  std::vector<vision::MapView> views;
  for (std::size_t k = 0; k < poses.size(); ++k)
    views.push_back(
        {scene.seen(poses[k], 1000 + k), sim::toTransform(poses[k], 0.0) * robotCamera()});
  vision::ViewMapConfig config;
  config.partition.min_matched_fraction = 0.2;
  return std::make_shared<const vision::ViewMap>(vision::ViewMap::build(std::move(views), config));
}

TEST(VisualLocalizer, KeepsADriftingRobotOnItsTrueTrack) {
  const Scene scene;
  const auto map = firstRun(scene);
  ASSERT_GT(map->locationCount(), 2);
  VisualLocalizer localizer(map, robotCamera(), scene.camera.intrinsics());

  // The hunt: 0.3 m beside the first run's way out, facing a little left; the odometry's
  // heading drifts 2 degrees per metre and its distance is 5% long.
  std::vector<double> odometry_error, localized_error;
  int fixes = 0;
  for (int k = 0; k < 30; ++k) {
    const double s = 0.3 * k;
    const sim::Pose2d truth{1.3 + s, 2.5, 0.05};
    const double drift = 2.0 * M_PI / 180.0 * s;
    const sim::Pose2d odometry{1.3 + 1.05 * s * std::cos(drift / 2),
                               2.5 + 1.05 * s * std::sin(drift / 2), 0.05 + drift};
    const LocalizationStep step = localizer.onImage(scene.seen(truth, std::uint64_t(k)), odometry);
    fixes += step.fixed;
    const sim::Pose2d estimate = localizer.pose(odometry);
    odometry_error.push_back(std::hypot(odometry.x_m - truth.x_m, odometry.y_m - truth.y_m));
    localized_error.push_back(std::hypot(estimate.x_m - truth.x_m, estimate.y_m - truth.y_m));
    EXPECT_LT(std::abs(sim::wrapAngle(estimate.yaw_rad - truth.yaw_rad)), 0.1) << "step " << k;
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::printf(
      "%d locations, %d fixes; odometry off %.2f m at the end, localized %.2f m (median %.2f m)\n",
      map->locationCount(), fixes, odometry_error.back(), localized_error.back(),
      median(localized_error));
  EXPECT_GT(fixes, 20);
  EXPECT_GT(odometry_error.back(), 0.6);
  EXPECT_LT(localized_error.back(), 0.25);
  EXPECT_LT(median(localized_error), 0.2);
}

TEST(VisualLocalizer, ASwitchTakesFixesOnlyWhereTheBestMatchedViewIsOfTheHmmsLocation) {
  const Scene scene;
  const auto map = firstRun(scene);
  VisualLocalizerConfig config;
  config.fix_needs_naive_agreement = true;
  VisualLocalizer localizer(map, robotCamera(), scene.camera.intrinsics(), config);
  // Along the first run's way out; the 11th image shows a third of its own keys and all of a
  // view of the far room (as a poster of it would): its best matched view is there, where the
  // HMM, coming from its neighbours, cannot be.
  int fixes = 0;
  for (int k = 0; k < 14; ++k) {
    const sim::Pose2d truth{1.3 + 0.2 * k, 2.2, 0.0};
    vision::ImageFeatures image = scene.seen(truth, std::uint64_t(k));
    if (k == 10) {
      vision::ImageFeatures mixed = scene.seen({9.5, 2.9, M_PI}, 99);
      for (std::size_t i = 0; i < image.size(); i += 3) {
        mixed.keypoints.push_back(image.keypoints[i]);
        const auto d = image.descriptor(i);
        mixed.descriptors.insert(mixed.descriptors.end(), d.begin(), d.end());
      }
      image = std::move(mixed);
    }
    const LocalizationStep step = localizer.onImage(image, truth);
    fixes += step.fixed;
    const bool agree = step.naive_location == step.location.location;
    EXPECT_EQ(agree, k != 10) << "step " << k;
    if (!agree) {
      EXPECT_FALSE(step.fixed);
      EXPECT_EQ(step.why_not, "the best matched view is of another location");
    }
  }
  EXPECT_GE(fixes, 10);
}

TEST(VisualLocalizer, ThePredictionsUncertaintyGrowsWithTheDistanceNotWithTheImageRate) {
  // Blind images along 10 m and a quarter turn: one every 0.1 m, or one every 2 m.
  const Scene scene;
  const auto map = firstRun(scene);
  const VisualLocalizerConfig config;
  const auto after = [&](int images) {
    VisualLocalizer localizer(map, robotCamera(), scene.camera.intrinsics(), config);
    for (int k = 0; k <= images; ++k) {
      const double f = double(k) / images;
      (void)localizer.onImage(vision::ImageFeatures{}, {1.0 + 10.0 * f, 2.2, f * M_PI / 2});
    }
    return localizer.covariance();
  };
  const Mat3d often = after(100), seldom = after(5);
  const double sigma_m = std::hypot(config.start_sigma_m, 10.0 * config.sigma_m_per_m);
  const double sigma_rad = std::hypot(
      config.start_sigma_rad, 10.0 * config.sigma_rad_per_m + M_PI / 2 * config.sigma_rad_per_rad);
  for (const Mat3d& P : {often, seldom}) {
    EXPECT_NEAR(std::sqrt(P(0, 0)), sigma_m, 1e-9);
    EXPECT_NEAR(std::sqrt(P(1, 1)), sigma_m, 1e-9);
    EXPECT_NEAR(std::sqrt(P(2, 2)), sigma_rad, 1e-9);
  }
}

TEST(VisualLocalizer, ABlindCameraKeepsTheOdometryAndBadInputIsRefused) {
  const Scene scene;
  const auto map = firstRun(scene);
  VisualLocalizer localizer(map, robotCamera(), scene.camera.intrinsics());
  const sim::Pose2d odometry{2.0, 2.2, 0.0};
  const LocalizationStep blind = localizer.onImage(vision::ImageFeatures{}, odometry);
  EXPECT_FALSE(blind.fixed);
  EXPECT_EQ(blind.location.use, vision::ObservationUse::kPredictionOnly);
  const sim::Pose2d unchanged = localizer.pose(odometry);
  EXPECT_DOUBLE_EQ(unchanged.x_m, 2.0);
  EXPECT_DOUBLE_EQ(unchanged.y_m, 2.2);

  VisualLocalizerConfig bad;
  bad.gate_sigma = 0.0;
  EXPECT_THROW(VisualLocalizer(map, robotCamera(), scene.camera.intrinsics(), bad), InputError);
  EXPECT_THROW(VisualLocalizer(map, robotCamera(), PinholeIntrinsics{}), InputError);
  std::vector<vision::MapView> no_pose{map->view(0), map->view(1)};
  no_pose[1].T_world_camera.reset();
  const auto unposed = std::make_shared<const vision::ViewMap>(vision::ViewMap::build(no_pose));
  EXPECT_THROW(VisualLocalizer(unposed, robotCamera(), scene.camera.intrinsics()), InputError);
}

}  // namespace
}  // namespace hobos::agent
