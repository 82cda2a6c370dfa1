#pragma once
// One robot of a simulated fleet as its own process (`hobos robot --id N --config FILE`): the
// robot's whole onboard stack, an ExplorerAgent, fed by the sim server over the sim link
// (sim_link.h) and talking to the other robots over HOBOSnet on real UDP and TCP sockets
// (net/transport/asio_transport.h), on the simulated clock the server shares. A restarted
// robot is a new incarnation: its node tells the fleet it lost its data, and the fleet sends
// it the public map again.

#include <functional>
#include <string>

#include "hobos/mission/fleet_config.h"
#include "hobos/mission/sim_link.h"

namespace hobos::mission {

// Patch ids of each incarnation: incarnation k numbers its patches from k times this.
inline constexpr PatchId kPatchIdsPerIncarnation = 1u << 20;

// Connects to the sim server, explores until the server ends the mission, sends the report
// and returns it. Throws InputError for a server that cannot be reached or speaks nonsense,
// net::ConnectionClosed when the server goes away mid-mission.
RobotReport runRobotProcess(RobotId id, const FleetConfig& config,
                            const std::function<void(const std::string& line)>& log = {});

}  // namespace hobos::mission
