#pragma once
// What robots exchange while exploring (paper 000, Section V-C): terminated patches (as
// patch updates), exploration grids (as deltas, when a new view is planned) and positions
// (at control rate). The payloads are the bytes the network carries; an in-process link
// delivers the same values.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hobos/core/ids.h"
#include "hobos/core/types.h"

namespace hobos::agent {

enum class MessageKind : std::uint8_t { kPatch = 1, kGrid = 2, kPosition = 3 };

struct AgentMessage {
  MessageKind kind = MessageKind::kPosition;
  RobotId sender = 0;
  double time_s = 0.0;
  std::vector<std::uint8_t> payload;  // encodePatchUpdate, encodeGridDelta or encodePosition
};

struct RobotPosition {
  RobotId robot = 0;
  double time_s = 0.0;
  Vec3d position_world = Vec3d::Zero();
  double yaw_rad = 0.0;
  friend bool operator==(const RobotPosition&, const RobotPosition&) = default;
};

// "HOBQ", version, robot, time, position, yaw, CRC32.
[[nodiscard]] std::vector<std::uint8_t> encodePosition(const RobotPosition& position);
// Throws InputError naming `source` for damaged, truncated or non-finite bytes.
[[nodiscard]] RobotPosition decodePosition(std::span<const std::uint8_t> bytes,
                                           const std::string& source = "position message");

}  // namespace hobos::agent
