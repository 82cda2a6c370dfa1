#include "hobos/agent/stop_navigator.h"

#include <algorithm>
#include <cmath>

#include "hobos/core/error.h"

namespace hobos::agent {

namespace {

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

}  // namespace

const char* toString(StopOutcome outcome) {
  switch (outcome) {
    case StopOutcome::kReached:
      return "reached";
    case StopOutcome::kNoProgress:
      return "no progress";
    case StopOutcome::kTookTooLong:
      return "took too long";
    case StopOutcome::kNoPlan:
      return "no plan";
  }
  return "?";
}

std::size_t countStops(const std::vector<StopRecord>& stops, StopOutcome outcome) {
  return std::size_t(std::count_if(stops.begin(), stops.end(),
                                   [&](const StopRecord& r) { return r.outcome == outcome; }));
}

bool StopNavigatorConfig::isValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!tracker.isValid(error)) return false;
  if (!(robot_radius_m >= 0.0)) return fail("robot_radius_m must be >= 0");
  if (!(look_turn_rate_rps > 0.0)) return fail("look_turn_rate_rps must be > 0");
  if (!(stop_tolerance_m > 0.0)) return fail("stop_tolerance_m must be > 0");
  if (!(ir_halt_m >= 0.0 && ir_block_m >= ir_halt_m)) return fail("0 <= ir_halt_m <= ir_block_m");
  if (!(block_memory_s > 0.0)) return fail("block_memory_s must be > 0");
  if (!(block_memory_again_s >= block_memory_s))
    return fail("block_memory_again_s must be >= block_memory_s");
  if (!(bump_memory_s > 0.0)) return fail("bump_memory_s must be > 0");
  if (!(ir_escape_m >= 0.0)) return fail("ir_escape_m must be >= 0");
  if (!(ir_escape_mps > 0.0)) return fail("ir_escape_mps must be > 0");
  if (!(bump_back_off_m >= 0.0)) return fail("bump_back_off_m must be >= 0");
  if (!(bump_back_off_mps > 0.0)) return fail("bump_back_off_mps must be > 0");
  if (!(bump_escape_window_s >= 0.0)) return fail("bump_escape_window_s must be >= 0");
  if (!(bump_escape_min_angle_rad >= M_PI / 2 && bump_escape_min_angle_rad <= M_PI))
    return fail("bump_escape_min_angle_rad must be in [pi/2, pi]");
  if (max_plan_failures < 1) return fail("max_plan_failures must be >= 1");
  if (!(retry_after_s >= 0.0)) return fail("retry_after_s must be >= 0");
  if (!(stall_timeout_s > 0.0)) return fail("stall_timeout_s must be > 0");
  if (!(stop_time_factor >= 1.0)) return fail("stop_time_factor must be >= 1");
  return true;
}

StopNavigator::StopNavigator(const plan::GridMap& floor_plan,
                             std::vector<Eigen::Vector2d> stops_world,
                             const StopNavigatorConfig& config)
    : config_(config),
      known_(floor_plan),
      tracker_(config.tracker),
      stops_(std::move(stops_world)) {
  std::string error;
  if (!config.isValid(&error)) throw InputError("stop navigator: " + error);
  if (floor_plan.size() == 0) throw InputError("stop navigator: an empty floor plan");
  // The plan's obstacles grown by the robot's radius: the robot's centre must stay out.
  const int r = int(std::ceil(config.robot_radius_m / floor_plan.resolution()));
  for (int y = 0; y < floor_plan.height(); ++y)
    for (int x = 0; x < floor_plan.width(); ++x) {
      if (floor_plan.state({x, y}) != plan::CellState::kOccupied) continue;
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx)
          if (dx * dx + dy * dy <= r * r) known_.set({x + dx, y + dy}, plan::CellState::kOccupied);
    }
  planner_ = std::make_unique<plan::DStarLite>(known_);
  if (stops_.empty()) state_ = NavigationState::kDone;
}

std::optional<plan::Cell> StopNavigator::nearestFree(const plan::GridMap& map, plan::Cell c) {
  for (int ring = 0; ring < std::max(map.width(), map.height()); ++ring)
    for (int dy = -ring; dy <= ring; ++dy)
      for (int dx = -ring; dx <= ring; ++dx) {
        if (std::max(std::abs(dx), std::abs(dy)) != ring) continue;
        const plan::Cell n{c.x + dx, c.y + dy};
        if (map.inBounds(n) && map.traversable(n)) return n;
      }
  return std::nullopt;
}

