#include "hobos/net/transport/radio_transport.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>

#include "hobos/core/error.h"

namespace hobos::net {

bool RadioTransportConfig::isValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error != nullptr) *error = "RadioTransportConfig: " + why;
    return false;
  };
  if (packet_bytes < 64) return fail("packet_bytes must be >= 64");
  if (max_tries_per_packet < 1) return fail("max_tries_per_packet must be >= 1");
  if (!(broadcast_bandwidth_bps > 0.0)) return fail("broadcast_bandwidth_bps must be > 0");
  return true;
}

RadioTransport::RadioTransport(const RadioTransportConfig& config, std::vector<HobosNetNode> nodes,
                               const RadioLinks& links)
    : config_(config),
      nodes_(std::move(nodes)),
      links_(links),
      radios_(nodes_.size()),
      traffic_(nodes_.size()),
      delivered_(nodes_.size()),
      packet_counters_(nodes_.size() * nodes_.size(), 0) {
  std::string error;
  if (!config.isValid(&error)) throw InputError(error);
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    if (!by_address_.emplace(nodes_[i].address(), i).second)
      throw InputError(
          "radio transport: nodes " + std::to_string(by_address_[nodes_[i].address()]) + " and " +
          std::to_string(i) + " have the same address " + toString(nodes_[i].address()));
}

void RadioTransport::handle(std::size_t i, std::vector<NetAction> actions, double now_s) {
  for (NetAction& action : actions) {
    if (auto* broadcast = std::get_if<BroadcastDatagram>(&action)) {
      enqueue(i, kBroadcast, std::move(broadcast->frame), now_s);
    } else if (auto* send = std::get_if<SendFrame>(&action)) {
      const auto to = by_address_.find(send->to);
      if (to == by_address_.end() || to->second == i) {
        ++traffic_[i].frames_lost;  // nobody listens there
        continue;
      }
      enqueue(i, to->second, std::move(send->frame), now_s);
    } else {
      delivered_[i].push_back(std::move(action));
    }
  }
}

void RadioTransport::advanceTo(double now_s) {
  while (!events_.empty() && events_.front().time_s <= now_s) {
    std::pop_heap(events_.begin(), events_.end(), std::greater<>{});
    Event event = std::move(events_.back());
    events_.pop_back();
    if (event.kind == EventKind::kTransmit) {
      transmitNext(event.node, event.time_s);
    } else {
      RadioTrafficStats& traffic = traffic_[event.node];
      ++traffic.frames_received;
      traffic.bytes_received += event.frame.size();
      handle(event.node, nodes_[event.node].receiveFrame(event.frame, event.time_s), event.time_s);
    }
  }
}

void RadioTransport::tick(double now_s) {
  advanceTo(now_s);
  for (std::size_t i = 0; i < nodes_.size(); ++i) handle(i, nodes_[i].tick(now_s), now_s);
  advanceTo(now_s);
}

std::vector<NetAction> RadioTransport::takeDelivered(std::size_t i) {
  std::vector<NetAction> out;
  out.swap(delivered_[i]);
  return out;
}

std::size_t RadioTransport::framesWaiting(std::size_t i) const {
  return radios_[i].small.size() + radios_[i].large.size();
}

void RadioTransport::enqueue(std::size_t from, std::size_t to, std::vector<std::uint8_t> frame,
                             double now_s) {
  RadioTrafficStats& traffic = traffic_[from];
  ++traffic.frames_sent;
  traffic.bytes_sent += frame.size();
  OutFrame out{to, std::move(frame), 0, {}};
  if (to == kBroadcast) out.reached.assign(nodes_.size(), 1);
  Radio& radio = radios_[from];
  (out.frame.size() <= config_.packet_bytes ? radio.small : radio.large).push(std::move(out));
  scheduleTransmit(from, now_s);
}

void RadioTransport::scheduleTransmit(std::size_t i, double now_s) {
  Radio& radio = radios_[i];
  if (radio.transmit_scheduled || (radio.small.empty() && radio.large.empty())) return;
  radio.transmit_scheduled = true;
  push(Event{std::max(now_s, radio.free_at_s), 0, EventKind::kTransmit, i, {}});
}

std::size_t RadioTransport::packetsOf(std::size_t bytes) const {
  return std::max<std::size_t>(1, (bytes + config_.packet_bytes - 1) / config_.packet_bytes);
}

std::size_t RadioTransport::packetBytes(std::size_t frame_bytes, std::size_t packet) const {
  return std::min(config_.packet_bytes, frame_bytes - packet * config_.packet_bytes);
}

// One packet of the frame at the head of node i's radio, the small frames first.
void RadioTransport::transmitNext(std::size_t i, double now_s) {
  Radio& radio = radios_[i];
  radio.transmit_scheduled = false;
  std::queue<OutFrame>& queue = radio.small.empty() ? radio.large : radio.small;
  assert(!queue.empty());
  OutFrame& out = queue.front();
  RadioTrafficStats& traffic = traffic_[i];
  const std::size_t n = nodes_.size();
  const std::size_t bytes = packetBytes(out.frame.size(), out.packets_sent);
  double airtime_s = 0.0;
  bool lost = false;
  if (out.to == kBroadcast) {
    // Once, at the rate every robot in reach can decode.
    double bandwidth_bps = config_.broadcast_bandwidth_bps;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const RadioHop hop = links_.hop(i, j);
      if (hop.up) bandwidth_bps = std::min(bandwidth_bps, hop.bandwidth_bps);
    }
    airtime_s = 8.0 * double(bytes) / bandwidth_bps;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || !out.reached[j]) continue;
      out.reached[j] =
          links_.hop(i, j).up && links_.packetThrough(i, j, packet_counters_[i * n + j]++);
    }
    out.reached[i] = 0;
  } else {
    const RadioHop hop = links_.hop(i, out.to);
    if (!hop.up) {
      lost = true;  // no connection
    } else {
      std::uint64_t& counter = packet_counters_[i * n + out.to];
      lost = true;
      for (int tries = 0; tries < config_.max_tries_per_packet; ++tries) {
        if (tries > 0) ++traffic.packets_resent;
        airtime_s += 8.0 * double(bytes) / hop.bandwidth_bps;
        if (links_.packetThrough(i, out.to, counter++)) {
          lost = false;
          break;
        }
      }
    }
  }
  const double done_s = now_s + airtime_s;
  traffic.airtime_s += airtime_s;
  radio.free_at_s = done_s;
  if (lost) {
    ++traffic.frames_lost;
    queue.pop();
  } else if (++out.packets_sent == packetsOf(out.frame.size())) {
    if (out.to == kBroadcast) {
      for (std::size_t j = 0; j < n; ++j)
        if (out.reached[j])
          push(Event{done_s + links_.hop(i, j).latency_s, 0, EventKind::kArrive, j, out.frame});
    } else {
      push(Event{done_s + links_.hop(i, out.to).latency_s, 0, EventKind::kArrive, out.to,
                 std::move(out.frame)});
    }
    queue.pop();
  }
  scheduleTransmit(i, done_s);
}

void RadioTransport::push(Event event) {
  event.order = next_order_++;
  events_.push_back(std::move(event));
  std::push_heap(events_.begin(), events_.end(), std::greater<>{});
}

}  // namespace hobos::net
