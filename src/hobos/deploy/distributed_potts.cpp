#include "hobos/deploy/distributed_potts.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "hobos/core/error.h"
#include "hobos/deploy/potts_conditional.h"

namespace hobos::deploy {
namespace {

std::mt19937_64 nodeRng(std::uint64_t seed, int self) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(self), 0x504F5454u};
  return std::mt19937_64(seq);
}

constexpr auto kHeld = static_cast<std::uint8_t>(SquareHold::kHeld);
constexpr auto kOffered = static_cast<std::uint8_t>(SquareHold::kOffered);
constexpr auto kNotHeld = static_cast<std::uint8_t>(SquareHold::kNotHeld);

}  // namespace

bool DistributedPottsConfig::isValid(std::string* error) const {
  if (!potts.isValid(error)) return false;
  auto fail = [error](const char* why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (resend_after_rounds < 1) return fail("resend_after_rounds must be >= 1");
  if (refresh_every_rounds < 1) return fail("refresh_every_rounds must be >= 1");
  return true;
}

DistributedPottsNode::DistributedPottsNode(FloorPlan plan, const Partition& start, int self,
                                           const DistributedPottsConfig& config, std::uint64_t seed)
    : plan_(std::move(plan)),
      self_(self),
      regions_(start.regions),
      config_(config),
      rng_(nodeRng(seed, self)) {
  std::string error;
  if (!config.isValid(&error)) throw InputError("distributed Potts config: " + error);
  if (start.regions < 1) throw InputError("distributed Potts: the start has no region");
  if (self < 0 || self >= start.regions)
    throw InputError("distributed Potts: node " + std::to_string(self) + " of " +
                     std::to_string(start.regions) + " regions");
  if (start.label.size() != static_cast<std::size_t>(plan_.size()))
    throw InputError("distributed Potts: the start has " + std::to_string(start.label.size()) +
                     " labels for a plan of " + std::to_string(plan_.size()) + " squares");
  const auto n = static_cast<std::size_t>(plan_.size());
  hold_.assign(n, kNotHeld);
  version_.assign(n, 0);
  view_ = start.label;
  for (int s = 0; s < plan_.size(); ++s) {
    const int l = start.label[static_cast<std::size_t>(s)];
    if (plan_.isFree(s) != (l != kUnclaimed) || l < kUnclaimed || l >= regions_)
      throw InputError("distributed Potts: square " + std::to_string(s) + " has label " +
                       std::to_string(l) + (plan_.isFree(s) ? " but is free" : " but is blocked") +
                       " (every free square in one of the regions, no other)");
    if (l == kUnclaimed) continue;
    ++claimed_;
    if (l != self_) continue;
    hold_[static_cast<std::size_t>(s)] = kHeld;
    ++committed_;
    addToRegion(s, +1);
  }
  // Constraint 2's optimal area, as the centralized sampler's: claimed squares / agents.
  optimal_area_ = static_cast<double>(claimed_) / regions_;
  resolved_below_.assign(static_cast<std::size_t>(regions_), 0);
  known_.resize(static_cast<std::size_t>(regions_));
}

bool DistributedPottsNode::inCommitted(int square) const {
  return hold_[static_cast<std::size_t>(square)] == kHeld;
}

bool DistributedPottsNode::bordersCommitted(int square, int except) const {
  bool borders = false;
  plan_.forEachFreeNeighbour(square,
                             [&](int n) { borders = borders || (n != except && inCommitted(n)); });
  return borders;
}

void DistributedPottsNode::addToRegion(int square, int sign) {
  const double x = plan_.xOf(square);
  const double y = plan_.yOf(square);
  com_.sum_x += sign * x;
  com_.sum_y += sign * y;
  com_.sum_xx_yy += sign * (x * x + y * y);
  area_ += sign;
}

// Constraint 3's law (as potts_equalizer.cpp): d / (ratio * r_g) clamped to
// [min_visit_probability, 1], from R_k's centre of mass.
double DistributedPottsNode::visitProbability(int square) const {
  const double cx = com_.sum_x / area_;
  const double cy = com_.sum_y / area_;
  const double gyration_sq = std::max(0.0, com_.sum_xx_yy / area_ - cx * cx - cy * cy);
  const double dx = plan_.xOf(square) - cx;
  const double dy = plan_.yOf(square) - cy;
  const double reference = config_.potts.far_distance_ratio * std::sqrt(gyration_sq);
  if (reference <= 0.0) return 1.0;
  return std::clamp(std::sqrt(dx * dx + dy * dy) / reference, config_.potts.min_visit_probability,
                    1.0);
}

std::uint32_t DistributedPottsNode::resolvedBelow() const {
  return pending_.empty() ? next_offer_ : pending_.begin()->first;
}

SquareOffer DistributedPottsNode::offerMessage(std::uint32_t id, const Pending& p) const {
  return SquareOffer{id,     resolvedBelow(), self_, p.taker, p.square, p.version,
                     static_cast<std::uint32_t>(area_), p.carried};
}

RegionState DistributedPottsNode::currentState() const {
  RegionState s;
  s.region = self_;
  s.state_version = state_version_;
  s.phase = phase_;
  s.pending_offers = static_cast<std::uint32_t>(pending_.size());
  s.sweeps =
      static_cast<std::uint32_t>(stats_.high_temperature_sweeps + stats_.low_temperature_sweeps);
  s.squares.reserve(static_cast<std::size_t>(committed_));
  for (int q = 0; q < plan_.size(); ++q)
    if (hold_[static_cast<std::size_t>(q)] != kNotHeld) s.squares.push_back(q);
  return s;
}

// route_to_smaller's distances, from this node's view: the regions that touch (4-adjacent
// squares) and their areas (latest states; this node's own exactly); a breadth-first search
// from every region below the optimal area. Unreachable or none known: a large number.
void DistributedPottsNode::updateRouteDistances() {
  constexpr int kFar = 1 << 30;
  route_distance_.assign(static_cast<std::size_t>(regions_), kFar);
  std::vector<int> queue;
  for (int r = 0; r < regions_; ++r) {
    const auto& k = known_[static_cast<std::size_t>(r)];
    const double a = r == self_ ? area_
                     : k        ? static_cast<double>(k->squares.size())
                                : optimal_area_;
    if (a < optimal_area_) {
      route_distance_[static_cast<std::size_t>(r)] = 0;
      queue.push_back(r);
    }
  }
  if (queue.empty()) return;
  std::vector<std::vector<char>> touch(static_cast<std::size_t>(regions_),
                                       std::vector<char>(static_cast<std::size_t>(regions_), 0));
  for (int q = 0; q < plan_.size(); ++q) {
    const int a = view_[static_cast<std::size_t>(q)];
    if (a < 0) continue;
    const int x = plan_.xOf(q);
    for (const int n : {x + 1 < plan_.width() ? q + 1 : -1, q + plan_.width()}) {
      if (n < 0 || n >= plan_.size()) continue;
      const int b = view_[static_cast<std::size_t>(n)];
      if (b < 0 || b == a) continue;
      touch[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] = 1;
      touch[static_cast<std::size_t>(b)][static_cast<std::size_t>(a)] = 1;
    }
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int a = queue[head];
    for (int b = 0; b < regions_; ++b) {
      if (!touch[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] ||
          route_distance_[static_cast<std::size_t>(b)] != kFar)
        continue;
      route_distance_[static_cast<std::size_t>(b)] =
          route_distance_[static_cast<std::size_t>(a)] + 1;
      queue.push_back(b);
    }
  }
}

// One sequential scan of this node's border (the paper's pseudocode), making offers.
void DistributedPottsNode::sweep(std::vector<OutgoingPottsMessage>& out) {
  const bool high = phase_ == PottsNodePhase::kHighTemperature;
  const double beta =
      high ? config_.potts.high_temperature_beta : config_.potts.low_temperature_beta;
  const double min_area_exclusive =
      high ? optimal_area_ : optimal_area_ - config_.potts.low_temperature_area_slack;
  const double taker_limit =
      high ? optimal_area_ : optimal_area_ + config_.potts.low_temperature_area_slack;
  // The scan starts at a random square and wraps around: a node's offers are limited by
  // constraint 2 until their replies come, and a scan always from square 0 would spend them
  // on the same stretch of its border, sweep after sweep (the centralized scan gets squares
  // back within the sweep and reaches the whole border).
  if (config_.route_to_smaller) updateRouteDistances();
  const int n = plan_.size();
  const int first = std::uniform_int_distribution<int>(0, n - 1)(rng_);
  for (int k = 0; k < n; ++k) {
    const int s = first + k < n ? first + k : first + k - n;
    if (!inCommitted(s)) continue;
    // Constraint 2: only while the region (its squares not on offer) is larger than the
    // optimal area; and never the last square of C_k.
    if (!(committed_ > min_area_exclusive) || committed_ < 2) break;
    // The histogram of the labels in N(i), the 4-neighbours.
    const NeighbourLabels h =
        neighbourLabels(plan_, s, self_, [&](int n) { return view_[static_cast<std::size_t>(n)]; });
    // Constraint 1: only squares on a border between regions.
    if (!h.border) continue;
    // Constraint 3: squares far from the region's centre of mass are visited more often.
    if (uniform_(rng_) >= visitProbability(s)) continue;
    const int to = drawPottsLabel(h, beta, uniform_(rng_));  // Eq. (8)
    if (to == self_) continue;
    // taker_at_most_optimal: not to a region that its latest state shows too large to take.
    if (config_.taker_at_most_optimal) {
      const auto& known = known_[static_cast<std::size_t>(to)];
      if (known) {
        const auto to_area = static_cast<int>(known->squares.size());
        if (to_area > taker_limit && to_area + 2 > area_) continue;
      }
    }
    // route_to_smaller: only towards a region below the optimal area.
    if (config_.route_to_smaller &&
        route_distance_[static_cast<std::size_t>(to)] >
            route_distance_[static_cast<std::size_t>(self_)] &&
        route_distance_[static_cast<std::size_t>(self_)] < (1 << 30))
      continue;
    // The handshake's invariant: C_k \ {s} one piece, and every square on offer next to it;
    // or, cutting C_k, a piece transfer.
    std::vector<VersionedSquare> carried;
    if (!cut_check_.removalKeepsConnected(plan_, s, [&](int q) { return inCommitted(q); })) {
      if (!offerWithPieces(s, to, carried)) continue;
      offer(s, to, std::move(carried), out);
      return;  // no other offer while the group is pending
    }
    bool pending_attached = true;
    plan_.forEachFreeNeighbour(s, [&](int n) {
      if (hold_[static_cast<std::size_t>(n)] == kOffered)
        pending_attached = pending_attached && bordersCommitted(n, s);
    });
    if (!pending_attached) continue;
    offer(s, to, {}, out);
  }
}

bool DistributedPottsNode::groupPending() const {
  return pending_.size() == 1 && !pending_.begin()->second.carried.empty();
}

// Whether a draw of `taker` at `square`, whose removal cuts C_k, may go as a piece transfer
// (the header's "Piece transfers"), and the squares it carries.
bool DistributedPottsNode::offerWithPieces(int square, int taker,
                                           std::vector<VersionedSquare>& carried) {
  if (!piece_transfers_on_ || !pending_.empty()) return false;
  const std::vector<std::vector<int>> pieces =
      cut_check_.piecesWithout(plan_, square, [&](int q) { return inCommitted(q); });
  std::size_t group = 1;
  for (std::size_t p = 1; p < pieces.size(); ++p) group += pieces[p].size();
  const auto& known = known_[static_cast<std::size_t>(taker)];
  if (known && known->squares.size() + group >= static_cast<std::size_t>(area_)) return false;
  for (std::size_t p = 1; p < pieces.size(); ++p)
    for (const int q : pieces[p])
      carried.push_back({q, version_[static_cast<std::size_t>(q)] + 1});
  return true;
}

void DistributedPottsNode::offer(int square, int taker, std::vector<VersionedSquare> carried,
                                 std::vector<OutgoingPottsMessage>& out) {
  const std::uint32_t id = next_offer_++;
  auto put_on_offer = [&](int q) {
    hold_[static_cast<std::size_t>(q)] = kOffered;
    --committed_;
    view_[static_cast<std::size_t>(q)] = taker;  // in view: as if taken, until refused
  };
  put_on_offer(square);
  for (const VersionedSquare& c : carried) put_on_offer(c.square);
  if (!carried.empty()) ++stats_.piece_offers;
  const auto& p = pending_
                      .emplace(id, Pending{square, taker, version_[static_cast<std::size_t>(square)] + 1,
                                           round_, std::move(carried)})
                      .first->second;
  state_changed_ = true;
  ++stats_.offers_made;
  out.push_back({taker, offerMessage(id, p)});
}

// Piece transfers start once the smallest region in this node's view (every region's state
// known) has not grown for stall_sweeps_before_piece_transfers high-temperature sweeps.
void DistributedPottsNode::updatePieceTransfers() {
  const int stall = config_.potts.stall_sweeps_before_piece_transfers;
  if (piece_transfers_on_ || stall < 0 || phase_ != PottsNodePhase::kHighTemperature) return;
  if (stall == 0) {
    piece_transfers_on_ = true;
    return;
  }
  int smallest = area_;
  for (int r = 0; r < regions_; ++r) {
    if (r == self_) continue;
    const auto& k = known_[static_cast<std::size_t>(r)];
    if (!k) return;
    smallest = std::min(smallest, static_cast<int>(k->squares.size()));
  }
  if (smallest > smallest_seen_) {
    smallest_seen_ = smallest;
    smallest_grew_sweep_ = stats_.high_temperature_sweeps;
  } else if (stats_.high_temperature_sweeps - smallest_grew_sweep_ >= stall) {
    piece_transfers_on_ = true;
  }
}

void DistributedPottsNode::updatePhase() {
  if (phase_ == PottsNodePhase::kHighTemperature) {
    bool move_on = stats_.high_temperature_sweeps >= config_.potts.max_high_temperature_sweeps;
    // Nearly equalized in this node's view, or another node has moved on.
    bool all_known = true;
    int lo = area_, hi = area_;
    for (int r = 0; r < regions_ && !move_on; ++r) {
      if (r == self_) continue;
      const auto& k = known_[static_cast<std::size_t>(r)];
      if (!k) {
        all_known = false;
        continue;
      }
      if (k->phase != PottsNodePhase::kHighTemperature) move_on = true;
      const int a = static_cast<int>(k->squares.size());
      lo = std::min(lo, a);
      hi = std::max(hi, a);
    }
    if (move_on || (all_known && hi - lo <= config_.potts.equalized_area_spread)) {
      phase_ = PottsNodePhase::kLowTemperature;
      state_changed_ = true;
    }
  }
  if (phase_ == PottsNodePhase::kLowTemperature &&
      stats_.low_temperature_sweeps >= config_.potts.low_temperature_sweeps) {
    phase_ = PottsNodePhase::kDone;
    state_changed_ = true;
  }
}

std::vector<OutgoingPottsMessage> DistributedPottsNode::step() {
  std::vector<OutgoingPottsMessage> out;
  ++round_;
  // 1. Offers still unanswered go again.
  for (auto& [id, p] : pending_) {
    if (round_ - p.sent_round < config_.resend_after_rounds) continue;
    p.sent_round = round_;
    ++stats_.offers_resent;
    out.push_back({p.taker, offerMessage(id, p)});
  }
  // 2. One sweep of the border (none while a piece transfer waits for its reply).
  updatePhase();
  if (phase_ != PottsNodePhase::kDone) {
    const bool high = phase_ == PottsNodePhase::kHighTemperature;
    if (!groupPending()) sweep(out);
    ++(high ? stats_.high_temperature_sweeps : stats_.low_temperature_sweeps);
    updatePieceTransfers();
    updatePhase();
  }
  // 3. This node's state, when it changed or is due again.
  if (state_changed_ || round_ - state_sent_round_ >= config_.refresh_every_rounds) {
    if (state_changed_) ++state_version_;
    state_changed_ = false;
    state_sent_round_ = round_;
    ++stats_.states_sent;
    out.push_back({kEveryNode, currentState()});
  }
  updateAgreement();
  return out;
}

void DistributedPottsNode::validateRegion(int region, const char* what) const {
  if (region < 0 || region >= regions_)
    throw InputError("Potts message: " + std::string(what) + " " + std::to_string(region) + " of " +
                     std::to_string(regions_) + " regions");
}

void DistributedPottsNode::validateSquare(int square, const char* what) const {
  if (square < 0 || square >= plan_.size() || !plan_.isFree(square))
    throw InputError("Potts message: " + std::string(what) + " " + std::to_string(square) +
                     " is not a free square of the plan");
}

std::vector<OutgoingPottsMessage> DistributedPottsNode::receive(const PottsMessage& message) {
  std::vector<OutgoingPottsMessage> out;
  if (const auto* o = std::get_if<SquareOffer>(&message)) {
    validateRegion(o->giver, "giver");
    validateRegion(o->taker, "taker");
    validateSquare(o->square, "offered square");
    if (o->taker != self_ || o->giver == self_)
      throw InputError("Potts message: an offer from region " + std::to_string(o->giver) +
                       " to region " + std::to_string(o->taker) + " at node " +
                       std::to_string(self_));
    for (const VersionedSquare& c : o->carried) validateSquare(c.square, "carried square");
    if (!groupConnected(*o))
      throw InputError("Potts message: " + describe(*o) +
                       ": the carried squares are not one piece with the square");
    const auto giver = static_cast<std::size_t>(o->giver);
    if (o->offer < resolved_below_[giver]) {  // answered long ago: the giver knows
      ++stats_.stale_messages;
      return out;
    }
    const auto key = std::make_pair(o->giver, o->offer);
    if (const auto it = decisions_.find(key); it != decisions_.end()) {
      ++stats_.stale_messages;
      out.push_back({o->giver, OfferReply{o->offer, o->giver, self_, o->square, it->second}});
    } else {
      // Take the square if this node holds no version of it and it borders C_j (and, with
      // taker_at_most_optimal, R_j is no larger than the optimal area). A piece transfer: if
      // this node holds none of its squares and ends smaller than the giver was.
      const double taker_limit = optimal_area_ + (phase_ == PottsNodePhase::kHighTemperature
                                                      ? 0.0
                                                      : config_.potts.low_temperature_area_slack);
      const auto group = static_cast<std::int64_t>(1 + o->carried.size());
      bool accept = hold_[static_cast<std::size_t>(o->square)] == kNotHeld &&
                    bordersCommitted(o->square, -1) &&
                    (o->carried.empty()
                         ? !config_.taker_at_most_optimal || area_ <= taker_limit ||
                               static_cast<std::int64_t>(area_) + 2 <= o->giver_area
                         : static_cast<std::int64_t>(area_) + group < o->giver_area);
      for (const VersionedSquare& c : o->carried)
        accept = accept && hold_[static_cast<std::size_t>(c.square)] == kNotHeld;
      if (accept) {
        auto take = [&](int q, std::uint32_t version) {
          const auto qs = static_cast<std::size_t>(q);
          hold_[qs] = kHeld;
          version_[qs] = version;
          ++committed_;
          addToRegion(q, +1);
          view_[qs] = self_;
        };
        take(o->square, o->version);
        for (const VersionedSquare& c : o->carried) take(c.square, c.version);
        state_changed_ = true;
        stats_.squares_taken += group;
      } else {
        ++stats_.offers_declined;
      }
      decisions_.emplace(key, accept);
      out.push_back({o->giver, OfferReply{o->offer, o->giver, self_, o->square, accept}});
    }
    // The decisions the giver no longer needs.
    if (o->resolved_below > resolved_below_[giver]) {
      resolved_below_[giver] = o->resolved_below;
      decisions_.erase(decisions_.lower_bound({o->giver, 0}),
                       decisions_.lower_bound({o->giver, o->resolved_below}));
    }
  } else if (const auto* r = std::get_if<OfferReply>(&message)) {
    validateRegion(r->giver, "giver");
    validateRegion(r->taker, "taker");
    validateSquare(r->square, "square");
    if (r->giver != self_)
      throw InputError("Potts message: a reply to region " + std::to_string(r->giver) +
                       " at node " + std::to_string(self_));
    const auto it = pending_.find(r->offer);
    if (it == pending_.end()) {  // a copy of a reply already handled
      ++stats_.stale_messages;
      return out;
    }
    if (it->second.square != r->square || it->second.taker != r->taker)
      throw InputError("Potts message: the reply to offer " + std::to_string(r->offer) +
                       " names square " + std::to_string(r->square) + " of region " +
                       std::to_string(r->taker) + ", the offer was square " +
                       std::to_string(it->second.square) + " to region " +
                       std::to_string(it->second.taker));
    auto settle = [&](int q) {
      const auto qs = static_cast<std::size_t>(q);
      if (r->accepted) {
        hold_[qs] = kNotHeld;
        addToRegion(q, -1);
        view_[qs] = r->taker;
      } else {
        hold_[qs] = kHeld;
        ++committed_;
        view_[qs] = self_;
      }
    };
    settle(r->square);
    for (const VersionedSquare& c : it->second.carried) settle(c.square);
    ++(r->accepted ? stats_.offers_accepted : stats_.offers_refused);
    if (r->accepted && !it->second.carried.empty()) {
      ++stats_.piece_transfers;
      stats_.squares_carried += static_cast<std::int64_t>(it->second.carried.size());
    }
    pending_.erase(it);
    state_changed_ = true;
  } else {
    const auto& st = std::get<RegionState>(message);
    validateRegion(st.region, "region");
    for (const int q : st.squares) validateSquare(q, "region square");
    if (st.region == self_) {  // this node's own state heard back
      ++stats_.stale_messages;
      return out;
    }
    auto& known = known_[static_cast<std::size_t>(st.region)];
    if (known && known->state_version > st.state_version) {
      ++stats_.stale_messages;
      return out;
    }
    // The view: the region's squares as it states them (this node's own squares aside). A
    // copy of the latest state is applied again: since it came, a reply may have put one of
    // its squares in the view of the region this node gave it to, which had passed it on.
    const bool again = known && known->state_version == st.state_version;
    if (again) ++stats_.stale_messages;
    auto forget = [&](int q) {
      const auto qs = static_cast<std::size_t>(q);
      if (view_[qs] == st.region && hold_[qs] == kNotHeld) view_[qs] = kUnclaimed;
    };
    if (known) {
      for (const int q : known->squares) forget(q);
    } else {  // the start's labels
      for (int q = 0; q < plan_.size(); ++q) forget(q);
    }
    for (const int q : st.squares)
      if (hold_[static_cast<std::size_t>(q)] == kNotHeld)
        view_[static_cast<std::size_t>(q)] = st.region;
    if (!again) known = st;
  }
  updateAgreement();
  return out;
}

// Whether an offer's square and carried squares, all distinct, are one 4-connected piece.
bool DistributedPottsNode::groupConnected(const SquareOffer& offer) const {
  if (offer.carried.empty()) return true;
  std::vector<int> group{offer.square};
  for (const VersionedSquare& c : offer.carried) group.push_back(c.square);
  std::sort(group.begin(), group.end());
  if (std::adjacent_find(group.begin(), group.end()) != group.end()) return false;
  std::vector<char> seen(group.size(), 0);
  // Marks q reached; false if q is not in the group or was reached before.
  auto reach = [&](int q) {
    const auto it = std::lower_bound(group.begin(), group.end(), q);
    if (it == group.end() || *it != q) return false;
    char& m = seen[static_cast<std::size_t>(it - group.begin())];
    return m == 0 && (m = 1) == 1;
  };
  std::vector<int> reached{offer.square};
  reach(offer.square);
  for (std::size_t head = 0; head < reached.size(); ++head)
    plan_.forEachFreeNeighbour(reached[head], [&](int n) {
      if (reach(n)) reached.push_back(n);
    });
  return reached.size() == group.size();
}

void DistributedPottsNode::updateAgreement() {
  if (agreed_ || phase_ != PottsNodePhase::kDone || !pending_.empty()) return;
  for (int r = 0; r < regions_; ++r) {
    if (r == self_) continue;
    const auto& k = known_[static_cast<std::size_t>(r)];
    if (!k || k->phase != PottsNodePhase::kDone || k->pending_offers != 0) return;
  }
  // The states and this node's region must cover every claimed square exactly once.
  Partition p;
  p.regions = regions_;
  p.label.assign(static_cast<std::size_t>(plan_.size()), kUnclaimed);
  int covered = 0;
  for (int q = 0; q < plan_.size(); ++q)
    if (inCommitted(q)) {
      p.label[static_cast<std::size_t>(q)] = self_;
      ++covered;
    }
  for (int r = 0; r < regions_; ++r) {
    if (r == self_) continue;
    for (const int q : known_[static_cast<std::size_t>(r)]->squares) {
      int& l = p.label[static_cast<std::size_t>(q)];
      if (l != kUnclaimed) return;  // claimed twice: a state is not the latest
      l = r;
      ++covered;
    }
  }
  if (covered != claimed_) return;
  agreed_ = std::move(p);
}

}  // namespace hobos::deploy