bool StopNavigator::bumpedNear(const Eigen::Vector2d& p_world) const {
  return std::any_of(bump_marks_world_.begin(), bump_marks_world_.end(), [&](const auto& mark) {
    return (mark.second - p_world).norm() <= config_.robot_radius_m;
  });
}

bool StopNavigator::straightOnIsClear(const sim::Pose2d& pose, double distance_m) const {
  const double step_m = 0.5 * known_.resolution();
  const Eigen::Vector2d heading(std::cos(pose.yaw_rad), std::sin(pose.yaw_rad));
  bool was_free = false;
  for (double s = 0.0;; s = std::min(distance_m, s + step_m)) {
    const Eigen::Vector2d p = Eigen::Vector2d(pose.x_m, pose.y_m) + s * heading;
    const auto cell = known_.cellAt(p.x(), p.y());
    const bool free = cell && known_.traversable(*cell) && !bumpedNear(p);
    if (was_free && !free) return false;  // from free floor into furniture or a door jamb
    was_free = free;
    if (s >= distance_m) return free;
  }
}

bool StopNavigator::planToStop(const sim::Pose2d& pose) {
  planned_ = planOn(*planner_, pose);
  path_.clear();
  if (planned_) followPlannerPath();
  return planned_;
}

bool StopNavigator::planOn(plan::DStarLite& planner, const sim::Pose2d& pose) const {
  const plan::GridMap& map = planner.map();
  const auto here = map.cellAt(pose.x_m, pose.y_m);
  const auto there = map.cellAt(stops_[next_].x(), stops_[next_].y());
  const auto start = here ? nearestFree(map, *here) : std::nullopt;
  const auto goal = there ? nearestFree(map, *there) : std::nullopt;
  return start && goal && planner.plan(*start, *goal);
}

void StopNavigator::followPlannerPath() {
  path_.clear();
  for (const plan::Cell& c : planner_->path()) {
    const Eigen::Vector2d p = planner_->map().centerOf(c);
    path_.emplace_back(p.x(), p.y(), 0.0);
  }
  tracker_.setPath(path_);
  new_path_ = true;
  double length_m = 0.0;
  for (std::size_t i = 1; i < path_.size(); ++i) length_m += (path_[i] - path_[i - 1]).norm();
  longest_path_m_ = std::max(longest_path_m_, length_m);
}

void StopNavigator::nextStop(double time_s, StopOutcome outcome) {
  done_stops_.push_back({outcome, stop_begun_s_, time_s, longest_path_m_});
  ++next_;
  planned_ = false;
  failures_ = 0;
  failed_at_s_ = -1e300;
  shut_in_ = false;
  to_go_m_ = best_to_go_m_ = kNoPath;
  longest_path_m_ = 0.0;
  stop_started_ = false;
  path_.clear();
  state_ = next_ < stops_.size() ? NavigationState::kDriving : NavigationState::kDone;
}

void StopNavigator::setCells(plan::Cell center, bool blocked,
                             std::vector<plan::CellChange>* changes) {
  const plan::GridMap& map = planner_->map();
  const int r = int(std::ceil(config_.robot_radius_m / map.resolution()));
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const plan::Cell c{center.x + dx, center.y + dy};
      if (dx * dx + dy * dy > r * r || !map.inBounds(c)) continue;
      if (known_.state(c) == plan::CellState::kOccupied) continue;  // on the plan anyway
      // Blocked while any remembered mark covers it.
      bool covered = blocked;
      for (int ey = -r; ey <= r && !covered; ++ey)
        for (int ex = -r; ex <= r && !covered; ++ex)
          covered = ex * ex + ey * ey <= r * r && sensed_.contains(map.index({c.x + ex, c.y + ey}));
      const plan::CellState want = covered ? plan::CellState::kOccupied : plan::CellState::kFree;
      if (map.state(c) != want) changes->push_back({c, want, plan::kFreeCost});
    }
}

