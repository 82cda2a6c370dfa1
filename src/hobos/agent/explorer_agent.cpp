#include "hobos/agent/explorer_agent.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hobos/core/error.h"
#include "hobos/explore/grid_codec.h"
#include "hobos/explore/grid_delta.h"
#include "hobos/explore/grid_merge.h"
#include "hobos/explore/view_utility.h"
#include "hobos/manifold/patch_update.h"
#include "hobos/plan/grid_path_planner.h"
#include "hobos/plan/lazy_prm_star.h"
#include "hobos/plan/ompl_lazy_prm.h"

namespace hobos::agent {

namespace {

explore::ExplorationGridConfig gridConfig(const Aabb& box_world, double cell_m) {
  explore::ExplorationGridConfig c;
  c.box_world = box_world;
  c.cell_size_m = cell_m;
  return c;
}

}  // namespace

bool ExplorerAgentConfig::isValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  std::string inner;
  if (!map.isValid(&inner)) return fail("map: " + inner);
  if (!frustum.isValid(&inner)) return fail("frustum: " + inner);
  if (!visible.isValid(&inner)) return fail("visible marking: " + inner);
  if (!nbv.isValid(&inner)) return fail("nbv: " + inner);
  if (!smoother.isValid(&inner)) return fail("smoother: " + inner);
  if (!tracker.isValid(&inner)) return fail("tracker: " + inner);
  if (!(grid_cell_m > 0.0) || !std::isfinite(grid_cell_m)) return fail("grid_cell_m must be > 0");
  if (!(grid_update_hz > 0.0) || !std::isfinite(grid_update_hz))
    return fail("grid_update_hz must be > 0");
  if (!(d_des_m > 0.0) || !(alpha_z > 0.0) || !std::isfinite(d_des_m) || !std::isfinite(alpha_z))
    return fail("d_des_m and alpha_z must be > 0");
  if (!(other_robot_radius_m >= 0.0)) return fail("other_robot_radius_m must be >= 0");
  if (roadmap_vertices < 10) return fail("roadmap_vertices must be at least 10");
  if (!(turn_rate_rps > 0.0) || !(yaw_tolerance_rad > 0.0)) return fail("turning must be > 0");
  if (!(t_go_margin_s >= 0.0)) return fail("t_go_margin_s must be >= 0");
  if (!(stall_timeout_s > 0.0)) return fail("stall_timeout_s must be > 0");
  if (max_failed_views < 1) return fail("max_failed_views must be at least 1");
  if (align_patches && !alignment.isValid(&inner)) return fail("alignment: " + inner);
  if (align_apply_after_frames < 0) return fail("align_apply_after_frames must be >= 0");
  return true;
}

std::unique_ptr<plan::PathPlanner> makePlanner(PlannerKind kind, const plan::LazyPrmConfig& space,
                                               double grid_resolution_m,
                                               plan::PositionValidityFn validity) {
  switch (kind) {
    case PlannerKind::kOmplLazyPrm:
      return std::make_unique<plan::OmplLazyPrm>(space, std::move(validity));
    case PlannerKind::kGridAStar: {
      plan::GridPathPlannerConfig c;
      c.space = space;
      c.resolution_m = grid_resolution_m;
      return std::make_unique<plan::GridPathPlanner>(c, std::move(validity));
    }
    case PlannerKind::kLazyPrmStar:
      break;
  }
  return std::make_unique<plan::LazyPrmStar>(space, std::move(validity));
}

ExplorerAgent::ExplorerAgent(RobotId id, const Aabb& box_world, const Transform& T_robot_camera,
                             const ExplorerAgentConfig& config)
    : id_(id),
      config_(config),
      T_robot_camera_(T_robot_camera),
      map_(id, config.map),
      grid_(gridConfig(box_world, config.grid_cell_m)),
      smoother_(config.smoother),
      tracker_(config.tracker) {
  std::string error;
  if (!config.isValid(&error)) throw InputError("explorer config: " + error);
  map_.privateMap().restoreNextPatchId(config.first_patch_id);
  query_ = std::make_unique<query::ObstacleQuery>(map_);
  plan::LazyPrmConfig space;
  space.bounds_min_m = box_world.min;
  space.bounds_max_m = box_world.max;
  space.plane_height_m = config.nbv.plane_height_m;
  space.robot_obstacle_radius_m = config.other_robot_radius_m;
  space.max_roadmap_vertices = config.roadmap_vertices;
  space.simplify = false;  // only the chosen path is smoothed
  space.seed = 1000003ULL * (id + 1);
  planner_ = makePlanner(config.planner, space, config.grid_cell_m / 2.0,
                         [this](const Vec3d& p) { return planningFree(p); });
  if (config.align_patches)
    aligner_ = std::make_unique<align::AlignWorker>(config.alignment, config.align_mode);
}

