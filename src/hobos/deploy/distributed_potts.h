#pragma once
// A distributed Potts model (HOBOS paper, "Area Equalization": the algorithm "could
// potentially be performed in a distributed manner since the decision to flip involves only
// knowledge of neighboring squares in the grid which belong to a neighboring agent"; the
// paper's implementation was centralized, potts_equalizer.h). One node per robot owns its
// region and runs the Gibbs sampler of Eq. (8) under the paper's three constraints on the
// squares of its own region's border; squares change region only through a handshake with
// the neighbour that takes them.
//
// The start. Every node computes the same start from the shared floor plan and seed
// (startDeployment in deployment.h: uniform placement, then region growing, which needs the
// whole plan): node k holds region k of the grown partition. Every square has a version, 0
// at the start, +1 each time it changes region.
//
// The protocol. Node k holds its region R_k as two sets: the squares it has on offer to a
// neighbour, P_k, and the others, C_k = R_k \ P_k. Only k takes a square out of R_k; others
// only add to it. Each round (step()) node k
//   1. sends again every offer unanswered for resend_after_rounds rounds;
//   2. makes one sequential scan of the squares s of C_k (in index order from a random square,
//      wrapping around; sweep() says why) that border another region in its view
//      (constraint 1), while |C_k| > optimal area (constraint 2; less
//      low_temperature_area_slack when smoothing) and |C_k| >= 2. Constraint 3 visits s with
//      probability clamp(d / (far_distance_ratio r_g), min_visit_probability, 1) from R_k's
//      centre of mass and radius of gyration. Eq. (8) draws the new label from the histogram
//      of s's 4-neighbours' labels in k's view (k's offered squares count as their taker's).
//      If the label is another region j (which taker_at_most_optimal and route_to_smaller
//      may rule out, see the config), C_k \ {s} is 4-connected and every square of P_k still
//      borders it, k moves s from C_k to P_k and sends SquareOffer(s, version + 1, |R_k|)
//      to j;
//   3. sends its RegionState (R_k, |P_k|, phase) when it changed, and again every
//      refresh_every_rounds rounds.
// Node j, receiving an offer of s, accepts it if it holds no version of s, s borders C_j
// and (taker_at_most_optimal) |R_j| <= optimal area or |R_j| + 2 <= the giver's |R_k|; then s
// joins C_j with the offer's version. Otherwise it refuses. It replies, and replies
// the same to every copy of the offer (it remembers its decisions until the giver says, in a
// later offer's resolved_below, that it has their replies; older copies are ignored). Node k,
// receiving the reply, drops s from R_k (accepted) or puts it back in C_k (refused).
//
// Why it holds, whatever the delays, losses, duplicates and reordering of messages:
//   - Contiguity. Invariant: C_k is 4-connected and every square of P_k borders C_k. Offers
//     keep it by the check of step 2; a refusal puts back a square that borders C_k; an
//     acceptance removes a square of P_k; a square taken borders C_k. So R_k minus any subset
//     of P_k (whichever offers are accepted, in whatever order) is 4-connected. The fleet's
//     partition gives a square to the holder of its highest version: region k is then C_k
//     plus the squares of P_k not yet taken, one piece at every moment. (A piece transfer,
//     below, is the only offer pending while it is: its group is one piece bordering C_k.)
//   - Constraint 2 at every flip. A flip of the fleet's partition is an acceptance. k offers
//     only while |C_k| > optimal (less the slack), so afterwards |C_k| >= floor(optimal); when
//     an offered square is taken, its region had it and C_k, at least floor(optimal) + 1 >
//     optimal squares (centralized: "larger than the optimal area"). The smallest region never
//     shrinks.
//   - Two neighbours acting at once. Each checks only its own sets, which only it takes
//     from; a taker accepts only a square bordering its C_j, which stays in R_j whatever j's
//     own offers become. Duplicated offers get the remembered decision, so a square is taken
//     at most once per version.
//   - Agreement. A node in kDone makes no more offers; once it also has none pending, its
//     region can only grow. So when a node (itself done, none pending) holds, from every
//     other node, a state that is kDone with no pending offer, and these states and its own
//     region cover every square exactly once, they are the final partition: every node ends
//     with the same one.
//
// Piece transfers (PottsConfig::stall_sweeps_before_piece_transfers; not in the paper, the way
// out of the dead end the centralized sampler documents). Once a node's view has gone that many
// of its high-temperature sweeps with every region's state known and without the smallest
// region growing, a draw at a square s whose removal would cut C_k may, when no offer of k is
// pending, become one offer of s with every piece of C_k \ {s} but the largest (the carried
// squares), provided the taker's latest known area plus the group is smaller than |R_k|. C_k
// becomes the largest piece; the group is connected (through s) and borders it (every piece
// holds a 4-neighbour of s). While the group is on offer k makes no other offer. The taker
// accepts it as one if it holds none of its squares, s borders C_j and |R_j| + |group| <
// the giver's |R_k| in the offer; so the pair's areas draw together and, as k only grows until
// the reply, k ends larger than j was: the smallest region never shrinks. (Constraint 2 holds
// for s only, as in the centralized sampler.)
//
// A node's view (the label of every square) starts as the grown partition and follows its own
// offers and replies and the other nodes' states; it only steers Eq. (8), the routing and the
// skipping of too large takers: the checks above use only the node's own sets.
//
// The schedule. High temperature (small beta) until the areas are nearly equal in the node's
// view (every region's latest state, spread of the areas |R_r| at most
// equalized_area_spread), another node has moved on, or max_high_temperature_sweeps; then
// low_temperature_sweeps sweeps at high beta; then kDone. The Gibbs draws of each node come
// from its own std::mt19937_64, seeded from the seed and the node's region.

