// A robot whose software restarts (a new incarnation) rejoins: its new messages and
// positions are not taken for old ones, and its peers send it their fleet data again. And a
// node stores at most max_stored_messages.

#include <gtest/gtest.h>

#include <map>

#include "net/test_network.h"

namespace hobos::net {
namespace {

using testing::pairs;
using testing::TestNetwork;

TEST(RestartTest, ARestartedRobotRejoinsAndReceivesTheFleetDataAgain) {
  TestNetwork net(2, NetConfig{}, pairs({{0, 1}}));
  net.setApplication(testing::positionsAndState(net, 5.0));
  net.node(0).publishFleetItem(1, 1, {1});
  net.node(0).publishFleetItem(2, 1, {2});
  net.run(0.0, 10.0, 0.1);
  ASSERT_EQ(net.inbox(1).items.size(), 2u);
  ASSERT_FALSE(net.inbox(0).positions.empty());
  net.route(1, net.node(1).sendPayload(1, {10}, 10.05), 10.05);
  ASSERT_EQ(net.inbox(0).payloads.size(), 1u);

  NetConfig restarted;
  restarted.incarnation = 1;
  net.restart(1, restarted);
  const std::size_t positions_before = net.inbox(0).positions.size();
  net.run(10.1, 20.0, 0.1);
  // Its fleet data again, its positions and its first message of the new run delivered.
  EXPECT_EQ(net.inbox(1).items.size(), 2u);
  EXPECT_GT(net.inbox(0).positions.size(), positions_before);
  net.route(1, net.node(1).sendPayload(1, {11}, 20.05), 20.05);
  ASSERT_EQ(net.inbox(0).payloads.size(), 2u);
  EXPECT_EQ(net.inbox(0).payloads[1].payload, std::vector<std::uint8_t>{11});
  EXPECT_EQ(net.node(0).stats().duplicates_dropped, 0u);
}

TEST(StoreCapacityTest, TheStoreKeepsAtMostItsCapacityDroppingWhatExpiresFirst) {
  NetConfig config;
  config.max_stored_messages = 3;
  TestNetwork net(1, config, pairs({}));
  for (int k = 0; k < 5; ++k)
    net.route(0, net.node(0).sendPayload(9, {std::uint8_t(k)}, 1.0 + k), 1.0 + k);
  EXPECT_EQ(net.node(0).queue().size(), 3u);
  EXPECT_EQ(net.node(0).queue().evicted(), 2u);
  for (const auto& [id, stored] : net.node(0).queue().stored())
    EXPECT_GE(stored.expires_at_s, 33.0);  // the last three (stored at 3, 4, 5 s) remain
}

}  // namespace
}  // namespace hobos::net
