// The agent aligns its terminated patches (Algorithm 1) before it sends them, and what it
// sends leaves another robot's public map equal to its own private map.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "hobos/agent/explorer_agent.h"
#include "hobos/sim/demo_world.h"

namespace hobos::agent {
namespace {

// A circle around the demo room's centre, the camera looking outwards (to the robot's left).
struct CircleDrive {
  sim::AnalyticScene room = sim::demoRoom();
  PinholeIntrinsics K = [] {
    PinholeIntrinsics k = sim::demoCamera();
    k.width_px /= 4;
    k.height_px /= 4;
    k.fx_px /= 4;
    k.fy_px /= 4;
    k.cx_px /= 4;
    k.cy_px /= 4;
    return k;
  }();
  Transform T_robot_camera = [] {
    Transform T = Transform::Identity();
    T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // camera z along the robot's x
    T.linear() = Eigen::AngleAxisd(M_PI / 2, Vec3d::UnitZ()) * T.linear();
    T.translation() = Vec3d(0, 0, 0.5);
    return T;
  }();
  Aabb box = [] {
    Aabb b;
    b.extend(Vec3d(-4, -3, 0));
    b.extend(Vec3d(4, 3, 2.8));
    return b;
  }();
  static constexpr int kFramesPerLap = 80;

