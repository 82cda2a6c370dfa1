#include "hobos/net/fleet_store.h"

#include <algorithm>

namespace hobos::net {

bool FleetStore::add(FleetItem item) {
  if (index_.contains(item.key)) return false;
  index_.emplace(item.key, items_.size());
  items_.push_back(std::move(item));
  return true;
}

FleetSummary FleetStore::summaryFor(RobotId peer) {
  FleetSummary summary;
  summary.held.reserve(index_.size());
  for (const auto& [key, at] : index_) summary.held.push_back(key);
  peers_[peer].told = items_.size();
  return summary;
}

std::vector<FleetItemKey> FleetStore::newsFor(RobotId peer, RobotId self) {
  PeerKnowledge& knowledge = peers_[peer];
  std::vector<FleetItemKey> news;
  for (; knowledge.told < items_.size(); ++knowledge.told) {
    const FleetItemKey& key = items_[knowledge.told].key;
    if (key.origin != self && !knowledge.held.contains(key)) news.push_back(key);
  }
  return news;
}

void FleetStore::applySummary(RobotId peer, const FleetSummary& summary) {
  PeerKnowledge& knowledge = peers_[peer];
  if (knowledge.incarnation != summary.incarnation) {  // restarted: it lost what it held
    const std::size_t told = knowledge.told;
    knowledge = PeerKnowledge{};
    knowledge.told = told;
    knowledge.incarnation = summary.incarnation;
  }
  knowledge.held.insert(summary.held.begin(), summary.held.end());  // else knowledge only grows
  for (const FleetItemKey& key : summary.held) knowledge.unconfirmed.erase(key);
  if (!summary.news_only) knowledge.summary_received = true;
}

std::size_t FleetStore::requeueUnconfirmed(RobotId peer, double now_s, double timeout_s) {
  PeerKnowledge& knowledge = peers_[peer];
  std::size_t due = 0;
  for (auto it = knowledge.unconfirmed.begin(); it != knowledge.unconfirmed.end();) {
    if (now_s - it->second < timeout_s) {
      ++it;
      continue;
    }
    knowledge.held.erase(it->first);
    knowledge.cursor = std::min(knowledge.cursor, index_.at(it->first));
    it = knowledge.unconfirmed.erase(it);
    ++due;
  }
  return due;
}

bool FleetStore::summaryReceived(RobotId peer) const {
  const auto it = peers_.find(peer);
  return it != peers_.end() && it->second.summary_received;
}

const FleetItem* FleetStore::nextFor(RobotId peer) {
  PeerKnowledge& knowledge = peers_[peer];
  if (!knowledge.summary_received) return nullptr;
  for (; knowledge.cursor < items_.size(); ++knowledge.cursor) {
    const FleetItem& item = items_[knowledge.cursor];
    if (item.key.origin != peer && mayTravel(item) && !knowledge.held.contains(item.key))
      return &item;
  }
  return nullptr;
}

}  // namespace hobos::net
