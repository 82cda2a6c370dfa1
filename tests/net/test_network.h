#pragma once
// A small in-process HOBOSnet network for tests: a vector of nodes, a link predicate that
// says who hears whom at time t, and the routing of every action the nodes return. Time is
// the caller's (a fake clock); nothing sleeps. Node i is robot i + 1.

#include <cmath>
#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "hobos/net/hobosnet_node.h"
#include "net/test_key.h"

namespace hobos::net::testing {

inline NetAddress testAddress(std::size_t index) {
  return {"10.0.0." + std::to_string(index + 1), 47471};
}

struct Inbox {
  std::vector<DeliverPayload> payloads;
  std::vector<DeliverGeneralInfo> infos;
  std::vector<DeliverFoundObject> objects;
  std::vector<DeliverFleetItem> items;
  std::vector<DeliverPosition> positions;
};

class TestNetwork {
 public:
  using LinkPredicate = std::function<bool(std::size_t from, std::size_t to, double t_s)>;
  // What the application of node i does before each of its ticks (e.g. broadcastState).
  using Application = std::function<std::vector<NetAction>(std::size_t i, double t_s)>;

  TestNetwork(std::size_t count, const NetConfig& config, LinkPredicate link)
      : link_(std::move(link)), inboxes_(count) {
    for (std::size_t i = 0; i < count; ++i) {
      nodes_.emplace_back(config, RobotId(i + 1), testAddress(i), testKey());
      by_address_[testAddress(i)] = i;
    }
  }

  [[nodiscard]] HobosNetNode& node(std::size_t i) { return nodes_[i]; }
  // Node i's robot restarts: a new node with `config` (e.g. a new incarnation), same address.
  void restart(std::size_t i, const NetConfig& config) {
    nodes_[i] = HobosNetNode(config, RobotId(i + 1), testAddress(i), testKey());
    inboxes_[i] = Inbox{};
  }
  [[nodiscard]] const Inbox& inbox(std::size_t i) const { return inboxes_[i]; }
  [[nodiscard]] std::size_t size() const { return nodes_.size(); }
  [[nodiscard]] std::size_t framesLost() const { return frames_lost_; }

  void setApplication(Application app) { app_ = std::move(app); }

  // Ticks every node at t_s (after its application) and routes what follows until the
  // network is quiet.
  void tick(double t_s) {
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      if (app_) route(i, app_(i, t_s), t_s);
      route(i, nodes_[i].tick(t_s), t_s);
    }
  }
  // Ticks every dt_s from `from_s` up to and including `to_s`.
  void run(double from_s, double to_s, double dt_s) {
    const auto steps = static_cast<long>((to_s - from_s) / dt_s + 0.5);
    for (long k = 0; k <= steps; ++k) tick(from_s + double(k) * dt_s);
  }

  // Carries out `actions` of node `from` at t_s: frames to those who hear it, deliveries to
  // its inbox; frames sent by receivers in turn are carried out too (FIFO).
  void route(std::size_t from, std::vector<NetAction> actions, double t_s) {
    std::deque<std::pair<std::size_t, NetAction>> pending;
    for (NetAction& a : actions) pending.emplace_back(from, std::move(a));
    while (!pending.empty()) {
      auto [sender, action] = std::move(pending.front());
      pending.pop_front();
      auto deliver = [&](std::size_t to, const std::vector<std::uint8_t>& frame) {
        for (NetAction& a : nodes_[to].receiveFrame(frame, t_s))
          pending.emplace_back(to, std::move(a));
      };
      if (auto* b = std::get_if<BroadcastDatagram>(&action)) {
        for (std::size_t to = 0; to < nodes_.size(); ++to) {
          if (to == sender) {
            deliver(to, b->frame);  // UDP broadcasts loop back to their sender
          } else if (link_(sender, to, t_s)) {
            deliver(to, b->frame);
          }
        }
      } else if (auto* s = std::get_if<SendFrame>(&action)) {
        const auto it = by_address_.find(s->to);
        if (it != by_address_.end() && link_(sender, it->second, t_s)) {
          deliver(it->second, s->frame);
        } else {
          ++frames_lost_;
        }
      } else {
        record(sender, std::move(action));
      }
    }
  }

 private:
  void record(std::size_t at, NetAction action) {
    Inbox& inbox = inboxes_[at];
    if (auto* p = std::get_if<DeliverPayload>(&action)) inbox.payloads.push_back(std::move(*p));
    if (auto* g = std::get_if<DeliverGeneralInfo>(&action)) inbox.infos.push_back(*g);
    if (auto* o = std::get_if<DeliverFoundObject>(&action)) inbox.objects.push_back(*o);
    if (auto* f = std::get_if<DeliverFleetItem>(&action)) inbox.items.push_back(std::move(*f));
    if (auto* q = std::get_if<DeliverPosition>(&action)) inbox.positions.push_back(std::move(*q));
  }

  LinkPredicate link_;
  Application app_;
  std::vector<HobosNetNode> nodes_;
  std::vector<Inbox> inboxes_;
  std::map<NetAddress, std::size_t> by_address_;
  std::size_t frames_lost_ = 0;
};

// Links as a set of unordered pairs that hear each other, at all times.
inline TestNetwork::LinkPredicate pairs(std::vector<std::pair<std::size_t, std::size_t>> links) {
  return [links = std::move(links)](std::size_t a, std::size_t b, double) {
    for (const auto& [x, y] : links)
      if ((x == a && y == b) || (x == b && y == a)) return true;
    return false;
  };
}

// Links between `a` and `b` during [from_s, to_s).
inline TestNetwork::LinkPredicate during(std::size_t a, std::size_t b, double from_s, double to_s) {
  return [=](std::size_t x, std::size_t y, double t_s) {
    return ((x == a && y == b) || (x == b && y == a)) && t_s >= from_s && t_s < to_s;
  };
}

inline TestNetwork::LinkPredicate anyOf(std::vector<TestNetwork::LinkPredicate> links) {
  return [links = std::move(links)](std::size_t a, std::size_t b, double t_s) {
    for (const auto& link : links)
      if (link(a, b, t_s)) return true;
    return false;
  };
}

// The application of a robot as the mapping paper runs it: its position at every tick
// (control rate) and its state to the fleet every `state_period_s`.
inline TestNetwork::Application positionsAndState(TestNetwork& net, double state_period_s) {
  return [&net, state_period_s](std::size_t i, double t_s) {
    HobosNetNode& node = net.node(i);
    node.setPosition({std::uint8_t(i), std::uint8_t(int(t_s * 10) & 0xFF)});
    const double phase = std::fmod(t_s, state_period_s);
    if (phase < 1e-9 || state_period_s - phase < 1e-9)
      return node.broadcastState({Vec3d(double(i), 0.0, 0.0), t_s}, t_s);
    return std::vector<NetAction>{};
  };
}

}  // namespace hobos::net::testing