void StopNavigator::markHit(double time_s, double memory_s, const Vec3d& hit_world,
                            std::vector<plan::CellChange>* changes) {
  const auto cell = planner_->map().cellAt(hit_world.x(), hit_world.y());
  if (!cell) return;
  const int index = planner_->map().index(*cell);
  if (const auto before = forgotten_.find(index); before != forgotten_.end()) {
    if (time_s <= before->second) memory_s = std::max(memory_s, config_.block_memory_again_s);
    forgotten_.erase(before);
  }
  const auto [it, fresh] = sensed_.try_emplace(index, time_s + memory_s);
  it->second = std::max(it->second, time_s + memory_s);
  if (!fresh) return;
  ++sensed_total_;
  setCells(*cell, true, changes);
}

void StopNavigator::markReadings(double time_s, const sim::Pose2d& pose,
                                 const std::vector<RangeReading>& readings) {
  std::vector<plan::CellChange> changes;
  const Transform T_world_robot = sim::toTransform(pose, 0.0);
  if (shut_in_) clearAlongBeams(T_world_robot, readings, &changes);
  for (const RangeReading& r : readings) {
    if (!r.range_m || *r.range_m > config_.ir_block_m) continue;
    markHit(time_s, config_.block_memory_s,
            T_world_robot * r.T_robot_sensor * Vec3d(*r.range_m, 0, 0), &changes);
  }
  // Marks older than the memory are forgotten: the person walked on.
  std::erase_if(bump_marks_world_, [&](const auto& mark) { return time_s > mark.first; });
  std::vector<int> old;
  for (const auto& [index, forget_at_s] : sensed_)
    if (time_s > forget_at_s) old.push_back(index);
  std::erase_if(forgotten_, [&](const auto& cell) { return time_s > cell.second; });
  for (const int index : old) {
    sensed_.erase(index);
    forgotten_[index] = time_s + config_.block_memory_again_s;
    setCells(planner_->map().cell(index), false, &changes);
  }
  repair(time_s, pose, changes);
}

void StopNavigator::clearAlongBeams(const Transform& T_world_robot,
                                    const std::vector<RangeReading>& readings,
                                    std::vector<plan::CellChange>* changes) {
  const plan::GridMap& map = planner_->map();
  const double step_m = 0.5 * map.resolution();
  for (const RangeReading& r : readings) {
    // Up to a cell short of what the beam meets (its range is noisy), at most ir_block_m.
    const double free_m = r.range_m ? std::min(*r.range_m - map.resolution(), config_.ir_block_m)
                                    : config_.ir_block_m;
    const Transform T_world_sensor = T_world_robot * r.T_robot_sensor;
    for (double d_m = 0.0; d_m <= free_m; d_m += step_m) {
      const Vec3d p_world = T_world_sensor * Vec3d(d_m, 0, 0);
      const auto cell = map.cellAt(p_world.x(), p_world.y());
      if (!cell) break;
      const int index = map.index(*cell);
      if (!sensed_.contains(index) || bumpedNear(map.centerOf(*cell))) continue;
      sensed_.erase(index);
      forgotten_.erase(index);  // seen gone: what is sensed there next is a newcomer
      setCells(*cell, false, changes);
    }
  }
}

void StopNavigator::onBump(double time_s, const sim::Pose2d& pose, const Vec3d& contact_robot) {
  ++bumps_;
  const Transform T_world_robot = sim::toTransform(pose, 0.0);
  const Vec3d direction_world =
      T_world_robot.linear() * Vec3d(contact_robot.x(), contact_robot.y(), 0.0);
  if (direction_world.norm() > 0.0)
    recent_contacts_.emplace_back(time_s, direction_world.normalized());
  startBumpEscape(time_s, pose);
  // The bumper knows where on its rim it was touched, not the obstacle's extent: the marks
  // cover the rim's tangent there, as wide as the robot.
  const Vec3d radial(contact_robot.x(), contact_robot.y(), 0.0);
  const Vec3d tangent =
      radial.norm() > 0.0 ? Vec3d(-radial.y(), radial.x(), 0.0).normalized() : Vec3d::UnitY();
  std::vector<plan::CellChange> changes;
  const double step_m = planner_->map().resolution();
  const int side = int(std::ceil(config_.robot_radius_m / step_m));
  for (int k = -side; k <= side; ++k) {
    const Vec3d mark_world = T_world_robot * (contact_robot + k * step_m * tangent);
    markHit(time_s, config_.bump_memory_s, mark_world, &changes);
    bump_marks_world_.emplace_back(time_s + config_.bump_memory_s, mark_world.head<2>());
  }
  repair(time_s, pose, changes);
}

