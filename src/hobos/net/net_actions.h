#pragma once
// What a HOBOSnet node asks its caller to do: send bytes (the transport's job) or hand data
// to the application. Plain values; the node keeps no reference to them.

#include <cstdint>
#include <variant>
#include <vector>

#include "hobos/core/ids.h"
#include "hobos/net/net_address.h"
#include "hobos/net/wire_messages.h"

namespace hobos::net {

// A UDP broadcast on the fleet's discovery port.
struct BroadcastDatagram {
  std::vector<std::uint8_t> frame;
};
// A frame for one peer's TCP address.
struct SendFrame {
  RobotId peer = 0;
  NetAddress to;
  std::vector<std::uint8_t> frame;
};
// Application data delivered exactly once.
struct DeliverPayload {
  RobotId source = 0;
  std::vector<std::uint8_t> payload;
};
struct DeliverGeneralInfo {
  RobotId source = 0;
  GeneralInfo info;
};
struct DeliverFoundObject {
  FoundObject object;
};
struct DeliverFleetItem {
  FleetItemKey key;
  std::vector<std::uint8_t> payload;
};
struct DeliverPosition {
  RobotId robot = 0;
  std::vector<std::uint8_t> payload;
};

using NetAction = std::variant<BroadcastDatagram, SendFrame, DeliverPayload, DeliverGeneralInfo,
                               DeliverFoundObject, DeliverFleetItem, DeliverPosition>;

}  // namespace hobos::net
