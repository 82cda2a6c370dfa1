#include "hobos/sim/diff_drive.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace hobos::sim {

namespace {

bool finite(double x) { return std::isfinite(x); }

// |v| + |w| b / 2: the larger wheel speed of (v, w).
double wheelLoad(const DiffDriveConfig& config, const Velocity& velocity) {
  return std::abs(velocity.v_mps) + std::abs(velocity.w_rps) * 0.5 * config.wheel_base_m;
}

}  // namespace

bool DiffDriveConfig::isValid(std::string* error) const {
  auto fail = [&](const char* message) {
    if (error) *error = message;
    return false;
  };
  if (!(max_speed_mps > 0.0) || !finite(max_speed_mps)) return fail("max_speed_mps must be > 0");
  if (!(max_turn_rate_rps > 0.0) || !finite(max_turn_rate_rps))
    return fail("max_turn_rate_rps must be > 0");
  if (!(max_accel_mps2 > 0.0)) return fail("max_accel_mps2 must be > 0");
  if (!(max_turn_accel_rps2 > 0.0)) return fail("max_turn_accel_rps2 must be > 0");
  if (!(wheel_base_m > 0.0)) return fail("wheel_base_m must be > 0");
  if (!(max_wheel_speed_mps > 0.0)) return fail("max_wheel_speed_mps must be > 0");
  if (!(footprint_radius_m > 0.0)) return fail("footprint_radius_m must be > 0");
  if (!(min_check_height_m >= 0.0) || !(body_height_m >= min_check_height_m))
    return fail("heights must satisfy 0 <= min_check_height_m <= body_height_m");
  if (!finite(floor_z_m)) return fail("floor_z_m must be finite");
  if (!finite(camera_height_m) || !finite(infrared_height_m) || !finite(antenna_height_m))
    return fail("sensor mount heights must be finite");
  if (check_heights < 1) return fail("check_heights must be at least 1");
  if (sweep_rays < 2) return fail("sweep_rays must be at least 2 (both sides of the footprint)");
  if (radial_rays < 3) return fail("radial_rays must be at least 3");
  if (!(clearance_m >= 0.0)) return fail("clearance_m must be >= 0");
  if (!(contact_tolerance_m > 0.0)) return fail("contact_tolerance_m must be > 0");
  if (!(max_segment_m > 0.0)) return fail("max_segment_m must be > 0");
  if (!(max_segment_rad > 0.0)) return fail("max_segment_rad must be > 0");
  return true;
}

Pose2d integrateArc(const Pose2d& start, const Velocity& velocity, double dt_s) {
  // With theta = w t, the displacement in the start frame is
  //   v t (sin(theta) / theta, (1 - cos(theta)) / theta),
  // exact for constant v and w. Small theta uses the Taylor series (error below 1e-20).
  const double theta = velocity.w_rps * dt_s;
  const double distance = velocity.v_mps * dt_s;
  double sinc = 0.0;    // sin(theta) / theta
  double cosinc = 0.0;  // (1 - cos(theta)) / theta
  if (std::abs(theta) < 1e-4) {
    const double t2 = theta * theta;
    sinc = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0);
    cosinc = theta / 2.0 * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0));
  } else {
    const double half_sin = std::sin(0.5 * theta);
    sinc = std::sin(theta) / theta;
    cosinc = 2.0 * half_sin * half_sin / theta;  // no cancellation in 1 - cos
  }
  return compose(start, Pose2d{distance * sinc, distance * cosinc, theta});
}

