// State updates (HOBOS paper, "State Update"): general info carries the source position,
// the number of objects it knows were found in the fleet and a timestamp; a receiver that
// learns the sender knows more objects queries it and gets objects found (ids, locations).

#include <gtest/gtest.h>

#include <set>

#include "net/test_network.h"

namespace hobos::net {
namespace {

using testing::pairs;
using testing::TestNetwork;

std::set<ObjectId> idsOf(const std::vector<DeliverFoundObject>& delivered) {
  std::set<ObjectId> ids;
  for (const auto& d : delivered) ids.insert(d.object.id);
  return ids;
}

TEST(StateUpdateTest, GeneralInfoReachesEveryKnownRobot) {
  TestNetwork net(3, NetConfig{}, pairs({{0, 1}, {0, 2}}));
  net.run(0.0, 1.0, 0.25);
  net.route(0, net.node(0).broadcastState({Vec3d(1.0, 2.0, 0.5), 1.1}, 1.1), 1.1);
  for (std::size_t i : {1, 2}) {
    ASSERT_EQ(net.inbox(i).infos.size(), 1u) << i;
    const DeliverGeneralInfo& got = net.inbox(i).infos[0];
    EXPECT_EQ(got.source, 1u);
    EXPECT_EQ(got.info.source_position_world, Vec3d(1.0, 2.0, 0.5));
    EXPECT_EQ(got.info.timestamp_s, 1.1);
    EXPECT_EQ(got.info.objects_known, 0u);
  }
  EXPECT_EQ(net.node(0).awaitingReply(), 0u);  // both receipts came back
}

TEST(StateUpdateTest, AReceiverThatLearnsOfMoreObjectsQueriesAndGetsThem) {
  TestNetwork net(2, NetConfig{}, pairs({{0, 1}}));
  net.run(0.0, 1.0, 0.25);
  net.node(0).reportObjectFound(7, Vec3d(1, 1, 0));
  net.node(0).reportObjectFound(9, Vec3d(4, 2, 0));
  net.route(0, net.node(0).broadcastState({Vec3d::Zero(), 1.1}, 1.1), 1.1);
  ASSERT_EQ(net.inbox(1).infos.size(), 1u);
  EXPECT_EQ(net.inbox(1).infos[0].info.objects_known, 2u);
  // Node 1 knew none: it queried, node 0 answered with its objects found.
  EXPECT_EQ(idsOf(net.inbox(1).objects), (std::set<ObjectId>{7, 9}));
  for (const auto& d : net.inbox(1).objects) {
    EXPECT_EQ(d.object.finder, 1u);
    EXPECT_EQ(d.object.location_world, d.object.id == 7 ? Vec3d(1, 1, 0) : Vec3d(4, 2, 0));
  }
  EXPECT_EQ(net.node(1).objects().size(), 2u);
  EXPECT_EQ(net.node(1).awaitingReply(), 0u);  // its query was answered

  // Node 1 now knows as many: node 0 does not query it.
  const auto originated = net.node(0).stats().messages_originated;
  net.route(1, net.node(1).broadcastState({Vec3d::Zero(), 1.2}, 1.2), 1.2);
  EXPECT_EQ(net.node(0).stats().messages_originated, originated + 1);  // only the receipt
  // Node 1 finds a third: node 0 queries and learns only that one as new.
  net.node(1).reportObjectFound(11, Vec3d(0, 5, 0));
  net.route(1, net.node(1).broadcastState({Vec3d::Zero(), 1.3}, 1.3), 1.3);
  EXPECT_EQ(idsOf(net.inbox(0).objects), (std::set<ObjectId>{11}));
  EXPECT_EQ(net.node(0).objects().size(), 3u);
}

TEST(StateUpdateTest, EqualCountsOfDifferentObjectsAreExchangedOnlyWithTheDigestOption) {
  for (const bool digest : {false, true}) {
    NetConfig config;
    config.query_on_object_digest_mismatch = digest;
    TestNetwork net(2, config, pairs({{0, 1}}));
    net.run(0.0, 1.0, 0.25);
    net.node(0).reportObjectFound(1, Vec3d(1, 0, 0));
    net.node(1).reportObjectFound(2, Vec3d(2, 0, 0));
    net.route(0, net.node(0).broadcastState({}, 1.1), 1.1);
    net.route(1, net.node(1).broadcastState({}, 1.1), 1.1);
    // The paper's rule ("knows of more objects") sees 1 against 1 and asks nothing.
    EXPECT_EQ(net.node(0).objects().size(), digest ? 2u : 1u) << digest;
    EXPECT_EQ(net.node(1).objects().size(), digest ? 2u : 1u) << digest;
  }
}

TEST(StateUpdateTest, ANewStateSupersedesTheOneStillWaiting) {
  TestNetwork net(2, NetConfig{}, testing::during(0, 1, 0.0, 1.0));
  net.run(0.0, 20.0, 0.25);
  net.route(0, net.node(0).broadcastState({Vec3d(1, 0, 0), 20.1}, 20.1), 20.1);
  net.route(0, net.node(0).broadcastState({Vec3d(2, 0, 0), 20.2}, 20.2), 20.2);
  EXPECT_EQ(net.node(0).queue().size(), 1u);
  EXPECT_EQ(net.node(0).awaitingReply(), 1u);
  const auto& stored = net.node(0).queue().stored().begin()->second.message;
  EXPECT_EQ(std::get<GeneralInfo>(stored.body).source_position_world, Vec3d(2, 0, 0));
}

TEST(StateUpdateTest, AResentGeneralInfoCarriesTheUpdatedState) {
  // Out of reach from 1 s to 55 s: the state sent at 20 s is resent at 60 s.
  TestNetwork net(
      2, NetConfig{},
      testing::anyOf({testing::during(0, 1, 0.0, 1.0), testing::during(0, 1, 55.0, 1e9)}));
  net.run(0.0, 19.75, 0.25);
  net.route(0, net.node(0).broadcastState({Vec3d(1, 0, 0), 20.0}, 20.0), 20.0);
  net.node(0).reportObjectFound(5, Vec3d(3, 3, 0));  // learnt meanwhile
  net.run(20.25, 62.0, 0.25);
  EXPECT_EQ(net.node(0).stats().resends, 1u);
  ASSERT_EQ(net.inbox(1).infos.size(), 1u);
  EXPECT_EQ(net.inbox(1).infos[0].info.objects_known, 1u);
  EXPECT_EQ(idsOf(net.inbox(1).objects), (std::set<ObjectId>{5}));
}

}  // namespace
}  // namespace hobos::net