#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "hobos/deploy/floor_plan.h"
#include "hobos/deploy/partition.h"
#include "hobos/deploy/potts_equalizer.h"
#include "hobos/deploy/potts_messages.h"
#include "hobos/deploy/region_cut.h"

namespace hobos::deploy {

struct DistributedPottsConfig {
  PottsConfig potts;  // the schedule; each of a node's rounds is one sweep of its border
  // An offer with no reply for this many rounds is sent again (losses; not in the paper).
  int resend_after_rounds = 4;
  // A node's state is sent again, unchanged, every this many rounds (losses).
  int refresh_every_rounds = 8;
  // Not in the paper: a node takes a square only while its region is no larger than the
  // optimal area (plus low_temperature_area_slack when smoothing), or smaller than the
  // giver's by two squares or more (so the giver stays at least as large): constraint 2 seen
  // from the taker. Givers skip regions whose latest state shows them too large to take.
  // Without it (false: the paper's constraints alone), regions above the optimal area trade
  // squares among themselves and the excess reaches the small regions far more slowly than
  // in the centralized scan, where it runs along the scan within a sweep
  // (docs/benchmarks.md).
  bool taker_at_most_optimal = true;
  // Not in the paper: a node does not give a square to a neighbour further than itself, in
  // regions crossed, from a region smaller than the optimal area (in its view: the regions'
  // latest states and where they touch), when it knows of one. The excess goes towards
  // where it is missing instead of wandering (docs/benchmarks.md).
  bool route_to_smaller = true;
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

// Who a message goes to: one region's node, or every other node.
inline constexpr int kEveryNode = -1;

struct OutgoingPottsMessage {
  int to = kEveryNode;
  PottsMessage message;
};

struct DistributedPottsStats {
  int high_temperature_sweeps = 0;
  int low_temperature_sweeps = 0;
  std::int64_t offers_made = 0;  // new offers (not counting resends)
  std::int64_t offers_resent = 0;
  std::int64_t offers_accepted = 0;  // this node's offers that were taken
  std::int64_t offers_refused = 0;
  std::int64_t squares_taken = 0;    // offers of others this node accepted
  std::int64_t offers_declined = 0;  // offers of others this node refused
  std::int64_t states_sent = 0;
  std::int64_t stale_messages = 0;  // old copies ignored (replies, offers, states)
  std::int64_t piece_offers = 0;     // offers that carried cut-off pieces (among offers_made)
  std::int64_t piece_transfers = 0;  // such offers of this node that were taken
  std::int64_t squares_carried = 0;  // the squares those pieces held
};

// How a node holds a square.
enum class SquareHold : std::uint8_t { kNotHeld, kHeld, kOffered };

class DistributedPottsNode {
 public:
  // Node `self` of the start partition's regions (region k's node is k). Throws InputError
  // for an invalid config, a start that does not fit the plan, or `self` not a region.
  DistributedPottsNode(FloorPlan plan, const Partition& start, int self,
                       const DistributedPottsConfig& config, std::uint64_t seed);

  // One round: resends, one sweep (until kDone), this node's state when due.
  [[nodiscard]] std::vector<OutgoingPottsMessage> step();
  // A message from another node; the replies to send. Throws InputError, changing nothing,
  // for a message that cannot be for this node (regions out of range, a square not free,
  // an offer to another node, a reply naming another square than its offer).
  [[nodiscard]] std::vector<OutgoingPottsMessage> receive(const PottsMessage& message);

