// The agent's messages over HOBOSnet (agent/fleet_link.h): patch updates as versioned fleet
// items handed on in order and once; grids and positions through; bad items refused; two
// robots apart while a patch is fused twice get its versions after they meet again, once
// each, and the receiver's public patch then equals the sender's private one voxel for voxel.

#include <gtest/gtest.h>

#include "hobos/agent/fleet_link.h"
#include "hobos/core/error.h"
#include "hobos/manifold/patch_update.h"
#include "hobos/manifold/public_patch_manager.h"
#include "hobos/net/transport/radio_transport.h"

namespace hobos::agent {
namespace {

// Writes every voxel of a block (distances around `distance_m`, varied so that they do not
// compress away), as one change of the patch's TSDF.
void writeBlock(manifold::Patch& patch, const tsdf::BlockIndex& index, float distance_m) {
  patch.tsdf.beginChange();
  tsdf::Block& block = patch.tsdf.allocateBlock(index);
  std::uint32_t state = 12345u + std::uint32_t(index.x()) * 7919u;
  for (tsdf::Voxel& voxel : block.voxels) {
    state = state * 1664525u + 1013904223u;
    voxel = {distance_m + float(state >> 8) * 1e-9f, 1.0f + float(state & 0xFF)};
  }
  patch.tsdf.markChanged(block);
}

// The agent's way of sending a patch: the blocks changed since its last update.
AgentMessage patchMessage(const manifold::Patch& patch, std::uint64_t& sent_generation) {
  AgentMessage m{MessageKind::kPatch, patch.key.robot, 0.0,
                 manifold::encodePatchUpdate(manifold::makePatchUpdate(patch, sent_generation))};
  sent_generation = patch.tsdf.generation();
  return m;
}

net::DeliverFleetItem item(RobotId origin, std::uint32_t id, std::uint32_t version,
                           std::vector<std::uint8_t> payload) {
  return net::DeliverFleetItem{{origin, id, version}, std::move(payload)};
}

TEST(FleetLinkTest, PatchVersionsAreHandedOnInOrderAndOnce) {
  manifold::Patch patch({2, 9}, Transform::Identity(), 0.05f);
  std::uint64_t sent = 0;
  writeBlock(patch, {0, 0, 0}, 0.1f);
  const AgentMessage v1 = patchMessage(patch, sent);
  writeBlock(patch, {1, 0, 0}, 0.2f);
  const AgentMessage v2 = patchMessage(patch, sent);

  FleetLink link(5);
  link.receive(item(2, 9, 2, v2.payload), 1.0);  // early: waits for version 1
  EXPECT_TRUE(link.takeReceived().empty());
  EXPECT_EQ(link.versionsWaiting(), 1u);
  link.receive(item(2, 9, 1, v1.payload), 2.0);
  const std::vector<AgentMessage> got = link.takeReceived();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].payload, v1.payload);
  EXPECT_EQ(got[1].payload, v2.payload);
  EXPECT_EQ(got[0].kind, MessageKind::kPatch);
  EXPECT_EQ(got[0].sender, 2u);
  EXPECT_EQ(link.versionsWaiting(), 0u);
  link.receive(item(2, 9, 1, v1.payload), 3.0);  // again
  EXPECT_TRUE(link.takeReceived().empty());
  EXPECT_EQ(link.stats().duplicates, 1u);
  // A payload that is not an update of the patch its key names, or no update at all.
  link.receive(item(2, 8, 1, v1.payload), 3.0);
  link.receive(item(3, 9, 1, v1.payload), 3.0);
  link.receive(item(2, 7, 1, {1, 2, 3}), 3.0);
  EXPECT_TRUE(link.takeReceived().empty());
  EXPECT_EQ(link.stats().rejected, 3u);
  // Grids and positions go through as they come; its own items never come back.
  link.receive(item(2, kGridItem, 4, {7, 7}), 4.0);
  link.receive(net::DeliverPosition{3, {1}}, 4.0);
  link.receive(item(5, 9, 1, v1.payload), 4.0);
  const std::vector<AgentMessage> rest = link.takeReceived();
  ASSERT_EQ(rest.size(), 2u);
  EXPECT_EQ(rest[0].kind, MessageKind::kGrid);
  EXPECT_EQ(rest[0].sender, 2u);
  EXPECT_EQ(rest[1].kind, MessageKind::kPosition);
  EXPECT_EQ(rest[1].sender, 3u);
  EXPECT_EQ(link.stats().patch_versions_received, 2u);
}

