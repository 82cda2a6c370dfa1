// HOBOSnet frames: every message round-trips; the format is pinned by golden bytes; every
// malformed, forged or foreign frame is dropped with its reason and never decoded.

#include "hobos/net/frame_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "hobos/core/error.h"
#include "net/test_key.h"

namespace hobos::net {
namespace {

using testing::testKey;

std::string hex(std::span<const std::uint8_t> bytes) {
  std::string out;
  char digits[3];
  for (const std::uint8_t b : bytes) {
    std::snprintf(digits, sizeof digits, "%02x", b);
    out += digits;
  }
  return out;
}

std::vector<WireMessage> everyKindOfMessage() {
  const MessageId id{3, 41};
  std::vector<WireMessage> all;
  all.push_back({3, Discovery{{"10.0.0.3", 47471}}});
  all.push_back({4, DiscoveryAck{{"192.168.1.20", 5000}}});
  all.push_back({3, DirectedMessage{id, 5, 0, 30.0,
                                    GeneralInfo{Vec3d(1.5, -2.0, 0.25), 4, 0xABCDEFull, 12.5}}});
  all.push_back({3, DirectedMessage{id, 5, 1, 12.0, ObjectsQuery{}}});
  all.push_back(
      {3, DirectedMessage{id, 5, 0, 30.0,
                          ObjectsFound{{{7, 3, Vec3d(1, 2, 3)}, {9, 4, Vec3d(-1, 0, 0)}}}}});
  all.push_back({5, DirectedMessage{{5, 2}, 3, 0, 30.0, Receipt{id}}});
  all.push_back({3, DirectedMessage{id, 5, 0, 30.0, AppPayload{{1, 2, 3, 0, 255}}}});
  all.push_back({3, FleetItem{{3, 17, 2}, 1, std::vector<std::uint8_t>(1000, 0x5A)}});
  all.push_back({3, FleetSummary{{{3, 1, 1}, {3, 1, 2}, {4, 9, 1}}, true, 7, true, {{4, 9, 1}}}});
  all.push_back({3, FleetRequest{{{3, 1, 1}, {4, 9, 1}}}});
  all.push_back({3, PositionUpdate{99, {9, 8, 7}}});
  return all;
}

TEST(FrameCodecTest, EveryKindOfMessageRoundTrips) {
  for (const WireMessage& message : everyKindOfMessage()) {
    const auto frame = encodeFrame(message, testKey());
    const DecodedFrame decoded = decodeFrame(frame, testKey(), 1 << 20);
    ASSERT_TRUE(decoded.ok()) << toString(decoded.drop) << " for body " << message.body.index();
    EXPECT_EQ(*decoded.message, message) << "body " << message.body.index();
  }
}

// The layout of frame_codec.h: length, version, protobuf envelope, crypto_auth tag.
TEST(FrameCodecTest, GoldenBytesPinTheFrameFormat) {
  const auto frame = encodeFrame({3, Discovery{{"10.0.0.3", 47471}}}, testKey());
  // 35000000: 53 bytes follow; 01: version 1; then the Envelope: 0803 sender 3, 5210 field
  // 10 (discovery, 16 bytes), 0a0e Address (14 bytes): 0a08 "10.0.0.3", 10eff202 port 47471;
  // then the 32-byte HMAC-SHA512-256 tag of the 25 bytes before it under the test key.
  EXPECT_EQ(hex(frame),
            "3500000001080352100a0e0a0831302e302e302e3310eff202"
            "3c5d00382c36eaa5cae5cc87d121dbac6e5c9767cba7ce95c2049855f2d0947b");
  ASSERT_EQ(frame.size(), kFrameOverheadBytes + 20);
  EXPECT_EQ(*announcedFrameBytes(frame), frame.size());
  EXPECT_EQ(frame[4], kFrameVersion);

  const auto position = encodeFrame({7, PositionUpdate{1, {0xAA}}}, testKey());
  // 0807 sender 7, 7a05 field 15 (position, 5 bytes): 0801 sequence 1, 1201aa payload {0xaa}.
  EXPECT_EQ(hex(position),
            "2a0000000108077a0508011201aa"
            "83b1ce99281b19e0788559359b273c9ffba61b866d6d6a9b36feafca667a24bf");
}

TEST(FrameCodecTest, EveryFlippedBitIsDroppedWithItsReason) {
  const auto frame = encodeFrame({3, PositionUpdate{5, {1, 2, 3}}}, testKey());
  for (std::size_t i = 0; i < frame.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      auto damaged = frame;
      damaged[i] ^= std::uint8_t(1u << bit);
      const DecodedFrame decoded = decodeFrame(damaged, testKey(), 1 << 20);
      ASSERT_FALSE(decoded.ok()) << "byte " << i << " bit " << bit;
      const FrameDrop expected = i < kFrameLengthBytes    ? FrameDrop::kWrongLength
                                 : i == kFrameLengthBytes ? FrameDrop::kUnknownVersion
                                                          : FrameDrop::kBadTag;
      EXPECT_EQ(decoded.drop, expected) << "byte " << i << " bit " << bit;
    }
  }
}

TEST(FrameCodecTest, WrongLengthsAreDropped) {
  const auto frame = encodeFrame({3, PositionUpdate{5, {1, 2, 3}}}, testKey());
  for (std::size_t n = 0; n < frame.size(); ++n)
    EXPECT_EQ(decodeFrame(std::span(frame).first(n), testKey(), 1 << 20).drop,
              FrameDrop::kWrongLength)
        << n << " bytes";
  auto longer = frame;
  longer.push_back(0);
  EXPECT_EQ(decodeFrame(longer, testKey(), 1 << 20).drop, FrameDrop::kWrongLength);
  // Longer than this node accepts, however well formed.
  const auto big =
      encodeFrame({3, FleetItem{{3, 1, 1}, 0, std::vector<std::uint8_t>(5000)}}, testKey());
  EXPECT_EQ(decodeFrame(big, testKey(), 4096).drop, FrameDrop::kWrongLength);
  EXPECT_TRUE(decodeFrame(big, testKey(), 8192).ok());
}

TEST(FrameCodecTest, UnknownVersionIsDroppedEvenWhenAuthenticated) {
  const auto valid = encodeFrame({3, PositionUpdate{5, {1}}}, testKey());
  const std::span body = std::span(valid).subspan(5, valid.size() - kFrameOverheadBytes);
  EXPECT_TRUE(decodeFrame(sealFrame(kFrameVersion, body, testKey()), testKey(), 1 << 20).ok());
  for (const std::uint8_t version : {0, 2, 255})
    EXPECT_EQ(
        decodeFrame(sealFrame(std::uint8_t(version), body, testKey()), testKey(), 1 << 20).drop,
        FrameDrop::kUnknownVersion);
}

TEST(FrameCodecTest, FramesOfAnotherFleetKeyAreForgeries) {
  const FleetAuthKey other = FleetAuthKey::fromHex(std::string(64, 'f'));
  const auto forged = encodeFrame({3, Discovery{{"10.0.0.3", 47471}}}, other);
  EXPECT_EQ(decodeFrame(forged, testKey(), 1 << 20).drop, FrameDrop::kBadTag);
}

TEST(FrameCodecTest, AuthenticatedGarbageIsDropped) {
  auto garbage = [](std::vector<std::uint8_t> body) {
    return decodeFrame(sealFrame(kFrameVersion, body, testKey()), testKey(), 1 << 20).drop;
  };
  EXPECT_EQ(garbage({}), FrameDrop::kGarbage);                  // no body at all
  EXPECT_EQ(garbage({0xFF, 0xFF, 0xFF}), FrameDrop::kGarbage);  // not protobuf
  EXPECT_EQ(garbage({0x08, 0x03}), FrameDrop::kGarbage);        // a sender and no message
  // Well-formed protobuf whose content no peer can mean: a NaN position, no address.
  const WireMessage nan{
      3, DirectedMessage{{3, 1}, 5, 0, 30.0, GeneralInfo{Vec3d(std::nan(""), 0, 0), 0, 0, 1.0}}};
  EXPECT_EQ(decodeFrame(encodeFrame(nan, testKey()), testKey(), 1 << 20).drop, FrameDrop::kGarbage);
  const WireMessage bad_host{3, Discovery{{"10.0.0.3\n\xff", 47471}}};
  EXPECT_EQ(decodeFrame(encodeFrame(bad_host, testKey()), testKey(), 1 << 20).drop,
            FrameDrop::kGarbage);
  const WireMessage no_address{3, Discovery{{"", 0}}};
  EXPECT_EQ(decodeFrame(encodeFrame(no_address, testKey()), testKey(), 1 << 20).drop,
            FrameDrop::kGarbage);
  const WireMessage negative_ttl{3, DirectedMessage{{3, 1}, 5, 0, -1.0, ObjectsQuery{}}};
  EXPECT_EQ(decodeFrame(encodeFrame(negative_ttl, testKey()), testKey(), 1 << 20).drop,
            FrameDrop::kGarbage);
}

TEST(FrameCodecTest, RandomBytesAndRandomAuthenticatedBodiesNeverDecode) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<std::uint8_t> bytes(rng() % 200);
    for (auto& b : bytes) b = std::uint8_t(rng());
    EXPECT_FALSE(decodeFrame(bytes, testKey(), 1 << 20).ok());
    // Authenticated random bodies either decode to a valid message or are garbage.
    const DecodedFrame sealed =
        decodeFrame(sealFrame(kFrameVersion, bytes, testKey()), testKey(), 1 << 20);
    if (!sealed.ok()) {
      EXPECT_EQ(sealed.drop, FrameDrop::kGarbage);
    }
  }
}

TEST(FleetAuthKeyTest, ParsesHexAndRejectsBadKeys) {
  EXPECT_EQ(testKey().bytes()[31], 0x1f);
  EXPECT_THROW((void)FleetAuthKey::fromHex("00"), InputError);
  EXPECT_THROW((void)FleetAuthKey::fromHex(std::string(63, '0') + "g"), InputError);
  EXPECT_THROW((void)FleetAuthKey::fromBytes(std::vector<std::uint8_t>(16)), InputError);
}

}  // namespace
}  // namespace hobos::net
