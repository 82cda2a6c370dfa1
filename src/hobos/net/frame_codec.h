#pragma once
// HOBOSnet frames: a WireMessage as protobuf (hobosnet.proto) inside a length-prefixed,
// versioned frame authenticated with the fleet key (libsodium crypto_auth, HMAC-SHA512-256):
//
//   offset 0       uint32 little-endian: bytes after this field (1 + N + 32)
//   offset 4       uint8 version (kFrameVersion)
//   offset 5       N bytes: the protobuf Envelope
//   offset 5 + N   32 bytes: crypto_auth tag over bytes [0, 5 + N)
//
// A frame that fails any check is dropped with its reason, never half-decoded.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "hobos/net/fleet_auth_key.h"
#include "hobos/net/wire_messages.h"

namespace hobos::net {

inline constexpr std::uint8_t kFrameVersion = 1;
inline constexpr std::size_t kFrameLengthBytes = 4;
inline constexpr std::size_t kFrameTagBytes = 32;  // crypto_auth_BYTES
inline constexpr std::size_t kFrameOverheadBytes = kFrameLengthBytes + 1 + kFrameTagBytes;

enum class FrameDrop : std::uint8_t {
  kWrongLength,     // shorter than a frame, longer than allowed, or not what its length says
  kUnknownVersion,  // a version this node does not speak
  kBadTag,          // not authenticated by the fleet key (forged or damaged)
  kGarbage,         // authenticated but not a valid message (bad protobuf, NaN, no body)
  kOwnFrame,        // this node's own broadcast heard back
};
inline constexpr std::size_t kFrameDropReasons = 5;
[[nodiscard]] std::string_view toString(FrameDrop reason);

struct DecodedFrame {
  std::optional<WireMessage> message;    // set when the frame is accepted
  FrameDrop drop = FrameDrop::kGarbage;  // why not, otherwise
  [[nodiscard]] bool ok() const { return message.has_value(); }
};

[[nodiscard]] std::vector<std::uint8_t> encodeFrame(const WireMessage& message,
                                                    const FleetAuthKey& key);
// Checks length, version and tag, in this order, then parses; never throws on any bytes.
[[nodiscard]] DecodedFrame decodeFrame(std::span<const std::uint8_t> frame, const FleetAuthKey& key,
                                       std::size_t max_frame_bytes);

// Frames arbitrary body bytes with a valid length and tag: for tests of the decoder (an
// authenticated peer sending garbage) and for a future version of the format.
[[nodiscard]] std::vector<std::uint8_t> sealFrame(std::uint8_t version,
                                                  std::span<const std::uint8_t> body,
                                                  const FleetAuthKey& key);

// The whole-frame size announced by the first kFrameLengthBytes bytes of `prefix`, or nullopt
// if fewer bytes are there (for transports that read frames from a stream).
[[nodiscard]] std::optional<std::size_t> announcedFrameBytes(std::span<const std::uint8_t> prefix);

}  // namespace hobos::net
