#pragma once
// HOBOSnet over a simulated radio: the nodes of a fleet in one process, their frames carried
// by a link model (the simulator's, or a test's table) on the caller's simulated clock, so
// that a mission replays exactly for a seed. No sockets, no threads, no wall clock.
//
// The radio of each robot is one transmitter (802.11 is half-duplex): it sends its frames
// one packet after the other, each packet taking 8 * bytes / bandwidth of the link it goes
// on, so that a link never carries more than its bandwidth's bytes per unit of time. Frames
// that fit in one packet (discovery, positions, summaries, requests) go before the packets of
// larger ones (fleet items), so that a large patch never delays a position by more than one
// packet (issue 7: "priorities ... so that large patches never delay positions").
//
//  - Directed frames (the real transport's TCP): a lost packet is sent again, up to
//    max_tries_per_packet times; a frame is lost when its link is down when one of its
//    packets is to go, or a packet fails every try (the connection broke). It arrives
//    latency_s after its last packet.
//  - Broadcasts (the real transport's UDP discovery): sent once at broadcast_bandwidth_bps;
//    each robot in reach receives it if every packet got through to it.
// Packet losses come from the link model's deterministic draws, one counter per direction.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <queue>
#include <string>
#include <vector>

#include "hobos/net/hobosnet_node.h"

namespace hobos::net {

// One direction of a radio link, now.
struct RadioHop {
  bool up = false;
  double bandwidth_bps = 0.0;  // goodput, bits per second; infinity: no limit
  double latency_s = 0.0;      // from the end of a frame's last packet to its arrival
};

// The link model the transport asks (node indices, 0..count-1). Implementations must answer
// the same for the same state and arguments: the transport asks in a deterministic order.
class RadioLinks {
 public:
  virtual ~RadioLinks() = default;
  [[nodiscard]] virtual RadioHop hop(std::size_t from, std::size_t to) const = 0;
  // Whether try `index` (0, 1, ... per direction) of a packet from `from` to `to` gets through.
  [[nodiscard]] virtual bool packetThrough(std::size_t from, std::size_t to,
                                           std::uint64_t index) const = 0;
};

// Every link up, without limit, delay or loss: what an ideal in-process link delivers, through
// the whole protocol.
class IdealRadioLinks final : public RadioLinks {
 public:
  [[nodiscard]] RadioHop hop(std::size_t, std::size_t) const override {
    return {true, std::numeric_limits<double>::infinity(), 0.0};
  }
  [[nodiscard]] bool packetThrough(std::size_t, std::size_t, std::uint64_t) const override {
    return true;
  }
};

struct RadioTransportConfig {
  std::size_t packet_bytes = 1500;  // the MTU: frames travel as packets of at most this
  int max_tries_per_packet = 8;     // link-layer and TCP retries of a directed packet
  // Broadcasts go at the basic rate (802.11a: 6 Mb/s, of which 60% goodput).
  double broadcast_bandwidth_bps = 3.6e6;
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

// What one robot's radio did.
struct RadioTrafficStats {
  std::uint64_t frames_sent = 0;  // handed to the radio (directed and broadcast)
  std::uint64_t bytes_sent = 0;   // of those frames
  std::uint64_t frames_received = 0;
  std::uint64_t bytes_received = 0;
  std::uint64_t frames_lost = 0;     // directed frames that did not arrive (link down or broken)
  std::uint64_t packets_resent = 0;  // tries after a lost packet
  double airtime_s = 0.0;            // the transmitter was busy this long
};

class RadioTransport {
 public:
  // Node i is robot nodes[i].self(); every node's address must be distinct. `links` must
  // outlive the transport. Throws InputError for an invalid config or duplicate addresses.
  RadioTransport(const RadioTransportConfig& config, std::vector<HobosNetNode> nodes,
                 const RadioLinks& links);

  [[nodiscard]] std::size_t size() const { return nodes_.size(); }
  [[nodiscard]] HobosNetNode& node(std::size_t i) { return nodes_[i]; }
  [[nodiscard]] const HobosNetNode& node(std::size_t i) const { return nodes_[i]; }
  [[nodiscard]] const RadioTrafficStats& traffic(std::size_t i) const { return traffic_[i]; }

  // Carries out actions node i returned at now_s (e.g. from broadcastState): frames go to its
  // radio, deliveries to its inbox.
  void handle(std::size_t i, std::vector<NetAction> actions, double now_s);
  // Everything the radios do up to now_s (inclusive): packets sent, frames arriving at their
  // nodes at their arrival times, and what those nodes answer.
  void advanceTo(double now_s);
  // advanceTo(now_s), then ticks every node at now_s (in index order), then advanceTo(now_s)
  // again: on ideal links the whole exchange a tick starts completes at now_s.
  void tick(double now_s);

  // What was delivered to node i's application since the last call (DeliverPayload,
  // DeliverFleetItem, DeliverPosition, ...), in delivery order.
  [[nodiscard]] std::vector<NetAction> takeDelivered(std::size_t i);
  // Frames waiting in node i's radio (not yet sent).
  [[nodiscard]] std::size_t framesWaiting(std::size_t i) const;

 private:
  static constexpr std::size_t kBroadcast = std::numeric_limits<std::size_t>::max();
  struct OutFrame {
    std::size_t to = kBroadcast;
    std::vector<std::uint8_t> frame;
    std::size_t packets_sent = 0;
    std::vector<char> reached;  // broadcasts: which nodes every packet reached so far
  };
  struct Radio {
    std::queue<OutFrame> small, large;  // frames of one packet go first
    bool in_progress_large = false;     // the front large frame has packets on the air
    double free_at_s = -std::numeric_limits<double>::infinity();
    bool transmit_scheduled = false;
  };
  enum class EventKind : std::uint8_t { kTransmit, kArrive };
  struct Event {
    double time_s = 0.0;
    std::uint64_t order = 0;  // FIFO among events of the same time
    EventKind kind = EventKind::kTransmit;
    std::size_t node = 0;  // the transmitter, or the receiver
    std::vector<std::uint8_t> frame;
    friend bool operator>(const Event& a, const Event& b) {
      return a.time_s != b.time_s ? a.time_s > b.time_s : a.order > b.order;
    }
  };

  void enqueue(std::size_t from, std::size_t to, std::vector<std::uint8_t> frame, double now_s);
  void scheduleTransmit(std::size_t i, double now_s);
  void transmitNext(std::size_t i, double now_s);
  void push(Event event);
  [[nodiscard]] std::size_t packetsOf(std::size_t bytes) const;
  [[nodiscard]] std::size_t packetBytes(std::size_t frame_bytes, std::size_t packet) const;

  RadioTransportConfig config_;
  std::vector<HobosNetNode> nodes_;
  const RadioLinks& links_;
  std::map<NetAddress, std::size_t> by_address_;
  std::vector<Radio> radios_;
  std::vector<RadioTrafficStats> traffic_;
  std::vector<std::vector<NetAction>> delivered_;
  std::vector<std::uint64_t> packet_counters_;  // per direction (from * n + to)
  std::vector<Event> events_;                   // a min-heap on (time, order)
  std::uint64_t next_order_ = 0;
};

}  // namespace hobos::net