ExplorerAgent::~ExplorerAgent() = default;

Transform ExplorerAgent::T_world_camera() const {
  return T_map_odometry_ * sim::toTransform(odometry_pose_, floor_z_m_) * T_robot_camera_;
}

// Algorithm 2's free space: "a position is considered feasible if it lies in a non-occupied
// explored voxel".
bool ExplorerAgent::planningFree(const Vec3d& p_world) const {
  const std::optional<Vec3i> cell = grid_.cellOf(p_world);
  return cell && grid_.isExplored(*cell) && !grid_.isOccupied(*cell);
}

void ExplorerAgent::onOdometry(double /*time_s*/, const sim::Pose2d& pose_odometry,
                               double floor_z_m) {
  if (have_pose_ && activity_ == AgentActivity::kLookingAround)
    look_turned_rad_ += std::abs(sim::wrapAngle(pose_odometry.yaw_rad - odometry_pose_.yaw_rad));
  odometry_pose_ = pose_odometry;
  floor_z_m_ = floor_z_m;
  have_pose_ = true;
  updatePose();
}

// The pose the robot maps and plans with: T_map_odometry odometry.
void ExplorerAgent::updatePose() {
  if (T_map_odometry_.matrix() == Transform::Identity().matrix()) {
    pose_ = odometry_pose_;
    return;
  }
  const Transform T_map_robot = T_map_odometry_ * sim::toTransform(odometry_pose_, floor_z_m_);
  const Mat3d& R = T_map_robot.linear();
  pose_ = {T_map_robot.translation().x(), T_map_robot.translation().y(),
           std::atan2(R(1, 0), R(0, 0))};
}

// A new correction of odometry. What is being mapped moves with the robot (the active patch,
// the frame waiting for the grid), so that it stays where the robot sees it.
void ExplorerAgent::setCorrection(const Transform& T_map_odometry) {
  if (T_map_odometry.matrix() == T_map_odometry_.matrix()) return;
  const Transform T_new_old = T_map_odometry * T_map_odometry_.inverse();
  if (const manifold::Patch* active = map_.privateMap().activePatch()) {
    manifold::Patch* patch = map_.privateMap().find(active->key);
    patch->T_world_patch = T_new_old * patch->T_world_patch;
  }
  pending_T_world_camera_ = T_new_old * pending_T_world_camera_;
  T_map_odometry_ = T_map_odometry;
  updatePose();
}

void ExplorerAgent::onDepth(double time_s, const DepthImage& depth,
                            const PinholeIntrinsics& intrinsics) {
  if (!have_pose_) return;
  const Transform T = T_world_camera();
  const manifold::FrameResult frame =
      map_.privateMap().integrate(manifold::DepthFrame{depth, intrinsics, T, time_s});
  ++depth_frames_;
  frame_poses_.push_back({time_s, sim::toTransform(odometry_pose_, floor_z_m_), frame.patch});
  // "The local patches ... are broadcasted ... as soon as they are completed" (after their
  // alignment, when there is one).
  if (frame.terminated) {
    if (aligner_) {
      aligner_->submit(frame.terminated->key, T_map_odometry_);
      submitted_at_frame_.push_back(depth_frames_);
    } else if (const manifold::Patch* patch = map_.privateMap().find(frame.terminated->key)) {
      sendPatch(time_s, *patch);
    }
  }
  if (aligner_) {
    const std::size_t delay = std::size_t(config_.align_apply_after_frames);
    if (delay == 0) {
      shareAlignments(time_s, aligner_->poll(map_));
    } else {  // exactly those whose patch ended `delay` frames ago, waiting for them if late
      std::size_t due = 0;
      while (due < submitted_at_frame_.size() && depth_frames_ >= submitted_at_frame_[due] + delay)
        ++due;
      shareAlignments(time_s, aligner_->finish(map_, due));
    }
  }
  query_->refresh();
  pending_depth_ = depth;
  pending_intrinsics_ = intrinsics;
  pending_T_world_camera_ = T;
}

