#include "hobos/net/fleet_store.h"

#include <algorithm>

namespace hobos::net {

bool FleetStore::add(FleetItem item) {
  if (index_.contains(item.key)) return false;
  wanted_.erase(item.key);
  index_.emplace(item.key, items_.size());
  items_.push_back(std::move(item));
  return true;
}

FleetSummary FleetStore::summaryFor(RobotId peer) {
  FleetSummary summary;
  summary.held.reserve(index_.size());
  for (const auto& [key, at] : index_) {
    summary.held.push_back(key);
    if (!mayTravel(items_[at])) summary.final_hop.push_back(key);
  }
  peers_[peer].told = items_.size();
  return summary;
}

FleetSummary FleetStore::newsFor(RobotId peer) {
  PeerKnowledge& knowledge = peers_[peer];
  FleetSummary news;
  news.news_only = true;
  for (; knowledge.told < items_.size(); ++knowledge.told) {
    const FleetItem& item = items_[knowledge.told];
    if (knowledge.held.contains(item.key)) continue;
    news.held.push_back(item.key);
    if (!mayTravel(item)) news.final_hop.push_back(item.key);
  }
  return news;
}

void FleetStore::applySummary(RobotId peer, const FleetSummary& summary) {
  PeerKnowledge& knowledge = peers_[peer];
  if (knowledge.incarnation != summary.incarnation) {  // restarted: it lost what it held
    knowledge.held.clear();
    knowledge.requested.clear();
    knowledge.requested_set.clear();
    knowledge.told = 0;
    knowledge.incarnation = summary.incarnation;
  }
  knowledge.held.insert(summary.held.begin(), summary.held.end());  // else knowledge only grows
  if (!summary.news_only) knowledge.summary_received = true;
  const std::set<FleetItemKey> final_hop(summary.final_hop.begin(), summary.final_hop.end());
  for (const FleetItemKey& key : summary.held)
    if (!holds(key) && !final_hop.contains(key)) wanted_[key].sources.insert(peer);
}

bool FleetStore::summaryReceived(RobotId peer) const {
  const auto it = peers_.find(peer);
  return it != peers_.end() && it->second.summary_received;
}

std::map<RobotId, std::vector<FleetItemKey>> FleetStore::takeRequests(
    const std::vector<RobotId>& connected, double now_s, double timeout_s) {
  std::map<RobotId, std::vector<FleetItemKey>> requests;
  const std::set<RobotId> in_reach(connected.begin(), connected.end());
  auto stalled = [&](const Wanted& w) {
    if (!w.asked || !in_reach.contains(*w.asked)) return true;
    const PeerKnowledge& source = peers_[*w.asked];
    return now_s - std::max(w.asked_s, source.last_item_s) >= timeout_s;
  };
  std::optional<RobotId> group_source;  // the versions of one item go to one peer
  FleetItemKey group{};
  for (auto& [key, w] : wanted_) {
    const bool same_group = key.origin == group.origin && key.item == group.item;
    if (!same_group) group_source.reset();
    group = key;
    if (!stalled(w)) {
      group_source = w.asked;
      continue;
    }
    std::optional<RobotId> source;
    if (same_group && group_source && w.sources.contains(*group_source) &&
        peers_[*group_source].summary_received) {
      source = group_source;
    } else {
      // The peer in reach with the fewest keys asked of it in this round, preferring one
      // not asked before for this key.
      std::size_t fewest = SIZE_MAX;
      for (const RobotId peer : w.sources) {
        if (!in_reach.contains(peer) || !peers_[peer].summary_received) continue;
        const std::size_t load = requests[peer].size() + (peer == w.asked ? 1000000 : 0);
        if (load < fewest) {
          fewest = load;
          source = peer;
        }
      }
    }
    if (!source) continue;
    requests[*source].push_back(key);
    w.asked = source;
    w.asked_s = now_s;
    group_source = source;
  }
  std::erase_if(requests, [](const auto& entry) { return entry.second.empty(); });
  return requests;
}

void FleetStore::addRequests(RobotId peer, const std::vector<FleetItemKey>& keys) {
  PeerKnowledge& knowledge = peers_[peer];
  for (const FleetItemKey& key : keys) {
    knowledge.held.erase(key);  // it says it lacks it (a copy sent before was lost)
    if (knowledge.requested_set.insert(key).second) knowledge.requested.push_back(key);
  }
}

const FleetItem* FleetStore::nextRequestedBy(RobotId peer) {
  PeerKnowledge& knowledge = peers_[peer];
  while (!knowledge.requested.empty()) {
    const FleetItemKey key = knowledge.requested.front();
    knowledge.requested.pop_front();
    knowledge.requested_set.erase(key);
    const auto at = index_.find(key);
    if (at == index_.end() || !mayTravel(items_[at->second])) continue;
    knowledge.held.insert(key);
    return &items_[at->second];
  }
  return nullptr;
}

}  // namespace hobos::net
