#pragma once
// What a sim server and the robot processes of a simulated fleet exchange (sim_server.h,
// robot_process.h), one frame each over a FrameStream, in lockstep on the simulated clock:
//   robot -> server: RobotHello, then a RobotCommand for every SimStep, a RobotReport at the end;
//   server -> robot: RobotWelcome (what the robot's own sensors and calibration would tell it),
//                    then a SimStep each control step (the time, odometry, a depth frame when
//                    due), the last one marked `end`.
// The robots' fleet data never crosses this link: it travels over HOBOSnet sockets. Frames
// are MessagePack maps with a version; decoding checks every field and throws InputError
// naming the message and what is wrong.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hobos/agent/fleet_link.h"
#include "hobos/core/aabb.h"
#include "hobos/core/camera.h"
#include "hobos/core/ids.h"
#include "hobos/core/mesh.h"
#include "hobos/mission/explore_mission.h"
#include "hobos/net/net_stats.h"
#include "hobos/sim/diff_drive.h"
#include "hobos/sim/pose2d.h"

namespace hobos::mission {

inline constexpr int kSimLinkVersion = 1;

struct RobotHello {
  RobotId robot = 0;
};

struct RobotWelcome {
  std::string world;
  int robots = 0;                 // in the fleet
  std::uint32_t incarnation = 0;  // how many times this robot connected before (a restart)
  Aabb box_world;                 // the box to explore, the only prior
  sim::Pose2d odometry;           // the odometry's estimate now (the start, on a first connection)
  double floor_z_m = 0.0;
  double camera_height_m = 0.0;  // the depth camera on the robot (robotFromCamera)
  double view_height_m = 0.0;    // the camera's height above the world's z = 0
  PinholeIntrinsics intrinsics;
  std::int64_t step_ns = 0;  // the simulated clock's control step
};

struct SimStep {
  std::int64_t tick = 0;
  double time_s = 0.0;
  sim::Pose2d odometry;
  std::optional<DepthImage> depth;  // taken at this step's pose
  bool want_grid = false;           // send the grid's explored cells with the command
  bool end = false;                 // the mission ended: send the report, then stop
};

struct RobotCommand {
  std::int64_t tick = 0;  // the step it answers
  sim::Velocity command;
  sim::Pose2d planning_pose;  // the pose the robot plans with
  bool done = false;
  // With want_grid: one bit per cell of the exploration grid, in cell id order.
  std::vector<std::uint8_t> explored_bits;
};

// What the robot says of itself when the mission ends, for the report.
struct RobotReport {
  TriangleMesh map_mesh;  // private and public patches, world frame
  TriangleMesh own_mesh;  // its private patches
  std::vector<StampedPose> corrected_trajectory;
  // Algorithm 1's records: what alignments.csv and metrics.json show (the candidate, its
  // reference and overlap, outcome, ICP status, fitness and residual, the correction, the
  // times, the patches the pose graph moved).
  std::vector<align::AlignmentRecord> alignments;
  std::vector<double> nbv_times_s;
  int views_planned = 0, views_failed = 0;
  std::string done_reason;
  std::uint64_t dropped_messages = 0;
  net::NetStats node;
  agent::FleetLinkStats link;
  std::uint64_t versions_waiting = 0;
  std::array<std::uint64_t, 4> messages{};  // sent, by agent::MessageKind
  std::uint64_t message_bytes = 0;
  PatchTraffic patches;
  std::vector<PatchKey> public_patches;  // the other robots' patches it holds
};

[[nodiscard]] std::vector<std::uint8_t> encode(const RobotHello& m);
[[nodiscard]] std::vector<std::uint8_t> encode(const RobotWelcome& m);
[[nodiscard]] std::vector<std::uint8_t> encode(const SimStep& m);
[[nodiscard]] std::vector<std::uint8_t> encode(const RobotCommand& m);
[[nodiscard]] std::vector<std::uint8_t> encode(const RobotReport& m);

// Each throws InputError naming `source` (e.g. "robot 2") for bytes that are not that message.
[[nodiscard]] RobotHello decodeHello(std::span<const std::uint8_t> bytes,
                                     const std::string& source);
[[nodiscard]] RobotWelcome decodeWelcome(std::span<const std::uint8_t> bytes,
                                         const std::string& source);
[[nodiscard]] SimStep decodeStep(std::span<const std::uint8_t> bytes, const std::string& source);
[[nodiscard]] RobotCommand decodeCommand(std::span<const std::uint8_t> bytes,
                                         const std::string& source);
[[nodiscard]] RobotReport decodeReport(std::span<const std::uint8_t> bytes,
                                       const std::string& source);

}  // namespace hobos::mission
