#pragma once
// Drives a ground robot along a scripted route: turn towards the next waypoint, then go at
// the reference speed (paper 000, Section V: 0.4 m/s), slowing down to turn.

#include <cstddef>
#include <optional>

#include "hobos/sim/diff_drive.h"
#include "hobos/sim/world.h"

namespace hobos::mission {

struct RouteFollowerConfig {
  double speed_mps = 0.4;
  double turn_gain = 2.0;          // w = gain * heading error
  double turn_in_place_rad = 0.6;  // above this heading error, turn without moving
  double waypoint_tolerance_m = 0.25;
};

class RouteFollower {
 public:
  // Follows `route` `laps` times (an open route once), starting at the waypoint nearest to
  // the robot's start, ending where it started.
  RouteFollower(const sim::Route& route, int laps, const sim::Pose2d& start,
                RouteFollowerConfig config = {});

  // The command for the robot at `pose`; nothing once the route is done.
  [[nodiscard]] std::optional<sim::Velocity> command(const sim::Pose2d& pose);
  [[nodiscard]] bool done() const { return next_ >= targets_.size(); }
  [[nodiscard]] double lengthM() const;  // of the whole route from the start

 private:
  std::vector<Eigen::Vector2d> targets_;
  std::size_t next_ = 0;
  RouteFollowerConfig config_;
  Eigen::Vector2d start_;
};

}  // namespace hobos::mission
