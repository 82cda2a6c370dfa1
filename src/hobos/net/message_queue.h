#pragma once
// The store-carry-forward queue (HOBOS paper, "HOBOSnet": "each node stores a queue of
// messages it is to forward to specific peers if it happens to encounter them. Each message
// also has its own TTL value"; "each message is kept in node queues for a 30 second limit").

#include <cstddef>
#include <map>
#include <vector>

#include "hobos/net/wire_messages.h"

namespace hobos::net {

struct StoredMessage {
  DirectedMessage message;
  double expires_at_s = 0.0;
};

class MessageQueue {
 public:
  explicit MessageQueue(std::size_t capacity) : capacity_(capacity) {}

  // Keeps `message` until now_s + message.ttl_s (its own TTL). False if a message with
  // the same id is already stored (it is not stored twice). When full, the message that
  // would expire first is dropped to make room (counted in evicted()).
  bool store(DirectedMessage message, double now_s);
  // Drops the messages whose TTL has passed; returns how many.
  std::size_t expire(double now_s);
  // Removes and returns the stored messages for which `take(message)` is true, with what is
  // left of their TTL written into message.ttl_s.
  template <typename Predicate>
  std::vector<DirectedMessage> takeIf(Predicate take, double now_s);
  // Removes the stored message with this id, if any.
  void erase(const MessageId& id) { stored_.erase(id); }

  [[nodiscard]] bool contains(const MessageId& id) const { return stored_.contains(id); }
  [[nodiscard]] bool empty() const { return stored_.empty(); }
  [[nodiscard]] std::size_t size() const { return stored_.size(); }
  [[nodiscard]] const std::map<MessageId, StoredMessage>& stored() const { return stored_; }
  [[nodiscard]] std::size_t evicted() const { return evicted_; }

 private:
  std::size_t capacity_;
  std::size_t evicted_ = 0;
  std::map<MessageId, StoredMessage> stored_;
};

template <typename Predicate>
std::vector<DirectedMessage> MessageQueue::takeIf(Predicate take, double now_s) {
  std::vector<DirectedMessage> taken;
  for (auto it = stored_.begin(); it != stored_.end();) {
    if (it->second.expires_at_s > now_s && take(it->second.message)) {
      DirectedMessage message = std::move(it->second.message);
      message.ttl_s = it->second.expires_at_s - now_s;
      taken.push_back(std::move(message));
      it = stored_.erase(it);
    } else {
      ++it;
    }
  }
  return taken;
}

}  // namespace hobos::net
