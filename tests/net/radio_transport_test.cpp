// HOBOSnet over the simulated radio transport (net/transport/radio_transport.h), on a fake
// clock with link tables: ideal links complete an exchange at once (robot 0 included); a
// link carries no more than its bandwidth and large items never hold positions back; lost
// packets are sent again and a lossy run replays exactly; frames sent into a broken link are
// lost and what was made meanwhile arrives once after the robots meet again.

#include "hobos/net/transport/radio_transport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "hobos/core/error.h"
#include "net/test_key.h"

namespace hobos::net {
namespace {

// A table of links, the same both ways; losses from a counter-based hash of the direction and
// the try, so that a run replays exactly.
class TableLinks final : public RadioLinks {
 public:
  TableLinks(std::size_t count, RadioHop hop, double loss = 0.0)
      : count_(count), hops_(count * count, hop), loss_(loss) {}
  void set(std::size_t a, std::size_t b, RadioHop hop) {
    hops_[a * count_ + b] = hop;
    hops_[b * count_ + a] = hop;
  }
  void setUp(std::size_t a, std::size_t b, bool up) {
    hops_[a * count_ + b].up = up;
    hops_[b * count_ + a].up = up;
  }
  [[nodiscard]] RadioHop hop(std::size_t from, std::size_t to) const override {
    return hops_[from * count_ + to];
  }
  [[nodiscard]] bool packetThrough(std::size_t from, std::size_t to,
                                   std::uint64_t index) const override {
    std::uint64_t x = (from * 1000003u + to) * 0x9E3779B97F4A7C15ull + index;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    x ^= x >> 31;
    return double(x >> 11) * 0x1.0p-53 >= loss_;
  }

