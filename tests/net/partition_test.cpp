// A fleet cut in two, producing data on both sides, then healed: every fleet item and every
// found object reaches every robot, each item delivered exactly once (HOBOS paper: "our
// communication system [must] be tolerant of sizeable periods of net partitioning").

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "net/test_network.h"

namespace hobos::net {
namespace {

using testing::TestNetwork;

TEST(PartitionTest, APartitionThatHealsDeliversEverythingExactlyOnce) {
  // Robots {1, 2} and {3, 4} hear only each other until 60 s; everybody hears everybody
  // after.
  const auto link = [](std::size_t a, std::size_t b, double t_s) {
    return t_s >= 60.0 || (a / 2 == b / 2);
  };
  NetConfig config;
  config.fleet_robots = {1, 2, 3, 4};  // the fleet roster: the other side is addressed too
  // Each side knows two objects: the paper's rule (query who knows more) would leave the two
  // pairs of objects unexchanged; the digest rule sees they differ.
  config.query_on_object_digest_mismatch = true;
  TestNetwork net(4, config, link);
  auto app = testing::positionsAndState(net, 5.0);
  net.setApplication([&](std::size_t i, double t_s) {
    // Each robot makes three versions of a patch and finds an object while partitioned.
    for (std::uint32_t v = 1; v <= 3; ++v)
      if (std::abs(t_s - 10.0 * v) < 1e-6)
        net.node(i).publishFleetItem(7, v, std::vector<std::uint8_t>(2000, std::uint8_t(i)));
    if (std::abs(t_s - 15.0) < 1e-6)
      net.node(i).reportObjectFound(ObjectId(100 + i), Vec3d(double(i), 1.0, 0.0));
    return app(i, t_s);
  });
  net.run(0.0, 59.9, 0.1);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(net.inbox(i).items.size(), 3u) << i;  // only the partner's
    EXPECT_EQ(net.node(i).objects().size(), 2u) << i;
  }
  net.run(60.0, 120.0, 0.1);

  for (std::size_t i = 0; i < 4; ++i) {
    std::map<FleetItemKey, int> counts;
    for (const auto& item : net.inbox(i).items) ++counts[item.key];
    EXPECT_EQ(counts.size(), 9u) << i;  // 3 versions from each of the 3 others
    for (const auto& [key, n] : counts) {
      EXPECT_EQ(n, 1) << "robot " << i + 1 << " got item of " << key.origin << " v" << key.version
                      << " " << n << " times";
      EXPECT_NE(key.origin, RobotId(i + 1));
    }
    std::set<ObjectId> ids;
    for (const auto& o : net.node(i).objects().all()) ids.insert(o.id);
    EXPECT_EQ(ids, (std::set<ObjectId>{100, 101, 102, 103})) << i;
    EXPECT_EQ(net.node(i).stats().droppedTotal(),
              net.node(i).stats().dropped(FrameDrop::kOwnFrame));
  }
}

}  // namespace
}  // namespace hobos::net
