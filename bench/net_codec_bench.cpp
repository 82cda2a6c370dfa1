// net_codec_bench: HOBOSnet frame encoding (protobuf + HMAC-SHA512-256) and decoding
// (checks, HMAC verification, protobuf parsing) speed and overhead, for fleet items of
// several sizes and for a position. One thread.
//
//   net_codec_bench [--seconds 0.5]

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <vector>

#include "hobos/net/frame_codec.h"

namespace {

using namespace hobos::net;
using Clock = std::chrono::steady_clock;

template <typename F>
double secondsPerCall(F&& f, double budget_s) {
  std::size_t calls = 0;
  const auto start = Clock::now();
  double elapsed = 0.0;
  do {
    for (int k = 0; k < 16; ++k) f();
    calls += 16;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < budget_s);
  return elapsed / double(calls);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("HOBOSnet frame codec speed");
  double budget_s = 0.5;
  app.add_option("--seconds", budget_s, "time per measurement");
  CLI11_PARSE(app, argc, argv);

  const FleetAuthKey key = FleetAuthKey::fromHex(std::string(64, '7'));
  std::printf(
      "| message | payload bytes | frame bytes | overhead bytes | encode (us) | decode (us) |"
      " decode (MB/s) |\n| --- | --- | --- | --- | --- | --- | --- |\n");
  auto report = [&](const char* name, const WireMessage& message, std::size_t payload_bytes) {
    const auto frame = encodeFrame(message, key);
    volatile std::size_t sink = 0;
    const double encode_s =
        secondsPerCall([&] { sink = sink + encodeFrame(message, key).size(); }, budget_s);
    const double decode_s =
        secondsPerCall([&] { sink = sink + decodeFrame(frame, key, 1u << 26).ok(); }, budget_s);
    std::printf("| %s | %zu | %zu | %zu | %.2f | %.2f | %.0f |\n", name, payload_bytes,
                frame.size(), frame.size() - payload_bytes, encode_s * 1e6, decode_s * 1e6,
                double(frame.size()) / decode_s / 1e6);
  };
  report("position", WireMessage{3, PositionUpdate{1234, std::vector<std::uint8_t>(48, 1)}}, 48);
  for (const std::size_t bytes : {1'000, 20'000, 200'000, 2'000'000})
    report("fleet item",
           WireMessage{3, FleetItem{{3, 17, 4}, 1, std::vector<std::uint8_t>(bytes, 2)}}, bytes);
  return 0;
}
