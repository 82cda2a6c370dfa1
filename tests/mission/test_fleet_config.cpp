// The fleet config file: its keys reach the mission, and a wrong file gives an error naming
// the file, the line and the key.

#include <gtest/gtest.h>

#include "hobos/core/error.h"
#include "hobos/mission/fleet_config.h"

namespace hobos::mission {
namespace {

const std::string kKey = "fleet_key: " + std::string(64, '0') + "\n";

std::string errorOf(const std::string& yaml) {
  try {
    (void)parseFleetConfig(yaml, "fleet.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FleetConfig, KeysReachTheMissionAndTheRobotsPorts) {
  const FleetConfig c = parseFleetConfig(
      "world: storage\nrobots: 4\nseed: 7\nstrategy: nearest\nalign: true\nmax_time_s: 60\n"
      "camera_width_px: 160\nserver_port: 9000\nudp_port: 9100\ntcp_port: 9200\n" +
          kKey,
      "fleet.yaml");
  EXPECT_EQ(c.world, "storage");
  EXPECT_EQ(c.mission.robots, 4);
  EXPECT_EQ(c.mission.seed, 7U);
  EXPECT_EQ(c.mission.agent.nbv.strategy, explore::ExploreStrategy::kNearestFrontier);
  EXPECT_TRUE(c.mission.agent.align_patches);
  EXPECT_EQ(c.mission.max_time_s, 60.0);
  EXPECT_EQ(c.mission.camera.width_px, 160);
  EXPECT_EQ(c.server_port, 9000);
  EXPECT_EQ(c.udpPortOf(3), 9103);
  EXPECT_EQ(c.tcpPortOf(3), 9203);
  const FleetConfig b = parseFleetConfig("discovery: broadcast\n" + kKey, "f");
  EXPECT_EQ(b.udpPortOf(3), b.udp_port);  // one port on every host
}

TEST(FleetConfig, AWrongFileNamesTheLineAndTheKey) {
  EXPECT_NE(errorOf(kKey + "robts: 3\n").find("fleet.yaml:2: unknown key 'robts'"),
            std::string::npos);
  EXPECT_NE(errorOf("robots: 3\n").find("fleet_key missing"), std::string::npos);
  EXPECT_NE(errorOf("fleet_key: abc\n").find("fleet_key"), std::string::npos);
  EXPECT_NE(errorOf(kKey + "strategy: random\n").find("'random' is not nbv or nearest"),
            std::string::npos);
  EXPECT_NE(errorOf(kKey + "server_port: 70000\n").find("server_port"), std::string::npos);
  EXPECT_NE(errorOf(kKey + "robots: 0\n").find("robots"), std::string::npos);
  EXPECT_NE(errorOf(kKey + "max_time_s: -1\n").find("positive"), std::string::npos);
  EXPECT_NE(errorOf("[1, 2]").find("a map of keys"), std::string::npos);
  EXPECT_NE(errorOf("a: [1,\n").find("fleet.yaml:"), std::string::npos);
  EXPECT_THROW((void)loadFleetConfig("/nonexistent/fleet.yaml"), InputError);
}

}  // namespace
}  // namespace hobos::mission
