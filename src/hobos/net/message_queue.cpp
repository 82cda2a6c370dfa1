#include "hobos/net/message_queue.h"

namespace hobos::net {

bool MessageQueue::store(DirectedMessage message, double now_s) {
  const MessageId id = message.id;
  const double expires_at_s = now_s + message.ttl_s;
  return stored_.try_emplace(id, StoredMessage{std::move(message), expires_at_s}).second;
}

std::size_t MessageQueue::expire(double now_s) {
  return std::erase_if(stored_,
                       [&](const auto& entry) { return entry.second.expires_at_s <= now_s; });
}

}  // namespace hobos::net
