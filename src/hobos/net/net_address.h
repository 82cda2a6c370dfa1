#pragma once
// Where a node listens: the IP address and port a discovery message carries (HOBOS paper,
// "Node Discovery": the broadcast "includes the IP address and robot identification").
// Opaque to the state machine; only the transports interpret it.

#include <compare>
#include <cstdint>
#include <string>

namespace hobos::net {

struct NetAddress {
  std::string host;        // e.g. "10.0.0.7"
  std::uint16_t port = 0;  // the node's TCP port
  auto operator<=>(const NetAddress&) const = default;
};

[[nodiscard]] inline std::string toString(const NetAddress& address) {
  return address.host + ":" + std::to_string(address.port);
}

}  // namespace hobos::net
