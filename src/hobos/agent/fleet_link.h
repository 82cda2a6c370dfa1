#pragma once
// The agent's messages over HOBOSnet (paper 000, Section V-C, carried by the HOBOS paper's
// "Communication Over Sparse Mobile Ad Hoc Peer-to-Peer Networks"):
//  - a patch update is a fleet item keyed by (robot, patch id) with a version per update:
//    the agent sends only the blocks changed since its last update of that patch (Section
//    IV-B), so a patch fused or aligned after it was sent travels again as a new version of
//    its changed voxels. Versions are handed to the agent in order (each one's blocks overwrite
//    the previous one's), those that arrive early wait for the missing ones;
//  - an exploration grid delta is a version of the robot's grid item (merging is a join:
//    order-free, grid_merge.h), handed on as it arrives;
//  - a position is the node's latest position (latest wins, never queued).
// Plain data both ways: AgentMessages in and out, the node's actions in. The link holds no
// reference to the node or the agent, so any transport (simulated radio, sockets) carries it.

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "hobos/agent/messages.h"
#include "hobos/net/hobosnet_node.h"

namespace hobos::agent {

// Item ids of fleet data: a patch's id is its patch id (below kGridItem); a robot's grid
// deltas are the versions of kGridItem + its incarnation (a restarted robot numbers its
// grid's versions from 1 again, under a new item; incarnations below 2^30); from
// kDeploymentItem up, the distributed deployment's region states
// (mission/distributed_deployment.h), which the link ignores.
inline constexpr std::uint32_t kGridItem = 0x8000'0000u;
inline constexpr std::uint32_t kDeploymentItem = 0xC000'0000u;

// What one robot's link carried, by kind (payload bytes: the agent's encoded messages).
struct FleetLinkStats {
  std::uint64_t patch_versions_published = 0, patch_bytes_published = 0;
  std::uint64_t grids_published = 0, grid_bytes_published = 0;
  std::uint64_t positions_published = 0;
  std::uint64_t patch_versions_received = 0, patch_bytes_received = 0;
  std::uint64_t grids_received = 0, grid_bytes_received = 0;
  std::uint64_t positions_received = 0;
  std::uint64_t rejected = 0;    // items whose payload does not match their key
  std::uint64_t duplicates = 0;  // versions handed on before (never expected from HOBOSnet)
};

class FleetLink {
 public:
  // incarnation: which run of the robot's software this is (net::NetConfig::incarnation).
  explicit FleetLink(RobotId self, std::uint32_t incarnation = 0)
      : self_(self), grid_item_(kGridItem + (incarnation & 0x3FFF'FFFFu)) {}

  // One of this robot's outgoing messages onto its node. Throws InputError for a patch update
  // whose header is damaged or names another robot, or a patch id at or above kGridItem.
  void publish(const AgentMessage& message, net::HobosNetNode& node);
  // What the node delivered (fleet items and positions; other actions are ignored), received
  // at now_s. The messages for the agent accumulate until takeReceived().
  void receive(const net::NetAction& action, double now_s);
  [[nodiscard]] std::vector<AgentMessage> takeReceived();

  // Patch versions received early, waiting for an earlier version.
  [[nodiscard]] std::size_t versionsWaiting() const;
  [[nodiscard]] const FleetLinkStats& stats() const { return stats_; }
  [[nodiscard]] RobotId self() const { return self_; }

 private:
  struct PatchStream {
    std::uint32_t next_version = 1;  // the next one to hand on
    std::map<std::uint32_t, std::vector<std::uint8_t>> early;
  };

  RobotId self_;
  std::uint32_t grid_item_;
  std::map<PatchId, std::uint32_t> patch_versions_;  // own: the last version published
  std::uint32_t grid_version_ = 0;
  std::map<PatchKey, PatchStream> received_;
  std::vector<AgentMessage> inbox_;
  FleetLinkStats stats_;
};

}  // namespace hobos::agent
