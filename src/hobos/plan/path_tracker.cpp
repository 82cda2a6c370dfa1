#include "hobos/plan/path_tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hobos::plan {

namespace {

bool positiveFinite(double x) { return x > 0.0 && std::isfinite(x); }

}  // namespace

bool PathTrackerConfig::isValid(std::string* error) const {
  auto fail = [error](const char* why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!positiveFinite(rate_hz)) return fail("rate_hz must be positive");
  if (!positiveFinite(reference_speed_mps)) return fail("reference_speed_mps must be positive");
  if (!positiveFinite(max_speed_mps)) return fail("max_speed_mps must be positive");
  if (!positiveFinite(max_turn_rate_rps)) return fail("max_turn_rate_rps must be positive");
  if (!positiveFinite(lookahead_m)) return fail("lookahead_m must be positive");
  if (!positiveFinite(goal_tolerance_m)) return fail("goal_tolerance_m must be positive");
  if (!positiveFinite(slow_down_gain)) return fail("slow_down_gain must be positive");
  if (!(min_speed_mps >= 0.0) || !std::isfinite(min_speed_mps)) {
    return fail("min_speed_mps must be non-negative");
  }
  if (!positiveFinite(turn_in_place_rad)) return fail("turn_in_place_rad must be positive");
  if (!positiveFinite(search_window_m)) return fail("search_window_m must be positive");
  return true;
}

PathTracker::PathTracker(const PathTrackerConfig& config) : config_(config) {
  std::string error;
  if (!config.isValid(&error)) throw std::invalid_argument("PathTrackerConfig: " + error);
}

void PathTracker::setPath(const std::vector<Vec3d>& path) {
  path_.clear();
  arc_.clear();
  for (const Vec3d& p : path) {
    if (!p.allFinite()) throw std::invalid_argument("PathTracker: non-finite path point");
    const Eigen::Vector2d q(p.x(), p.y());
    if (!path_.empty() && (q - path_.back()).norm() < 1e-9) continue;
    arc_.push_back(path_.empty() ? 0.0 : arc_.back() + (q - path_.back()).norm());
    path_.push_back(q);
  }
  progress_m_ = 0.0;
  done_ = path_.empty();
}

Eigen::Vector2d PathTracker::pointAt(double s) const {
  if (s <= 0.0 || path_.size() == 1) return path_.front();
  if (s >= arc_.back()) return path_.back();
  const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
  const auto i = static_cast<std::size_t>(it - arc_.begin());  // arc_[i - 1] <= s < arc_[i]
  const double t = (s - arc_[i - 1]) / (arc_[i] - arc_[i - 1]);
  return path_[i - 1] + t * (path_[i] - path_[i - 1]);
}

TrackingCommand PathTracker::update(const sim::Pose2d& pose) {
  TrackingCommand cmd;
  if (path_.empty() || done_) {
    cmd.done = true;
    return cmd;
  }
  const Eigen::Vector2d robot(pose.x_m, pose.y_m);
  const double total = arc_.back();

  // Closest point on the path within the search window ahead of the last progress.
  double best_d2 = std::numeric_limits<double>::infinity();
  double best_s = progress_m_;
  if (path_.size() == 1) {
    best_d2 = (robot - path_.front()).squaredNorm();
  } else {
    const auto first = std::upper_bound(arc_.begin(), arc_.end(), progress_m_) - arc_.begin();
    for (auto i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(first, 1)); i < path_.size();
         ++i) {
      if (arc_[i - 1] > progress_m_ + config_.search_window_m) break;
      const Eigen::Vector2d d = path_[i] - path_[i - 1];
      const double len2 = d.squaredNorm();
      const double t = std::clamp((robot - path_[i - 1]).dot(d) / len2, 0.0, 1.0);
      const double s = arc_[i - 1] + t * std::sqrt(len2);
      if (s < progress_m_) continue;
      const double d2 = (robot - (path_[i - 1] + t * d)).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best_s = s;
      }
    }
    if (!std::isfinite(best_d2)) best_d2 = (robot - pointAt(progress_m_)).squaredNorm();
  }
  progress_m_ = std::max(progress_m_, best_s);
  cmd.cross_track_m = std::sqrt(best_d2);
  cmd.remaining_m = total - progress_m_;

  const Eigen::Vector2d end = path_.back();
  const double to_end = (end - robot).norm();
  const double c = std::cos(pose.yaw_rad);
  const double sn = std::sin(pose.yaw_rad);
  const Eigen::Vector2d end_local(c * (end.x() - robot.x()) + sn * (end.y() - robot.y()),
                                  -sn * (end.x() - robot.x()) + c * (end.y() - robot.y()));
  const bool near_end = cmd.remaining_m <= config_.lookahead_m;
  // Done at the end, or when the end has just been passed (it is behind, very close).
  if (near_end && (to_end <= config_.goal_tolerance_m ||
                   (end_local.x() < 0.0 && to_end <= 2.0 * config_.goal_tolerance_m))) {
    done_ = true;
    cmd.done = true;
    return cmd;
  }

  const Eigen::Vector2d target = pointAt(std::min(progress_m_ + config_.lookahead_m, total));
  const Eigen::Vector2d d = target - robot;
  const double lx = c * d.x() + sn * d.y();
  const double ly = -sn * d.x() + c * d.y();
  const double dist2 = lx * lx + ly * ly;
  const double alpha = std::atan2(ly, lx);
  if (std::abs(alpha) > config_.turn_in_place_rad || dist2 < 1e-12) {
    cmd.velocity.v_mps = 0.0;
    cmd.velocity.w_rps = dist2 < 1e-12 ? 0.0 : std::copysign(config_.max_turn_rate_rps, alpha);
    return cmd;
  }
  const double curvature = 2.0 * ly / dist2;
  double v = std::min({config_.reference_speed_mps, config_.max_speed_mps,
                       config_.slow_down_gain * (cmd.remaining_m + to_end) * 0.5});
  v = std::max(v, std::min(config_.min_speed_mps, config_.max_speed_mps));
  double w = curvature * v;
  if (std::abs(w) > config_.max_turn_rate_rps) {  // keep the arc, slow down
    w = std::copysign(config_.max_turn_rate_rps, w);
    v = w / curvature;
  }
  cmd.velocity.v_mps = v;
  cmd.velocity.w_rps = w;
  return cmd;
}

}  // namespace hobos::plan