Velocity limitVelocity(const DiffDriveConfig& config, const Velocity& current,
                       const Velocity& command, double dt_s) {
  // The target: the command within the speed and turn-rate limits, scaled down as a whole
  // (same curvature) if a wheel would exceed its limit. Non-finite commands mean stop.
  Velocity target{finite(command.v_mps) ? command.v_mps : 0.0,
                  finite(command.w_rps) ? command.w_rps : 0.0};
  target.v_mps = std::clamp(target.v_mps, -config.max_speed_mps, config.max_speed_mps);
  target.w_rps = std::clamp(target.w_rps, -config.max_turn_rate_rps, config.max_turn_rate_rps);
  const double target_load = wheelLoad(config, target);
  if (target_load > config.max_wheel_speed_mps) {
    const double scale = config.max_wheel_speed_mps / target_load;
    target.v_mps *= scale;
    target.w_rps *= scale;
  }
  // The change within the acceleration limits.
  const double max_dv = config.max_accel_mps2 * dt_s;
  const double max_dw = config.max_turn_accel_rps2 * dt_s;
  const double dv = std::clamp(target.v_mps - current.v_mps, -max_dv, max_dv);
  const double dw = std::clamp(target.w_rps - current.w_rps, -max_dw, max_dw);
  // A reachable target is taken exactly (v + (t - v) may round away from t).
  Velocity next{
      std::abs(target.v_mps - current.v_mps) <= max_dv ? target.v_mps : current.v_mps + dv,
      std::abs(target.w_rps - current.w_rps) <= max_dw ? target.w_rps : current.w_rps + dw};
  if (wheelLoad(config, next) <= config.max_wheel_speed_mps) return next;
  // Clamping v and w separately can leave the wheel limit (a diamond in the (v, w) plane,
  // convex): move only as far along the change as keeps both wheels within the limit.
  if (wheelLoad(config, current) > config.max_wheel_speed_mps) {
    const double scale = config.max_wheel_speed_mps / wheelLoad(config, next);
    return {next.v_mps * scale, next.w_rps * scale};
  }
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    const Velocity trial{current.v_mps + mid * dv, current.w_rps + mid * dw};
    (wheelLoad(config, trial) <= config.max_wheel_speed_mps ? lo : hi) = mid;
  }
  return {current.v_mps + lo * dv, current.w_rps + lo * dw};
}

DiffDriveRobot::DiffDriveRobot(const DiffDriveConfig& config, const Pose2d& start)
    : config_(config) {
  assert(config.isValid());
  reset(start);
}

void DiffDriveRobot::reset(const Pose2d& pose) {
  state_.pose = Pose2d{pose.x_m, pose.y_m, wrapAngle(pose.yaw_rad)};
  state_.velocity = Velocity{};
}

std::pair<double, double> DiffDriveRobot::wheelSpeeds_mps() const {
  const double half_turn = 0.5 * config_.wheel_base_m * state_.velocity.w_rps;
  return {state_.velocity.v_mps - half_turn, state_.velocity.v_mps + half_turn};
}

double DiffDriveRobot::checkHeight(int level) const {
  const double low = config_.min_check_height_m;
  const double high = config_.body_height_m;
  if (config_.check_heights == 1) return config_.floor_z_m + 0.5 * (low + high);
  return config_.floor_z_m + low + (high - low) * level / (config_.check_heights - 1);
}

bool DiffDriveRobot::poseClear(const Pose2d& pose, const RayCaster& world, Contact* contact) const {
  // Rays from the centre to the rim: anything inside the footprint blocks one of them.
  const double radius = config_.footprint_radius_m;
  for (int level = 0; level < config_.check_heights; ++level) {
    const Vec3d centre(pose.x_m, pose.y_m, checkHeight(level));
    for (int k = 0; k < config_.radial_rays; ++k) {
      const double angle = pose.yaw_rad + 2.0 * M_PI * k / config_.radial_rays;
      const Vec3d direction(std::cos(angle), std::sin(angle), 0.0);
      if (const auto hit = world.castRay(centre, direction, radius)) {
        if (contact) *contact = {centre + hit->distance_m * direction, hit->normal_world};
        return false;
      }
    }
  }
  return true;
}

bool DiffDriveRobot::footprintClear(const Pose2d& pose, const RayCaster& world) const {
  return poseClear(pose, world, nullptr);
}

