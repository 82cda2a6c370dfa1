#pragma once
// Path tracking for the differential-drive robot (paper 000 Section V-C: 20 Hz, 0.4 m/s):
// pure pursuit on a polyline (e.g. the B-spline smoother's samples). Each update finds the
// closest point ahead of the last one on the path, aims at the point `lookahead_m` further
// along it, and commands the arc through that point at the reference speed, slowing down for
// the end and for sharp arcs; a large heading error is first turned away on the spot.

#include <cstddef>
#include <string>
#include <vector>

#include "hobos/core/types.h"
#include "hobos/sim/diff_drive.h"
#include "hobos/sim/pose2d.h"

namespace hobos::plan {

struct PathTrackerConfig {
  double rate_hz = 20.0;             // control rate (the caller's loop)
  double reference_speed_mps = 0.4;  // cruise speed
  double max_speed_mps = 0.4;        // |v| command limit
  double max_turn_rate_rps = 1.5;    // |w| command limit
  double lookahead_m = 0.3;          // pure-pursuit lookahead along the path
  double goal_tolerance_m = 0.05;    // done within this distance of the path's end
  double slow_down_gain = 1.0;       // v <= gain * distance to the end, 1/s
  double min_speed_mps = 0.05;       // the slow-down never goes below this before done
  double turn_in_place_rad = 1.2;    // heading errors above this are turned on the spot
  double search_window_m = 1.0;      // the closest point is searched this far ahead
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

struct TrackingCommand {
  sim::Velocity velocity;      // command for the next 1 / rate_hz seconds
  bool done = false;           // the end is reached: the command is zero
  double cross_track_m = 0.0;  // distance from the robot to the path
  double remaining_m = 0.0;    // path length left from the closest point
};

class PathTracker {
 public:
  // Throws std::invalid_argument on an invalid config.
  explicit PathTracker(const PathTrackerConfig& config = PathTrackerConfig{});

  // A new path (x, y used; at least one point). Resets the progress.
  void setPath(const std::vector<Vec3d>& path);
  [[nodiscard]] TrackingCommand update(const sim::Pose2d& pose);
  [[nodiscard]] bool done() const { return done_; }
  [[nodiscard]] const PathTrackerConfig& config() const { return config_; }

 private:
  [[nodiscard]] Eigen::Vector2d pointAt(double s) const;  // at arc length s

  PathTrackerConfig config_;
  std::vector<Eigen::Vector2d> path_;
  std::vector<double> arc_;  // cumulative arc length at each vertex
  double progress_m_ = 0.0;  // arc length of the last closest point
  bool done_ = true;
};

}  // namespace hobos::plan
