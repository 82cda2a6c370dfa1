#pragma once
// How a scavenger robot gets round its region (HOBOS paper, "Path Planning and Navigation"):
// it drives from stop to stop of its coverage tour with D* Lite on a grid of the floor plan.
// Cells the plan does not show are free (the optimistic style); what the infrared sensors
// meet on the way (people, furniture not on the plan) is marked blocked, and D* Lite repairs
// the path instead of planning anew. People walk on, so a mark is forgotten after a while;
// one sensed again soon after it was forgotten is not a passer-by, and is kept longer.
// When its bumper touches something (a door jamb missed because the pose has drifted), it
// backs off, marks the cell it touched and repairs the path the same way.
// At each stop the robot turns once on the spot, so that its camera sees all round. A stop
// it cannot reach is skipped: after max_plan_failures plans when the floor plan itself has no
// path there, after no progress along its path for stall_timeout_s, or when it has taken
// stall_timeout_s plus stop_time_factor times as long as the longest path planned to it needs
// at the reference speed. Shut in by its marks alone, it turns on the spot, and a beam that
// passes through a mark's cell clears it.

#include <array>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hobos/plan/dstar_lite.h"
#include "hobos/plan/path_tracker.h"

namespace hobos::agent {

struct StopNavigatorConfig {
  plan::PathTrackerConfig tracker;
  double robot_radius_m = 0.25;  // blocked cells of the plan and of the sensors grow by this
  bool look_around = true;       // a full turn at each stop
  double look_turn_rate_rps = 0.8;
  double stop_tolerance_m = 0.3;  // a stop is reached this close
  double ir_block_m = 0.6;        // readings closer than this mark the cell they hit
  double ir_halt_m = 0.25;        // closer than this, driving on: stop and turn away, ...
  double ir_escape_m = 0.3;       // ... then, clear, drive this far straight on (not into
                                  // what the plan blocks or the bumper marked) ...
  double ir_escape_mps = 0.15;    // ... at this speed before following the path again
  double block_memory_s = 8.0;    // a sensed mark is forgotten after this long, ...
  // ... but kept this long when sensed again within this long of being forgotten: what stays
  // put is seldom a person (an object past a door, which sent the robot to and fro)
  double block_memory_again_s = 60.0;
  double bump_memory_s = 60.0;  // a bump's mark: what the sensors miss is seldom a person
  // After a bump the robot moves this far away from the contacts of the last
  // bump_escape_window_s: back (or forward) along its axis when that way makes at least
  // bump_escape_min_angle_rad with every one of them; otherwise it first turns on the spot to
  // the way out, against the sum of their directions (sideways out of a wedge) ...
  double bump_back_off_m = 0.15;
  double bump_back_off_mps = 0.1;  // ... at this speed
  double bump_escape_window_s = 3.0;
  double bump_escape_min_angle_rad = 100.0 * M_PI / 180.0;
  int max_plan_failures = 3;
  double retry_after_s = 2.0;  // a failed plan is tried again after this long (people move)
  double stall_timeout_s = 30.0;
  // Progress along each repaired path does not show a robot sent to and fro between two ways
  // (what blocks one forgotten before the other is done); this bound on a stop's time does.
  double stop_time_factor = 2.0;
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

// One infrared reading: where the sensor is on the robot and what it measured (none: nothing
// within range).
struct RangeReading {
  Transform T_robot_sensor = Transform::Identity();  // beam along the sensor's +x
  std::optional<double> range_m;
};

enum class NavigationState : std::uint8_t { kDriving, kLooking, kDone };

// How a stop of the tour ended: reached (and looked round), or skipped for one of the reasons
// above.
enum class StopOutcome : std::uint8_t { kReached, kNoProgress, kTookTooLong, kNoPlan };
[[nodiscard]] const char* toString(StopOutcome outcome);

struct StopRecord {
  StopOutcome outcome = StopOutcome::kReached;
  double begun_s = 0.0, ended_s = 0.0;  // its first step, and when it was reached or skipped
  double longest_path_m = 0.0;          // the longest path planned to it (0: none)
};
[[nodiscard]] std::size_t countStops(const std::vector<StopRecord>& stops, StopOutcome outcome);

class StopNavigator {
 public:
  // `floor_plan`: the known map (its geometry set, occupied cells blocked); `stops_world`: the
  // tour, in order. Throws InputError for an invalid config or an empty plan.
  StopNavigator(const plan::GridMap& floor_plan, std::vector<Eigen::Vector2d> stops_world,
                const StopNavigatorConfig& config = {});

  // The velocity until the next call, from the pose and the latest readings.
  [[nodiscard]] sim::Velocity step(double time_s, const sim::Pose2d& pose,
                                   const std::vector<RangeReading>& readings);
  // The bumper touched something at `contact_robot` (robot frame) when the robot was at `pose`.
  void onBump(double time_s, const sim::Pose2d& pose, const Vec3d& contact_robot);

