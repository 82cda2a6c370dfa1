#pragma once
// What HOBOSnet nodes say to each other, as plain data (the codec turns it into frames).
// HOBOS paper: two message types, discovery and robot state update; the state update is
// either *general info* or *objects found*, the latter answering a query. HOBOS adds
// receipts (the "reply" whose absence makes a sender resend), application payloads to one
// robot, and the fleet data of the mapping paper (000, Section V-C): fleet items (patch and
// grid deltas), summaries of the items a node holds, and positions.

#include <compare>
#include <cstdint>
#include <variant>
#include <vector>

#include "hobos/core/ids.h"
#include "hobos/core/types.h"
#include "hobos/net/net_address.h"

namespace hobos::net {

using ObjectId = std::uint32_t;

// "A UDP broadcast that includes the IP address and robot identification of the sender."
struct Discovery {
  NetAddress sender_address;
  friend bool operator==(const Discovery&, const Discovery&) = default;
};
// "All nodes receiving the discovery message reply back with an acknowledgement that
// includes their identifying information."
struct DiscoveryAck {
  NetAddress sender_address;
  friend bool operator==(const DiscoveryAck&, const DiscoveryAck&) = default;
};

struct MessageId {
  RobotId source = 0;
  std::uint64_t sequence = 0;
  auto operator<=>(const MessageId&) const = default;
};

// "The source robot position, the total number of objects that the source robot knows have
// been found globally, and a timestamp" (source and destination are in DirectedMessage).
struct GeneralInfo {
  Vec3d source_position_world = Vec3d::Zero();
  std::uint32_t objects_known = 0;
  std::uint64_t objects_digest = 0;  // order-free digest of the known object ids
  double timestamp_s = 0.0;
  friend bool operator==(const GeneralInfo& a, const GeneralInfo& b) {
    return a.source_position_world == b.source_position_world &&
           a.objects_known == b.objects_known && a.objects_digest == b.objects_digest &&
           a.timestamp_s == b.timestamp_s;
  }
};
struct ObjectsQuery {
  friend bool operator==(const ObjectsQuery&, const ObjectsQuery&) = default;
};
struct FoundObject {
  ObjectId id = 0;
  RobotId finder = 0;
  Vec3d location_world = Vec3d::Zero();
  friend bool operator==(const FoundObject& a, const FoundObject& b) {
    return a.id == b.id && a.finder == b.finder && a.location_world == b.location_world;
  }
};
// "A list of object IDs and the locations in which they were found."
struct ObjectsFound {
  std::vector<FoundObject> objects;
  friend bool operator==(const ObjectsFound&, const ObjectsFound&) = default;
};
struct Receipt {
  MessageId acknowledged;
  friend bool operator==(const Receipt&, const Receipt&) = default;
};
struct AppPayload {
  std::vector<std::uint8_t> data;
  friend bool operator==(const AppPayload&, const AppPayload&) = default;
};

using DirectedBody = std::variant<GeneralInfo, ObjectsQuery, ObjectsFound, Receipt, AppPayload>;

// A state update for one destination, carried by two-hop multicopy: hops is 0 on the copy a
// source sends and 1 on the copy a relay forwards; ttl_s is what is left of its life.
struct DirectedMessage {
  MessageId id;  // id.source is the source robot
  RobotId destination = 0;
  std::uint32_t hops = 0;
  double ttl_s = 0.0;
  DirectedBody body;
  friend bool operator==(const DirectedMessage&, const DirectedMessage&) = default;
};

// One version of one item of fleet data (e.g. the voxels of a patch changed since the last
// version); every version matters, each reaches every robot once.
struct FleetItemKey {
  RobotId origin = 0;
  std::uint32_t item = 0;
  std::uint32_t version = 0;
  auto operator<=>(const FleetItemKey&) const = default;
};
struct FleetItem {
  FleetItemKey key;
  std::uint32_t hops = 0;  // links crossed before this one (0 from the origin)
  std::vector<std::uint8_t> payload;
  friend bool operator==(const FleetItem&, const FleetItem&) = default;
};
// The keys a node holds, sent to a peer when it comes into reach, with a request for the
// peer's own (which may not have seen a new connection: TTLs expire on each side alone);
// then, while in reach, the news: keys it came to hold since, so that nobody sends it those.
struct FleetSummary {
  std::vector<FleetItemKey> held;
  bool reply_requested = false;
  std::uint32_t incarnation = 0;        // of the sender: a new one holds only what it lists
  bool news_only = false;               // only the keys the sender came to hold since the last
  std::vector<FleetItemKey> final_hop;  // held keys the sender may not pass on (hop limit)
  friend bool operator==(const FleetSummary&, const FleetSummary&) = default;
};
// The items a node asks one peer for (it lacks them, the peer offered them).
struct FleetRequest {
  std::vector<FleetItemKey> keys;
  friend bool operator==(const FleetRequest&, const FleetRequest&) = default;
};
// A robot's latest position (latest wins, never queued): the sequence orders them.
struct PositionUpdate {
  std::uint64_t sequence = 0;
  std::vector<std::uint8_t> payload;
  friend bool operator==(const PositionUpdate&, const PositionUpdate&) = default;
};

using WireBody = std::variant<Discovery, DiscoveryAck, DirectedMessage, FleetItem, FleetSummary,
                              PositionUpdate, FleetRequest>;

struct WireMessage {
  RobotId sender = 0;
  WireBody body;
  friend bool operator==(const WireMessage&, const WireMessage&) = default;
};

}  // namespace hobos::net
