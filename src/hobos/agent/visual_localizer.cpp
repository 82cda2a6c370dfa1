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

// The strongest `count` keys of an image (all of them for 0 or fewer keys).
vision::ImageFeatures strongest(const vision::ImageFeatures& image, int count) {
  if (count <= 0 || int(image.size()) <= count) return image;
  std::vector<std::size_t> order(image.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::nth_element(order.begin(), order.begin() + count, order.end(),
                   [&](std::size_t a, std::size_t b) {
                     return image.keypoints[a].response > image.keypoints[b].response;
                   });
  vision::ImageFeatures kept;
  for (int i = 0; i < count; ++i) {
    const std::size_t k = order[std::size_t(i)];
    kept.keypoints.push_back(image.keypoints[k]);
    const auto d = image.descriptor(k);
    kept.descriptors.insert(kept.descriptors.end(), d.begin(), d.end());
  }
  return kept;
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
  if (!(bearing_sigma_rad > 0.0) || !(prior_sigma_m > 0.0) || !(near_view_sigma_m > 0.0))
    return fail("sigmas must be > 0");
  if (!(max_jump_m > 0.0) || !(max_turn_rad > 0.0)) return fail("gates must be > 0");
  if (!(gain > 0.0 && gain <= 1.0)) return fail("gain must be in (0, 1]");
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
  const vision::ImageFeatures query = strongest(image, config_.query_keys);
  const vision::ViewMapCorrespondences c = index_.match(query);
  step.location = hmm_.update(c.location_matches);  // Eqs. (1)-(3)
  step.naive_location = c.best_location;
  if (step.location.use == vision::ObservationUse::kPredictionOnly) {
    step.why_not = "nothing matched";
    return step;
  }
  // The location's best matched views.
  std::vector<int> views = map_->viewsOf(step.location.location);
  std::sort(views.begin(), views.end(), [&](int a, int b) {
    return c.view_matches[std::size_t(a)] > c.view_matches[std::size_t(b)];
  });
  if (int(views.size()) > config_.fix_views) views.resize(std::size_t(config_.fix_views));

  // The camera's centre and heading predicted from the odometry.
  const sim::Pose2d predicted = pose(odometry);
  const Eigen::Vector2d t_robot_camera = T_robot_camera_.translation().head<2>();
  const Vec3d forward_robot =
      T_robot_camera_.linear() * R_level_current_.transpose() * Vec3d::UnitZ();
  const double camera_yaw_in_robot = std::atan2(forward_robot.y(), forward_robot.x());
  const Eigen::Vector2d prior =
      Eigen::Vector2d(predicted.x_m, predicted.y_m) + rotated(predicted.yaw_rad, t_robot_camera);

  // Normal equations of the rays, the view points and the prior (see the header).
  Eigen::Matrix2d H = Eigen::Matrix2d::Identity() / std::pow(config_.prior_sigma_m, 2);
  Eigen::Vector2d b = H * prior;
  double sin_sum = 0.0, cos_sum = 0.0;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> rays;  // centre, direction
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
    const double yaw = std::atan2(forward.y(), forward.x()) + r.motion.theta_rad;  // > 0: left
    sin_sum += std::sin(yaw);
    cos_sum += std::cos(yaw);
    ++step.rays;
    if (!r.motion.translation_observable) {  // no parallax: at the view
      const double w = 1.0 / std::pow(config_.near_view_sigma_m, 2);
      H += w * Eigen::Matrix2d::Identity();
      b += w * centre;
      continue;
    }
    const Vec3d d = r.motion.secondCentreDirectionInFirst();
    const Eigen::Vector2d direction = (d.x() * right + d.z() * forward).normalized();
    const Eigen::Vector2d normal(-direction.y(), direction.x());
    const double range = std::max(0.3, (prior - centre).norm());
    const double w = 1.0 / std::pow(config_.bearing_sigma_rad * range, 2);
    H += w * normal * normal.transpose();
    b += w * normal * normal.dot(centre);
    rays.emplace_back(centre, direction);
  }
  if (step.rays == 0) {
    step.why_not = "no view of the location gave an offset";
    return step;
  }
  const Eigen::Vector2d camera_xy = H.ldlt().solve(b);
  for (const auto& [centre, direction] : rays)
    if (direction.dot(camera_xy - centre) < -0.2) {
      step.why_not = "the fix lies behind a view";
      ++refused_;
      return step;
    }
  const double base_yaw = sim::wrapAngle(std::atan2(sin_sum, cos_sum) - camera_yaw_in_robot);
  const Eigen::Vector2d base_xy = camera_xy - rotated(base_yaw, t_robot_camera);
  step.fix = {base_xy.x(), base_xy.y(), base_yaw};
  const sim::Pose2d off = sim::between(predicted, step.fix);
  if (std::hypot(off.x_m, off.y_m) > config_.max_jump_m ||
      std::abs(off.yaw_rad) > config_.max_turn_rad) {
    step.why_not = "the fix is too far from the estimate";
    ++refused_;
    return step;
  }
  // Move the estimate `gain` of the way, then keep the odometry's increments from there.
  const sim::Pose2d target = sim::compose(
      predicted, {config_.gain * off.x_m, config_.gain * off.y_m, config_.gain * off.yaw_rad});
  correction_ = sim::compose(target, sim::between(odometry, sim::Pose2d{}));
  step.fixed = true;
  ++fixes_;
  return step;
}

}  // namespace hobos::agent
