// Two-hop multicopy with store-carry-forward (HOBOS paper, "State Update"): a message is
// copied from its sender to every connected node, which may forward it only to its
// destination; queued copies live 30 s; a sender without reply resends after 40 s.

#include <gtest/gtest.h>

#include "hobos/net/frame_codec.h"
#include "net/test_network.h"

namespace hobos::net {
namespace {

using testing::anyOf;
using testing::during;
using testing::pairs;
using testing::testKey;
using testing::TestNetwork;

TEST(TwoHopTest, ARelayDeliversToADestinationTheSourceCannotReach) {
  TestNetwork net(3, NetConfig{}, pairs({{0, 1}, {1, 2}}));
  net.run(0.0, 2.0, 0.25);
  ASSERT_FALSE(net.node(0).peers().isKnown(3));
  net.route(0, net.node(0).sendPayload(3, {1, 2, 3}, 2.1), 2.1);
  ASSERT_EQ(net.inbox(2).payloads.size(), 1u);
  EXPECT_EQ(net.inbox(2).payloads[0].source, 1u);
  EXPECT_EQ(net.inbox(2).payloads[0].payload, (std::vector<std::uint8_t>{1, 2, 3}));
  // The receipt went back the same way: the source no longer waits.
  EXPECT_EQ(net.node(0).awaitingReply(), 0u);
  EXPECT_EQ(net.node(1).stats().messages_relayed, 2u);  // the payload, then its receipt
  net.run(2.25, 100.0, 0.25);
  EXPECT_EQ(net.inbox(2).payloads.size(), 1u);  // once, never resent
  EXPECT_EQ(net.node(0).stats().resends, 0u);
}

TEST(TwoHopTest, ARelayCarriesAMessageUntilItMeetsTheDestination) {
  // Node 1 meets node 0 first, then node 2 (after node 0's TTL ran out): it carries the
  // message between the meetings.
  TestNetwork net(3, NetConfig{}, anyOf({during(0, 1, 0.0, 5.0), during(1, 2, 15.0, 1e9)}));
  net.run(0.0, 2.0, 0.25);
  net.route(0, net.node(0).sendPayload(3, {5}, 2.25), 2.25);
  EXPECT_EQ(net.node(1).queue().size(), 1u);
  net.run(2.5, 14.75, 0.25);
  EXPECT_TRUE(net.inbox(2).payloads.empty());
  net.run(15.0, 17.0, 0.25);  // node 1's discovery (it stores a message) finds node 2
  ASSERT_EQ(net.inbox(2).payloads.size(), 1u);
  EXPECT_EQ(net.node(1).queue().size(), 1u);  // the receipt, to carry back
  for (const auto& [id, stored] : net.node(1).queue().stored()) {
    EXPECT_EQ(id.source, 3u);
    EXPECT_EQ(stored.message.destination, 1u);
    EXPECT_TRUE(std::holds_alternative<Receipt>(stored.message.body));
  }
}

TEST(TwoHopTest, NoThirdHop) {
  // A chain 0 - 1 - 2 - 3: node 1 holds the copy for robot 4 and may give it to it only.
  TestNetwork net(4, NetConfig{}, pairs({{0, 1}, {1, 2}, {2, 3}}));
  net.run(0.0, 2.0, 0.25);
  net.route(0, net.node(0).sendPayload(4, {6}, 2.1), 2.1);
  net.run(2.25, 35.0, 0.25);
  EXPECT_TRUE(net.inbox(3).payloads.empty());
  EXPECT_EQ(net.node(1).stats().messages_relayed, 0u);
  EXPECT_EQ(net.node(1).stats().queue_expired, 1u);    // carried 30 s, then dropped
  EXPECT_GT(net.node(2).stats().frames_accepted, 0u);  // node 2 was in reach of node 1
  EXPECT_TRUE(net.node(2).queue().empty());

  // A relayed copy (hop 1) that reaches a node other than its destination goes nowhere.
  const WireMessage relayed{2, DirectedMessage{{1, 99}, 4, 1, 30.0, AppPayload{{1}}}};
  const auto actions = net.node(2).receiveFrame(encodeFrame(relayed, testKey()), 35.1);
  EXPECT_TRUE(actions.empty());
  EXPECT_EQ(net.node(2).stats().third_hop_refused, 1u);
  EXPECT_TRUE(net.node(2).queue().empty());
}

TEST(TwoHopTest, EveryConnectedNodeGetsACopyAndTheDestinationDeliversOnce) {
  // Nodes 1 and 2 both get a copy from node 0, and both later meet node 3.
  TestNetwork net(4, NetConfig{},
                  anyOf({during(0, 1, 0.0, 5.0), during(0, 2, 0.0, 5.0), during(1, 3, 10.0, 1e9),
                         during(2, 3, 10.0, 1e9)}));
  net.run(0.0, 2.0, 0.25);
  net.route(0, net.node(0).sendPayload(4, {7}, 2.1), 2.1);
  EXPECT_EQ(net.node(1).queue().size(), 1u);
  EXPECT_EQ(net.node(2).queue().size(), 1u);
  net.run(2.25, 20.0, 0.25);
  EXPECT_EQ(net.inbox(3).payloads.size(), 1u);
  EXPECT_EQ(net.node(3).stats().messages_delivered, 1u);
  EXPECT_GE(net.node(3).stats().duplicates_dropped, 1u);
}

TEST(TwoHopTest, QueuedMessagesExpireAfter30s) {
  TestNetwork net(2, NetConfig{}, during(0, 1, 0.0, 1.0));
  net.run(0.0, 19.75, 0.25);
  net.route(0, net.node(0).sendPayload(2, {1}, 20.0), 20.0);
  net.run(20.25, 49.75, 0.25);
  EXPECT_EQ(net.node(0).queue().size(), 1u);
  net.tick(50.0);
  EXPECT_TRUE(net.node(0).queue().empty());
  EXPECT_EQ(net.node(0).stats().queue_expired, 1u);
}

TEST(TwoHopTest, ARelaysCopyExpiresAfter30sToo) {
  // Node 1 gets the copy at 2 s and meets node 2 only at 35 s: too late.
  TestNetwork net(3, NetConfig{}, anyOf({during(0, 1, 0.0, 5.0), during(1, 2, 35.0, 1e9)}));
  net.run(0.0, 1.75, 0.25);
  net.route(0, net.node(0).sendPayload(3, {1}, 2.0), 2.0);
  net.run(2.25, 41.75, 0.25);  // before node 0 would resend (at 42 s, and out of reach)
  EXPECT_TRUE(net.inbox(2).payloads.empty());
  EXPECT_EQ(net.node(1).stats().queue_expired, 1u);
}

TEST(TwoHopTest, ASenderWithoutReplyResendsAfter40s) {
  // In reach at first and again from 55 s: the first copy (stored at 20 s) expired at 50 s.
  TestNetwork net(2, NetConfig{}, anyOf({during(0, 1, 0.0, 5.0), during(0, 1, 55.0, 1e9)}));
  net.run(0.0, 19.75, 0.25);
  net.route(0, net.node(0).sendPayload(2, {4, 2}, 20.0), 20.0);
  net.run(20.25, 59.75, 0.25);
  EXPECT_TRUE(net.inbox(1).payloads.empty());
  EXPECT_EQ(net.node(0).stats().resends, 0u);
  net.run(60.0, 62.0, 0.25);  // resent at 60 s: stored, discovery, delivered
  EXPECT_EQ(net.node(0).stats().resends, 1u);
  ASSERT_EQ(net.inbox(1).payloads.size(), 1u);
  EXPECT_EQ(net.inbox(1).payloads[0].payload, (std::vector<std::uint8_t>{4, 2}));
  EXPECT_EQ(net.node(0).awaitingReply(), 0u);  // the receipt arrived
  net.run(62.25, 200.0, 0.25);
  EXPECT_EQ(net.node(0).stats().resends, 1u);
  EXPECT_EQ(net.inbox(1).payloads.size(), 1u);
}

TEST(TwoHopTest, AResendOfAMessageThatArrivedIsAnsweredNotDeliveredAgain) {
  // The payload arrives at 2 s but the receipt is lost (the link fails in that direction).
  bool receipts_pass = true;
  TestNetwork net(2, NetConfig{}, [&](std::size_t from, std::size_t, double) {
    return from == 0 || receipts_pass;
  });
  net.run(0.0, 1.75, 0.25);
  receipts_pass = false;
  net.route(0, net.node(0).sendPayload(2, {3}, 2.0), 2.0);
  EXPECT_EQ(net.inbox(1).payloads.size(), 1u);
  EXPECT_EQ(net.node(0).awaitingReply(), 1u);
  receipts_pass = true;
  net.run(2.25, 45.0, 0.25);
  EXPECT_EQ(net.node(0).stats().resends, 1u);
  EXPECT_EQ(net.inbox(1).payloads.size(), 1u);  // the resend was a duplicate
  EXPECT_EQ(net.node(1).stats().duplicates_dropped, 1u);
  EXPECT_EQ(net.node(0).awaitingReply(), 0u);  // and it was answered
}

}  // namespace
}  // namespace hobos::net
