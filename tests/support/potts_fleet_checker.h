#pragma once
// The fleet's partition of the distributed Potts model (deploy/distributed_potts.h), followed
// delivery by delivery in a shadow copy: a square changes region only when an offer about it
// is taken (the taker then holds the square's highest version). At each flip: constraint 2
// (the region left was larger than the optimal area) or, for a piece transfer, the pair's areas
// drawing together; constraint 1 (the offered square joins a region next to it); the smallest
// region never shrinking; both regions one 4-connected piece.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "hobos/deploy/distributed_potts.h"
#include "hobos/deploy/floor_plan.h"
#include "hobos/deploy/in_process_potts.h"
#include "hobos/deploy/partition.h"
#include "hobos/deploy/potts_messages.h"

namespace hobos::test {

// Whether region l is one 4-connected piece (a breadth-first search inside it).
inline bool regionConnected(const deploy::FloorPlan& plan, const std::vector<int>& label, int l) {
  int first = -1, area = 0;
  for (int q = 0; q < plan.size(); ++q)
    if (label[static_cast<std::size_t>(q)] == l) {
      if (first < 0) first = q;
      ++area;
    }
  if (first < 0) return false;
  std::vector<char> seen(label.size(), 0);
  std::vector<int> queue{first};
  seen[static_cast<std::size_t>(first)] = 1;
  for (std::size_t head = 0; head < queue.size(); ++head)
    plan.forEachFreeNeighbour(queue[head], [&](int n) {
      if (seen[static_cast<std::size_t>(n)] || label[static_cast<std::size_t>(n)] != l) return;
      seen[static_cast<std::size_t>(n)] = 1;
      queue.push_back(n);
    });
  return static_cast<int>(queue.size()) == area;
}

class PottsFleetChecker {
 public:
  PottsFleetChecker(const deploy::FloorPlan& plan, const deploy::Partition& start) : plan_(plan) {
    labels_ = start.label;
    areas_ = start.areas();
    min_area_ = *std::min_element(areas_.begin(), areas_.end());
    optimal_area_ = static_cast<double>(plan.freeCount()) / start.regions;
  }

  // For runInProcessPotts's observer; ASSERTs (check HasFatalFailure after it).
  void check(const std::vector<deploy::DistributedPottsNode>& nodes,
             const deploy::PottsMessage* delivered) {
    using deploy::describe;
    if (delivered == nullptr) {
      // After every round: the whole fleet's partition is the shadow's, without ties.
      int ties = 0;
      const deploy::Partition now = deploy::fleetPartition(nodes, &ties);
      ASSERT_EQ(ties, 0);
      ASSERT_EQ(now.label, labels_) << "round " << nodes.front().rounds();
      return;
    }
    std::vector<int> group;
    if (const auto* o = std::get_if<deploy::SquareOffer>(delivered)) {
      group.push_back(o->square);
      for (const deploy::VersionedSquare& c : o->carried) group.push_back(c.square);
    }
    if (const auto* r = std::get_if<deploy::OfferReply>(delivered)) group.push_back(r->square);
    if (group.empty()) return;
    // The holders of the squares' highest versions, from every node. A copy of an offer
    // answered long ago changes none; an offer taken moves its whole group, from one region.
    std::vector<int> holders;
    bool moved = false;
    for (const int square : group) {
      holders.push_back(highestVersionHolder(nodes, square));
      ASSERT_NE(holders.back(), deploy::kUnclaimed) << "square " << square << " " << describe(*delivered);
      moved = moved || holders.back() != labels_[static_cast<std::size_t>(square)];
    }
    if (!moved) return;
    const int from = labels_[static_cast<std::size_t>(group.front())];
    const int holder = holders.front();
    for (std::size_t k = 0; k < group.size(); ++k) {
      ASSERT_EQ(labels_[static_cast<std::size_t>(group[k])], from) << describe(*delivered);
      ASSERT_EQ(holders[k], holder) << "square " << group[k] << " " << describe(*delivered);
    }
    ++flips_;
    const auto n = static_cast<int>(group.size());
    if (n == 1) {
      // Constraint 2 at the flip: the region it left was larger than the optimal area.
      ASSERT_GT(areas_[static_cast<std::size_t>(from)], optimal_area_) << describe(*delivered);
    } else {
      // A piece transfer: the region joined ends smaller than the region left was.
      ASSERT_LT(areas_[static_cast<std::size_t>(holder)] + n, areas_[static_cast<std::size_t>(from)])
          << describe(*delivered);
      ++piece_transfers_;
    }
    // Constraint 1: the square joins a region next to it.
    bool next_to_new_region = false;
    plan_.forEachFreeNeighbour(group.front(), [&](int q) {
      next_to_new_region = next_to_new_region || labels_[static_cast<std::size_t>(q)] == holder;
    });
    ASSERT_TRUE(next_to_new_region) << describe(*delivered);
    for (const int square : group) labels_[static_cast<std::size_t>(square)] = holder;
    areas_[static_cast<std::size_t>(from)] -= n;
    areas_[static_cast<std::size_t>(holder)] += n;
    // The smallest region never shrinks.
    const int min_now = *std::min_element(areas_.begin(), areas_.end());
    ASSERT_GE(min_now, min_area_);
    min_area_ = min_now;
    ASSERT_TRUE(regionConnected(plan_, labels_, from)) << "flip " << flips_;
    ASSERT_TRUE(regionConnected(plan_, labels_, holder)) << "flip " << flips_;
  }

  [[nodiscard]] const std::vector<int>& labels() const { return labels_; }
  [[nodiscard]] long flips() const { return flips_; }
  [[nodiscard]] long pieceTransfers() const { return piece_transfers_; }

 private:
  // The node holding the square's highest version (kUnclaimed if none, or a tie).
  static int highestVersionHolder(const std::vector<deploy::DistributedPottsNode>& nodes,
                                  int square) {
    std::int64_t best = -1;
    int holder = deploy::kUnclaimed, holders_of_best = 0;
    for (const deploy::DistributedPottsNode& node : nodes) {
      if (node.hold(square) == deploy::SquareHold::kNotHeld) continue;
      const auto v = static_cast<std::int64_t>(node.version(square));
      if (v > best) {
        best = v;
        holder = node.self();
        holders_of_best = 1;
      } else if (v == best) {
        ++holders_of_best;
      }
    }
    return holders_of_best == 1 ? holder : deploy::kUnclaimed;
  }

  const deploy::FloorPlan& plan_;
  std::vector<int> labels_;
  std::vector<int> areas_;
  int min_area_ = 0;
  double optimal_area_ = 0.0;
  long flips_ = 0;
  long piece_transfers_ = 0;
};

// The channel of the fleet tests: 1-3 rounds of delay (so messages overtake each other), 10%
// lost, 10% duplicated, and every message lost for 5 rounds early on.
inline deploy::ExchangeChannel unreliableChannel(std::uint64_t seed) {
  deploy::ExchangeChannel c;
  c.min_delay_rounds = 1;
  c.max_delay_rounds = 3;
  c.loss = 0.1;
  c.duplication = 0.1;
  c.outage_first_round = 10;
  c.outage_rounds = 5;
  c.seed = seed;
  return c;
}

}  // namespace hobos::test
