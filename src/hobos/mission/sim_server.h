#pragma once
// The simulated world served to robot processes (HOBOS: every robot runs the same software,
// here as one process each, talking HOBOSnet over real sockets). The server owns what the
// in-process mission's simulator owns (explore_scene.h): the robots' bodies, odometry and
// depth cameras, the simulated clock, the ground truth. Each control step it sends every
// connected robot the time, its odometry and, when due, a depth frame, and waits for every
// robot's velocity command (lockstep: the mission replays at the pace of the slowest robot,
// never faster than its robots think). A robot whose process dies is dropped and stands
// still; one that connects again with the same id is welcomed as a new incarnation and
// explores on from where its body stands. At the end every robot sends its report and the
// server assembles the same result as runExploreMission.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hobos/mission/explore_mission.h"
#include "hobos/mission/fleet_config.h"
#include "hobos/mission/sim_link.h"

namespace hobos::mission {

struct SimServerEvents {
  std::function<void(double sim_time_s, double coverage)> progress;
  std::function<void(const std::string& line)> log;  // connections, losses
  // At each coverage sample: the result so far (true and odometry trajectories, coverage; the
  // robots' own figures come with their reports at the end), as runExploreMission's observer.
  ExploreObserver observer;
};

struct FleetMissionResult {
  ExploreMissionResult mission;
  // Robot i's report from its last incarnation (empty for a robot lost at the end).
  std::vector<std::optional<RobotReport>> reports;
  std::vector<std::uint32_t> connections;  // how many times robot i connected
};

// Listens on config.server_host:server_port, waits up to connect_timeout_s for every robot,
// then runs the mission. Throws InputError when the port cannot be bound or robots did not
// connect.
[[nodiscard]] FleetMissionResult runSimServer(const sim::World& world, const FleetConfig& config,
                                              const SimServerEvents& events = {});

}  // namespace hobos::mission
