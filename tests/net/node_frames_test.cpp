// A node fed malformed, forged or foreign frames: each is dropped and counted by reason and
// nothing reaches the application or the tables.

#include <gtest/gtest.h>

#include "hobos/net/frame_codec.h"
#include "net/test_network.h"

namespace hobos::net {
namespace {

using testing::testKey;

TEST(NodeFramesTest, MalformedAndForgedFramesAreCountedAndNeverDelivered) {
  HobosNetNode node(NetConfig{}, 2, {"10.0.0.2", 47471}, testKey());
  const FleetAuthKey other = FleetAuthKey::fromHex(std::string(64, 'a'));
  const WireMessage discovery{1, Discovery{{"10.0.0.1", 47471}}};
  const WireMessage payload{1, DirectedMessage{{1, 1}, 2, 0, 30.0, AppPayload{{1, 2}}}};

  auto feed = [&](const std::vector<std::uint8_t>& frame) {
    EXPECT_TRUE(node.receiveFrame(frame, 1.0).empty());
  };
  feed(encodeFrame(discovery, other));  // forged: another fleet's key
  feed(encodeFrame(payload, other));
  auto truncated = encodeFrame(payload, testKey());
  truncated.pop_back();
  feed(truncated);
  feed({1, 2, 3});
  auto unknown_version = encodeFrame(payload, testKey());
  unknown_version[kFrameLengthBytes] = 9;
  feed(unknown_version);
  feed(sealFrame(kFrameVersion, std::vector<std::uint8_t>{0xFF, 0x00, 0x13}, testKey()));
  feed(encodeFrame({2, Discovery{{"10.0.0.2", 47471}}}, testKey()));  // its own broadcast

  const NetStats& stats = node.stats();
  EXPECT_EQ(stats.dropped(FrameDrop::kBadTag), 2u);
  EXPECT_EQ(stats.dropped(FrameDrop::kWrongLength), 2u);
  EXPECT_EQ(stats.dropped(FrameDrop::kUnknownVersion), 1u);
  EXPECT_EQ(stats.dropped(FrameDrop::kGarbage), 1u);
  EXPECT_EQ(stats.dropped(FrameDrop::kOwnFrame), 1u);
  EXPECT_EQ(stats.frames_accepted, 0u);
  EXPECT_TRUE(node.peers().known().empty());  // a forged discovery added nobody

  // The same messages with the fleet key are accepted.
  EXPECT_FALSE(node.receiveFrame(encodeFrame(discovery, testKey()), 2.0).empty());
  const auto actions = node.receiveFrame(encodeFrame(payload, testKey()), 2.0);
  ASSERT_FALSE(actions.empty());
  EXPECT_TRUE(std::holds_alternative<DeliverPayload>(actions.front()));
  EXPECT_EQ(stats.frames_accepted, 2u);
}

}  // namespace
}  // namespace hobos::net