// Away from the recent contacts: reversing into what was behind, or out of a wedge between a
// contact in front and one behind, bumped at every step for ever.
void StopNavigator::startBumpEscape(double time_s, const sim::Pose2d& pose) {
  std::erase_if(recent_contacts_,
                [&](const auto& c) { return time_s - c.first > config_.bump_escape_window_s; });
  escaping_bump_ = true;
  backing_until_s_ = time_s + config_.bump_back_off_m / config_.bump_back_off_mps;
  const Vec3d axis(std::cos(pose.yaw_rad), std::sin(pose.yaw_rad), 0.0);
  const double most_cos = std::cos(config_.bump_escape_min_angle_rad);
  const auto leads_away = [&](const Vec3d& way) {
    return std::all_of(recent_contacts_.begin(), recent_contacts_.end(),
                       [&](const auto& c) { return way.dot(c.second) <= most_cos; });
  };
  escape_turning_ = false;
  escape_yaw_rad_ = pose.yaw_rad;
  for (const double sign : {-1.0, 1.0})
    if (leads_away(sign * axis)) {
      escape_sign_ = sign;
      return;
    }
  // Against the sum of the contacts' directions; opposite contacts: square to the last one.
  Vec3d away = Vec3d::Zero();
  for (const auto& [t, u] : recent_contacts_) away -= u;
  if (away.norm() < 0.2) {
    const Vec3d& u = recent_contacts_.back().second;
    away = Vec3d(-u.y(), u.x(), 0.0);
  }
  const double way = std::atan2(away.y(), away.x());
  // Forward or back, whichever needs the smaller turn.
  escape_sign_ = std::cos(way - pose.yaw_rad) >= 0.0 ? 1.0 : -1.0;
  escape_yaw_rad_ = escape_sign_ > 0.0 ? way : sim::wrapAngle(way + M_PI);
  escape_turning_ = true;
  escape_turn_until_s_ = time_s + M_PI / config_.look_turn_rate_rps + 1.0;
}

void StopNavigator::repair(double time_s, const sim::Pose2d& pose,
                           const std::vector<plan::CellChange>& changes) {
  if (changes.empty()) return;
  if (!planned_) {
    for (const plan::CellChange& c : changes) planner_->updateCell(c);
    return;
  }
  if (const auto here = planner_->map().cellAt(pose.x_m, pose.y_m)) planner_->moveStart(*here);
  ++replans_;
  const bool ok = planner_->update(changes);
  path_.clear();
  if (!ok) {  // planned again after retry_after_s
    planned_ = false;
    failed_at_s_ = time_s;
    ++failures_;
    return;
  }
  followPlannerPath();
}

