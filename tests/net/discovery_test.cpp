// Node discovery (HOBOS paper, "Node Discovery"): a UDP broadcast with the sender's address
// and robot id, acknowledged by every receiver with its own; both sides update both tables.
// The loop: proactive while the known-node table is empty or messages are stored, on demand
// when a message is for an unknown destination or one whose TTL expired.

#include <gtest/gtest.h>

#include "net/test_network.h"

namespace hobos::net {
namespace {

using testing::anyOf;
using testing::during;
using testing::pairs;
using testing::TestNetwork;

TEST(DiscoveryTest, BroadcastAndAcknowledgementFillBothTablesOnBothSides) {
  TestNetwork net(2, NetConfig{}, pairs({{0, 1}}));
  net.route(0, net.node(0).tick(0.0), 0.0);  // node 0's first turn: its known table is empty
  EXPECT_EQ(net.node(0).stats().discoveries_proactive, 1u);
  for (std::size_t i : {0, 1}) {
    const RobotId other = i == 0 ? 2 : 1;
    EXPECT_TRUE(net.node(i).peers().isKnown(other)) << i;
    EXPECT_TRUE(net.node(i).peers().isConnected(other, 0.0)) << i;
    EXPECT_EQ(net.node(i).peers().addressOf(other), testing::testAddress(1 - i)) << i;
  }
  // The sender heard its own broadcast back and dropped it.
  EXPECT_EQ(net.node(0).stats().dropped(FrameDrop::kOwnFrame), 1u);
  // Node 1 knows a node now and stores nothing: its own loop stays quiet.
  net.route(1, net.node(1).tick(0.0), 0.0);
  EXPECT_EQ(net.node(1).stats().discoveries_proactive, 0u);
}

TEST(DiscoveryTest, ConnectedEntriesExpireAfter10sUnlessAMessageResetsThem) {
  TestNetwork net(3, NetConfig{}, pairs({{0, 1}, {0, 2}}));
  net.tick(0.0);
  // Nodes 0 and 2 keep talking (their positions at every tick); node 1 is silent.
  for (double t = 0.25; t <= 30.0; t += 0.25) {
    net.node(0).setPosition({0});
    net.node(2).setPosition({2});
    net.tick(t);
    EXPECT_TRUE(net.node(0).peers().isConnected(3, t)) << t;
    EXPECT_EQ(net.node(0).peers().isConnected(2, t), t < 10.0) << t;
  }
  EXPECT_TRUE(net.node(0).peers().isKnown(2));  // known forever
}

TEST(DiscoveryTest, ProactiveWhileTheKnownTableIsEmpty) {
  TestNetwork net(1, NetConfig{}, pairs({}));
  net.run(0.0, 4.75, 0.25);  // turns at 0, 1, 2, 3, 4 (discovery_interval_s = 1)
  EXPECT_EQ(net.node(0).stats().discoveries_proactive, 5u);
  EXPECT_EQ(net.node(0).stats().discoveries_on_demand, 0u);
}

TEST(DiscoveryTest, ProactiveWhileMessagesAreStored) {
  TestNetwork net(2, NetConfig{}, during(0, 1, 0.0, 5.0));
  net.run(0.0, 19.75, 0.25);
  const auto before = net.node(0).stats().discoveries_proactive;
  EXPECT_EQ(before, 1u);  // only the first turn: it knows node 1 and stores nothing
  // Node 1's TTL has expired and nobody is in reach: the payload is stored ...
  net.route(0, net.node(0).sendPayload(2, {42}, 20.0), 20.0);
  EXPECT_EQ(net.node(0).queue().size(), 1u);
  net.run(20.0, 49.75, 0.25);
  // ... and every turn while it is stored broadcasts a discovery (20, 21, ..., 49).
  EXPECT_EQ(net.node(0).stats().discoveries_proactive - before, 30u);
  net.run(50.0, 59.75, 0.25);  // stored 30 s, then dropped: the loop is quiet again
  EXPECT_TRUE(net.node(0).queue().empty());
  EXPECT_EQ(net.node(0).stats().discoveries_proactive - before, 30u);
  EXPECT_EQ(net.node(0).stats().discoveries_on_demand, 0u);
}

TEST(DiscoveryTest, OnDemandForAnUnknownDestination) {
  TestNetwork net(3, NetConfig{}, pairs({{0, 1}}));
  net.run(0.0, 2.25, 0.25);
  ASSERT_TRUE(net.node(0).peers().isConnected(2, 2.25));
  // To robot 3, never contacted: copied to node 1 (the relay stores it), nothing stored here.
  net.route(0, net.node(0).sendPayload(3, {7}, 2.5), 2.5);
  EXPECT_TRUE(net.node(0).queue().empty());
  EXPECT_EQ(net.node(1).queue().size(), 1u);
  net.run(2.75, 3.0, 0.25);
  EXPECT_EQ(net.node(0).stats().discoveries_on_demand, 1u);
  // To a connected destination: no discovery.
  net.route(0, net.node(0).sendPayload(2, {8}, 3.25), 3.25);
  net.run(3.5, 5.0, 0.25);
  EXPECT_EQ(net.node(0).stats().discoveries_on_demand, 1u);
}

TEST(DiscoveryTest, ADestinationFoundOnDemandGetsTheMessageDirectly) {
  // Node 2 comes into reach of node 0 just after the message is sent.
  TestNetwork net(3, NetConfig{}, anyOf({pairs({{0, 1}}), during(0, 2, 2.6, 1e9)}));
  net.run(0.0, 2.25, 0.25);
  net.route(0, net.node(0).sendPayload(3, {7}, 2.5), 2.5);
  EXPECT_TRUE(net.inbox(2).payloads.empty());
  net.tick(3.0);  // the on-demand discovery finds robot 3, which gets the payload
  EXPECT_EQ(net.node(0).stats().discoveries_on_demand, 1u);
  ASSERT_EQ(net.inbox(2).payloads.size(), 1u);
  EXPECT_EQ(net.node(0).awaitingReply(), 0u);
  net.run(3.25, 60.0, 0.25);
  EXPECT_EQ(net.inbox(2).payloads.size(), 1u);
}

TEST(DiscoveryTest, TwoNodesThatHeardTheSameBroadcastFirstMeetWhenTheyShareTheirState) {
  NetConfig config;
  config.fleet_robots = {1, 2, 3};
  TestNetwork net(3, config, pairs({{0, 1}, {0, 2}, {1, 2}}));
  net.tick(0.0);  // nodes 1 and 2 hear node 0's discovery before their own first turn
  for (std::size_t i : {1, 2}) {
    EXPECT_EQ(net.node(i).stats().discoveries_proactive, 0u) << i;
    EXPECT_EQ(net.node(i).peers().known().size(), 1u) << i;
  }
  net.run(0.25, 5.0, 0.25);  // they know a node and store nothing: they stay quiet
  EXPECT_FALSE(net.node(1).peers().isKnown(3));
  // Node 1 shares its state with the fleet: robot 3 is unknown, so its next discovery turn
  // (at 6 s) broadcasts on demand.
  net.route(1, net.node(1).broadcastState({}, 5.1), 5.1);
  net.run(5.25, 6.0, 0.25);
  EXPECT_EQ(net.node(1).stats().discoveries_on_demand, 1u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(net.node(i).peers().known().size(), 2u) << i;
}

TEST(DiscoveryTest, OnDemandForADestinationWhoseTtlExpired) {
  // Node 2 stays in reach (positions at every tick); node 1 is in reach only at first.
  TestNetwork net(3, NetConfig{}, anyOf({during(0, 1, 0.0, 5.0), pairs({{0, 2}})}));
  for (double t = 0.0; t <= 12.0; t += 0.25) {
    net.node(0).setPosition({0});
    net.node(2).setPosition({2});
    net.tick(t);
  }
  ASSERT_TRUE(net.node(0).peers().isKnown(2));
  ASSERT_FALSE(net.node(0).peers().isConnected(2, 12.0));
  ASSERT_TRUE(net.node(0).peers().isConnected(3, 12.0));
  net.route(0, net.node(0).sendPayload(2, {9}, 12.1), 12.1);
  EXPECT_TRUE(net.node(0).queue().empty());  // copied to node 2, the relay
  net.tick(13.0);
  EXPECT_EQ(net.node(0).stats().discoveries_on_demand, 1u);
}

}  // namespace
}  // namespace hobos::net