void ExplorerAgent::sendPatch(double time_s, const manifold::Patch& patch) {
  auto [it, added] = sent_generation_.try_emplace(patch.key, 0);
  outbox_.push_back({MessageKind::kPatch, id_, time_s,
                     manifold::encodePatchUpdate(manifold::makePatchUpdate(patch, it->second))});
  it->second = patch.tsdf.generation();
}

// Takes the alignments the worker applied and sends what they changed: the corrected patch,
// or the older patch it was fused into (only its changed blocks), and the earlier patches the
// pose graph moved (their new poses).
void ExplorerAgent::shareAlignments(double time_s, std::vector<align::AlignmentRecord> done) {
  for (align::AlignmentRecord& record : done) {
    if (!submitted_at_frame_.empty()) submitted_at_frame_.erase(submitted_at_frame_.begin());
    const PatchKey sent = record.outcome == align::AlignmentOutcome::kFused ? record.reference->key
                                                                            : record.candidate;
    if (const manifold::Patch* patch = map_.privateMap().find(sent)) sendPatch(time_s, *patch);
    for (const PatchKey& key : record.moved_patches)
      if (const manifold::Patch* patch = map_.privateMap().find(key);
          patch != nullptr && key != sent && sent_generation_.contains(key))
        sendPatch(time_s, *patch);
    alignments_.push_back(std::move(record));
  }
  if (config_.plan_with_corrected_pose && !done.empty()) setCorrection(aligner_->T_corr());
}

void ExplorerAgent::finishAlignment(double time_s) {
  if (!aligner_) return;
  shareAlignments(time_s, aligner_->drain(map_));
  query_->refresh();
}

std::vector<std::pair<double, Transform>> ExplorerAgent::estimatedTrajectory() const {
  std::vector<std::pair<double, Transform>> out;
  for (const FramePose& f : frame_poses_) out.emplace_back(f.time_s, f.T_world_robot);
  return out;
}

std::vector<std::pair<double, Transform>> ExplorerAgent::correctedTrajectory() const {
  const Transform T_corr = aligner_ ? aligner_->T_corr() : Transform::Identity();
  std::vector<std::pair<double, Transform>> out;
  for (const FramePose& f : frame_poses_)
    out.emplace_back(f.time_s, aligner_
                                   ? aligner_->corrections().of(f.patch, T_corr) * f.T_world_robot
                                   : f.T_world_robot);
  return out;
}

void ExplorerAgent::onMessage(const AgentMessage& message) {
  if (message.sender == id_) return;
  try {
    switch (message.kind) {
      case MessageKind::kPatch:
        map_.publicMap().apply(message.payload,
                               "patch from robot " + std::to_string(message.sender));
        query_->refresh();
        break;
      case MessageKind::kGrid:
        explore::applyDelta(
            grid_, explore::decodeGridDelta(message.payload,
                                            "grid from robot " + std::to_string(message.sender)));
        break;
      case MessageKind::kPosition: {
        const RobotPosition p = decodePosition(message.payload);
        others_[p.robot] = p;
        break;
      }
    }
  } catch (const InputError&) {
    ++dropped_messages_;
  }
}

void ExplorerAgent::updateGrid() {
  if (config_.marking == explore::ViewMode::kFrustum) {
    // The paper's square pyramid from its apex at the sensor: also the space before the
    // camera's minimum range, which joins the robot to what it sees.
    explore::SensorFrustum pyramid = config_.frustum;
    pyramid.min_range_m = 0.0;
    explore::markFrustum(grid_, T_world_camera(), pyramid);
  } else if (pending_depth_) {
    explore::markVisible(grid_, *pending_depth_, pending_intrinsics_, pending_T_world_camera_,
                         config_.visible);
    pending_depth_.reset();
  }
  // The robot's own body is free space, seen or not.
  const double r = 0.5 * config_.grid_cell_m;
  for (const double dx : {-r, 0.0, r})
    for (const double dy : {-r, 0.0, r}) {
      const Vec3d p(pose_.x_m + dx, pose_.y_m + dy, config_.nbv.plane_height_m);
      if (const auto cell = grid_.cellOf(p)) grid_.markExplored(*cell);
    }
}

