// The agent aligns its terminated patches (Algorithm 1) before it sends them, and what it
// sends leaves another robot's public map equal to its own private map.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "hobos/agent/explorer_agent.h"
#include "hobos/sim/demo_world.h"

namespace hobos::agent {
namespace {

// Two laps of a circle around the demo room's centre, the camera looking outwards (to the
// robot's left), exact poses.
TEST(AgentAlignmentTest, PatchesAreAlignedThenSentAndTheOthersMapFollows) {
  const sim::AnalyticScene room = sim::demoRoom();
  PinholeIntrinsics K = sim::demoCamera();
  K.width_px /= 4;
  K.height_px /= 4;
  K.fx_px /= 4;
  K.fy_px /= 4;
  K.cx_px /= 4;
  K.cy_px /= 4;
  Transform T_robot_camera = Transform::Identity();
  T_robot_camera.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // camera z along the robot's x
  T_robot_camera.linear() = Eigen::AngleAxisd(M_PI / 2, Vec3d::UnitZ()) * T_robot_camera.linear();
  T_robot_camera.translation() = Vec3d(0, 0, 0.5);

  Aabb box;
  box.extend(Vec3d(-4, -3, 0));
  box.extend(Vec3d(4, 3, 2.8));
  ExplorerAgentConfig config;
  config.map.voxel_size_m = 0.1f;
  config.map.integrator.truncation_m = 0.3f;
  config.align_patches = true;
  config.align_mode = align::AlignMode::kBackground;
  config.align_apply_after_frames = 2;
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

}  // namespace
}  // namespace hobos::agent
