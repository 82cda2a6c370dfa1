#include "hobos/agent/messages.h"

#include <cmath>

#include "hobos/core/bytes.h"
#include "hobos/core/crc32.h"
#include "hobos/core/error.h"

namespace hobos::agent {

namespace {

constexpr std::uint16_t kPositionVersion = 1;
constexpr std::size_t kPositionBytes = 4 + 2 + 4 + 8 * 5 + 4;

}  // namespace

std::vector<std::uint8_t> encodePosition(const RobotPosition& position) {
  ByteWriter w;
  w.putMagic("HOBQ");
  w.put(kPositionVersion);
  w.put(position.robot);
  w.put(position.time_s);
  for (int i = 0; i < 3; ++i) w.put(position.position_world[i]);
  w.put(position.yaw_rad);
  w.put(crc32(w.bytes()));
  return std::move(w.bytes());
}

RobotPosition decodePosition(std::span<const std::uint8_t> bytes, const std::string& source) {
  ByteReader r(bytes, source);
  r.expectMagic("HOBQ", "position message");
  if (const auto version = r.get<std::uint16_t>("version"); version != kPositionVersion)
    r.fail("unsupported version " + std::to_string(version));
  if (bytes.size() != kPositionBytes)
    r.fail("size " + std::to_string(bytes.size()) + " instead of " +
           std::to_string(kPositionBytes));
  if (crc32(bytes.first(bytes.size() - 4)) !=
      ByteReader(bytes.last(4), source).get<std::uint32_t>("checksum"))
    r.fail("checksum mismatch (damaged message)");
  RobotPosition p;
  p.robot = r.get<RobotId>("robot");
  p.time_s = r.get<double>("time");
  for (int i = 0; i < 3; ++i) p.position_world[i] = r.get<double>("position");
  p.yaw_rad = r.get<double>("yaw");
  if (!std::isfinite(p.time_s) || !p.position_world.allFinite() || !std::isfinite(p.yaw_rad))
    r.fail("non-finite time, position or yaw");
  return p;
}

}  // namespace hobos::agent
