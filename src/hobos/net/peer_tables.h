#pragma once
// The two tables of a HOBOSnet node (HOBOS paper, "HOBOSnet"): "all nodes that it has ever
// contacted" and "all connected nodes", whose entries "expire with a time to live (TTL) of
// 10 seconds"; "this TTL is reset each time a message is exchanged between the two nodes".

#include <map>
#include <optional>
#include <vector>

#include "hobos/core/ids.h"
#include "hobos/net/net_address.h"

namespace hobos::net {

struct KnownNode {
  NetAddress address;
  double first_contact_s = 0.0;
  double last_contact_s = 0.0;
};

class PeerTables {
 public:
  explicit PeerTables(double connected_ttl_s) : connected_ttl_s_(connected_ttl_s) {}

  // A message from `robot` arrived at `now_s`; `address` when it carried one (discovery and
  // its acknowledgement). Returns true when `robot` was not connected before, i.e. it has
  // just come into reach. A robot whose address was never learnt stays out of both tables.
  bool recordContact(RobotId robot, const std::optional<NetAddress>& address, double now_s);

  // Removes the connected entries whose TTL has passed; returns their robots.
  std::vector<RobotId> expire(double now_s);

  [[nodiscard]] bool isKnown(RobotId robot) const { return known_.contains(robot); }
  [[nodiscard]] bool isConnected(RobotId robot, double now_s) const;
  [[nodiscard]] std::vector<RobotId> connected(double now_s) const;
  [[nodiscard]] const std::map<RobotId, KnownNode>& known() const { return known_; }
  [[nodiscard]] std::optional<NetAddress> addressOf(RobotId robot) const;
  // When the TTL of a connected robot runs out (nullopt if it is not connected).
  [[nodiscard]] std::optional<double> connectedUntil(RobotId robot) const;

 private:
  double connected_ttl_s_;
  std::map<RobotId, KnownNode> known_;
  std::map<RobotId, double> connected_until_s_;
};

}  // namespace hobos::net
