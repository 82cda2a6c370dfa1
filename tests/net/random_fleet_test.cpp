// Random fleets over fixed seeds: links come and go at random for 200 s while robots publish
// items, find objects and send payloads to each other; then everybody is in reach for 90 s.
// Whatever the pattern, every item and payload reaches its robots exactly once and every
// robot knows every object.

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <string>
#include <tuple>

#include "net/test_network.h"

namespace hobos::net {
namespace {

using testing::TestNetwork;

TEST(RandomFleetTest, EverythingArrivesExactlyOnceWhateverThePartitions) {
  constexpr std::size_t kRobots = 6;
  constexpr double kChaosEnd_s = 200.0, kEnd_s = 290.0, kSlot_s = 10.0;
  for (const unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u}) {
    std::mt19937 rng(seed);
    // Each pair is linked or not during each 10 s slot, with probability 0.25.
    std::map<std::tuple<std::size_t, std::size_t, int>, bool> up;
    std::bernoulli_distribution coin(0.25);
    for (std::size_t a = 0; a < kRobots; ++a)
      for (std::size_t b = a + 1; b < kRobots; ++b)
        for (int slot = 0; slot < int(kChaosEnd_s / kSlot_s); ++slot) up[{a, b, slot}] = coin(rng);
    auto link = [&](std::size_t a, std::size_t b, double t_s) {
      if (t_s >= kChaosEnd_s) return true;
      return up.at({std::min(a, b), std::max(a, b), int(t_s / kSlot_s)});
    };
    NetConfig config;
    for (std::size_t i = 0; i < kRobots; ++i) config.fleet_robots.push_back(RobotId(i + 1));
    config.query_on_object_digest_mismatch = true;
    config.fleet_max_hops = seed % 2 == 0 ? 0 : 2;
    TestNetwork net(kRobots, config, link);
    auto app = testing::positionsAndState(net, 5.0);

    std::uniform_int_distribution<std::size_t> robot(0, kRobots - 1);
    std::map<std::pair<std::size_t, std::size_t>, int> payloads_sent;  // (from, to) -> count
    std::uint32_t next_version = 1;
    std::set<FleetItemKey> published;
    std::set<ObjectId> found;
    net.setApplication([&](std::size_t i, double t_s) {
      std::vector<NetAction> out = app(i, t_s);
      const long step = std::lround(t_s * 10.0);
      if (t_s < kChaosEnd_s && step % 97 == long(i * 13)) {  // now and then, per robot
        published.insert({RobotId(i + 1), 1, next_version});
        net.node(i).publishFleetItem(1, next_version++, std::vector<std::uint8_t>(3000, 1));
        found.insert(ObjectId(1000 * (i + 1) + step));
        net.node(i).reportObjectFound(ObjectId(1000 * (i + 1) + step), Vec3d(double(i), 0, 0));
        std::size_t to = robot(rng);
        if (to == i) to = (i + 1) % kRobots;
        ++payloads_sent[{i, to}];
        for (NetAction& a : net.node(i).sendPayload(RobotId(to + 1), {std::uint8_t(i)}, t_s))
          out.push_back(std::move(a));
      }
      return out;
    });
    net.run(0.0, kEnd_s, 0.1);

    for (std::size_t i = 0; i < kRobots; ++i) {
      const std::string where = "seed " + std::to_string(seed) + " robot " + std::to_string(i);
      std::map<FleetItemKey, int> items;
      for (const auto& item : net.inbox(i).items) ++items[item.key];
      std::map<FleetItemKey, int> expected;
      for (const FleetItemKey& key : published)
        if (key.origin != RobotId(i + 1)) expected[key] = 1;
      EXPECT_EQ(items, expected) << where;
      std::map<std::size_t, int> payloads;
      for (const auto& p : net.inbox(i).payloads) ++payloads[p.source - 1];
      for (std::size_t from = 0; from < kRobots; ++from) {
        const auto it = payloads_sent.find({from, i});
        EXPECT_EQ(payloads[from], it == payloads_sent.end() ? 0 : it->second)
            << where << ", payloads from " << from;
      }
      std::set<ObjectId> known;
      for (const auto& o : net.node(i).objects().all()) known.insert(o.id);
      EXPECT_EQ(known, found) << where;
    }
  }
}

}  // namespace
}  // namespace hobos::net