 private:
  std::size_t count_;
  std::vector<RadioHop> hops_;
  double loss_;
};

std::vector<HobosNetNode> makeNodes(std::size_t count, NetConfig config = {}) {
  for (std::size_t i = 0; i < count; ++i) config.fleet_robots.push_back(RobotId(i));
  std::vector<HobosNetNode> nodes;
  for (std::size_t i = 0; i < count; ++i)  // robots 0, 1, ...
    nodes.emplace_back(config, RobotId(i), NetAddress{"robot" + std::to_string(i), 47471},
                       testing::testKey());
  return nodes;
}

struct Received {
  std::map<FleetItemKey, int> items;
  std::vector<FleetItemKey> order;
  std::size_t positions = 0;
};

void collect(RadioTransport& radio, std::vector<Received>& received) {
  for (std::size_t i = 0; i < radio.size(); ++i)
    for (const NetAction& action : radio.takeDelivered(i)) {
      if (const auto* item = std::get_if<DeliverFleetItem>(&action)) {
        ++received[i].items[item->key];
        received[i].order.push_back(item->key);
      }
      if (std::holds_alternative<DeliverPosition>(action)) ++received[i].positions;
    }
}

// Every robot's position at each tick and its general info every 5 s, as a mission does.
void applicationTurn(RadioTransport& radio, double t_s) {
  for (std::size_t i = 0; i < radio.size(); ++i) {
    radio.node(i).setPosition({std::uint8_t(i), std::uint8_t(int(t_s * 20) & 0xFF)});
    if (std::fmod(t_s + 1e-9, 5.0) < 1e-6)
      radio.handle(i, radio.node(i).broadcastState({Vec3d(double(i), 0, 0), t_s}, t_s), t_s);
  }
}

TEST(RadioTransportTest, IdealLinksCompleteAnExchangeAtTheTickThatStartsIt) {
  const IdealRadioLinks links;
  RadioTransportConfig config;
  config.broadcast_bandwidth_bps = std::numeric_limits<double>::infinity();  // ideal too
  RadioTransport radio(config, makeNodes(3), links);
  std::vector<Received> received(3);
  radio.tick(0.0);  // discovery, acknowledgements, summaries
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(radio.node(i).peers().connected(0.0).size(), 2u);
  radio.node(0).publishFleetItem(5, 1, std::vector<std::uint8_t>(100000, 7));
  radio.node(0).setPosition({1, 2, 3});
  radio.tick(0.05);
  collect(radio, received);
  // Robot 0's item and position reached both others at 0.05 s, once.
  for (std::size_t i = 1; i < 3; ++i) {
    EXPECT_EQ(received[i].items, (std::map<FleetItemKey, int>{{{0, 5, 1}, 1}})) << i;
    EXPECT_EQ(received[i].positions, 1u) << i;
  }
  EXPECT_TRUE(received[0].items.empty());
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(radio.framesWaiting(i), 0u);
    EXPECT_EQ(radio.traffic(i).frames_lost, 0u);
    EXPECT_EQ(radio.traffic(i).airtime_s, 0.0);
  }
}

TEST(RadioTransportTest, ALinkCarriesAtMostItsBandwidthAndPositionsGoFirst) {
  const double bandwidth_bps = 2e6, latency_s = 0.004;
  const TableLinks links(2, RadioHop{true, bandwidth_bps, latency_s});
  RadioTransportConfig config;
  config.broadcast_bandwidth_bps = bandwidth_bps;
  RadioTransport radio(config, makeNodes(2), links);
  std::vector<Received> received(2);
  const double dt_s = 0.05;
  radio.tick(0.0);
  for (std::uint32_t item = 1; item <= 10; ++item)  // 1 MB: 4 s of this link
    radio.node(0).publishFleetItem(item, 1, std::vector<std::uint8_t>(100000, std::uint8_t(item)));
  std::size_t positions_while_busy = 0, ticks_while_busy = 0;
  double all_arrived_s = -1.0;
  for (int k = 1; k <= 200; ++k) {
    const double t_s = k * dt_s;
    applicationTurn(radio, t_s);
    const std::size_t positions_before = received[1].positions;
    radio.tick(t_s);
    collect(radio, received);
    // Since the start, robot 1 received at most what the link carries in that time (plus
    // the packet on the air at the start).
    EXPECT_LE(double(radio.traffic(1).bytes_received),
              bandwidth_bps / 8.0 * t_s + double(config.packet_bytes))
        << t_s;
    if (radio.framesWaiting(0) > 0) {
      ++ticks_while_busy;
      positions_while_busy += received[1].positions - positions_before;
    }
    if (all_arrived_s < 0.0 && received[1].items.size() == 10) all_arrived_s = t_s;
  }
  ASSERT_GT(all_arrived_s, 0.0);
  // 10 items of 100 kB take at least 4 s on a 2 Mb/s link, and not much more.
  EXPECT_GE(all_arrived_s, 10 * 100000 * 8.0 / bandwidth_bps);
  EXPECT_LT(all_arrived_s, 5.0);
  for (const auto& [key, n] : received[1].items) EXPECT_EQ(n, 1) << key.item;
  // While the items streamed, a position still arrived at almost every tick.
  ASSERT_GT(ticks_while_busy, 60u);
  EXPECT_GE(positions_while_busy + 2, ticks_while_busy);
  EXPECT_GE(radio.traffic(0).airtime_s,
            8.0 * double(radio.traffic(1).bytes_received) / bandwidth_bps);
}

TEST(RadioTransportTest, LostPacketsAreSentAgainAndALossyRunReplaysExactly) {
  const auto run = [] {
    const TableLinks links(3, RadioHop{true, 20e6, 0.002}, /*loss=*/0.3);
    RadioTransport radio(RadioTransportConfig{}, makeNodes(3), links);
    std::vector<Received> received(3);
    for (int k = 0; k <= 600; ++k) {
      const double t_s = k * 0.05;
      if (k % 40 == 0 && k < 400)
        for (std::size_t i = 0; i < 3; ++i)
          radio.node(i).publishFleetItem(std::uint32_t(k), 1,
                                         std::vector<std::uint8_t>(30000, std::uint8_t(i)));
      applicationTurn(radio, t_s);
      radio.tick(t_s);
      collect(radio, received);
    }
    return std::make_pair(
        std::move(received),
        std::vector<RadioTrafficStats>{radio.traffic(0), radio.traffic(1), radio.traffic(2)});
  };
  const auto [received, traffic] = run();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(received[i].items.size(), 20u) << i;  // 10 items of each of the 2 others
    for (const auto& [key, n] : received[i].items) EXPECT_EQ(n, 1);
    EXPECT_GT(traffic[i].packets_resent, 100u) << i;
  }
  // The same seedless table twice: the same packets lost, the same deliveries, in order.
  const auto [again, traffic_again] = run();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(again[i].order, received[i].order) << i;
    EXPECT_EQ(again[i].positions, received[i].positions) << i;
    EXPECT_EQ(traffic_again[i].bytes_sent, traffic[i].bytes_sent) << i;
    EXPECT_EQ(traffic_again[i].packets_resent, traffic[i].packets_resent) << i;
    EXPECT_EQ(traffic_again[i].frames_lost, traffic[i].frames_lost) << i;
    EXPECT_EQ(traffic_again[i].airtime_s, traffic[i].airtime_s) << i;
  }
}