// Algorithm 2, first line: "update obstacles in exploration grid by requests (4)", for the
// explored cells of the planning layer.
void ExplorerAgent::updateOccupancy() {
  const std::optional<Vec3i> layer = grid_.cellOf(
      Vec3d(grid_.origin_world().x(), grid_.origin_world().y(), config_.nbv.plane_height_m));
  if (!layer) return;
  const Vec3i dims = grid_.dims();
  for (int y = 0; y < dims.y(); ++y)
    for (int x = 0; x < dims.x(); ++x) {
      const Vec3i cell(x, y, layer->z());
      if (!grid_.isExplored(cell)) continue;
      Vec3d p = grid_.centerOf(cell);
      p.z() = config_.nbv.plane_height_m;
      const bool occupied = query_->inCollision(p, config_.d_des_m, config_.alpha_z);
      if (occupied != grid_.isOccupied(cell)) grid_.setOccupied(cell, occupied);
    }
}

// The rest of the path runs into what the map now shows: the cells along it are checked
// again by Eq. (4) at their centres, as at planning time, and must still be free.
bool ExplorerAgent::pathBlocked() {
  const Eigen::Vector2d here(pose_.x_m, pose_.y_m);
  bool ahead = false;
  for (const Vec3d& p : path_) {
    const double from_robot_m = (p.head<2>() - here).norm();
    ahead = ahead || from_robot_m < 0.3;
    // Not the robot's own surroundings: it may have started or stopped within d_des of
    // something.
    if (!ahead || from_robot_m < 0.3) continue;
    const std::optional<Vec3i> cell = grid_.cellOf(Vec3d(p.x(), p.y(), config_.nbv.plane_height_m));
    if (!cell || !grid_.isExplored(*cell)) return true;
    Vec3d centre = grid_.centerOf(*cell);
    centre.z() = config_.nbv.plane_height_m;
    const bool occupied = query_->inCollision(centre, config_.d_des_m, config_.alpha_z);
    if (occupied != grid_.isOccupied(*cell)) grid_.setOccupied(*cell, occupied);
    if (occupied) return true;
  }
  return false;
}

bool ExplorerAgent::viewObsolete() const {
  if (config_.replan_below_utility_fraction <= 0.0 || view_utility_cells_ == 0) return false;
  if (config_.nbv.strategy != explore::ExploreStrategy::kNextBestView) return false;
  const std::size_t left = explore::countUnexploredVisible(
      grid_, view_eye_world_, target_yaw_rad_, config_.frustum, id_, config_.nbv.utility_mode);
  return double(left) < config_.replan_below_utility_fraction * double(view_utility_cells_);
}

void ExplorerAgent::shareGrid(double time_s) {
  const explore::GridDelta delta = explore::collectDelta(grid_, grid_sent_generation_);
  grid_sent_generation_ = grid_.generation();
  outbox_.push_back({MessageKind::kGrid, id_, time_s, explore::encodeGridDelta(delta)});
}

void ExplorerAgent::finish(const std::string& reason) {
  activity_ = AgentActivity::kDone;
  done_reason_ = reason;
  path_.clear();
}

void ExplorerAgent::planNextView(double time_s) {
  updateOccupancy();
  std::vector<Vec3d> others;
  for (const auto& [robot, p] : others_) others.push_back(p.position_world);
  planner_->setOtherRobots(std::move(others));  // also: the grid changed since the last plan
  Vec3d start(pose_.x_m, pose_.y_m, config_.nbv.plane_height_m);
  // Next to an obstacle the robot's own cell can be within d_des: start from the nearest free
  // cell around it.
  if (!planner_->isFree(start)) {
    const double c = config_.grid_cell_m;
    double best = 1e9;
    Vec3d found = start;
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) {
        const Vec3d q = start + Vec3d(dx * c, dy * c, 0.0);
        if (planner_->isFree(q) && (q - start).norm() < best) {
          best = (q - start).norm();
          found = q;
        }
      }
    start = found;
  }
  NbvRecord record{time_s, explore::computeNextBestView(grid_, id_, start, config_.frustum,
                                                        *planner_, config_.nbv, blacklist_)};
  const explore::NbvResult& nbv = record.result;
  nbv_log_.push_back(record);
  explored_at_last_view_ = grid_.numExplored();
  if (!nbv.found) {
    if (grid_.numBorder() == 0) {
      finish("no frontier left");
      return;
    }
    if (++failed_views_ >= config_.max_failed_views) {
      finish(nbv.why_not + " in " + std::to_string(failed_views_) + " tries, turning between");
      return;
    }
    // Look around a quarter turn and try again.
    activity_ = AgentActivity::kLookingAround;
    look_turned_rad_ = 0.0;
    look_goal_rad_ = 0.5 * std::numbers::pi;
    return;
  }
  failed_views_ = 0;
  std::vector<Vec3d> raw = nbv.path_world;
  if ((raw.front() - Vec3d(pose_.x_m, pose_.y_m, raw.front().z())).norm() > 1e-6)
    raw.insert(raw.begin(), Vec3d(pose_.x_m, pose_.y_m, raw.front().z()));
  const plan::SmoothingResult smooth =
      smoother_.smooth(raw, [this](const Vec3d& p) { return planningFree(p); });
  path_ = smooth.samples;
  tracker_.setPath(path_);
  target_yaw_rad_ = nbv.view.yaw_rad;
  activity_ = AgentActivity::kFollowing;
  // t_go: the time to reach the view at the reference speed, and to turn to its yaw.
  view_deadline_s_ = time_s + plan::polylineLength(path_) / config_.tracker.reference_speed_mps +
                     std::numbers::pi / config_.turn_rate_rps + config_.t_go_margin_s;
  // "Clean the old and set the new self-intentions in 3D grid; share 3D grid."
  const Vec3d eye(nbv.view.position_world.x(), nbv.view.position_world.y(),
                  config_.nbv.view_height_m);
  const std::vector<Vec3i> intended = explore::cellsVisibleFrom(
      grid_, eye, nbv.view.yaw_rad, config_.frustum, id_, config_.nbv.utility_mode);
  grid_.setIntentions(id_, intended);
  view_eye_world_ = eye;  // also the blacklisted position, if it brings nothing
  view_utility_cells_ = nbv.view.utility_cells;
  shareGrid(time_s);
}

