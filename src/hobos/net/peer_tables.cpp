#include "hobos/net/peer_tables.h"

namespace hobos::net {

bool PeerTables::recordContact(RobotId robot, const std::optional<NetAddress>& address,
                               double now_s) {
  auto known = known_.find(robot);
  if (known == known_.end()) {
    if (!address) return false;  // no way to answer it yet: wait for its discovery
    known = known_.emplace(robot, KnownNode{*address, now_s, now_s}).first;
  } else {
    if (address) known->second.address = *address;  // a robot may come back elsewhere
    known->second.last_contact_s = now_s;
  }
  const bool was_connected = isConnected(robot, now_s);
  connected_until_s_[robot] = now_s + connected_ttl_s_;  // the paper's TTL reset
  return !was_connected;
}

std::vector<RobotId> PeerTables::expire(double now_s) {
  std::vector<RobotId> expired;
  for (auto it = connected_until_s_.begin(); it != connected_until_s_.end();) {
    if (it->second <= now_s) {
      expired.push_back(it->first);
      it = connected_until_s_.erase(it);
    } else {
      ++it;
    }
  }
  return expired;
}

bool PeerTables::isConnected(RobotId robot, double now_s) const {
  const auto it = connected_until_s_.find(robot);
  return it != connected_until_s_.end() && it->second > now_s;
}

std::vector<RobotId> PeerTables::connected(double now_s) const {
  std::vector<RobotId> robots;
  for (const auto& [robot, until_s] : connected_until_s_)
    if (until_s > now_s) robots.push_back(robot);
  return robots;
}

std::optional<NetAddress> PeerTables::addressOf(RobotId robot) const {
  const auto it = known_.find(robot);
  if (it == known_.end()) return std::nullopt;
  return it->second.address;
}

std::optional<double> PeerTables::connectedUntil(RobotId robot) const {
  const auto it = connected_until_s_.find(robot);
  if (it == connected_until_s_.end()) return std::nullopt;
  return it->second;
}

}  // namespace hobos::net
