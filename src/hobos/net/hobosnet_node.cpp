#include "hobos/net/hobosnet_node.h"

#include <algorithm>
#include <cassert>
#include <limits>
#include <set>
#include <string>

#include "hobos/core/error.h"
#include "hobos/net/frame_codec.h"

namespace hobos::net {
namespace {

// The directed messages whose source waits for a reply, and resends without one.
bool expectsReply(const DirectedBody& body) {
  return std::holds_alternative<GeneralInfo>(body) || std::holds_alternative<AppPayload>(body) ||
         std::holds_alternative<ObjectsQuery>(body);
}

// Receipts answer general info and application payloads.
bool wantsReceipt(const DirectedBody& body) {
  return std::holds_alternative<GeneralInfo>(body) || std::holds_alternative<AppPayload>(body);
}

NetConfig validated(const NetConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw InputError(error);
  return config;
}

}  // namespace

HobosNetNode::HobosNetNode(const NetConfig& config, RobotId self, NetAddress self_address,
                           FleetAuthKey key)
    : config_(validated(config)),
      self_(self),
      self_address_(std::move(self_address)),
      key_(key),
      peers_(config.connected_ttl_s),
      queue_(config.max_stored_messages),
      fleet_(config.fleet_max_hops),
      // Ids and position sequences of this run come after those of every earlier run.
      next_sequence_((std::uint64_t{config.incarnation} << 32) + 1),
      position_sequence_(std::uint64_t{config.incarnation} << 32) {}

// ---------------------------------------------------------------- events

std::vector<NetAction> HobosNetNode::receiveFrame(std::span<const std::uint8_t> frame,
                                                  double now_s) {
  now_s = advanceClock(now_s);
  Actions out;
  DecodedFrame decoded = decodeFrame(frame, key_, config_.max_frame_bytes);
  if (!decoded.ok()) {
    ++stats_.frames_dropped[static_cast<std::size_t>(decoded.drop)];
    return out;
  }
  WireMessage& message = *decoded.message;
  const RobotId sender = message.sender;
  if (sender == self_) {  // its own broadcast, looped back
    ++stats_.frames_dropped[static_cast<std::size_t>(FrameDrop::kOwnFrame)];
    return out;
  }
  ++stats_.frames_accepted;

  if (const auto* discovery = std::get_if<Discovery>(&message.body)) {
    // "All nodes receiving the discovery message reply back with an acknowledgement"; "both
    // the sender and receiver update their global knowledge and currently connected tables".
    const bool new_contact = peers_.recordContact(sender, discovery->sender_address, now_s);
    sendTo(sender, DiscoveryAck{self_address_}, out);
    if (new_contact) {
      queue_may_move_ = true;
      sendSummary(sender, true, out);
      handAwaitingTo(sender, now_s, out);
    }
  } else if (const auto* ack = std::get_if<DiscoveryAck>(&message.body)) {
    onContact(sender, ack->sender_address, now_s, out);
  } else {
    // Any message exchanged resets the connected TTL (paper, "HOBOSnet").
    onContact(sender, std::nullopt, now_s, out);
    if (auto* directed = std::get_if<DirectedMessage>(&message.body)) {
      receiveDirected(sender, std::move(*directed), now_s, out);
    } else if (auto* item = std::get_if<FleetItem>(&message.body)) {
      fleet_.markHeldBy(sender, item->key);
      fleet_.heardFrom(sender, now_s);
      if (item->hops < std::numeric_limits<std::uint32_t>::max()) ++item->hops;  // this link
      const FleetItemKey key = item->key;
      std::vector<std::uint8_t> payload = item->payload;
      if (key.origin != self_ && fleet_.add(std::move(*item))) {
        ++stats_.fleet_items_received;
        out.push_back(DeliverFleetItem{key, std::move(payload)});
        sendFleetNews(now_s, out);  // at once: the peers in reach may ask this node for it
      } else {
        ++stats_.fleet_duplicates;
      }
    } else if (const auto* summary = std::get_if<FleetSummary>(&message.body)) {
      fleet_.applySummary(sender, *summary);
      if (summary->reply_requested) sendSummary(sender, false, out);
      sendFleetRequests(now_s, out);  // at once, not at the next tick
    } else if (const auto* request = std::get_if<FleetRequest>(&message.body)) {
      fleet_.addRequests(sender, request->keys);
      sendFleetItems(now_s, out);  // with what is left of this tick's budget
    } else if (auto* position = std::get_if<PositionUpdate>(&message.body)) {
      std::uint64_t& latest = position_received_[sender];
      if (position->sequence > latest) {  // latest wins
        latest = position->sequence;
        out.push_back(DeliverPosition{sender, std::move(position->payload)});
      } else {
        ++stats_.positions_stale;
      }
    }
  }
  // Stored messages move only when a robot came into reach or a message was stored.
  if (queue_may_move_) serviceQueue(now_s, out);
  queue_may_move_ = false;
  return out;
}

std::vector<NetAction> HobosNetNode::tick(double now_s) {
  now_s = advanceClock(now_s);
  Actions out;
  for (const RobotId gone : peers_.expire(now_s)) fleet_.awaitSummary(gone);
  stats_.queue_expired += queue_.expire(now_s);
  std::erase_if(delivered_ids_, [&](const auto& entry) {
    return entry.second + config_.seen_id_memory_s <= now_s;
  });
  requestMissingSummaries(now_s, out);
  resendOverdue(now_s, out);
  discoveryTurn(now_s, out);
  serviceQueue(now_s, out);
  // Priorities: control and state updates above, then positions, then fleet items within
  // the budget, so that large items never delay positions.
  sendPositions(now_s, out);
  sendFleetNews(now_s, out);
  sendFleetRequests(now_s, out);
  const double budget = double(config_.tick_budget_bytes);
  fleet_credit_bytes_ = std::min(fleet_credit_bytes_ + budget, budget);
  sendFleetItems(now_s, out);
  return out;
}

std::vector<NetAction> HobosNetNode::sendPayload(RobotId destination,
                                                 std::vector<std::uint8_t> payload, double now_s) {
  assert(destination != self_);
  now_s = advanceClock(now_s);
  Actions out;
  originate(destination, AppPayload{std::move(payload)}, now_s, out);
  return out;
}

std::vector<NetAction> HobosNetNode::broadcastState(const RobotState& state, double now_s) {
  now_s = advanceClock(now_s);
  state_ = state;
  Actions out;
  std::set<RobotId> destinations(config_.fleet_robots.begin(), config_.fleet_robots.end());
  for (const auto& [robot, node] : peers_.known()) destinations.insert(robot);
  destinations.erase(self_);
  for (const RobotId robot : destinations) {
    // The latest state supersedes the one still waiting for this robot.
    for (auto it = awaiting_reply_.begin(); it != awaiting_reply_.end();) {
      if (it->second.message.destination == robot &&
          std::holds_alternative<GeneralInfo>(it->second.message.body)) {
        queue_.erase(it->first);
        it = awaiting_reply_.erase(it);
      } else {
        ++it;
      }
    }
    originate(robot, currentGeneralInfo(), now_s, out);
  }
  return out;
}

bool HobosNetNode::publishFleetItem(std::uint32_t item, std::uint32_t version,
                                    std::vector<std::uint8_t> payload) {
  return fleet_.add(FleetItem{{self_, item, version}, 0, std::move(payload)});
}

void HobosNetNode::setPosition(std::vector<std::uint8_t> payload) {
  position_payload_ = std::move(payload);
  position_set_ = true;
  ++position_sequence_;
}

void HobosNetNode::reportObjectFound(ObjectId id, const Vec3d& location_world) {
  objects_.add(FoundObject{id, self_, location_world});
}

// ---------------------------------------------------------------- helpers

double HobosNetNode::advanceClock(double now_s) {
  last_now_s_ = std::max(last_now_s_, now_s);  // time never goes back
  return last_now_s_;
}

void HobosNetNode::sendTo(RobotId peer, const WireBody& body, Actions& out) {
  const auto address = peers_.addressOf(peer);
  if (!address) return;
  std::vector<std::uint8_t> frame = encodeFrame(WireMessage{self_, body}, key_);
  ++stats_.frames_sent;
  stats_.bytes_sent += frame.size();
  out.push_back(SendFrame{peer, *address, std::move(frame)});
}

void HobosNetNode::broadcast(const WireBody& body, Actions& out) {
  std::vector<std::uint8_t> frame = encodeFrame(WireMessage{self_, body}, key_);
  ++stats_.frames_sent;
  stats_.bytes_sent += frame.size();
  out.push_back(BroadcastDatagram{std::move(frame)});
}

void HobosNetNode::onContact(RobotId peer, const std::optional<NetAddress>& address, double now_s,
                             Actions& out) {
  if (!peers_.recordContact(peer, address, now_s)) return;
  queue_may_move_ = true;
  // Just came into reach: tell it what fleet data this node holds, so that it can ask for
  // what it lacks; it does the same.
  sendSummary(peer, true, out);
  handAwaitingTo(peer, now_s, out);
}

// A destination found (e.g. by the on-demand discovery that a message to it started) gets
// directly what was sent to it through relays and is still unanswered.
void HobosNetNode::handAwaitingTo(RobotId peer, double now_s, Actions& out) {
  for (auto& [id, awaiting] : awaiting_reply_) {
    if (awaiting.message.destination != peer || awaiting.handed_to_destination) continue;
    awaiting.handed_to_destination = true;
    queue_.erase(id);
    DirectedMessage message = awaiting.message;
    message.hops = 0;
    message.ttl_s = std::max(0.0, config_.message_ttl_s - (now_s - awaiting.sent_s));
    sendTo(peer, message, out);
  }
}

void HobosNetNode::sendSummary(RobotId peer, bool reply_requested, Actions& out) {
  if (reply_requested) summary_requested_s_[peer] = last_now_s_;
  FleetSummary summary = fleet_.summaryFor(peer);
  summary.reply_requested = reply_requested;
  summary.incarnation = config_.incarnation;
  sendTo(peer, summary, out);
}

void HobosNetNode::originate(RobotId destination, DirectedBody body, double now_s, Actions& out) {
  DirectedMessage message{
      {self_, next_sequence_++}, destination, 0, config_.message_ttl_s, std::move(body)};
  ++stats_.messages_originated;
  // On-demand discovery: "if (unknown(destination) || destination.ttl < time)".
  if (!peers_.isConnected(destination, now_s)) send_request_to_unreachable_ = true;
  if (expectsReply(message.body))
    awaiting_reply_[message.id] = {message, now_s, peers_.isConnected(destination, now_s)};
  dispatchOwn(std::move(message), now_s, out);
}

// Two-hop multicopy, first hop: "copies a message from the sender to all immediately
// connected nodes"; the destination in reach gets it directly; nobody in reach: stored.
void HobosNetNode::dispatchOwn(DirectedMessage message, double now_s, Actions& out) {
  message.hops = 0;
  if (peers_.isConnected(message.destination, now_s)) {
    sendTo(message.destination, message, out);
    return;
  }
  const std::vector<RobotId> connected = peers_.connected(now_s);
  if (connected.empty()) {
    queue_.store(std::move(message), now_s);
    return;
  }
  for (const RobotId relay : connected) sendTo(relay, message, out);
}

void HobosNetNode::serviceQueue(double now_s, Actions& out) {
  stats_.queue_expired += queue_.expire(now_s);
  if (queue_.empty()) return;
  // Store-carry-forward: whatever waits for a robot now in reach goes to it.
  for (DirectedMessage& message : queue_.takeIf(
           [&](const DirectedMessage& m) { return peers_.isConnected(m.destination, now_s); },
           now_s)) {
    const bool relayed = message.id.source != self_;
    message.hops = relayed ? 1 : 0;  // a relay's copy is the second and last hop
    if (relayed) ++stats_.messages_relayed;
    sendTo(message.destination, message, out);
  }
  // This node's own messages stored while nobody was in reach: copied to the relays now in
  // reach. A relay's stored copies go only to their destination (above).
  if (peers_.connected(now_s).empty()) return;
  for (DirectedMessage& message :
       queue_.takeIf([&](const DirectedMessage& m) { return m.id.source == self_; }, now_s))
    dispatchOwn(std::move(message), now_s, out);
}

void HobosNetNode::requestMissingSummaries(double now_s, Actions& out) {
  for (const RobotId peer : peers_.connected(now_s)) {
    if (fleet_.summaryReceived(peer)) continue;
    const auto asked = summary_requested_s_.find(peer);
    if (asked == summary_requested_s_.end() || now_s - asked->second >= config_.summary_retry_s)
      sendSummary(peer, true, out);
  }
}

// "If an original sender does not receive a reply within 40 seconds it resends the original
// message, likely with updated state information."
void HobosNetNode::resendOverdue(double now_s, Actions& out) {
  std::vector<DirectedMessage> overdue;
  for (auto it = awaiting_reply_.begin(); it != awaiting_reply_.end();) {
    if (now_s - it->second.sent_s >= config_.resend_after_s) {
      overdue.push_back(std::move(it->second.message));
      queue_.erase(it->first);
      it = awaiting_reply_.erase(it);
    } else {
      ++it;
    }
  }
  for (DirectedMessage& message : overdue) {
    ++stats_.resends;
    if (std::holds_alternative<GeneralInfo>(message.body)) {
      message.body = currentGeneralInfo();     // the updated state ...
      message.id = {self_, next_sequence_++};  // ... is a new message
    }
    // Other messages keep their id, so that a destination that had them drops the copy
    // and only answers again.
    message.ttl_s = config_.message_ttl_s;
    if (!peers_.isConnected(message.destination, now_s)) send_request_to_unreachable_ = true;
    awaiting_reply_[message.id] = {message, now_s, peers_.isConnected(message.destination, now_s)};
    dispatchOwn(std::move(message), now_s, out);
  }
}

// The paper's discovery loop, one turn per discovery_interval_s:
//   proactive: if (isempty(global node list) || exist(stored messages)) send discovery
//   on-demand: else if (send message request) and (unknown(destination) ||
//              destination.ttl < time) send discovery
void HobosNetNode::discoveryTurn(double now_s, Actions& out) {
  if (now_s < next_discovery_turn_s_) return;
  next_discovery_turn_s_ = now_s + config_.discovery_interval_s;
  if (peers_.known().empty() || !queue_.empty()) {
    ++stats_.discoveries_proactive;
    broadcast(Discovery{self_address_}, out);
  } else if (send_request_to_unreachable_) {
    ++stats_.discoveries_on_demand;
    broadcast(Discovery{self_address_}, out);
  }
  send_request_to_unreachable_ = false;
}

void HobosNetNode::sendPositions(double now_s, Actions& out) {
  if (!position_set_) return;
  for (const RobotId peer : peers_.connected(now_s)) {
    std::uint64_t& sent = position_sent_[peer];
    if (sent >= position_sequence_) continue;
    sent = position_sequence_;
    const std::size_t before = stats_.bytes_sent;
    sendTo(peer, PositionUpdate{position_sequence_, position_payload_}, out);
    ++stats_.positions_sent;
    stats_.position_bytes_sent += stats_.bytes_sent - before;
    fleet_credit_bytes_ -= double(stats_.bytes_sent - before);  // positions count, never wait
  }
}

// News of the fleet items that came in since a peer in reach was last told: small, sent
// before any item so that two peers rarely send this node the same item.
void HobosNetNode::sendFleetNews(double now_s, Actions& out) {
  for (const RobotId peer : peers_.connected(now_s)) {
    if (!fleet_.summaryReceived(peer)) continue;  // its full summary is still to come
    FleetSummary news = fleet_.newsFor(peer);
    if (news.held.empty()) continue;
    news.incarnation = config_.incarnation;
    sendTo(peer, news, out);
  }
}

// Asks the peers in reach for the items they offered and this node lacks, each item of one
// peer only, again of another when the one asked went out of reach or silent.
void HobosNetNode::sendFleetRequests(double now_s, Actions& out) {
  for (auto& [peer, keys] :
       fleet_.takeRequests(peers_.connected(now_s), now_s, config_.fleet_request_timeout_s)) {
    stats_.fleet_items_requested += keys.size();
    sendTo(peer, FleetRequest{std::move(keys)}, out);
  }
}

// Requested fleet items, round robin over the peers in reach, while the tick's budget lasts
// (refilled at each tick); the excess of an item larger than what is left is taken from the
// next ticks.
void HobosNetNode::sendFleetItems(double now_s, Actions& out) {
  const std::vector<RobotId> connected = peers_.connected(now_s);
  if (connected.empty()) return;
  bool progress = true;
  while (fleet_credit_bytes_ > 0.0 && progress) {
    progress = false;
    for (std::size_t n = 0; n < connected.size() && fleet_credit_bytes_ > 0.0; ++n) {
      const RobotId peer = connected[fleet_round_robin_++ % connected.size()];
      const FleetItem* item = fleet_.nextRequestedBy(peer);
      if (item == nullptr) continue;
      const std::size_t before = stats_.bytes_sent;
      sendTo(peer, *item, out);
      ++stats_.fleet_items_sent;
      stats_.fleet_item_bytes_sent += stats_.bytes_sent - before;
      fleet_credit_bytes_ -= double(stats_.bytes_sent - before);
      progress = true;
    }
  }
}

void HobosNetNode::receiveDirected(RobotId sender, DirectedMessage message, double now_s,
                                   Actions& out) {
  (void)sender;
  if (message.destination == self_) {
    handleForMe(message, now_s, out);
    return;
  }
  // A relay "is then only allowed to forward a message specifically to the destination
  // node": a copy that was relayed already (hop 1) goes no further.
  if (message.hops >= 1) {
    ++stats_.third_hop_refused;
    return;
  }
  message.ttl_s = std::min(message.ttl_s, config_.message_ttl_s);
  if (queue_.store(std::move(message), now_s)) queue_may_move_ = true;  // forwarded when in reach
}

void HobosNetNode::handleForMe(const DirectedMessage& message, double now_s, Actions& out) {
  const RobotId source = message.id.source;
  if (delivered_ids_.contains(message.id)) {
    ++stats_.duplicates_dropped;
    if (wantsReceipt(message.body)) originate(source, Receipt{message.id}, now_s, out);
    return;
  }
  delivered_ids_.emplace(message.id, now_s);
  ++stats_.messages_delivered;
  if (const auto* info = std::get_if<GeneralInfo>(&message.body)) {
    out.push_back(DeliverGeneralInfo{source, *info});
    originate(source, Receipt{message.id}, now_s, out);
    // "If the receiver of the message determines that the sender knows of more objects that
    // have been found it follows up with a query."
    const bool knows_more = info->objects_known > objects_.size();
    const bool knows_other = config_.query_on_object_digest_mismatch &&
                             info->objects_known == objects_.size() &&
                             info->objects_digest != objects_.digest();
    const bool query_pending =
        std::any_of(awaiting_reply_.begin(), awaiting_reply_.end(), [&](const auto& entry) {
          return entry.second.message.destination == source &&
                 std::holds_alternative<ObjectsQuery>(entry.second.message.body);
        });
    if ((knows_more || knows_other) && !query_pending)
      originate(source, ObjectsQuery{}, now_s, out);
  } else if (std::holds_alternative<ObjectsQuery>(message.body)) {
    // "... to which the sender sends out an objects found message".
    originate(source, ObjectsFound{objects_.all()}, now_s, out);
  } else if (const auto* found = std::get_if<ObjectsFound>(&message.body)) {
    for (const FoundObject& object : found->objects)
      if (objects_.add(object)) out.push_back(DeliverFoundObject{object});
    std::erase_if(awaiting_reply_, [&](const auto& entry) {
      return entry.second.message.destination == source &&
             std::holds_alternative<ObjectsQuery>(entry.second.message.body);
    });
  } else if (const auto* receipt = std::get_if<Receipt>(&message.body)) {
    awaiting_reply_.erase(receipt->acknowledged);
  } else if (const auto* app = std::get_if<AppPayload>(&message.body)) {
    out.push_back(DeliverPayload{source, app->data});
    originate(source, Receipt{message.id}, now_s, out);
  }
}

GeneralInfo HobosNetNode::currentGeneralInfo() const {
  return GeneralInfo{state_.position_world, static_cast<std::uint32_t>(objects_.size()),
                     objects_.digest(), state_.timestamp_s};
}

}  // namespace hobos::net
