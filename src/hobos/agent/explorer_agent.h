#pragma once
// One robot's onboard exploration stack (paper 000, Section V-C, Fig. 7): it maps its depth
// into its private patches, keeps the exploration grid, plans next-best views (Algorithm 2)
// and follows them, and exchanges patches, grids and positions with the other robots. It
// knows only what its sensors, its odometry and the messages tell it, never ground truth.
//
// The four concurrent tasks run on the caller's clock, in step():
//  - at grid_update_hz (10 Hz): newly explored cells from the current pose (frustum) or the
//    last depth image (visibility);
//  - when the time t_go to reach the current view has elapsed (or the view is reached, or its
//    path is blocked): a new next-best view;
//  - on reception (onMessage): merging grids, patches into the public map, positions;
//  - at control rate (every step): path following, then turning to the view's yaw.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hobos/agent/messages.h"
#include "hobos/align/align_worker.h"
#include "hobos/explore/exploration_grid.h"
#include "hobos/explore/next_best_view.h"
#include "hobos/explore/sensor_marking.h"
#include "hobos/manifold/manifold_map.h"
#include "hobos/plan/bspline_smoother.h"
#include "hobos/plan/free_space.h"
#include "hobos/plan/path_tracker.h"
#include "hobos/query/obstacle_query.h"
#include "hobos/sim/pose2d.h"

namespace hobos::agent {

enum class PlannerKind : std::uint8_t { kLazyPrmStar, kOmplLazyPrm, kGridAStar };

struct ExplorerAgentConfig {
  manifold::PrivateMapConfig map;  // paper: 5 cm voxels, d_max 0.5 m, 3 m / 90 degree patches
  double grid_cell_m = 0.2;
  explore::SensorFrustum frustum;  // the depth camera's pyramid
  // kFrustum: the paper's rule (every cell in the pyramid, behind walls too); kVisibility:
  // only the cells the depth rays crossed.
  explore::ViewMode marking = explore::ViewMode::kFrustum;
  explore::VisibleMarkingConfig visible;
  explore::NbvConfig nbv;
  double grid_update_hz = 10.0;
  // Eq. (4) around the planning height: the robot's body (0.05-0.5 m) with a margin.
  double d_des_m = 0.35;
  double alpha_z = 0.7;
  double other_robot_radius_m = 0.6;
  PlannerKind planner = PlannerKind::kLazyPrmStar;
  int roadmap_vertices = 1500;
  plan::BSplineSmootherConfig smoother;
  plan::PathTrackerConfig tracker;  // paper: 20 Hz, 0.4 m/s
  double turn_rate_rps = 1.2;       // turning on the spot (look-around, final yaw)
  double yaw_tolerance_rad = 0.15;
  double t_go_margin_s = 3.0;  // added to the expected travel time of a view
  // A new view is also planned when the current one would see less than this fraction of
  // the unexplored cells it was chosen for (others or the way there saw them); 0: only when
  // t_go has elapsed, the view is reached or its path is blocked, as in the paper.
  double replan_below_utility_fraction = 0.3;
  // Giving up: after this many consecutive failed plans (turning a quarter between them), or
  // when the grid has not grown by min_progress_cells for stall_timeout_s. A view reached
  // with less growth than that is not chosen again.
  // Algorithm 1 (paper 000, Section IV-C) on every terminated patch before it is sent: a
  // background worker aligns it to the map and fuses it into an older own patch.
  bool align_patches = false;
  align::PatchAlignerConfig alignment;
  align::AlignMode align_mode = align::AlignMode::kBackground;
  // 0: an alignment is applied at the first depth frame after it finished (a real robot);
  // n > 0: exactly n depth frames after its patch ended, waiting for it if it is late, so
  // that a simulated mission replays the same whatever the machine's load.
  int align_apply_after_frames = 0;
  // The robot's own pose corrected too (HOBOS): it maps, plans and reports its position with
  // T_corr applied to its odometry, in the frame of its corrected patches; false: the paper's
  // posterior correction, which moves the map but leaves the robot where odometry says.
  bool plan_with_corrected_pose = true;
  // The id of the robot's first patch: a robot restarted without its map (a new incarnation)
  // starts above the ids it used before, so that its new patches never reuse a key the
  // fleet already holds.
  PatchId first_patch_id = 0;
  int max_failed_views = 8;
  std::size_t min_progress_cells = 10;
  double stall_timeout_s = 60.0;
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

enum class AgentActivity : std::uint8_t { kLookingAround, kFollowing, kTurning, kIdle, kDone };

struct NbvRecord {
  double time_s = 0.0;
  explore::NbvResult result;
};

class ExplorerAgent {
 public:
  // `box_world` is the box to explore, the only prior; `T_robot_camera` the depth camera on
  // the robot (z up, x forward). Throws InputError for an invalid config or box.
  ExplorerAgent(RobotId id, const Aabb& box_world, const Transform& T_robot_camera,
                const ExplorerAgentConfig& config);
  ~ExplorerAgent();
  ExplorerAgent(const ExplorerAgent&) = delete;
  ExplorerAgent& operator=(const ExplorerAgent&) = delete;

