#pragma once
// One robot's HOBOSnet node (HOBOS paper, "Communication Over Sparse Mobile Ad Hoc
// Peer-to-Peer Networks") as a sans-IO state machine: no sockets, no threads, no clock.
// Each event (a frame received, a tick, a request of the application) takes the caller's
// time in seconds and returns the actions to carry out: frames to send, data to deliver.
// The caller ticks it regularly (e.g. at 10 Hz); transports wrap it (transports/).

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <vector>

#include "hobos/core/ids.h"
#include "hobos/core/types.h"
#include "hobos/net/fleet_auth_key.h"
#include "hobos/net/fleet_store.h"
#include "hobos/net/found_objects.h"
#include "hobos/net/message_queue.h"
#include "hobos/net/net_actions.h"
#include "hobos/net/net_config.h"
#include "hobos/net/net_stats.h"
#include "hobos/net/peer_tables.h"

namespace hobos::net {

// What a robot tells the fleet in its general info, besides its found objects.
struct RobotState {
  Vec3d position_world = Vec3d::Zero();
  double timestamp_s = 0.0;
};

class HobosNetNode {
 public:
  // Throws InputError if `config` is not valid (with NetConfig::isValid's message).
  HobosNetNode(const NetConfig& config, RobotId self, NetAddress self_address, FleetAuthKey key);

  // A frame from a UDP datagram or a TCP stream. Bad frames are dropped and counted.
  [[nodiscard]] std::vector<NetAction> receiveFrame(std::span<const std::uint8_t> frame,
                                                    double now_s);
  // Timers: TTLs, resends, the discovery loop, positions and fleet items within the budget.
  [[nodiscard]] std::vector<NetAction> tick(double now_s);
  // Application data for one robot, carried by two-hop multicopy and resent until received.
  [[nodiscard]] std::vector<NetAction> sendPayload(RobotId destination,
                                                   std::vector<std::uint8_t> payload, double now_s);
  // General info to every robot of config.fleet_robots and every robot ever contacted (the
  // previous one still waiting for each is superseded).
  [[nodiscard]] std::vector<NetAction> broadcastState(const RobotState& state, double now_s);

  // Fleet data of this robot, offered to every peer in reach and sent to those that ask for
  // it (within the tick budget). False if this (item, version) was published before.
  bool publishFleetItem(std::uint32_t item, std::uint32_t version,
                        std::vector<std::uint8_t> payload);
  // This robot's latest position, sent at the next tick to connected peers; never queued.
  void setPosition(std::vector<std::uint8_t> payload);
  // An object this robot found (counted in its next general info).
  void reportObjectFound(ObjectId id, const Vec3d& location_world);

  [[nodiscard]] RobotId self() const { return self_; }
  [[nodiscard]] const NetAddress& address() const { return self_address_; }
  [[nodiscard]] const NetConfig& config() const { return config_; }
  [[nodiscard]] const PeerTables& peers() const { return peers_; }
  [[nodiscard]] const MessageQueue& queue() const { return queue_; }
  [[nodiscard]] const FleetStore& fleet() const { return fleet_; }
  [[nodiscard]] const FoundObjects& objects() const { return objects_; }
  [[nodiscard]] const NetStats& stats() const { return stats_; }
  // Directed messages sent and awaiting their reply.
  [[nodiscard]] std::size_t awaitingReply() const { return awaiting_reply_.size(); }

 private:
  using Actions = std::vector<NetAction>;
  struct AwaitingReply {
    DirectedMessage message;
    double sent_s = 0.0;
    bool handed_to_destination = false;
  };

  double advanceClock(double now_s);
  void sendTo(RobotId peer, const WireBody& body, Actions& out);
  void broadcast(const WireBody& body, Actions& out);
  void onContact(RobotId peer, const std::optional<NetAddress>& address, double now_s,
                 Actions& out);
  void sendSummary(RobotId peer, bool reply_requested, Actions& out);
  void handAwaitingTo(RobotId peer, double now_s, Actions& out);
  void originate(RobotId destination, DirectedBody body, double now_s, Actions& out);
  void dispatchOwn(DirectedMessage message, double now_s, Actions& out);
  void serviceQueue(double now_s, Actions& out);
  void requestMissingSummaries(double now_s, Actions& out);
  void resendOverdue(double now_s, Actions& out);
  void discoveryTurn(double now_s, Actions& out);
  void sendPositions(double now_s, Actions& out);
  void sendFleetNews(double now_s, Actions& out);
  void sendFleetRequests(double now_s, Actions& out);
  void sendFleetItems(double now_s, Actions& out);
  void receiveDirected(RobotId sender, DirectedMessage message, double now_s, Actions& out);
  void handleForMe(const DirectedMessage& message, double now_s, Actions& out);
  [[nodiscard]] GeneralInfo currentGeneralInfo() const;

  NetConfig config_;
  RobotId self_;
  NetAddress self_address_;
  FleetAuthKey key_;

  PeerTables peers_;
  MessageQueue queue_;
  FleetStore fleet_;
  FoundObjects objects_;
  NetStats stats_;

  double last_now_s_ = 0.0;
  std::uint64_t next_sequence_;
  std::map<MessageId, AwaitingReply> awaiting_reply_;
  std::map<MessageId, double> delivered_ids_;  // id -> when first delivered
  RobotState state_;
  double next_discovery_turn_s_ = -1e300;
  bool send_request_to_unreachable_ = false;  // since the last discovery turn
  bool queue_may_move_ = false;               // in the frame being received
  bool position_set_ = false;
  std::vector<std::uint8_t> position_payload_;
  std::uint64_t position_sequence_;
  std::map<RobotId, std::uint64_t> position_sent_;      // latest sequence sent to each peer
  std::map<RobotId, std::uint64_t> position_received_;  // latest sequence delivered per robot
  std::map<RobotId, double> summary_requested_s_;       // when each peer was last asked
  double fleet_credit_bytes_ = 0.0;
  std::size_t fleet_round_robin_ = 0;
};

}  // namespace hobos::net
