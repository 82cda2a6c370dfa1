// Fleet data over HOBOSnet (paper 000, Sections IV-B and V-C): patch and grid deltas keyed
// by (robot, item, version) reach every robot once, relayed when their origin and a robot
// never meet (within the two-hop limit unless configured otherwise); positions at control
// rate, latest wins, never queued; large items never delay positions.

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "hobos/net/frame_codec.h"
#include "net/test_network.h"

namespace hobos::net {
namespace {

using testing::anyOf;
using testing::during;
using testing::pairs;
using testing::positionsAndState;
using testing::TestNetwork;

std::map<FleetItemKey, int> countByKey(const std::vector<DeliverFleetItem>& items) {
  std::map<FleetItemKey, int> counts;
  for (const auto& item : items) ++counts[item.key];
  return counts;
}

TEST(FleetDataTest, ItemsReachAPeerOnceAndAreNotSentAgainAfterReconnecting) {
  // In reach twice, with an expired connection between.
  TestNetwork net(2, NetConfig{}, anyOf({during(0, 1, 0.0, 20.0), during(0, 1, 40.0, 60.0)}));
  net.setApplication(positionsAndState(net, 5.0));
  for (std::uint32_t v = 1; v <= 3; ++v)
    net.node(0).publishFleetItem(1, v, std::vector<std::uint8_t>(100, std::uint8_t(v)));
  net.node(1).publishFleetItem(4, 1, {9});
  net.run(0.0, 30.0, 0.1);
  EXPECT_FALSE(net.node(0).peers().isConnected(2, 30.0));
  net.node(0).publishFleetItem(1, 4, {4});  // made while apart
  net.run(30.1, 60.0, 0.1);

  const auto got = countByKey(net.inbox(1).items);
  EXPECT_EQ(got, (std::map<FleetItemKey, int>{
                     {{1, 1, 1}, 1}, {{1, 1, 2}, 1}, {{1, 1, 3}, 1}, {{1, 1, 4}, 1}}));
  EXPECT_EQ(net.inbox(1).items[0].payload, std::vector<std::uint8_t>(100, 1));
  // Versions arrive in order, each item crossed the link once, none went back to its origin.
  for (std::size_t k = 0; k < net.inbox(1).items.size(); ++k)
    EXPECT_EQ(net.inbox(1).items[k].key.version, k + 1);
  EXPECT_EQ(net.node(0).stats().fleet_items_sent, 4u);
  EXPECT_EQ(net.node(1).stats().fleet_items_sent, 1u);
  EXPECT_EQ(net.node(1).stats().fleet_duplicates, 0u);
  EXPECT_EQ(countByKey(net.inbox(0).items), (std::map<FleetItemKey, int>{{{2, 4, 1}, 1}}));
}

TEST(FleetDataTest, ItemsFlowAgainWhenOnlyOneSideSawTheConnectionExpire) {
  TestNetwork net(2, NetConfig{}, pairs({{0, 1}}));
  // Node 0 talks at every tick, node 1 is silent: node 0's entry for node 1 expires at 10 s
  // while node 1 still counts node 0 as connected.
  for (double t = 0.0; t <= 14.0; t += 0.25) {
    net.node(0).setPosition({1});
    net.tick(t);
  }
  ASSERT_FALSE(net.node(0).peers().isConnected(2, 14.0));
  ASSERT_TRUE(net.node(1).peers().isConnected(1, 14.0));
  net.node(0).publishFleetItem(1, 1, {1});
  // Node 1 speaks again: node 0 sees a new contact, node 1 does not; their summaries still
  // cross, so the item goes at once (one tick to ask, one to send).
  net.route(1, net.node(1).broadcastState({}, 14.1), 14.1);
  net.tick(14.25);  // node 1 asks for it ...
  net.tick(14.5);   // ... and node 0 sends it
  EXPECT_EQ(countByKey(net.inbox(1).items), (std::map<FleetItemKey, int>{{{1, 1, 1}, 1}}));
}

TEST(FleetDataTest, PeersInReachAreToldOfNewItemsSoTheyDoNotSendThemToo) {
  // Robot 4's item reaches node 0 through node 1 at once; node 2, in reach of node 0 all
  // along, gets the item itself only at 30 s (from robot 4) and must not send it to node 0.
  NetConfig config;
  config.fleet_robots = {1, 2, 3, 4};  // so that robots 3 and 4 look for each other
  TestNetwork net(4, config, anyOf({pairs({{3, 1}, {1, 0}, {0, 2}}), during(2, 3, 30.0, 1e9)}));
  net.setApplication(positionsAndState(net, 5.0));
  net.node(3).publishFleetItem(1, 1, std::vector<std::uint8_t>(1000, 4));
  net.run(0.0, 40.0, 0.1);
  ASSERT_TRUE(net.node(2).fleet().holds({4, 1, 1}));
  EXPECT_EQ(countByKey(net.inbox(0).items), (std::map<FleetItemKey, int>{{{4, 1, 1}, 1}}));
  EXPECT_EQ(net.node(0).stats().fleet_duplicates, 0u);
  EXPECT_EQ(net.node(2).stats().fleet_items_sent, 0u);
}

TEST(FleetDataTest, ALostSummaryIsAskedForAgain) {
  // Two nodes wired by hand: node 1's summaries to node 0 are lost when they first meet, so
  // node 0 does not know node 1 holds an item.
  NetConfig config;
  HobosNetNode a(config, 1, testing::testAddress(0), testing::testKey());
  HobosNetNode b(config, 2, testing::testAddress(1), testing::testKey());
  b.publishFleetItem(5, 1, {5});
  auto isSummary = [](const NetAction& action) {
    const auto* send = std::get_if<SendFrame>(&action);
    return send && std::holds_alternative<FleetSummary>(
                       decodeFrame(send->frame, testing::testKey(), 1 << 20).message->body);
  };
  bool lose_summaries = true;
  std::vector<std::pair<HobosNetNode*, NetAction>> wire;
  auto carry = [&](HobosNetNode& from, std::vector<NetAction> actions, double t) {
    for (auto& action : actions) wire.emplace_back(&from, std::move(action));
    while (!wire.empty()) {
      auto [sender, action] = std::move(wire.front());
      wire.erase(wire.begin());
      if (lose_summaries && sender == &b && isSummary(action)) continue;
      HobosNetNode& to = sender == &a ? b : a;
      const std::vector<std::uint8_t>* frame = nullptr;
      if (const auto* send = std::get_if<SendFrame>(&action)) frame = &send->frame;
      if (const auto* datagram = std::get_if<BroadcastDatagram>(&action)) frame = &datagram->frame;
      if (frame == nullptr) continue;
      for (auto& next : to.receiveFrame(*frame, t)) wire.emplace_back(&to, std::move(next));
    }
  };
  carry(a, a.tick(0.0), 0.0);  // discovery, acknowledgement, summaries (b's lost)
  lose_summaries = false;
  ASSERT_TRUE(a.peers().isConnected(2, 0.0));
  for (double t = 0.5; t < 5.0; t += 0.5) {
    carry(a, a.tick(t), t);
    carry(b, b.tick(t), t);
  }
  EXPECT_FALSE(a.fleet().holds({2, 5, 1}));   // node 0 waits for node 1's summary ...
  for (double t = 5.0; t <= 6.0; t += 0.5) {  // ... asks again after summary_retry_s ...
    carry(a, a.tick(t), t);
    carry(b, b.tick(t), t);
  }
  EXPECT_TRUE(a.fleet().holds({2, 5, 1}));  // ... asks for the item and gets it
  EXPECT_EQ(b.stats().fleet_items_sent, 1u);
}

TEST(FleetDataTest, ARelayPassesItemsOnWhenOriginAndReceiverNeverMeet) {
  TestNetwork net(3, NetConfig{}, anyOf({during(0, 1, 0.0, 20.0), during(1, 2, 20.0, 1e9)}));
  net.setApplication(positionsAndState(net, 5.0));
  net.node(0).publishFleetItem(1, 1, {1});
  net.node(0).publishFleetItem(2, 1, {2});
  net.run(0.0, 60.0, 0.1);
  EXPECT_FALSE(net.node(2).peers().isKnown(1));  // node 2 never met robot 1 ...
  EXPECT_EQ(countByKey(net.inbox(2).items),      // ... and has its items, once
            (std::map<FleetItemKey, int>{{{1, 1, 1}, 1}, {{1, 2, 1}, 1}}));
}

TEST(FleetDataTest, ItemsTravelTwoHopsUnlessConfiguredToSpreadFurther) {
  // 0 meets 1, then 1 meets 2, then 2 meets 3: robot 4 is three hops from robot 1.
  auto chain = anyOf({during(0, 1, 0.0, 20.0), during(1, 2, 20.0, 40.0), during(2, 3, 40.0, 1e9)});
  for (const std::uint32_t max_hops : {2u, 0u}) {
    NetConfig config;
    config.fleet_max_hops = max_hops;
    TestNetwork net(4, config, chain);
    net.setApplication(positionsAndState(net, 5.0));
    net.node(0).publishFleetItem(1, 1, {1});
    net.node(2).publishFleetItem(3, 1, {3});
    net.run(0.0, 70.0, 0.1);
    const auto at3 = countByKey(net.inbox(3).items);
    EXPECT_EQ(at3.count({3, 3, 1}), 1u) << max_hops;                             // one hop
    EXPECT_EQ(at3.count({1, 1, 1}), max_hops == 0 ? 1u : 0u) << max_hops;        // three hops
    EXPECT_EQ(countByKey(net.inbox(2).items).count({1, 1, 1}), 1u) << max_hops;  // two hops
  }
}

TEST(FleetDataTest, PositionsAreNeverQueuedAndTheLatestWins) {
  TestNetwork net(2, NetConfig{}, during(0, 1, 10.0, 1e9));
  for (int k = 1; k <= 5; ++k) {  // while nobody is in reach
    net.node(0).setPosition({std::uint8_t(k)});
    net.tick(double(k));
  }
  EXPECT_TRUE(net.node(0).queue().empty());
  EXPECT_EQ(net.node(0).stats().positions_sent, 0u);
  net.run(6.0, 11.0, 0.25);                      // discovery finds node 1 at 10 s
  ASSERT_EQ(net.inbox(1).positions.size(), 1u);  // only the latest
  EXPECT_EQ(net.inbox(1).positions[0].payload, std::vector<std::uint8_t>{5});
  EXPECT_EQ(net.inbox(1).positions[0].robot, 1u);
  net.run(11.25, 12.0, 0.25);  // unchanged: not sent again
  EXPECT_EQ(net.inbox(1).positions.size(), 1u);
  net.node(0).setPosition({6});
  net.tick(12.25);
  ASSERT_EQ(net.inbox(1).positions.size(), 2u);
  EXPECT_EQ(net.inbox(1).positions[1].payload, std::vector<std::uint8_t>{6});
  // An older position arriving late is dropped.
  const WireMessage late{1, PositionUpdate{3, {3}}};
  EXPECT_TRUE(net.node(1).receiveFrame(encodeFrame(late, testing::testKey()), 12.3).empty());
  EXPECT_EQ(net.node(1).stats().positions_stale, 1u);
}

TEST(FleetDataTest, LargeItemsNeverDelayPositions) {
  NetConfig config;
  config.tick_budget_bytes = 10'000;
  TestNetwork net(2, config, pairs({{0, 1}}));
  for (std::uint32_t item = 1; item <= 4; ++item)
    net.node(0).publishFleetItem(item, 1, std::vector<std::uint8_t>(50'000, 0xAB));
  std::vector<double> item_arrivals;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k;
    net.node(0).setPosition({std::uint8_t(k)});
    net.node(1).setPosition({0});  // node 1 talks too, or node 0's TTL for it runs out
    const std::size_t items_before = net.inbox(1).items.size();
    net.tick(t);
    if (net.inbox(1).items.size() > items_before) item_arrivals.push_back(t);
    // From the first tick in reach on, node 1 has node 0's position of this very tick.
    if (k >= 1) {
      ASSERT_FALSE(net.inbox(1).positions.empty()) << t;
      EXPECT_EQ(net.inbox(1).positions.back().payload, std::vector<std::uint8_t>{std::uint8_t(k)})
          << t;
    }
  }
  // Every item arrived, one at a time, each paid for by about five ticks of budget.
  ASSERT_EQ(item_arrivals.size(), 4u);
  for (std::size_t i = 1; i < item_arrivals.size(); ++i)
    EXPECT_GE(item_arrivals[i] - item_arrivals[i - 1], 0.45) << i;
}

}  // namespace
}  // namespace hobos::net