TEST(RadioTransportTest, WhatIsMadeWhileApartArrivesOnceAfterTheRobotsMeetAgain) {
  TableLinks links(2, RadioHop{true, 10e6, 0.002});
  RadioTransport radio(RadioTransportConfig{}, makeNodes(2), links);
  std::vector<Received> received(2);
  std::map<FleetItemKey, double> first_s;
  for (int k = 0; k <= 1200; ++k) {
    const double t_s = k * 0.05;
    links.setUp(0, 1, !(t_s >= 5.0 && t_s < 30.0));  // apart from 5 s to 30 s
    if (k == 20) radio.node(0).publishFleetItem(1, 1, std::vector<std::uint8_t>(50000, 1));
    if (k == 200) radio.node(0).publishFleetItem(1, 2, std::vector<std::uint8_t>(50000, 2));
    applicationTurn(radio, t_s);
    radio.tick(t_s);
    collect(radio, received);
    for (const auto& [key, n] : received[1].items) first_s.emplace(key, t_s);
  }
  // Version 1 before the cut, version 2 (made at 10 s, while apart) after they met again.
  ASSERT_EQ(received[1].items, (std::map<FleetItemKey, int>{{{0, 1, 1}, 1}, {{0, 1, 2}, 1}}));
  EXPECT_LT(first_s.at({0, 1, 1}), 5.0);
  EXPECT_GE(first_s.at({0, 1, 2}), 30.0);
  EXPECT_LT(first_s.at({0, 1, 2}), 40.0);
  // Positions sent into the broken link before the connection expired were lost.
  EXPECT_GT(radio.traffic(0).frames_lost, 0u);
  EXPECT_EQ(radio.node(1).stats().fleet_duplicates, 0u);
}

TEST(RadioTransportTest, EveryVersionOfABusyItemArrivesOnceAndInOrder) {
  // The distributed deployment's load: each of 3 robots publishes a new version of one item
  // 3 times a second on average (200 B to 4 kB, one or several packets) among small payloads,
  // for 200 s. Every robot must receive every other robot's versions, once, in order.
  const std::size_t n = 3;
  NetConfig config;
  config.tick_budget_bytes = std::numeric_limits<std::size_t>::max() / 2;  // as on ideal links
  IdealRadioLinks links;
  RadioTransport transport(RadioTransportConfig{}, makeNodes(n, config), links);
  constexpr std::uint32_t kItem = 0xC000'0000;
  std::vector<std::uint32_t> published(n, 0);
  std::vector<std::vector<FleetItemKey>> received(n);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> draw(0.0, 1.0);
  std::uniform_int_distribution<int> size(200, 4000);
  for (int k = 0; k <= 2200; ++k) {
    const double t = 0.1 * k;
    transport.advanceTo(t);
    for (std::size_t i = 0; i < n; ++i)
      for (const NetAction& a : transport.takeDelivered(i))
        if (const auto* item = std::get_if<DeliverFleetItem>(&a)) received[i].push_back(item->key);
    for (std::size_t i = 0; i < n && t < 200.0; ++i) {
      if (draw(rng) < 0.3) {
        ASSERT_TRUE(transport.node(i).publishFleetItem(
            kItem, ++published[i], std::vector<std::uint8_t>(std::size_t(size(rng)), 1)));
      }
      if (draw(rng) < 0.3)
        transport.handle(i, transport.node(i).sendPayload(RobotId((i + 1) % n), {2, 3}, t), t);
    }
    transport.tick(t);
  }
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<FleetItemKey> expected;  // by origin, then version: the order of arrival
    for (std::size_t j = 0; j < n; ++j)
      for (std::uint32_t v = 1; v <= published[j] && j != i; ++v)
        expected.push_back({RobotId(j), kItem, v});
    std::vector<FleetItemKey> by_origin = received[i];
    std::stable_sort(
        by_origin.begin(), by_origin.end(),
        [](const FleetItemKey& a, const FleetItemKey& b) { return a.origin < b.origin; });
    EXPECT_EQ(by_origin, expected) << "robot " << i;
  }
  EXPECT_GT(published[0], 500u);
}

TEST(RadioTransportTest, BadConfigsAndDuplicateAddressesAreRefused) {
  const IdealRadioLinks links;
  RadioTransportConfig config;
  config.packet_bytes = 10;
  EXPECT_THROW(RadioTransport(config, makeNodes(2), links), InputError);
  std::vector<HobosNetNode> nodes = makeNodes(1);
  nodes.emplace_back(NetConfig{}, RobotId(1), NetAddress{"robot0", 47471}, testing::testKey());
  EXPECT_THROW(RadioTransport(RadioTransportConfig{}, std::move(nodes), links), InputError);
}

}  // namespace
}  // namespace hobos::net
