// libFuzzer target for HOBOSnet's frame decoder and the node behind it. The first input byte
// chooses what the rest is: a raw frame (length, version and tag checks), or a body sealed
// with the fleet key (the protobuf parser and the content checks, then a node's handling of
// whatever decodes). Nothing may crash, and nothing but a decoded frame may be accepted.
// Build: cmake -DHOBOS_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ ...; run: fuzz_frame_decoder
// -max_total_time=60

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "hobos/net/frame_codec.h"
#include "hobos/net/hobosnet_node.h"

namespace {

const hobos::net::FleetAuthKey& fuzzKey() {
  static const auto key = hobos::net::FleetAuthKey::fromHex(
      "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f");
  return key;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hobos::net;
  if (size == 0) return 0;
  const std::span<const std::uint8_t> rest(data + 1, size - 1);
  const bool sealed = (data[0] & 1) != 0;
  const std::vector<std::uint8_t> frame = sealed
                                              ? sealFrame(kFrameVersion, rest, fuzzKey())
                                              : std::vector<std::uint8_t>(rest.begin(), rest.end());
  const DecodedFrame decoded = decodeFrame(frame, fuzzKey(), 1 << 20);
  if (!sealed && decoded.ok()) std::abort();  // a raw input cannot carry a valid tag
  if (decoded.ok()) {
    // Whatever an authenticated peer can say, a node handles: re-encoding is stable ...
    const auto again = decodeFrame(encodeFrame(*decoded.message, fuzzKey()), fuzzKey(), 1 << 21);
    if (!again.ok() || !(*again.message == *decoded.message)) std::abort();
    // ... and a node survives it, then ticks on.
    HobosNetNode node(NetConfig{}, 1, {"10.0.0.1", 47471}, fuzzKey());
    (void)node.receiveFrame(frame, 1.0);
    (void)node.tick(2.0);
    if (node.stats().frames_accepted + node.stats().droppedTotal() != 1) std::abort();
  }
  return 0;
}