bool DiffDriveRobot::chordClear(const Pose2d& a, const Pose2d& b, bool check_end,
                                const RayCaster& world, Contact* contact) const {
  const double dx = b.x_m - a.x_m;
  const double dy = b.y_m - a.y_m;
  const double length = std::hypot(dx, dy);
  // Turning on the spot, the disc covers what it covered: nothing new can block it. (Checking
  // the turned pose's rim rays instead found a wall the robot touched at one yaw within its
  // radius at the next, and a robot at a wall could never turn away from it.)
  if (length == 0.0) return true;
  // The footprint sweeps the band |lateral| <= r along the chord. A ray parallel to the
  // chord at lateral offset l starts on the centre line (inside the footprint) and must
  // reach the footprint's leading edge, sqrt(r^2 - l^2) ahead, plus the chord and the
  // clearance. Because the rays cover the whole chord, a wall of any thickness is found
  // whatever the step length: nothing tunnels.
  const Vec3d direction(dx / length, dy / length, 0.0);
  const Vec3d lateral(-direction.y(), direction.x(), 0.0);
  const double radius = config_.footprint_radius_m;
  for (int level = 0; level < config_.check_heights; ++level) {
    const Vec3d centre(a.x_m, a.y_m, checkHeight(level));
    for (int j = 0; j < config_.sweep_rays; ++j) {
      const double offset = radius * (2.0 * j / (config_.sweep_rays - 1) - 1.0);
      const double lead = std::sqrt(std::max(0.0, radius * radius - offset * offset));
      const Vec3d origin = centre + offset * lateral;
      const double reach = lead + length + config_.clearance_m;
      if (const auto hit = world.castRay(origin, direction, reach)) {
        if (contact) *contact = {origin + hit->distance_m * direction, hit->normal_world};
        return false;
      }
    }
  }
  return !check_end || poseClear(b, world, contact);
}

StepResult DiffDriveRobot::step(double dt_s, const Velocity& command, const RayCaster& world) {
  assert(dt_s >= 0.0);
  StepResult result;
  const Pose2d start = state_.pose;
  const Velocity velocity = limitVelocity(config_, state_.velocity, command, dt_s);
  result.applied = velocity;
  result.limited = velocity.v_mps != command.v_mps || velocity.w_rps != command.w_rps;
  if (dt_s <= 0.0) {
    state_.velocity = velocity;
    return result;
  }

  // A robot already touching geometry (a bad start pose) may still move where its sweep is
  // free; otherwise every reached pose must be clear too.
  const bool check_end = poseClear(start, world, nullptr);

  // The step's arc, cut into chords short enough that the chord stays within a few mm of
  // the arc (sagitta <= length * turn / 8).
  const double path_m = std::abs(velocity.v_mps) * dt_s;
  const double turn_rad = std::abs(velocity.w_rps) * dt_s;
  const int segments =
      std::max({1, int(std::ceil(path_m / config_.max_segment_m)),
                path_m > 0.0 ? int(std::ceil(turn_rad / config_.max_segment_rad)) : 1});
  Pose2d segment_start = start;
  double t_lo = 0.0;
  Contact contact;
  bool collided = false;
  for (int i = 1; i <= segments; ++i) {
    const double t_hi = dt_s * i / segments;
    const Pose2d segment_end = integrateArc(start, velocity, t_hi);
    if (chordClear(segment_start, segment_end, check_end, world, &contact)) {
      segment_start = segment_end;
      t_lo = t_hi;
      continue;
    }
    // Binary search of the latest safe time in (t_lo, t_hi): the chord from segment_start
    // to the pose at t is clear at t_lo and blocked at t_hi.
    collided = true;
    double lo = t_lo;
    double hi = t_hi;
    const double speed = std::max(std::abs(velocity.v_mps), 1e-12);
    while ((hi - lo) * speed > config_.contact_tolerance_m && hi - lo > 1e-12 * dt_s) {
      const double mid = 0.5 * (lo + hi);
      Contact trial_contact;
      if (chordClear(segment_start, integrateArc(start, velocity, mid), check_end, world,
                     &trial_contact)) {
        lo = mid;
      } else {
        hi = mid;
        contact = trial_contact;
      }
    }
    t_lo = lo;
    break;
  }

  const Pose2d end =
      collided ? integrateArc(start, velocity, t_lo) : integrateArc(start, velocity, dt_s);
  result.collided = collided;
  result.fraction = collided ? t_lo / dt_s : 1.0;
  result.distance_m = std::abs(velocity.v_mps) * (collided ? t_lo : dt_s);
  result.delta = between(start, end);
  if (collided) {
    result.applied = Velocity{};
    result.contact_point_world = contact.point;
    result.contact_normal_world = contact.normal;
  }
  state_.pose = end;
  state_.velocity = result.applied;
  return result;
}

}  // namespace hobos::sim