  [[nodiscard]] NavigationState state() const { return state_; }
  [[nodiscard]] bool done() const { return state_ == NavigationState::kDone; }
  // The stops done with, in the tour's order.
  [[nodiscard]] const std::vector<StopRecord>& stopsDone() const { return done_stops_; }
  [[nodiscard]] std::size_t stopsReached() const {
    return countStops(done_stops_, StopOutcome::kReached);
  }
  [[nodiscard]] std::size_t stopsSkipped() const { return done_stops_.size() - stopsReached(); }
  [[nodiscard]] std::size_t replans() const { return replans_; }
  [[nodiscard]] std::size_t cellsSensed() const { return sensed_total_; }
  [[nodiscard]] std::size_t bumps() const { return bumps_; }
  // The path being followed (world x, y), empty when none.
  [[nodiscard]] const std::vector<Vec3d>& path() const { return path_; }
  [[nodiscard]] const plan::GridMap& map() const { return planner_->map(); }

 private:
  [[nodiscard]] static std::optional<plan::Cell> nearestFree(const plan::GridMap& map,
                                                             plan::Cell c);
  bool planToStop(const sim::Pose2d& pose);
  // `planner`'s plan from the robot's cell (or the nearest free one) to the stop's.
  [[nodiscard]] bool planOn(plan::DStarLite& planner, const sim::Pose2d& pose) const;
  // Whether driving distance_m straight on keeps the robot's centre off what the floor plan
  // (grown by the robot's radius) blocks and what the bumper marked, or brings it off: never
  // from free cells into blocked ones, and ending on a free one. The infrared's own marks do
  // not count: they surround what it has just turned away from.
  [[nodiscard]] bool straightOnIsClear(const sim::Pose2d& pose, double distance_m) const;
  [[nodiscard]] bool bumpedNear(const Eigen::Vector2d& p_world) const;
  void followPlannerPath();  // the planner's path, in metres, to the tracker
  void nextStop(double time_s, StopOutcome outcome);
  void markReadings(double time_s, const sim::Pose2d& pose,
                    const std::vector<RangeReading>& readings);
  // A beam's marks up to what it meets (or ir_block_m) are cleared: what was there has gone
  // (a person walked on), and a mark sensed there next is not "sensed again". Bump marks stay.
  // Only while shut in: beams that pass a desk leg cut its marks, and the robot bumped it.
  void clearAlongBeams(const Transform& T_world_robot, const std::vector<RangeReading>& readings,
                       std::vector<plan::CellChange>* changes);
  // Marks the cell under `hit_world` as blocked for memory_s from time_s (or longer: if marked
  // so, or if sensed again soon after a mark there was forgotten).
  void markHit(double time_s, double memory_s, const Vec3d& hit_world,
               std::vector<plan::CellChange>* changes);
  // D* Lite's repair for these changes, from the robot's cell.
  void repair(double time_s, const sim::Pose2d& pose, const std::vector<plan::CellChange>& changes);
  void setCells(plan::Cell center, bool blocked, std::vector<plan::CellChange>* changes);

  StopNavigatorConfig config_;
  plan::GridMap known_;  // the floor plan grown by the robot radius
  std::unique_ptr<plan::DStarLite> planner_;
  plan::PathTracker tracker_;
  std::vector<Eigen::Vector2d> stops_;
  std::vector<StopRecord> done_stops_;
  std::size_t next_ = 0, replans_ = 0, sensed_total_ = 0, bumps_ = 0;
  NavigationState state_ = NavigationState::kDriving;
  bool planned_ = false;
  int failures_ = 0;
  bool shut_in_ = false;  // the last plan failed for the marks alone
  double failed_at_s_ = -1e300;
  double turned_rad_ = 0.0, last_yaw_rad_ = 0.0;
  // Progress to the stop: the tracked path's length still to go (plus the robot's distance
  // from it), the least since the last progress, and when that was.
  static constexpr double kNoPath = std::numeric_limits<double>::infinity();
  double to_go_m_ = kNoPath, best_to_go_m_ = kNoPath, progress_time_s_ = 0.0;
  double stop_begun_s_ = 0.0, longest_path_m_ = 0.0;  // for the bound on the stop's time
  bool stop_started_ = false, new_path_ = false;
  // The way out after a bump: turn to escape_yaw_rad_, then drive escape_sign_ (+1 forward, -1
  // back) until backing_until_s_.
  void startBumpEscape(double time_s, const sim::Pose2d& pose);
  std::vector<std::pair<double, Vec3d>> recent_contacts_;  // (time, unit direction, world)
  bool escaping_bump_ = false, escape_turning_ = false;
  double escape_yaw_rad_ = 0.0, escape_sign_ = -1.0, escape_turn_until_s_ = 0.0;
  double backing_until_s_ = -1e300;
  int halt_turn_sign_ = 0;  // the way it turns from what the infrared sees (0: nothing close)
  double escaping_until_s_ = -1e300;
  std::map<int, double> sensed_;     // cell index -> when its blocked mark is forgotten
  std::map<int, double> forgotten_;  // cell index -> until when a mark there is sensed again
  std::vector<std::pair<double, Eigen::Vector2d>> bump_marks_world_;  // (forgotten at, where)
  std::vector<Vec3d> path_;
};

}  // namespace hobos::agent