TEST(FleetLinkTest, PublishRefusesAnotherRobotsPatchAndDamagedUpdates) {
  net::HobosNetNode node(net::NetConfig{}, 1, {"robot1", 47471},
                         net::FleetAuthKey::fromBytes(std::vector<std::uint8_t>(32, 1)));
  FleetLink link(1);
  manifold::Patch theirs({4, 1}, Transform::Identity(), 0.05f);
  writeBlock(theirs, {0, 0, 0}, 0.1f);
  std::uint64_t sent = 0;
  EXPECT_THROW(link.publish(patchMessage(theirs, sent), node), InputError);
  EXPECT_THROW(link.publish({MessageKind::kPatch, 1, 0.0, {1, 2, 3}}, node), InputError);
  EXPECT_EQ(node.fleet().size(), 0u);
}

// Links between two robots that are up except while `apart`.
class OnOffLinks final : public net::RadioLinks {
 public:
  bool apart = false;
  [[nodiscard]] net::RadioHop hop(std::size_t, std::size_t) const override {
    return {!apart, 5e6, 0.003};
  }
  [[nodiscard]] bool packetThrough(std::size_t, std::size_t, std::uint64_t) const override {
    return !apart;
  }
};

TEST(FleetLinkTest, APatchFusedWhileApartArrivesAfterTheRobotsMeetAgainOnce) {
  OnOffLinks links;
  net::NetConfig config;
  config.fleet_robots = {0, 1};
  const auto key = net::FleetAuthKey::fromBytes(std::vector<std::uint8_t>(32, 9));
  std::vector<net::HobosNetNode> nodes;
  nodes.emplace_back(config, 0, net::NetAddress{"robot0", 47471}, key);
  nodes.emplace_back(config, 1, net::NetAddress{"robot1", 47471}, key);
  net::RadioTransport radio(net::RadioTransportConfig{}, std::move(nodes), links);
  std::vector<FleetLink> fleet_links{FleetLink(0), FleetLink(1)};

  manifold::Patch patch({0, 4}, Transform::Identity(), 0.05f);
  for (int b = 0; b < 6; ++b) writeBlock(patch, {b, 0, 0}, 0.05f * float(b));
  std::uint64_t sent = 0;
  manifold::PublicPatchManager public_map;  // robot 1's
  std::size_t versions_applied = 0, bytes_v1 = 0, bytes_v3 = 0;
  for (int k = 0; k <= 1200; ++k) {
    const double t_s = 0.05 * k;
    links.apart = t_s >= 5.0 && t_s < 30.0;
    if (k == 20 || k == 200 || k == 300) {  // terminated at 1 s, fused at 10 s and 15 s
      if (k > 20) writeBlock(patch, {k / 100, 0, 0}, -0.1f);
      const AgentMessage m = patchMessage(patch, sent);
      (k == 20 ? bytes_v1 : bytes_v3) = m.payload.size();
      fleet_links[0].publish(m, radio.node(0));
    }
    for (std::size_t i = 0; i < 2; ++i) {
      fleet_links[i].publish(
          {MessageKind::kPosition, RobotId(i), t_s, encodePosition({RobotId(i), t_s, {}, 0.0})},
          radio.node(i));
      if (k % 100 == 0)
        radio.handle(i, radio.node(i).broadcastState({Vec3d::Zero(), t_s}, t_s), t_s);
    }
    radio.tick(t_s);
    for (std::size_t i = 0; i < 2; ++i)
      for (const net::NetAction& action : radio.takeDelivered(i))
        fleet_links[i].receive(action, t_s);
    for (const AgentMessage& m : fleet_links[1].takeReceived()) {
      if (m.kind != MessageKind::kPatch) continue;
      public_map.apply(m.payload);
      ++versions_applied;
      if (t_s >= 5.0 && t_s < 30.0) ADD_FAILURE() << "a patch crossed while apart at " << t_s;
    }
  }
  EXPECT_EQ(versions_applied, 3u);
  EXPECT_EQ(fleet_links[1].stats().duplicates, 0u);
  EXPECT_EQ(radio.node(1).stats().fleet_duplicates, 0u);
  EXPECT_LT(bytes_v3, bytes_v1 / 3);  // a fusion sends only the block it changed
  // Robot 1's public patch is robot 0's private one, voxel for voxel.
  const manifold::Patch* received = public_map.find(patch.key);
  ASSERT_NE(received, nullptr);
  ASSERT_EQ(received->tsdf.numBlocks(), patch.tsdf.numBlocks());
  for (const auto& [index, block] : patch.tsdf.blocks()) {
    const tsdf::Block* other = received->tsdf.findBlock(index);
    ASSERT_NE(other, nullptr);
    for (int v = 0; v < tsdf::kVoxelsPerBlock; ++v) {
      EXPECT_EQ(other->voxels[v].distance_m, block->voxels[v].distance_m);
      EXPECT_EQ(other->voxels[v].weight, block->voxels[v].weight);
    }
  }
}

}  // namespace
}  // namespace hobos::agent
