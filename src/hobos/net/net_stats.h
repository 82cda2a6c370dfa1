#pragma once
// Counters of one HOBOSnet node, for tests, logs and benchmarks.

#include <array>
#include <cstddef>
#include <cstdint>

#include "hobos/net/frame_codec.h"

namespace hobos::net {

struct NetStats {
  std::array<std::uint64_t, kFrameDropReasons> frames_dropped{};  // indexed by FrameDrop
  std::uint64_t frames_accepted = 0;
  std::uint64_t frames_sent = 0;  // datagrams and TCP frames
  std::uint64_t bytes_sent = 0;
  std::uint64_t discoveries_proactive = 0;
  std::uint64_t discoveries_on_demand = 0;
  std::uint64_t messages_originated = 0;  // directed messages created here
  std::uint64_t messages_relayed = 0;     // copies forwarded to their destination by this relay
  std::uint64_t messages_delivered = 0;   // directed messages for this node, first copy
  std::uint64_t duplicates_dropped = 0;   // further copies of a delivered message
  std::uint64_t third_hop_refused = 0;    // relayed copies not for this node (two-hop limit)
  std::uint64_t queue_expired = 0;        // stored messages whose TTL ran out
  std::uint64_t resends = 0;              // messages sent again after resend_after_s
  std::uint64_t fleet_items_sent = 0;
  std::uint64_t fleet_item_bytes_sent = 0;  // their frames (within bytes_sent)
  std::uint64_t fleet_items_requested = 0;  // keys asked of peers (again after a timeout)
  std::uint64_t fleet_items_received = 0;   // new items
  std::uint64_t fleet_duplicates = 0;       // items received that were held already
  std::uint64_t positions_sent = 0;
  std::uint64_t position_bytes_sent = 0;  // their frames (within bytes_sent)
  std::uint64_t positions_stale = 0;      // older than the latest one delivered

  [[nodiscard]] std::uint64_t dropped(FrameDrop reason) const {
    return frames_dropped[static_cast<std::size_t>(reason)];
  }
  [[nodiscard]] std::uint64_t droppedTotal() const {
    std::uint64_t total = 0;
    for (const std::uint64_t n : frames_dropped) total += n;
    return total;
  }
};

}  // namespace hobos::net
