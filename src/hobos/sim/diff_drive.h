#pragma once
// A differential-drive ground robot (Wifibot Lab V4 in paper 000 Section V, the ER1 of
// paper 002): commanded by a forward speed v and a turn rate w, limited in speed, turn rate,
// wheel speed and acceleration, moved exactly along arcs, and stopped before its circular
// footprint touches the world's geometry. Ground truth: only the simulator sees its pose.

#include <string>
#include <utility>

#include "hobos/core/types.h"
#include "hobos/sim/pose2d.h"
#include "hobos/sim/ray_caster.h"

namespace hobos::sim {

struct DiffDriveConfig {
  // Limits. The papers' missions run at 0.4 m/s; the model allows up to 1 m/s.
  double max_speed_mps = 1.0;        // |v|
  double max_turn_rate_rps = 2.0;    // |w|
  double max_accel_mps2 = 1.0;       // |dv/dt|
  double max_turn_accel_rps2 = 4.0;  // |dw/dt|
  double wheel_base_m = 0.30;        // distance between the left and right wheels
  double max_wheel_speed_mps = 1.0;  // |v -+ w * wheel_base / 2| for either wheel
  // Body: Wifibot Lab V4 is about 0.4 m x 0.3 m; a circle of 0.25 m holds it.
  double footprint_radius_m = 0.25;
  double body_height_m = 0.50;  // top of the body, computer and stereo rig, above the floor
  double floor_z_m = 0.0;       // height of the floor the robot drives on
  // Sensor mounts, above the floor.
  double camera_height_m = 0.45;    // stereo rig / depth camera
  double infrared_height_m = 0.10;  // proximity sensors
  double antenna_height_m = 0.55;   // radio, on a thin mast
  // Collision checking: horizontal rays at `check_heights` levels from min_check_height_m
  // to body_height_m above the floor. `sweep_rays` rays parallel to the motion, spread
  // across the footprint's width, find anything in the band the footprint sweeps (they set
  // the smallest obstacle width always seen: 2 r / (sweep_rays - 1), 6 cm by default);
  // `radial_rays` rays from the centre check each reached pose.
  double min_check_height_m = 0.05;
  int check_heights = 3;
  int sweep_rays = 9;
  int radial_rays = 16;
  double clearance_m = 0.01;          // a stopped robot keeps at least this gap ahead
  double contact_tolerance_m = 1e-4;  // precision of the stop position
  double max_segment_m = 0.1;         // a step's arc is checked as chords of this length...
  double max_segment_rad = 0.2;       // ...and this turn at most

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

struct Velocity {
  double v_mps = 0.0;  // forward speed
  double w_rps = 0.0;  // turn rate, counter-clockwise positive
};

struct DiffDriveState {
  Pose2d pose;        // ground truth on the floor plane
  Velocity velocity;  // the velocity applied during the last step
};

struct StepResult {
  bool collided = false;    // the motion was cut short by geometry; the robot is stopped
  double fraction = 1.0;    // part of dt the robot moved
  double distance_m = 0.0;  // path length travelled (arc length)
  Pose2d delta;             // true motion, in the robot frame at the step's start
  Velocity applied;         // the velocity after the limits (zero after a collision)
  bool limited = false;     // a limit changed the command
  Vec3d contact_point_world = Vec3d::Zero();   // when collided: where a check ray hit
  Vec3d contact_normal_world = Vec3d::Zero();  // when collided: the surface normal there
};

// Exact motion at constant v and w for dt seconds from `start` (an arc; a line for w = 0).
[[nodiscard]] Pose2d integrateArc(const Pose2d& start, const Velocity& velocity, double dt_s);

// The velocity applied for dt given the current one and a command: the command is clamped to
// the speed and turn-rate limits and scaled (keeping its curvature) to the wheel limit; the
// change is clamped to the acceleration limits and shortened to keep the wheel limit.
[[nodiscard]] Velocity limitVelocity(const DiffDriveConfig& config, const Velocity& current,
                                     const Velocity& command, double dt_s);

class DiffDriveRobot {
 public:
  DiffDriveRobot(const DiffDriveConfig& config, const Pose2d& start);

  // Applies the command for dt (limits, then the exact arc), stopping before a collision.
  StepResult step(double dt_s, const Velocity& command, const RayCaster& world);
  StepResult step(double dt_s, double v_mps, double w_rps, const RayCaster& world) {
    return step(dt_s, Velocity{v_mps, w_rps}, world);
  }

  // Whether the footprint at `pose` is free of geometry (e.g. to check a start pose).
  [[nodiscard]] bool footprintClear(const Pose2d& pose, const RayCaster& world) const;

  // Puts the robot at `pose`, at rest (a mission's start, not a motion).
  void reset(const Pose2d& pose);

  [[nodiscard]] const DiffDriveState& state() const { return state_; }
  [[nodiscard]] const Pose2d& pose() const { return state_.pose; }
  [[nodiscard]] const DiffDriveConfig& config() const { return config_; }
  // The robot frame (x forward, y left, z up) on the floor, and lifted to a mount height.
  [[nodiscard]] Transform T_world_base() const { return T_world_mount(0.0); }
  [[nodiscard]] Transform T_world_mount(double height_above_floor_m) const {
    return toTransform(state_.pose, config_.floor_z_m + height_above_floor_m);
  }
  [[nodiscard]] Vec3d antennaPosition_world() const {
    return T_world_mount(config_.antenna_height_m).translation();
  }
  // Wheel speeds (left, right) of the current velocity.
  [[nodiscard]] std::pair<double, double> wheelSpeeds_mps() const;

 private:
  struct Contact {
    Vec3d point = Vec3d::Zero();
    Vec3d normal = Vec3d::Zero();
  };
  // Whether the footprint can move along the chord from a to b (and rest at b when
  // check_end); the first blocking hit goes to *contact.
  bool chordClear(const Pose2d& a, const Pose2d& b, bool check_end, const RayCaster& world,
                  Contact* contact) const;
  bool poseClear(const Pose2d& pose, const RayCaster& world, Contact* contact) const;
  [[nodiscard]] double checkHeight(int level) const;

  DiffDriveConfig config_;
  DiffDriveState state_;
};

}  // namespace hobos::sim
