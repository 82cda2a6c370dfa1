#include "hobos/mission/route_follower.h"

#include <algorithm>
#include <cmath>

namespace hobos::mission {

RouteFollower::RouteFollower(const sim::Route& route, int laps, const sim::Pose2d& start,
                             RouteFollowerConfig config)
    : config_(config), start_(start.x_m, start.y_m) {
  const auto& w = route.waypoints_world;
  if (w.empty()) return;
  std::size_t first = 0;
  for (std::size_t i = 1; i < w.size(); ++i)
    if ((w[i] - start_).norm() < (w[first] - start_).norm()) first = i;
  const int rounds = route.closed ? std::max(laps, 1) : 1;
  for (int lap = 0; lap < rounds; ++lap)
    for (std::size_t k = 0; k < w.size(); ++k) {
      const std::size_t i = route.closed ? (first + k) % w.size() : k;
      targets_.push_back(w[i]);
    }
  if (route.closed) targets_.push_back(w[first]);
  targets_.push_back(start_);  // back to where it started
}

std::optional<sim::Velocity> RouteFollower::command(const sim::Pose2d& pose) {
  const Eigen::Vector2d p(pose.x_m, pose.y_m);
  while (next_ < targets_.size() && (targets_[next_] - p).norm() < config_.waypoint_tolerance_m)
    ++next_;
  if (done()) return std::nullopt;
  const Eigen::Vector2d to = targets_[next_] - p;
  const double error = sim::wrapAngle(std::atan2(to.y(), to.x()) - pose.yaw_rad);
  const double w = config_.turn_gain * error;
  if (std::abs(error) > config_.turn_in_place_rad) return sim::Velocity{0.0, w};
  const double v = config_.speed_mps * std::cos(error) * std::min(1.0, to.norm() / 0.5 + 0.2);
  return sim::Velocity{v, w};
}

double RouteFollower::lengthM() const {
  double length = 0.0;
  Eigen::Vector2d at = start_;
  for (const auto& t : targets_) {
    length += (t - at).norm();
    at = t;
  }
  return length;
}

}  // namespace hobos::mission
