// The sim link between a sim server and its robot processes: every message reads back as
// written, and frames that are not the message expected give InputError naming the problem.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "hobos/core/error.h"
#include "hobos/mission/sim_link.h"

namespace hobos::mission {
namespace {

template <typename F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SimLink, EveryMessageReadsBackAsWritten) {
  EXPECT_EQ(decodeHello(encode(RobotHello{7}), "test").robot, 7U);

  RobotWelcome w;
  w.world = "carpark";
  w.robots = 3;
  w.incarnation = 2;
  w.box_world.extend(Vec3d(-1, -2, 0));
  w.box_world.extend(Vec3d(10, 20, 2.5));
  w.odometry = {1.5, -2.25, 0.75};
  w.floor_z_m = 0.1;
  w.camera_height_m = 0.4;
  w.view_height_m = 0.5;
  w.intrinsics = {160, 128, 120.5, 120.5, 79.5, 63.5};
  w.step_ns = 50'000'000;
  const RobotWelcome w2 = decodeWelcome(encode(w), "test");
  EXPECT_EQ(w2.world, w.world);
  EXPECT_EQ(w2.incarnation, 2U);
  EXPECT_EQ(w2.box_world.max, w.box_world.max);
  EXPECT_EQ(w2.odometry.y_m, -2.25);
  EXPECT_EQ(w2.intrinsics.cy_px, 63.5);
  EXPECT_EQ(w2.step_ns, w.step_ns);

  SimStep s;
  s.tick = 41;
  s.time_s = 2.05;
  s.odometry = {0.1, 0.2, 0.3};
  s.depth = DepthImage(4, 3);
  s.depth->at(3, 2) = 1.25f;
  s.want_grid = true;
  const SimStep s2 = decodeStep(encode(s), "test");
  EXPECT_EQ(s2.tick, 41);
  ASSERT_TRUE(s2.depth);
  EXPECT_EQ(s2.depth->depth_m, s.depth->depth_m);
  EXPECT_TRUE(s2.want_grid);
  EXPECT_FALSE(s2.end);
  s.depth.reset();
  EXPECT_FALSE(decodeStep(encode(s), "test").depth);

  RobotCommand c;
  c.tick = 41;
  c.command = {0.4, -0.2};
  c.planning_pose = {3, 4, 1};
  c.done = true;
  c.explored_bits = {0xFF, 0x01};
  const RobotCommand c2 = decodeCommand(encode(c), "test");
  EXPECT_EQ(c2.command.w_rps, -0.2);
  EXPECT_EQ(c2.explored_bits, c.explored_bits);
  EXPECT_TRUE(c2.done);

  RobotReport r;
  r.map_mesh.vertices = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0)};
  r.map_mesh.colors = {Rgb8{1, 2, 3}, Rgb8{4, 5, 6}, Rgb8{7, 8, 9}};
  r.map_mesh.triangles = {{0, 1, 2}};
  Transform T = Transform::Identity();
  T.translation() = Vec3d(1, 2, 3);
  r.corrected_trajectory = {{0.5, T}};
  align::AlignmentRecord a;
  a.candidate = {1, 4};
  a.reference = align::ReferenceMatch{{1, 2}, true, Aabb{}, 3.5, 0.4};
  a.outcome = align::AlignmentOutcome::kFused;
  a.icp.status = align::IcpStatus::kConverged;
  a.icp.fitness = 0.8;
  a.T_correction = T;
  a.moved_patches = {{1, 3}};
  a.graph_solve.time_s = 0.001;
  r.alignments = {a, align::AlignmentRecord{}};
  r.nbv_times_s = {0.1, 0.2};
  r.views_planned = 2;
  r.done_reason = "no frontier";
  r.node.frames_sent = 99;
  r.node.frames_dropped[1] = 4;
  r.link.grids_received = 5;
  r.messages = {0, 3, 4, 5};
  r.patches.updates = 6;
  r.public_patches = {{0, 1}, {2, 1u << 20}};
  const RobotReport r2 = decodeReport(encode(r), "test");
  EXPECT_EQ(r2.map_mesh.triangles, r.map_mesh.triangles);
  EXPECT_EQ(r2.map_mesh.colors[2].b, 9);
  ASSERT_EQ(r2.corrected_trajectory.size(), 1U);
  EXPECT_EQ(r2.corrected_trajectory[0].T_world_robot.translation(), Vec3d(1, 2, 3));
  ASSERT_EQ(r2.alignments.size(), 2U);
  EXPECT_EQ(r2.alignments[0].candidate, a.candidate);
  ASSERT_TRUE(r2.alignments[0].reference);
  EXPECT_EQ(r2.alignments[0].reference->key, (PatchKey{1, 2}));
  EXPECT_EQ(r2.alignments[0].reference->overlap_m3, 3.5);
  EXPECT_EQ(r2.alignments[0].outcome, align::AlignmentOutcome::kFused);
  EXPECT_EQ(r2.alignments[0].icp.fitness, 0.8);
  EXPECT_EQ(r2.alignments[0].T_correction.translation(), Vec3d(1, 2, 3));
  EXPECT_EQ(r2.alignments[0].moved_patches, a.moved_patches);
  EXPECT_FALSE(r2.alignments[1].reference);
  EXPECT_EQ(r2.done_reason, r.done_reason);
  EXPECT_EQ(r2.node.frames_sent, 99U);
  EXPECT_EQ(r2.node.frames_dropped[1], 4U);
  EXPECT_EQ(r2.link.grids_received, 5U);
  EXPECT_EQ(r2.messages, r.messages);
  EXPECT_EQ(r2.patches.updates, 6U);
  EXPECT_EQ(r2.public_patches, r.public_patches);
}

