#include "hobos/net/message_queue.h"

#include <algorithm>

namespace hobos::net {

bool MessageQueue::store(DirectedMessage message, double now_s) {
  const MessageId id = message.id;
  if (stored_.contains(id)) return false;
  if (stored_.size() >= capacity_) {
    const auto first_to_expire = std::min_element(
        stored_.begin(), stored_.end(),
        [](const auto& a, const auto& b) { return a.second.expires_at_s < b.second.expires_at_s; });
    stored_.erase(first_to_expire);
    ++evicted_;
  }
  const double expires_at_s = now_s + message.ttl_s;
  stored_.emplace(id, StoredMessage{std::move(message), expires_at_s});
  return true;
}

std::size_t MessageQueue::expire(double now_s) {
  return std::erase_if(stored_,
                       [&](const auto& entry) { return entry.second.expires_at_s <= now_s; });
}

}  // namespace hobos::net
