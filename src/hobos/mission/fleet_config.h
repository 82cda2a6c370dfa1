#pragma once
// A simulated fleet of robot processes: one config file that the sim server (sim_server.h)
// and every robot process (robot_process.h) read, so that they agree on the world, the
// mission, the agent and where everyone listens. A YAML map of flat keys, all optional but
// the fleet key; unknown keys are errors (a typo never passes silently):
//
//   world: carpark            # a world generator or a world file (.yaml)
//   world_seed: 1
//   robots: 3
//   seed: 1                   # starts, sensor noise and odometry drift
//   strategy: nbv             # or nearest
//   marking: frustum          # or visibility
//   align: false              # Algorithm 1 and the pose graph on each terminated patch
//   random_starts: false
//   stop_coverage: 0.9
//   max_time_s: 900
//   drift_percent: 1.0
//   yaw_walk_deg_per_sqrt_m: 0.5
//   camera_width_px: 640
//   camera_height_px: 512
//   voxel_size_m: 0.05
//   truncation_m: 0.5
//   server_host: 127.0.0.1    # the sim server
//   server_port: 47400
//   net_host: 127.0.0.1       # the address robots bind and advertise for HOBOSnet
//   udp_port: 47410           # robot i binds udp_port + i and tcp_port + i (unicast
//   tcp_port: 47430           #   discovery to each); with broadcast, all bind udp_port
//   discovery: unicast        # or broadcast (robots on their own hosts, one subnet)
//   fleet_key: <64 hex digits> # the secret that authenticates every HOBOSnet frame
//   connect_timeout_s: 60     # robots connecting to the server, the server waiting for them
//   step_timeout_s: 120       # a robot that answers no step for this long is dropped

#include <cstdint>
#include <filesystem>
#include <string>

#include "hobos/mission/explore_mission.h"
#include "hobos/net/fleet_auth_key.h"

namespace hobos::mission {

struct FleetConfig {
  std::string world = "carpark";
  std::uint64_t world_seed = 1;
  ExploreMissionConfig mission;  // its radio settings are unused: HOBOSnet runs on sockets
  std::string server_host = "127.0.0.1";
  std::uint16_t server_port = 47400;
  std::string net_host = "127.0.0.1";
  std::uint16_t udp_port = 47410, tcp_port = 47430;
  bool broadcast_discovery = false;
  net::FleetAuthKey fleet_key;
  double connect_timeout_s = 60.0;
  double step_timeout_s = 120.0;

  // Robot i's HOBOSnet ports.
  [[nodiscard]] std::uint16_t udpPortOf(RobotId robot) const {
    return broadcast_discovery ? udp_port : std::uint16_t(udp_port + robot);
  }
  [[nodiscard]] std::uint16_t tcpPortOf(RobotId robot) const {
    return std::uint16_t(tcp_port + robot);
  }
};

// Throws InputError naming the file, line and key for anything wrong.
[[nodiscard]] FleetConfig loadFleetConfig(const std::filesystem::path& path);
[[nodiscard]] FleetConfig parseFleetConfig(const std::string& yaml, const std::string& source);

}  // namespace hobos::mission