TEST(SimLink, FramesThatAreNotTheMessageExpectedAreRefusedWithTheReason) {
  const std::vector<std::uint8_t> garbage = {0xC1, 0x00, 0x17};
  EXPECT_NE(errorOf([&] { (void)decodeStep(garbage, "robot 2"); }).find("robot 2"),
            std::string::npos);
  // A hello where a step was expected.
  EXPECT_NE(errorOf([&] { (void)decodeStep(encode(RobotHello{1}), "x"); }).find("kind"),
            std::string::npos);
  // Another version.
  nlohmann::json j = nlohmann::json::from_msgpack(encode(RobotHello{1}));
  j["version"] = 99;
  EXPECT_NE(
      errorOf([&] { (void)decodeHello(nlohmann::json::to_msgpack(j), "x"); }).find("version 99"),
      std::string::npos);
  // A depth image whose pixels do not match its size.
  SimStep s;
  s.depth = DepthImage(4, 3);
  j = nlohmann::json::from_msgpack(encode(s));
  j["depth"]["width_px"] = 5;
  EXPECT_NE(errorOf([&] { (void)decodeStep(nlohmann::json::to_msgpack(j), "x"); }).find("depth"),
            std::string::npos);
  // A missing field, a non-finite value.
  j = nlohmann::json::from_msgpack(encode(RobotCommand{}));
  j.erase("planning_pose");
  EXPECT_NE(errorOf([&] {
              (void)decodeCommand(nlohmann::json::to_msgpack(j), "x");
            }).find("planning_pose"),
            std::string::npos);
  j = nlohmann::json::from_msgpack(encode(RobotCommand{}));
  j["v_mps"] = std::numeric_limits<double>::infinity();
  EXPECT_NE(
      errorOf([&] { (void)decodeCommand(nlohmann::json::to_msgpack(j), "x"); }).find("not finite"),
      std::string::npos);
  // A mesh triangle naming a vertex that is not there.
  RobotReport r;
  r.own_mesh.vertices = {Vec3f(0, 0, 0)};
  r.own_mesh.triangles = {{0, 0, 3}};
  EXPECT_NE(errorOf([&] { (void)decodeReport(encode(r), "x"); }).find("missing vertex"),
            std::string::npos);
}

}  // namespace
}  // namespace hobos::mission