  [[nodiscard]] const FloorPlan& plan() const { return plan_; }
  [[nodiscard]] int self() const { return self_; }
  [[nodiscard]] int regions() const { return regions_; }
  [[nodiscard]] double optimalArea() const { return optimal_area_; }
  [[nodiscard]] PottsNodePhase phase() const { return phase_; }
  [[nodiscard]] int rounds() const { return round_; }
  [[nodiscard]] SquareHold hold(int square) const {
    return static_cast<SquareHold>(hold_[static_cast<std::size_t>(square)]);
  }
  // The version of a square this node holds.
  [[nodiscard]] std::uint32_t version(int square) const {
    return version_[static_cast<std::size_t>(square)];
  }
  // This node's view of every square's region (kUnclaimed where it does not know).
  [[nodiscard]] const std::vector<int>& view() const { return view_; }
  [[nodiscard]] int area() const { return area_; }                // |R_k|
  [[nodiscard]] int committedArea() const { return committed_; }  // |C_k|
  [[nodiscard]] std::size_t pendingOffers() const { return pending_.size(); }
  [[nodiscard]] const DistributedPottsStats& stats() const { return stats_; }
  // Whether this node knows the final partition (see "Agreement" above), and that partition.
  [[nodiscard]] bool agreed() const { return agreed_.has_value(); }
  [[nodiscard]] const Partition& agreedPartition() const { return *agreed_; }

 private:
  struct Pending {
    int square = 0;
    int taker = 0;
    std::uint32_t version = 0;
    int sent_round = 0;
    std::vector<VersionedSquare> carried;  // a piece transfer's cut-off pieces
  };
  struct Region {
    double sum_x = 0.0, sum_y = 0.0, sum_xx_yy = 0.0;
  };

  void sweep(std::vector<OutgoingPottsMessage>& out);
  [[nodiscard]] bool groupPending() const;
  [[nodiscard]] bool offerWithPieces(int square, int taker, std::vector<VersionedSquare>& carried);
  void updatePieceTransfers();
  void offer(int square, int taker, std::vector<VersionedSquare> carried,
             std::vector<OutgoingPottsMessage>& out);
  [[nodiscard]] bool groupConnected(const SquareOffer& offer) const;
  void updateRouteDistances();
  [[nodiscard]] bool inCommitted(int square) const;
  [[nodiscard]] bool bordersCommitted(int square, int except) const;
  [[nodiscard]] double visitProbability(int square) const;
  void addToRegion(int square, int sign);
  [[nodiscard]] SquareOffer offerMessage(std::uint32_t id, const Pending& p) const;
  [[nodiscard]] std::uint32_t resolvedBelow() const;
  [[nodiscard]] RegionState currentState() const;
  void updatePhase();
  void updateAgreement();
  void validateRegion(int region, const char* what) const;
  void validateSquare(int square, const char* what) const;

  FloorPlan plan_;
  int self_;
  int regions_;
  DistributedPottsConfig config_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  int claimed_ = 0;
  double optimal_area_ = 0.0;

  std::vector<std::uint8_t> hold_;  // SquareHold per square
  std::vector<std::uint32_t> version_;
  int area_ = 0, committed_ = 0;
  Region com_;
  std::vector<int> view_;            // label per square in this node's view (kUnclaimed: not known)
  std::vector<int> route_distance_;  // per region: regions crossed to one below the optimal area
  std::map<std::uint32_t, Pending> pending_;
  std::uint32_t next_offer_ = 1;
  // Per giver: offers below the mark are answered there; decisions on those at or above it.
  std::vector<std::uint32_t> resolved_below_;
  std::map<std::pair<int, std::uint32_t>, bool> decisions_;
  std::vector<std::optional<RegionState>> known_;  // latest state of each other node

  PottsNodePhase phase_ = PottsNodePhase::kHighTemperature;
  int round_ = 0;
  std::uint32_t state_version_ = 0;
  bool state_changed_ = true;
  int state_sent_round_ = 0;
  std::optional<Partition> agreed_;
  DistributedPottsStats stats_;
  // Piece transfers: when the smallest region in view last grew, and whether they are on.
  int smallest_seen_ = 0;
  int smallest_grew_sweep_ = 0;
  bool piece_transfers_on_ = false;

  RegionCutCheck cut_check_;
};

}  // namespace hobos::deploy
