#pragma once
// Fleet data held by a node (paper 000, Sections IV-B and V-C: patch updates of the changed
// voxels, exploration grid deltas), with per-peer knowledge of what each peer holds. Items
// move on request: a node learns from its peers' summaries and news which items they hold
// and may pass on, asks one peer in reach for each item it lacks, and sends what it is asked
// for. So no item crosses to a robot twice, even from two peers, and an item still reaches
// robots that never meet its origin (a relay passes it on, within the hop limit).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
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

  // ---- what this node tells its peers
  // Every key held (those it may not pass on also listed as final); remembers that `peer`
  // has been told of all of them.
  [[nodiscard]] FleetSummary summaryFor(RobotId peer);
  // The keys this node came to hold since `peer` was last told, except those it holds.
  [[nodiscard]] FleetSummary newsFor(RobotId peer);

  // ---- what peers hold and offer
  // A peer's summary or news: what it holds, and the items it offers that this node lacks
  // become wanted from it. Before a full summary arrives, nothing is asked of the peer. A
  // summary of a new incarnation of the peer replaces what was known of it.
  void applySummary(RobotId peer, const FleetSummary& summary);
  void markHeldBy(RobotId peer, const FleetItemKey& key) { peers_[peer].held.insert(key); }
  // Out of reach: its next full summary is awaited (knowledge is kept).
  void awaitSummary(RobotId peer) { peers_[peer].summary_received = false; }
  [[nodiscard]] bool summaryReceived(RobotId peer) const;
  // Something arrived from `peer`: its outstanding requests are making progress.
  void heardFrom(RobotId peer, double now_s) { peers_[peer].last_item_s = now_s; }

  // ---- requests this node makes
  // For each peer in reach, the wanted keys to ask it for now: those never asked for, and
  // those asked of a peer now out of reach or that sent nothing for timeout_s. The versions
  // of one item go to one peer. The keys are marked as asked.
  [[nodiscard]] std::map<RobotId, std::vector<FleetItemKey>> takeRequests(
      const std::vector<RobotId>& connected, double now_s, double timeout_s);
  [[nodiscard]] std::size_t wanted() const { return wanted_.size(); }

  // ---- requests peers make of this node
  void addRequests(RobotId peer, const std::vector<FleetItemKey>& keys);
  // The next item `peer` asked for that this node holds and may pass on, or nullptr. The
  // caller sends it.
  [[nodiscard]] const FleetItem* nextRequestedBy(RobotId peer);

 private:
  struct PeerKnowledge {
    std::set<FleetItemKey> held;
    std::size_t told = 0;  // the peer was told of every item before it
    bool summary_received = false;
    std::uint32_t incarnation = 0;
    double last_item_s = -1e300;
    std::deque<FleetItemKey> requested;  // what it asked this node for, in order
    std::set<FleetItemKey> requested_set;
  };
  struct Wanted {
    std::set<RobotId> sources;     // peers that offered it
    std::optional<RobotId> asked;  // the peer it was asked of (none yet); robot 0 is a robot
    double asked_s = -1e300;
  };
  [[nodiscard]] bool mayTravel(const FleetItem& item) const {
    return max_hops_ == 0 || item.hops < max_hops_;
  }

  std::uint32_t max_hops_;
  std::vector<FleetItem> items_;  // in the order they were added: versions of an item in order
  std::map<FleetItemKey, std::size_t> index_;
  std::map<RobotId, PeerKnowledge> peers_;
  std::map<FleetItemKey, Wanted> wanted_;
};

}  // namespace hobos::net
