// HOBOSnet on real sockets: three nodes on loopback (UDP discovery, TCP frames) discover
// each other, deliver a payload and fleet items exactly once, and drop a forged datagram
// and a stream that announces an oversized frame.
// Real time runs here (sockets), bounded by a deadline; nothing sleeps.

#include "hobos/net/transport/asio_transport.h"

#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/write.hpp>
#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "hobos/net/frame_codec.h"
#include "net/test_network.h"

namespace hobos::net {
namespace {

namespace asio = boost::asio;

struct LoopbackFleet {
  explicit LoopbackFleet(std::size_t count) : inboxes(count) {
    NetConfig config;
    config.udp_port = 0;  // any free ports: every node gets its own
    config.tcp_port = 0;
    config.discovery_interval_s = 0.1;
    for (std::size_t i = 0; i < count; ++i) config.fleet_robots.push_back(RobotId(i + 1));
    for (std::size_t i = 0; i < count; ++i) {
      AsioTransportConfig transport;
      transport.bind_host = "127.0.0.1";
      transport.advertised_host = "127.0.0.1";
      transport.tick_period_s = 0.02;
      nodes.push_back(std::make_unique<AsioTransport>(
          io, config, RobotId(i + 1), testing::testKey(), transport,
          [this, i](const NetAction& action) { record(i, action); }));
    }
    std::vector<asio::ip::udp::endpoint> everyone;  // loopback has no broadcast
    for (const auto& node : nodes)
      everyone.emplace_back(asio::ip::make_address("127.0.0.1"), node->udpPort());
    for (const auto& node : nodes) {
      node->setDiscoveryTargets(everyone);
      node->start();
    }
  }

  void record(std::size_t i, const NetAction& action) {
    if (const auto* p = std::get_if<DeliverPayload>(&action)) inboxes[i].payloads.push_back(*p);
    if (const auto* f = std::get_if<DeliverFleetItem>(&action)) inboxes[i].items.push_back(*f);
  }

  // Runs the io_context until `done` holds or 10 s have passed; true if it holds.
  bool runUntil(const std::function<bool()>& done) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!done()) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      io.run_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  bool allConnected() const {
    for (const auto& node : nodes)
      if (node->node().peers().known().size() + 1 != nodes.size()) return false;
    return true;
  }

  // Every node shares its state with the fleet, as every robot does. The paper's discovery
  // loop is proactive only while a node knows nobody, so a node that hears another's
  // broadcast before its own first turn stays quiet; a message for a robot it does not know
  // yet makes it discover on demand.
  void shareStates() {
    for (const auto& node : nodes)
      node->post([](HobosNetNode& n, double now_s) {
        return n.broadcastState({Vec3d::Zero(), now_s}, now_s);
      });
  }

  std::string knownCounts() const {
    std::string counts = "peers known by each node:";
    for (const auto& node : nodes)
      counts += " " + std::to_string(node->node().peers().known().size());
    return counts;
  }

  asio::io_context io;
  std::vector<std::unique_ptr<AsioTransport>> nodes;
  std::vector<testing::Inbox> inboxes;
};

TEST(AsioTransportTest, ThreeNodesOnLoopbackDiscoverEachOtherAndDeliverOnce) {
  LoopbackFleet fleet(3);
  fleet.shareStates();
  ASSERT_TRUE(fleet.runUntil([&] { return fleet.allConnected(); })) << fleet.knownCounts();
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(fleet.nodes[i]->node().peers().known().size(), 2u) << i;

  fleet.nodes[0]->post([](HobosNetNode& node, double now_s) {
    node.publishFleetItem(1, 1, std::vector<std::uint8_t>(100'000, 0x42));  // several segments
    node.publishFleetItem(1, 2, {2});
    return node.sendPayload(3, {7, 7, 7}, now_s);
  });
  ASSERT_TRUE(fleet.runUntil([&] {
    return !fleet.inboxes[2].payloads.empty() && fleet.inboxes[1].items.size() == 2 &&
           fleet.inboxes[2].items.size() == 2 && fleet.nodes[0]->node().awaitingReply() == 0;
  }));
  // A little longer: nothing arrives twice.
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
  fleet.runUntil([&] { return std::chrono::steady_clock::now() > until; });
  ASSERT_EQ(fleet.inboxes[2].payloads.size(), 1u);
  EXPECT_EQ(fleet.inboxes[2].payloads[0].source, 1u);
  EXPECT_EQ(fleet.inboxes[2].payloads[0].payload, (std::vector<std::uint8_t>{7, 7, 7}));
  for (std::size_t i : {1, 2}) {
    ASSERT_EQ(fleet.inboxes[i].items.size(), 2u) << i;
    EXPECT_EQ(fleet.inboxes[i].items[0].key, (FleetItemKey{1, 1, 1}));
    EXPECT_EQ(fleet.inboxes[i].items[0].payload, std::vector<std::uint8_t>(100'000, 0x42));
    EXPECT_EQ(fleet.inboxes[i].items[1].key, (FleetItemKey{1, 1, 2}));
  }
}

TEST(AsioTransportTest, AForgedDatagramIsDroppedAndCounted) {
  LoopbackFleet fleet(2);
  ASSERT_TRUE(fleet.runUntil([&] { return fleet.allConnected(); })) << fleet.knownCounts();
  asio::ip::udp::socket attacker(fleet.io, asio::ip::udp::endpoint(asio::ip::udp::v4(), 0));
  const auto forged =
      encodeFrame({9, Discovery{{"127.0.0.1", 1}}}, FleetAuthKey::fromHex(std::string(64, 'e')));
  attacker.send_to(
      asio::buffer(forged),
      asio::ip::udp::endpoint(asio::ip::make_address("127.0.0.1"), fleet.nodes[0]->udpPort()));
  ASSERT_TRUE(fleet.runUntil(
      [&] { return fleet.nodes[0]->node().stats().dropped(FrameDrop::kBadTag) == 1; }));
  EXPECT_FALSE(fleet.nodes[0]->node().peers().isKnown(9));
}

TEST(AsioTransportTest, AStreamAnnouncingAnOversizedFrameIsCountedAndCut) {
  LoopbackFleet fleet(1);
  asio::ip::tcp::socket peer(fleet.io);
  peer.connect({asio::ip::make_address("127.0.0.1"), fleet.nodes[0]->tcpPort()});
  const std::vector<std::uint8_t> huge_length{0xFF, 0xFF, 0xFF, 0x7F};
  asio::write(peer, asio::buffer(huge_length));
  ASSERT_TRUE(fleet.runUntil(
      [&] { return fleet.nodes[0]->node().stats().dropped(FrameDrop::kWrongLength) == 1; }));
  EXPECT_EQ(fleet.nodes[0]->node().stats().frames_accepted, 0u);
}

}  // namespace
}  // namespace hobos::net
