#include "hobos/agent/visual_localizer.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/vision/camera_levelling.h"
#include "hobos/vision/view_offset.h"

namespace hobos::agent {
namespace {

// Gravity (down) in a camera's frame, from its rotation in the world (z up).
Mat3d levellingOf(const Mat3d& R_parent_camera) {
  return vision::levellingRotation(R_parent_camera.transpose() * Vec3d(0.0, 0.0, -1.0));
}

Eigen::Vector2d rotated(double yaw, const Eigen::Vector2d& v) {
  return Eigen::Rotation2Dd(yaw) * v;
}

}  // namespace

bool VisualLocalizerConfig::isValid(std::string* error) const {
  auto fail = [error](const char* why) {
    if (error != nullptr) *error = std::string("VisualLocalizerConfig: ") + why;
    return false;
  };
  if (!index.isValid(error) || !hmm.isValid(error) || !match.isValid(error) ||
      !ransac.isValid(error))
    return false;
  if (fix_views < 1 || min_view_matches < 4) return fail("fix_views >= 1, min_view_matches >= 4");
  for (const double sigma : {start_sigma_m, start_sigma_rad, image_noise, min_bearing_sigma_rad,
                             heading_sigma_rad, gate_sigma})
    if (!(sigma > 0.0)) return fail("sigmas, the image noise and the gate must be > 0");
  for (const double growth : {sigma_m_per_m, sigma_rad_per_m, sigma_rad_per_rad})
    if (!(growth >= 0.0)) return fail("the prediction's growth must be >= 0");
  return true;
}

VisualLocalizer::VisualLocalizer(std::shared_ptr<const vision::ViewMap> map,
                                 const Transform& T_robot_camera,
                                 const PinholeIntrinsics& intrinsics,
                                 const VisualLocalizerConfig& config)
    : map_(std::move(map)),
      T_robot_camera_(T_robot_camera),
      intrinsics_(intrinsics),
      config_(config),
      index_(*map_, config.index),
      hmm_(map_->graph().transitionMatrix(), config.hmm),
      R_level_current_(levellingOf(T_robot_camera.linear())) {
  P_at_fix_.diagonal() << std::pow(config.start_sigma_m, 2), std::pow(config.start_sigma_m, 2),
      std::pow(config.start_sigma_rad, 2);
  P_ = P_at_fix_;
  std::string error;
  if (!config.isValid(&error)) throw InputError("visual localizer: " + error);
  if (!intrinsics.isValid(&error)) throw InputError("visual localizer: intrinsics: " + error);
  for (int v = 0; v < map_->viewCount(); ++v)
    if (!map_->view(v).T_world_camera)
      throw InputError("visual localizer: view " + std::to_string(v) +
                       " of the map has no recorded pose");
}

sim::Pose2d VisualLocalizer::pose(const sim::Pose2d& odometry) const {
  return sim::compose(correction_, odometry);
}

LocalizationStep VisualLocalizer::onImage(const vision::ImageFeatures& image,
                                          const sim::Pose2d& odometry) {
  LocalizationStep step;
  // Prediction: the estimate follows the odometry, and its uncertainty grows in proportion to
  // the distance driven and the angle turned since the last fix (odometry drifts by a scale
  // bias, which does not average out). Adding (sigma * step)^2 for each image instead made the
  // growth depend on how often images come: at 0.15 m per image, sigma after 10 m was 0.06 m,
  // not 0.5 m, and the gate then dropped the right views after a wrong fix for minutes.
  if (last_odometry_) {
    const sim::Pose2d delta = sim::between(*last_odometry_, odometry);
    driven_since_fix_m_ += std::hypot(delta.x_m, delta.y_m);
    turned_since_fix_rad_ += std::abs(delta.yaw_rad);
  }
  last_odometry_ = odometry;
  P_ = P_at_fix_;
  P_(0, 0) += std::pow(config_.sigma_m_per_m * driven_since_fix_m_, 2);
  P_(1, 1) += std::pow(config_.sigma_m_per_m * driven_since_fix_m_, 2);
  P_(2, 2) += std::pow(config_.sigma_rad_per_m * driven_since_fix_m_ +
                           config_.sigma_rad_per_rad * turned_since_fix_rad_,
                       2);
  const vision::ImageFeatures query = vision::strongestKeypoints(image, config_.query_keys);
  const vision::ViewMapCorrespondences c = index_.match(query);
  step.location = hmm_.update(c.location_matches);  // Eqs. (1)-(3)
  step.location_matches = c.location_matches;
  step.naive_location = c.best_location;
  if (step.location.use == vision::ObservationUse::kPredictionOnly) {
    step.why_not = "nothing matched";
    return step;
  }
  if (config_.fix_needs_naive_agreement && step.naive_location != step.location.location) {
    step.why_not = "the best matched view is of another location";
    return step;
  }
  // The location's best matched views.
  std::vector<int> views = map_->viewsOf(step.location.location);
  std::sort(views.begin(), views.end(), [&](int a, int b) {
    return c.view_matches[std::size_t(a)] > c.view_matches[std::size_t(b)];
  });
  if (int(views.size()) > config_.fix_views) views.resize(std::size_t(config_.fix_views));

  const sim::Pose2d predicted = pose(odometry);

  // The camera's centre predicted, and the camera's heading on the robot.
  const Eigen::Vector2d t_robot_camera = T_robot_camera_.translation().head<2>();
  const Vec3d forward_robot =
      T_robot_camera_.linear() * R_level_current_.transpose() * Vec3d::UnitZ();
  const double camera_yaw_in_robot = std::atan2(forward_robot.y(), forward_robot.x());
  const Eigen::Vector2d prior =
      Eigen::Vector2d(predicted.x_m, predicted.y_m) + rotated(predicted.yaw_rad, t_robot_camera);
  const Eigen::Matrix2d P_xy = P_.topLeftCorner<2, 2>();
  const double predicted_camera_yaw = predicted.yaw_rad + camera_yaw_in_robot;
  const double gate2 = config_.gate_sigma * config_.gate_sigma;

  // The update in information form: the prior plus every ray the gate keeps.
  Eigen::Matrix2d information = P_xy.inverse();
  Eigen::Vector2d b = information * prior;
  double yaw_information = 0.0, yaw_weighted = 0.0;  // headings, as offsets from the prediction
  for (const int v : views) {
    if (c.view_matches[std::size_t(v)] < config_.min_view_matches) break;
    const vision::MapView& view = map_->view(v);
    std::vector<vision::NormalizedCorrespondence> pairs =
        vision::viewCorrespondences(view.features, query, intrinsics_, config_.match);
    if (int(pairs.size()) < std::max(4, config_.ransac.min_inliers)) continue;
    const Mat3d R_world_view = view.T_world_camera->linear();
    const Mat3d R_level_view = levellingOf(R_world_view);
    for (vision::NormalizedCorrespondence& p : pairs)
      p = vision::levelled(p, R_level_view, R_level_current_);
    const vision::PlanarRansacResult r = vision::estimatePlanarMotionRansac(pairs, config_.ransac);
    if (!r.found) continue;
    // The levelled view camera's axes on the floor.
    const Mat3d R_world_level = R_world_view * R_level_view.transpose();
    const Eigen::Vector2d forward = (R_world_level * Vec3d::UnitZ()).head<2>().normalized();
    const Eigen::Vector2d right = (R_world_level * Vec3d::UnitX()).head<2>().normalized();
    const Eigen::Vector2d centre = view.T_world_camera->translation().head<2>();
    // The heading: the view's plus the turn (theta > 0: to the left).
    const double yaw_offset = sim::wrapAngle(std::atan2(forward.y(), forward.x()) +
                                             r.motion.theta_rad - predicted_camera_yaw);
    if (yaw_offset * yaw_offset >
        gate2 * (P_(2, 2) + config_.heading_sigma_rad * config_.heading_sigma_rad)) {
      ++step.outliers;
      continue;
    }
    // No parallax: the robot may stand at the view or see only far points (down a corridor),
    // so the view gives the heading alone.
    if (r.motion.translation_observable) {
      const Vec3d d = r.motion.secondCentreDirectionInFirst();
      const Eigen::Vector2d direction = (d.x() * right + d.z() * forward).normalized();
      const Eigen::Vector2d normal(-direction.y(), direction.x());
      const double bearing_sigma = std::max(config_.min_bearing_sigma_rad,
                                            config_.image_noise / r.motion.median_parallax_rad);
      const double sigma = bearing_sigma * std::max(0.3, (prior - centre).norm());
      const double innovation = normal.dot(centre - prior);
      if (direction.dot(prior - centre) < 0.0 ||
          innovation * innovation > gate2 * (sigma * sigma + normal.dot(P_xy * normal))) {
        ++step.outliers;
        continue;
      }
      const double w = 1.0 / (sigma * sigma);
      information += w * normal * normal.transpose();
      b += w * normal * normal.dot(centre);
    }
    const double w_yaw = 1.0 / std::pow(config_.heading_sigma_rad, 2);
    yaw_information += w_yaw;
    yaw_weighted += w_yaw * yaw_offset;
    ++step.rays;
  }
  if (step.rays == 0) {
    step.why_not = step.outliers > 0 ? "every view's offset is an outlier"
                                     : "no view of the location gave an offset";
    refused_ += step.outliers > 0;
    return step;
  }
  const Eigen::Matrix2d P_xy_after = information.inverse();
  const Eigen::Vector2d camera_xy = P_xy_after * b;
  // The heading: a scalar Kalman update by the views' mean.
  const double yaw_measured_variance = 1.0 / yaw_information;
  const double K = P_(2, 2) / (P_(2, 2) + yaw_measured_variance);
  const double base_yaw = sim::wrapAngle(predicted.yaw_rad + K * (yaw_weighted / yaw_information));
  const Eigen::Vector2d base_xy = camera_xy - rotated(base_yaw, t_robot_camera);
  step.fix = {base_xy.x(), base_xy.y(), base_yaw};
  const double yaw_variance_after = (1.0 - K) * P_(2, 2);
  P_.setZero();
  P_.topLeftCorner<2, 2>() = P_xy_after;
  P_(2, 2) = yaw_variance_after;
  P_at_fix_ = P_;
  driven_since_fix_m_ = turned_since_fix_rad_ = 0.0;
  correction_ = sim::compose(step.fix, sim::between(odometry, sim::Pose2d{}));
  step.fixed = true;
  return step;
}

}  // namespace hobos::agent
