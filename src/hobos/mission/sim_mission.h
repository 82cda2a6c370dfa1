#pragma once
// The first simulated missions (issue 3): N robots driven along a scripted route in a
// simulated world, each mapping its own depth with the pose its odometry estimates, and the
// metrics of the result against the world's ground truth.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hobos/align/align_worker.h"
#include "hobos/core/mesh.h"
#include "hobos/manifold/manifold_map.h"
#include "hobos/mission/route_follower.h"
#include "hobos/sim/color_camera.h"
#include "hobos/sim/depth_camera.h"
#include "hobos/sim/diff_drive.h"
#include "hobos/sim/landmark_sensor.h"
#include "hobos/sim/odometry.h"
#include "hobos/sim/world.h"

namespace hobos::mission {

struct SimMissionConfig {
  int robots = 1;
  std::string route = "loop";
  int laps = 1;              // 2: the paper's double loop
  double depth_hz = 5.0;     // paper: ELAS depth at 5 Hz
  double control_hz = 20.0;  // paper: odometry and control at 20 Hz
  bool map_with_true_poses = false;
  sim::DepthCameraConfig camera;  // 640x512, 0.5-5 m, stereo-like noise
  sim::DiffDriveConfig robot;
  sim::OdometryConfig odometry;
  RouteFollowerConfig follower;
  manifold::PrivateMapConfig map;  // paper: 5 cm voxels, d_max 0.5 m, 3 m / 90 degree patches
  // Algorithm 1 on every terminated patch (paper 000, Section IV-C), beside mapping.
  bool align_patches = false;
  align::PatchAlignerConfig alignment;
  align::AlignMode align_mode = align::AlignMode::kBackground;
  // n > 0: each alignment is applied exactly n depth frames after its patch ended (waiting for
  // it if late), so that a mission replays the same whatever the machine's load; 0: as soon
  // as it is done (a real robot).
  int align_apply_after_frames = 2;
  // Co-localization (paper 000, Sections V-A and V-B): each robot starts in its own frame
  // (its odometry from the identity) and joins the common frame when its camera first sees
  // one of the world's landmarks, whose poses are known in it; it then re-expresses its map.
  bool start_in_own_frames = false;
  sim::LandmarkSensorConfig landmark_sensor;
  // Robots in the common frame send each other their terminated patches (once aligned, when
  // aligning) over an ideal radio; the receivers keep them in their public maps, where
  // Algorithm 1 finds them as references.
  bool share_patches = false;
  std::uint64_t seed = 1;
  double max_time_s = 3600.0;
  double completeness_threshold_m = 0.05;
  std::vector<int> saved_frames = {10};  // depth frames of which images are kept

  [[nodiscard]] bool isValid(std::string* error) const;
};

struct StampedPose {
  double time_s;
  Transform T_world_robot;
};

struct MapAccuracy {
  std::size_t vertices = 0;
  double mean_error_m = 0.0;  // mesh vertex to world surface
  double median_error_m = 0.0;
  std::size_t seen_points = 0;  // world surface samples the robot's camera saw (5 cm cells)
  double completeness = 0.0;    // of those, the part within the threshold of the mesh
};

struct TrajectoryError {
  double length_m = 0.0;
  double rmse_m = 0.0;         // estimated vs true positions over the run
  double final_error_m = 0.0;  // at the end of the run
};

// Algorithm 1's work on one robot's patches.
struct AlignmentSummary {
  std::size_t patches = 0, corrected = 0, fused = 0, no_reference = 0, icp_failed = 0, rejected = 0;
  double median_time_s = 0.0, max_time_s = 0.0;              // per patch: sampling, ICP and fusion
  double median_map_thread_s = 0.0, max_map_thread_s = 0.0;  // per patch: copies, apply
};
[[nodiscard]] AlignmentSummary summarizeAlignments(
    const std::vector<align::AlignmentRecord>& records);

struct SavedFrame {
  int robot = 0;
  int frame = 0;
  DepthImage depth;
  sim::ColorImage color;  // the robot's monocular camera at the same pose
};

struct RobotRun {
  std::string name;
  std::unique_ptr<manifold::ManifoldMap> map;
  std::vector<StampedPose> true_trajectory, estimated_trajectory;
  // The estimate moved by the alignment of the patch of each pose (align_patches only).
  std::vector<StampedPose> corrected_trajectory;
  std::vector<align::AlignmentRecord> alignments;  // in the order of the patches
  std::vector<Vec3d> seen_surface_world;
  int depth_frames = 0;
  std::optional<double> colocalized_at_s;  // start_in_own_frames: when it joined the frame
  Transform T_world_odometry = Transform::Identity();  // its frame as it estimated it
  bool collided = false;
  bool finished = false;  // reached the end of its route
  TrajectoryError trajectory;
  TrajectoryError corrected;  // of corrected_trajectory (align_patches only)
  MapAccuracy accuracy;
  TriangleMesh mesh;  // its map, world frame
};

struct SimMissionResult {
  std::string world;
  std::vector<RobotRun> robots;
  std::vector<SavedFrame> saved;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;     // the simulation loop: sensing, mapping, motion
  double metrics_wall_s = 0.0;  // meshing and the metrics after it
  TriangleMesh merged_mesh;
  MapAccuracy merged_accuracy;
};

using MissionProgress = std::function<void(double sim_time_s, double route_done_fraction)>;

// Runs the mission to its end (every robot at the end of its route, or max_time_s).
// Throws InputError naming the robot or the route if the world does not allow it.
[[nodiscard]] SimMissionResult runSimMission(const sim::World& world,
                                             const SimMissionConfig& config,
                                             const MissionProgress& progress = {});

// The camera frame (x right, y down, z forward) in the robot frame (x forward, z up), lifted
// by the camera's height above the robot's base.
[[nodiscard]] Transform robotFromCamera(double height_m = 0.0);

// Trajectories as (time, pose) pairs, as the trajectory writer takes them.
[[nodiscard]] std::vector<std::pair<double, Transform>> timedPoses(
    const std::vector<StampedPose>& poses);
// The positions of a trajectory, in order.
[[nodiscard]] std::vector<Vec3d> positionsOf(const std::vector<StampedPose>& poses);

// Metrics against the world's ground truth.
[[nodiscard]] MapAccuracy mapAccuracy(const TriangleMesh& mesh, const sim::WorldMesh& world,
                                      const std::vector<Vec3d>& seen_surface_world,
                                      double threshold_m);
// For each pose of `poses`, the index of the pose of `reference` nearest to it in time (both
// ordered by time; empty when the reference is).
[[nodiscard]] std::vector<std::size_t> nearestInTime(const std::vector<StampedPose>& reference,
                                                     const std::vector<StampedPose>& poses);
// Each estimated pose against the true pose nearest in time.
[[nodiscard]] TrajectoryError trajectoryError(const std::vector<StampedPose>& truth,
                                              const std::vector<StampedPose>& estimate);

}  // namespace hobos::mission
