// A fleet of robot processes: the sim server (in this process) serves a small world to three
// `hobos robot` processes that talk HOBOSnet over loopback sockets. One robot process is
// killed mid-mission: the others explore on; restarted, it rejoins as a new incarnation,
// receives the other robots' patches again, and its new patches reach them.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <set>
#include <thread>

#include "hobos/core/error.h"
#include "hobos/mission/robot_process.h"
#include "hobos/mission/sim_server.h"
#include "hobos/net/transport/frame_stream.h"
#include "support/temp_folder.h"
#include "support/two_rooms.h"

extern char** environ;

namespace hobos::mission {
namespace {

// Two rooms, a pillar in the first; three robots start in the first room.
sim::World pillarRoom() {
  return test::twoRooms({{"r0", Vec3d(1.2, 1.1, 0), M_PI},
                         {"r1", Vec3d(1.2, 2.5, 0), M_PI},
                         {"r2", Vec3d(1.2, 3.9, 0), M_PI}});
}

// A base port with `count` free TCP ports from it (probed, then released).
std::uint16_t freePorts(int count) {
  for (int base = 20000 + int(::getpid() % 2000) * 16; base < 60000; base += 97) {
    try {
      std::vector<net::FrameListener> held;
      for (int k = 0; k < count; ++k) held.emplace_back("127.0.0.1", std::uint16_t(base + k));
      return std::uint16_t(base);
    } catch (const InputError&) {
    }
  }
  throw std::runtime_error("no free ports");
}

// A `hobos robot` process, killed when the object goes.
class RobotProcess {
 public:
  RobotProcess(RobotId id, const std::filesystem::path& config, const std::filesystem::path& log) {
    std::string program = HOBOS_CLI, command = "robot", id_flag = "--id",
                id_text = std::to_string(id), config_flag = "--config",
                config_text = config.string();
    std::vector<char*> argv = {program.data(), command.data(),     id_flag.data(),
                               id_text.data(), config_flag.data(), config_text.data(),
                               nullptr};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    const int error = posix_spawn(&pid_, HOBOS_CLI, &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (error != 0) throw std::runtime_error("cannot start " + std::string(HOBOS_CLI));
  }
  ~RobotProcess() { kill(); }
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  // The exit status, waiting for it.
  int wait() {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  pid_t pid_ = -1;
};

TEST(RobotFleet, AKilledRobotLeavesTheOthersExploringAndRejoinsWithThePublicMap) {
  const test::TempFolder dir("hobos_fleet");
  const std::uint16_t base = freePorts(8);
  const std::filesystem::path config_path = dir.path() / "fleet.yaml";
  std::ofstream(config_path) << "robots: 3\n"
                                "max_time_s: 70\n"
                                "stop_coverage: 0.99\n"
                                "marking: visibility\n"
                                "camera_width_px: 160\n"
                                "camera_height_px: 128\n"
                                "voxel_size_m: 0.1\n"
                                "truncation_m: 0.3\n"
                                "server_port: "
                             << base << "\nudp_port: " << base + 1 << "\ntcp_port: " << base + 4
                             << "\nfleet_key: " << std::string(64, 'a') << "\n";
  FleetConfig config = loadFleetConfig(config_path);
  config.mission.agent.visible.pixel_stride = 2;

  // The server calls back at each coverage sample (every simulated second), in its loop: the
  // test kills robot 1 at 20 s and starts it again 8 s after the server lost it, holding the
  // server until the new process had time to connect, so the run does not depend on the
  // machine's speed.
  std::vector<std::unique_ptr<RobotProcess>> robots;
  const auto log_of = [&](int i) { return dir.path() / ("robot" + std::to_string(i) + ".log"); };
  bool killed = false, restarted = false;
  double lost_at_s = -1.0;
  std::vector<std::string> lines;
  SimServerEvents events;
  events.log = [&](const std::string& line) { lines.push_back(line); };
  events.progress = [&](double t, double) {
    if (!killed && t >= 20.0) {
      robots[1]->kill();
      killed = true;
      lost_at_s = t;
    }
    if (killed && !restarted && t >= lost_at_s + 8.0) {
      robots[1] = std::make_unique<RobotProcess>(1, config_path, log_of(1));
      restarted = true;
      std::this_thread::sleep_for(std::chrono::seconds(2));
    }
  };
  // `--serve`'s live view: the result so far at each sample, its true tracks up to then.
  std::vector<std::pair<double, double>> observed;  // (last sample's time, last true pose's)
  events.observer = [&](const ExploreMissionResult& so_far) {
    observed.emplace_back(so_far.coverage.back().time_s,
                          so_far.robots[0].true_trajectory.back().time_s);
  };
  for (RobotId i = 0; i < 3; ++i)
    robots.push_back(std::make_unique<RobotProcess>(i, config_path, log_of(int(i))));
  const FleetMissionResult result = runSimServer(pillarRoom(), config, events);
  for (auto& r : robots) EXPECT_EQ(r->wait(), 0);
  ASSERT_TRUE(killed && restarted);
  std::size_t losses = 0;
  for (const std::string& line : lines) losses += line.starts_with("robot 1 lost");
  EXPECT_EQ(losses, 1U);

  const ExploreMissionResult& mission = result.mission;
  std::printf("  %s after %.1f s; robot 1 killed at %.1f s; grid coverage %.3f\n",
              mission.end_reason.c_str(), mission.sim_time_s, lost_at_s,
              mission.coverage.back().grid);
  EXPECT_EQ(result.connections, (std::vector<std::uint32_t>{1, 2, 1}));
  ASSERT_EQ(observed.size(), mission.coverage.size());
  for (std::size_t k = 0; k < observed.size(); ++k) {
    EXPECT_EQ(observed[k].first, mission.coverage[k].time_s) << k;
    EXPECT_NEAR(observed[k].second, observed[k].first, 0.2) << k;  // within a control step
  }
  ASSERT_TRUE(result.reports[0] && result.reports[1] && result.reports[2]);
  // While robot 1 was gone the others drove on and the fleet's coverage grew.
  const auto poseAt = [](const std::vector<StampedPose>& trajectory, double t) {
    for (const StampedPose& p : trajectory)
      if (p.time_s >= t) return p.T_world_robot.translation();
    return trajectory.back().T_world_robot.translation();
  };
  double others_moved_m = 0.0;
  for (const int i : {0, 2})
    others_moved_m += (poseAt(mission.robots[i].true_trajectory, lost_at_s + 8.0) -
                       poseAt(mission.robots[i].true_trajectory, lost_at_s))
                          .norm();
  EXPECT_GT(others_moved_m, 0.3);
  const auto coverageAt = [&](double t) {
    for (const CoverageSample& s : mission.coverage)
      if (s.time_s >= t) return s.grid;
    return mission.coverage.back().grid;
  };
  EXPECT_GT(coverageAt(lost_at_s + 8.0), coverageAt(lost_at_s));
  // The restarted robot received the others' patches made before it was killed (their first
  // patches end within the first look-around), and its new incarnation's patches reached them
  // beside those of its first.
  const std::set<PatchKey> held_by_1(result.reports[1]->public_patches.begin(),
                                     result.reports[1]->public_patches.end());
  EXPECT_TRUE(held_by_1.contains(PatchKey{0, 0}));
  EXPECT_TRUE(held_by_1.contains(PatchKey{2, 0}));
  for (const int i : {0, 2}) {
    bool first = false, second = false;
    for (const PatchKey& k : result.reports[i]->public_patches) {
      first = first || (k.robot == 1 && k.patch < kPatchIdsPerIncarnation);
      second = second || (k.robot == 1 && k.patch >= kPatchIdsPerIncarnation);
    }
    EXPECT_TRUE(first && second) << "robot " << i;
  }
  EXPECT_GT(result.reports[1]->node.fleet_items_received, 0U);
  EXPECT_EQ(result.reports[1]->link.rejected, 0U);
}

}  // namespace
}  // namespace hobos::mission