  // The robot's pose as its odometry estimates it (world frame, on the floor at floor_z_m).
  void onOdometry(double time_s, const sim::Pose2d& pose_odometry, double floor_z_m = 0.0);
  // A depth image taken at the last odometry pose.
  void onDepth(double time_s, const DepthImage& depth, const PinholeIntrinsics& intrinsics);
  // A message from another robot. Damaged payloads are counted and dropped.
  void onMessage(const AgentMessage& message);
  // Runs the due tasks at `time_s` and returns the velocity command until the next step.
  [[nodiscard]] sim::Velocity step(double time_s);
  // Messages to send (patches, grids, positions), oldest first; empties the outbox.
  [[nodiscard]] std::vector<AgentMessage> takeOutbox();

  [[nodiscard]] RobotId id() const { return id_; }
  [[nodiscard]] const explore::ExplorationGrid& grid() const { return grid_; }
  [[nodiscard]] const manifold::ManifoldMap& map() const { return map_; }
  [[nodiscard]] AgentActivity activity() const { return activity_; }
  [[nodiscard]] bool done() const { return activity_ == AgentActivity::kDone; }
  [[nodiscard]] const std::string& doneReason() const { return done_reason_; }
  [[nodiscard]] const std::vector<NbvRecord>& nbvLog() const { return nbv_log_; }
  [[nodiscard]] const std::vector<Vec3d>& currentPath() const { return path_; }
  [[nodiscard]] std::size_t droppedMessages() const { return dropped_messages_; }
  [[nodiscard]] const ExplorerAgentConfig& config() const { return config_; }
  // What Algorithm 1 did with each patch so far (align_patches only), in patch order.
  [[nodiscard]] const std::vector<align::AlignmentRecord>& alignments() const {
    return alignments_;
  }
  // The pose the robot maps and plans with: odometry, corrected with plan_with_corrected_pose.
  [[nodiscard]] const sim::Pose2d& pose() const { return pose_; }
  // The correction applied to odometry (identity without plan_with_corrected_pose).
  [[nodiscard]] const Transform& T_map_odometry() const { return T_map_odometry_; }
  // The pose of each depth frame as the odometry gave it, and the same moved by the
  // correction of the patch it went into (paper 000, Fig. 4), world frame.
  [[nodiscard]] std::vector<std::pair<double, Transform>> estimatedTrajectory() const;
  [[nodiscard]] std::vector<std::pair<double, Transform>> correctedTrajectory() const;
  // Waits for the alignments in flight and applies them (e.g. at the end of a mission).
  void finishAlignment(double time_s);

 private:
  [[nodiscard]] Transform T_world_camera() const;
  [[nodiscard]] bool planningFree(const Vec3d& p_world) const;
  void updateGrid();
  void updateOccupancy();
  void planNextView(double time_s);
  void endView();
  [[nodiscard]] bool pathBlocked();
  [[nodiscard]] bool viewObsolete() const;
  void shareGrid(double time_s);
  void finish(const std::string& reason);
  void shareAlignments(double time_s, std::vector<align::AlignmentRecord> done);
  void sendPatch(double time_s, const manifold::Patch& patch);
  void updatePose();
  void setCorrection(const Transform& T_map_odometry);

  RobotId id_;
  ExplorerAgentConfig config_;
  Transform T_robot_camera_;
  manifold::ManifoldMap map_;
  std::unique_ptr<query::ObstacleQuery> query_;
  explore::ExplorationGrid grid_;
  std::unique_ptr<plan::PathPlanner> planner_;
  plan::BSplineSmoother smoother_;
  plan::PathTracker tracker_;

  sim::Pose2d odometry_pose_{};
  Transform T_map_odometry_ = Transform::Identity();
  sim::Pose2d pose_{};  // T_map_odometry_ odometry_pose_, on the floor
  double floor_z_m_ = 0.0;
  bool have_pose_ = false;
  std::optional<DepthImage> pending_depth_;
  PinholeIntrinsics pending_intrinsics_{};
  Transform pending_T_world_camera_ = Transform::Identity();
  std::map<RobotId, RobotPosition> others_;

  AgentActivity activity_ = AgentActivity::kLookingAround;
  double look_turned_rad_ = 0.0;
  double look_goal_rad_ = 2.0 * 3.14159265358979323846;
  double target_yaw_rad_ = 0.0;
  double view_deadline_s_ = 0.0;
  double next_grid_update_s_ = 0.0;
  int failed_views_ = 0;
  std::size_t explored_at_last_view_ = 0;
  std::size_t explored_at_progress_ = 0;
  double last_progress_s_ = 0.0;
  std::vector<Vec3d> blacklist_;  // views reached without progress
  std::size_t view_utility_cells_ = 0;
  Vec3d view_eye_world_ = Vec3d::Zero();
  std::vector<Vec3d> path_;
  std::vector<NbvRecord> nbv_log_;
  std::vector<AgentMessage> outbox_;
  std::uint64_t grid_sent_generation_ = 0;
  std::size_t dropped_messages_ = 0;
  std::string done_reason_;

  std::unique_ptr<align::AlignWorker> aligner_;
  std::vector<align::AlignmentRecord> alignments_;
  std::map<PatchKey, std::uint64_t> sent_generation_;  // of each own patch sent
  std::vector<std::size_t> submitted_at_frame_;        // depth frame of each patch in the aligner
  std::size_t depth_frames_ = 0;
  struct FramePose {
    double time_s;
    Transform T_world_robot;
    PatchKey patch;
  };
  std::vector<FramePose> frame_poses_;
};

[[nodiscard]] std::unique_ptr<plan::PathPlanner> makePlanner(PlannerKind kind,
                                                             const plan::LazyPrmConfig& space,
                                                             double grid_resolution_m,
                                                             plan::PositionValidityFn validity);

}  // namespace hobos::agent