// The view was reached (or its time is up): one that brought no progress is not chosen
// again.
void ExplorerAgent::endView() {
  if (grid_.numExplored() < explored_at_last_view_ + config_.min_progress_cells)
    blacklist_.push_back(view_eye_world_);
  activity_ = AgentActivity::kIdle;
}

sim::Velocity ExplorerAgent::step(double time_s) {
  if (!have_pose_ || done()) return {};
  outbox_.push_back(
      {MessageKind::kPosition, id_, time_s,
       encodePosition({id_, time_s, Vec3d(pose_.x_m, pose_.y_m, floor_z_m_), pose_.yaw_rad})});
  if (time_s >= next_grid_update_s_) {
    updateGrid();
    // Watchdog: the grid must keep growing (by this robot or the others).
    if (grid_.numExplored() >= explored_at_progress_ + config_.min_progress_cells) {
      explored_at_progress_ = grid_.numExplored();
      last_progress_s_ = time_s;
    } else if (time_s - last_progress_s_ > config_.stall_timeout_s) {
      finish("no progress for " + std::to_string(int(config_.stall_timeout_s)) + " s");
      return {};
    }
    next_grid_update_s_ = time_s + 1.0 / config_.grid_update_hz;
    if ((activity_ == AgentActivity::kFollowing || activity_ == AgentActivity::kTurning) &&
        (viewObsolete() || (activity_ == AgentActivity::kFollowing && pathBlocked())))
      activity_ = AgentActivity::kIdle;
  }
  if (activity_ == AgentActivity::kFollowing || activity_ == AgentActivity::kTurning) {
    if (time_s >= view_deadline_s_) endView();  // t_go elapsed
  }
  if (activity_ == AgentActivity::kIdle) planNextView(time_s);
  switch (activity_) {
    case AgentActivity::kLookingAround:
      if (look_turned_rad_ >= look_goal_rad_) {
        activity_ = AgentActivity::kIdle;
        return {};
      }
      return {0.0, config_.turn_rate_rps};
    case AgentActivity::kFollowing: {
      const plan::TrackingCommand command = tracker_.update(pose_);
      if (!command.done) return command.velocity;
      activity_ = AgentActivity::kTurning;
      [[fallthrough]];
    }
    case AgentActivity::kTurning: {
      const double error = sim::wrapAngle(target_yaw_rad_ - pose_.yaw_rad);
      if (std::abs(error) <= config_.yaw_tolerance_rad) {
        endView();  // reached
        return {};
      }
      return {0.0, std::clamp(2.0 * error, -config_.turn_rate_rps, config_.turn_rate_rps)};
    }
    case AgentActivity::kIdle:
    case AgentActivity::kDone:
      break;
  }
  return {};
}

std::vector<AgentMessage> ExplorerAgent::takeOutbox() {
  std::vector<AgentMessage> out;
  out.swap(outbox_);
  return out;
}

}  // namespace hobos::agent
