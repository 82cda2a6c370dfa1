// Writes the seed inputs of fuzz_frame_decoder into a folder: one of every HOBOSnet message
// (each wire body, each directed body) in the fuzzer's input format, so that a short run
// starts from every path of the decoder and the node instead of finding the protobuf layout
// first. Input format (frame_decoder_fuzzer.cpp): byte 0 odd, then the protobuf envelope
// that the fuzzer seals with its key; byte 0 even, then a whole frame (here forged: tagged
// with another key, since a raw input can never carry the fuzzer's own tag).
//
//   frame_decoder_seeds DIR

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "hobos/net/frame_codec.h"

namespace {

using namespace hobos::net;

std::vector<WireMessage> everyMessage() {
  const MessageId id{2, 7};
  auto directed = [&](DirectedBody body) {
    return WireMessage{2, DirectedMessage{id, 1, 0, 30.0, std::move(body)}};
  };
  const FleetItemKey key{2, 5, 3};
  return {
      {2, Discovery{{"10.0.0.2", 47471}}},
      {2, DiscoveryAck{{"10.0.0.2", 47471}}},
      directed(GeneralInfo{hobos::Vec3d(1.0, 2.0, 0.5), 3, 0x1234, 12.5}),
      directed(ObjectsQuery{}),
      directed(ObjectsFound{{{101, 2, hobos::Vec3d(4.0, 1.0, 0.0)}}}),
      directed(Receipt{{1, 9}}),
      directed(AppPayload{{1, 2, 3, 4}}),
      {2, FleetItem{key, 1, std::vector<std::uint8_t>(64, 0x5A)}},
      {2, FleetSummary{{key, {3, 1, 1}}, true, 4, false, {key}}},
      {2, FleetSummary{{key}, false, 4, true, {}}},
      {2, PositionUpdate{42, {9, 8, 7}}},
      {2, FleetRequest{{key, {1, 2, 1}}}},
  };
}

bool writeFile(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  return bool(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: frame_decoder_seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  // The fuzzer's key (frame_decoder_fuzzer.cpp) and another one for the forged frames.
  const auto key =
      FleetAuthKey::fromHex("000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f");
  const auto other_key = FleetAuthKey::fromHex(std::string(64, 'f'));
  int n = 0;
  for (const WireMessage& message : everyMessage()) {
    const std::vector<std::uint8_t> frame = encodeFrame(message, key);
    if (!decodeFrame(frame, key, std::size_t(1) << 20).ok()) {
      std::fprintf(stderr, "frame_decoder_seeds: seed %d does not decode\n", n);
      return 1;
    }
    std::vector<std::uint8_t> sealed{1};  // the envelope between version and tag
    sealed.insert(sealed.end(), frame.begin() + kFrameLengthBytes + 1,
                  frame.end() - kFrameTagBytes);
    std::vector<std::uint8_t> forged{0};
    const std::vector<std::uint8_t> forged_frame = encodeFrame(message, other_key);
    forged.insert(forged.end(), forged_frame.begin(), forged_frame.end());
    const std::string stem = dir + "/seed-" + std::to_string(n++);
    if (!writeFile(stem + "-sealed", sealed) || !writeFile(stem + "-forged", forged)) {
      std::fprintf(stderr, "frame_decoder_seeds: cannot write into %s\n", dir.c_str());
      return 1;
    }
  }
  std::printf("frame_decoder_seeds: %d messages written to %s\n", n, dir.c_str());
  return 0;
}