  static ExplorerAgentConfig config() {
    ExplorerAgentConfig c;
    c.map.voxel_size_m = 0.1f;
    c.map.integrator.truncation_m = 0.3f;
    c.align_patches = true;
    c.align_mode = align::AlignMode::kBackground;
    c.align_apply_after_frames = 2;
    return c;
  }
  static sim::Pose2d truePose(int k) {
    const double a = 2.0 * M_PI * k / kFramesPerLap;
    return {1.2 * std::cos(a), 1.2 * std::sin(a), sim::wrapAngle(a + M_PI / 2)};
  }
  DepthImage depthAt(const sim::Pose2d& pose) const {
    return room.renderDepth(K, sim::toTransform(pose, 0.0) * T_robot_camera);
  }
};

// Two laps, exact poses.
TEST(AgentAlignmentTest, PatchesAreAlignedThenSentAndTheOthersMapFollows) {
  const CircleDrive drive;
  const sim::AnalyticScene& room = drive.room;
  const PinholeIntrinsics& K = drive.K;
  const Transform& T_robot_camera = drive.T_robot_camera;
  const Aabb& box = drive.box;
  const ExplorerAgentConfig config = CircleDrive::config();
  ExplorerAgent sender(1, box, T_robot_camera, config);
  ExplorerAgent receiver(2, box, T_robot_camera, config);

  const int frames_per_lap = 80;
  double time_s = 0.0;
  std::set<PatchKey> received;
  for (int k = 0; k < 2 * frames_per_lap; ++k, time_s += 0.2) {
    const double a = 2.0 * M_PI * k / frames_per_lap;
    const sim::Pose2d pose{1.2 * std::cos(a), 1.2 * std::sin(a), a + M_PI / 2};
    sender.onOdometry(time_s, pose);
    sender.onDepth(time_s, room.renderDepth(K, sim::toTransform(pose, 0.0) * T_robot_camera), K);
    for (const AgentMessage& m : sender.takeOutbox()) {
      if (m.kind != MessageKind::kPatch) continue;
      received.insert(manifold::decodePatchUpdate(m.payload).key);
      receiver.onMessage(m);
    }
  }
  sender.finishAlignment(time_s);
  for (const AgentMessage& m : sender.takeOutbox()) receiver.onMessage(m);

  // The second lap revisits the first: patches were fused into older ones.
  std::size_t fused = 0;
  for (const align::AlignmentRecord& r : sender.alignments())
    fused += r.outcome == align::AlignmentOutcome::kFused;
  EXPECT_GT(fused, 0u);
  // Exact poses: the corrections are tiny.
  for (const align::AlignmentRecord& r : sender.alignments())
    EXPECT_LT(r.T_correction.translation().norm(), 0.03);
  // Every terminated patch the sender keeps is in the receiver's public map, with its pose
  // and its voxels; fused patches were never sent.
  std::size_t compared = 0;
  for (const auto& [key, patch] : sender.map().privateMap().patches()) {
    if (patch->active) continue;
    const manifold::Patch* copy = receiver.map().publicMap().find(key);
    ASSERT_NE(copy, nullptr) << "patch " << key.patch;
    EXPECT_EQ(copy->T_world_patch.matrix(), patch->T_world_patch.matrix());
    EXPECT_EQ(copy->tsdf.numObservedVoxels(), patch->tsdf.numObservedVoxels());
    ++compared;
  }
  EXPECT_GT(compared, 2u);
  for (const PatchKey& key : received) EXPECT_NE(sender.map().privateMap().find(key), nullptr);
  EXPECT_EQ(receiver.map().publicMap().size(), compared);
  EXPECT_EQ(sender.correctedTrajectory().size(), std::size_t(2 * frames_per_lap));
  EXPECT_EQ(sender.estimatedTrajectory().size(), std::size_t(2 * frames_per_lap));
}

// Two laps with odometry that turns 0.03 degree too much a frame (4.6 degrees, about 0.1 m
// at the end): the second lap's patches close on the first's, and the robot's own pose,
// corrected by them, ends nearer the truth than its odometry.
TEST(AgentAlignmentTest, TheRobotPlansWithItsCorrectedPoseAndOthersGetTheMovedPatches) {
  const CircleDrive drive;
  const int frames = 2 * CircleDrive::kFramesPerLap;
  const sim::Pose2d truth = CircleDrive::truePose(frames - 1);
  auto error = [&](const sim::Pose2d& p) {
    return std::hypot(p.x_m - truth.x_m, p.y_m - truth.y_m);
  };
  // Drives the two laps; returns the odometry's last pose.
  auto driveWith = [&](ExplorerAgent& sender, ExplorerAgent& receiver) {
    const double yaw_error_per_frame_rad = 0.0005;
    sim::Pose2d odometry = CircleDrive::truePose(0);
    double time_s = 0.0;
    for (int k = 0; k < frames; ++k, time_s += 0.2) {
      if (k > 0) {  // the true step, turned by the odometry's heading error
        const Transform step = sim::toTransform(CircleDrive::truePose(k - 1), 0.0).inverse() *
                               sim::toTransform(CircleDrive::truePose(k), 0.0);
        const Transform T = sim::toTransform(odometry, 0.0) *
                            Transform(Eigen::AngleAxisd(yaw_error_per_frame_rad, Vec3d::UnitZ())) *
                            step;
        odometry = {T.translation().x(), T.translation().y(),
                    std::atan2(T.linear()(1, 0), T.linear()(0, 0))};
      }
      sender.onOdometry(time_s, odometry);
      sender.onDepth(time_s, drive.depthAt(CircleDrive::truePose(k)), drive.K);
      for (const AgentMessage& m : sender.takeOutbox()) receiver.onMessage(m);
    }
    sender.finishAlignment(time_s);
    for (const AgentMessage& m : sender.takeOutbox()) receiver.onMessage(m);
    return odometry;
  };

  ExplorerAgent sender(1, drive.box, drive.T_robot_camera, CircleDrive::config());
  ExplorerAgent receiver(2, drive.box, drive.T_robot_camera, CircleDrive::config());
  const sim::Pose2d odometry = driveWith(sender, receiver);
  ASSERT_GT(error(odometry), 0.07);
  EXPECT_LT(error(sender.pose()), 0.5 * error(odometry))
      << error(sender.pose()) << " vs odometry " << error(odometry);
  EXPECT_FALSE(sender.T_map_odometry().isApprox(Transform::Identity(), 1e-6));
  // The pose graph moved earlier patches; the receiver holds each at its last pose.
  std::size_t moved = 0;
  for (const align::AlignmentRecord& r : sender.alignments()) moved += r.moved_patches.size();
  EXPECT_GT(moved, 0u);
  for (const auto& [key, patch] : sender.map().privateMap().patches()) {
    if (patch->active) continue;
    const manifold::Patch* copy = receiver.map().publicMap().find(key);
    ASSERT_NE(copy, nullptr) << "patch " << key.patch;
    EXPECT_EQ(copy->T_world_patch.matrix(), patch->T_world_patch.matrix());
  }

  // The paper's posterior correction: the map is corrected, the robot stays where its
  // odometry says.
  ExplorerAgentConfig paper = CircleDrive::config();
  paper.plan_with_corrected_pose = false;
  ExplorerAgent posterior(3, drive.box, drive.T_robot_camera, paper);
  ExplorerAgent listener(4, drive.box, drive.T_robot_camera, paper);
  const sim::Pose2d odometry_again = driveWith(posterior, listener);
  EXPECT_GT(posterior.alignments().size(), 4u);
  EXPECT_TRUE(posterior.T_map_odometry().isApprox(Transform::Identity()));
  EXPECT_EQ(posterior.pose().x_m, odometry_again.x_m);
  EXPECT_EQ(posterior.pose().y_m, odometry_again.y_m);
}

}  // namespace
}  // namespace hobos::agent
