#pragma once
// Fleet data held by a node (paper 000, Sections IV-B and V-C: patch updates of the changed
// voxels, exploration grid deltas), with per-peer knowledge of what each peer already holds,
// so that no item is sent twice to a peer and an item still reaches robots that never meet
// its origin (a relay passes it on, within the hop limit).

#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "hobos/net/wire_messages.h"

namespace hobos::net {

class FleetStore {
 public:
  // max_hops: links an item may cross from its origin (0: no limit).
  explicit FleetStore(std::uint32_t max_hops) : max_hops_(max_hops) {}

  // Holds `item` (own or received); false if it was already held (a duplicate).
  bool add(FleetItem item);
  [[nodiscard]] bool holds(const FleetItemKey& key) const { return index_.contains(key); }
  [[nodiscard]] std::size_t size() const { return items_.size(); }
  // Every key held; remembers that `peer` is told of all of them (for news()).
  [[nodiscard]] FleetSummary summaryFor(RobotId peer);
  // The keys this node came to hold since `peer` was last told (by summaryFor or news),
  // other than its own items and those the peer holds: so that the peer does not send them
  // here too.
  [[nodiscard]] std::vector<FleetItemKey> newsFor(RobotId peer, RobotId self);

  // What `peer` holds: an item it sent or was sent, or its summary (which also allows
  // sending it items: before its summary arrives nothing is sent to it). A summary of a new
  // incarnation of the peer replaces what was known of it.
  void markHeldBy(RobotId peer, const FleetItemKey& key) {
    PeerKnowledge& knowledge = peers_[peer];
    knowledge.held.insert(key);
    knowledge.unconfirmed.erase(key);
  }
  // Sent to `peer` at now_s: held by it unless it does not confirm (its news or summary)
  // within the timeout of requeueUnconfirmed (the frame was lost with the connection).
  void markSent(RobotId peer, const FleetItemKey& key, double now_s) {
    PeerKnowledge& knowledge = peers_[peer];
    knowledge.held.insert(key);
    knowledge.unconfirmed[key] = now_s;
  }
  // Items sent to `peer` before now_s - timeout_s and not confirmed become due again;
  // returns how many.
  std::size_t requeueUnconfirmed(RobotId peer, double now_s, double timeout_s);
  void applySummary(RobotId peer, const FleetSummary& summary);
  // Out of reach: its next summary is awaited before sending it more (knowledge is kept).
  void awaitSummary(RobotId peer) { peers_[peer].summary_received = false; }
  [[nodiscard]] bool summaryReceived(RobotId peer) const;

  // The oldest held item that `peer` lacks and that may cross one more link, or nullptr.
  // The caller sends it and calls markHeldBy.
  [[nodiscard]] const FleetItem* nextFor(RobotId peer);

 private:
  struct PeerKnowledge {
    std::set<FleetItemKey> held;
    std::size_t cursor = 0;  // every item before it is held by the peer or may not travel
    std::size_t told = 0;    // the peer was told of every item before it
    std::map<FleetItemKey, double> unconfirmed;  // sent to the peer, when
    bool summary_received = false;
    std::uint32_t incarnation = 0;
  };
  [[nodiscard]] bool mayTravel(const FleetItem& item) const {
    return max_hops_ == 0 || item.hops < max_hops_;
  }

  std::uint32_t max_hops_;
  std::vector<FleetItem> items_;  // in the order they were added: versions of an item in order
  std::map<FleetItemKey, std::size_t> index_;
  std::map<RobotId, PeerKnowledge> peers_;
};

}  // namespace hobos::net