sim::Velocity StopNavigator::step(double time_s, const sim::Pose2d& pose,
                                  const std::vector<RangeReading>& readings) {
  if (state_ == NavigationState::kDone) return {};
  markReadings(time_s, pose, readings);
  if (escaping_bump_) {
    const double error = sim::wrapAngle(escape_yaw_rad_ - pose.yaw_rad);
    if (escape_turning_ && std::abs(error) > 0.1 && time_s < escape_turn_until_s_)
      return {0.0, std::copysign(config_.look_turn_rate_rps, error)};
    if (escape_turning_) {  // aligned: now the drive
      escape_turning_ = false;
      backing_until_s_ = time_s + config_.bump_back_off_m / config_.bump_back_off_mps;
    }
    if (time_s < backing_until_s_) return {escape_sign_ * config_.bump_back_off_mps, 0.0};
    escaping_bump_ = false;
  }
  if (state_ == NavigationState::kLooking) {
    turned_rad_ += std::abs(sim::wrapAngle(pose.yaw_rad - last_yaw_rad_));
    last_yaw_rad_ = pose.yaw_rad;
    if (turned_rad_ >= kTwoPi) {
      nextStop(time_s, StopOutcome::kReached);
      return {};
    }
    return {0.0, config_.look_turn_rate_rps};
  }
  // Progress is the path still to go, not the distance to the stop: a way round through the
  // corridor first leads away from a stop in the next room.
  if (!stop_started_) {
    stop_started_ = true;
    progress_time_s_ = stop_begun_s_ = time_s;
  }
  if (to_go_m_ < best_to_go_m_ - 0.1) {
    best_to_go_m_ = to_go_m_;
    progress_time_s_ = time_s;
  }
  const double stop_time_limit_s =
      config_.stall_timeout_s +
      config_.stop_time_factor * longest_path_m_ / config_.tracker.reference_speed_mps;
  if (time_s - progress_time_s_ > config_.stall_timeout_s) {
    nextStop(time_s, StopOutcome::kNoProgress);
    return {};
  }
  if (time_s - stop_begun_s_ > stop_time_limit_s) {
    nextStop(time_s, StopOutcome::kTookTooLong);
    return {};
  }
  // Something right ahead: stop and turn away from the nearer side, and keep turning that way
  // until nothing is: facing a corner, both sensors see a wall, and choosing the nearer side
  // afresh each step turned the robot back and forth for ever.
  const RangeReading* nearest = nullptr;
  for (const RangeReading& r : readings)
    if (r.range_m && *r.range_m < config_.ir_halt_m && (!nearest || *r.range_m < *nearest->range_m))
      nearest = &r;
  const auto halt = [&]() -> sim::Velocity {
    if (halt_turn_sign_ == 0)
      halt_turn_sign_ = nearest->T_robot_sensor.translation().y() >= 0.0 ? -1 : 1;
    escaping_until_s_ = -1e300;
    return {0.0, halt_turn_sign_ * config_.look_turn_rate_rps};
  };
  if (nearest && halt_turn_sign_ != 0) return halt();
  // Clear again: a short step straight on before the path is followed again. Turned back to
  // a path that passes the obstacle closer than ir_halt_m, the robot met it again at once and
  // turned to and fro on the spot.
  if (halt_turn_sign_ != 0) {
    halt_turn_sign_ = 0;
    if (straightOnIsClear(pose, config_.ir_escape_m))
      escaping_until_s_ = time_s + config_.ir_escape_m / config_.ir_escape_mps;
  }
  if (time_s < escaping_until_s_) {
    if (nearest) return halt();
    return {config_.ir_escape_mps, 0.0};
  }
  if (!planned_) {
    // Shut in by its own marks, the robot turns on the spot: its beams clear what has gone.
    const sim::Velocity waiting =
        shut_in_ ? sim::Velocity{0.0, config_.look_turn_rate_rps} : sim::Velocity{};
    if (time_s - failed_at_s_ < config_.retry_after_s) return waiting;
    if (!planToStop(pose)) {
      failed_at_s_ = time_s;
      // Marks alone (a person's route across the only door, re-marked at every pass) fail
      // every stop alike, and skipping them emptied the tour: only the floor plan having no
      // path counts, the stall timeout bounds the rest.
      plan::DStarLite floor_plan_only(known_);
      shut_in_ = planOn(floor_plan_only, pose);
      if (!shut_in_ && ++failures_ >= config_.max_plan_failures)
        nextStop(time_s, StopOutcome::kNoPlan);
      return waiting;
    }
    shut_in_ = false;
  }
  const plan::TrackingCommand command = tracker_.update(pose);
  to_go_m_ = command.remaining_m + command.cross_track_m;
  if (new_path_) {  // a repaired path's length is where its progress starts, not progress
    best_to_go_m_ = to_go_m_;
    new_path_ = false;
  }
  const double distance = (Eigen::Vector2d(pose.x_m, pose.y_m) - stops_[next_]).norm();
  if (distance < config_.stop_tolerance_m || command.done) {
    if (!config_.look_around) {
      nextStop(time_s, StopOutcome::kReached);
      return {};
    }
    state_ = NavigationState::kLooking;
    turned_rad_ = 0.0;
    last_yaw_rad_ = pose.yaw_rad;
    return {0.0, config_.look_turn_rate_rps};
  }
  // Only driving on meets what is close: the footprint is round, so a turn on the spot to
  // the path is safe. Halted on every sweep of a sensor past a desk leg, the robot turned
  // back from it and to the path again for good.
  if (nearest && command.velocity.v_mps > 0.0) return halt();
  return command.velocity;
}

}  // namespace hobos::agent
