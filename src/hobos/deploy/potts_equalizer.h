#pragma once
// Area equalization by the Potts model (HOBOS paper, "Area Equalization", Eq. 8):
//   p(x_i) = 1/Z exp(beta * sum_{x_j in N(x_i)} 1[x_i = x_j]),
// sampled by a sequential-scan Gibbs sampler under the paper's three constraints:
//   1. only squares on the border between regions change label;
//   2. a square changes label only if its region is larger than the optimal area (claimed
//      squares / agents);
//   3. squares further from their region's centre of mass are updated more often.
// The schedule: many sweeps at high temperature (small beta) until the areas are nearly
// equal, then smoothing sweeps at low temperature (high beta).
//
// The paper gives neither the betas, the sweep counts nor the law of constraint 3; the
// defaults below are this project's and say so.

#include <cstdint>
#include <functional>
#include <random>
#include <span>
#include <string>

#include "hobos/deploy/floor_plan.h"
#include "hobos/deploy/partition.h"

namespace hobos::deploy {

struct PottsConfig {
  // High temperature ("small beta"; paper gives no value) and at most this many sweeps
  // ("many times"; paper gives no count). Small against the low temperature's beta; 0.5
  // equalizes as well but leaves rougher borders (docs/benchmarks.md).
  double high_temperature_beta = 1.0;
  int max_high_temperature_sweeps = 4000;
  // The areas count as "nearly equalized", ending the high-temperature phase, when the largest
  // and the smallest region differ by at most this many squares (not in the paper). 1 is the
  // least possible when the claimed squares are not a multiple of the agents.
  int equalized_area_spread = 1;
  // Low temperature ("high beta"; paper gives no value) and its sweep count (not in the paper).
  double low_temperature_beta = 4.0;
  int low_temperature_sweeps = 50;
  // Not in the paper: during smoothing, constraint 2 lets a square leave a region larger than
  // the optimal area minus this many squares. 0 is the paper's constraint; with it, areas that
  // are exactly equal (an optimal area that is a whole number) can no longer change and the
  // smoothing does nothing.
  int low_temperature_area_slack = 0;
  // Constraint 3 (paper gives no law): a border square at distance d from its region's centre
  // of mass is visited in a sweep with probability
  //   clamp(d / (far_distance_ratio * r_g), min_visit_probability, 1),
  // r_g being the region's radius of gyration.
  double far_distance_ratio = 1.0;
  double min_visit_probability = 0.1;
  // A flip that would cut its region in two is not made. The paper is silent: its constraints
  // "try to make the covered regions contiguous"; this keeps them so.
  bool keep_regions_contiguous = true;
  // Not in the paper: the way out of a dead end. A region that passes a bottleneck as a strip
  // one square wide (a room's wall from door to door) shuts in the region beside it, which can
  // then grow only by cutting the strip, a flip the contiguity rule forbids. Once the
  // high-temperature phase has gone this many sweeps without the smallest region growing, such a
  // flip is made with the pieces it cuts off: the square and every piece of its region but the
  // largest join the region drawn, provided that the region joined ends smaller than the region
  // left was. The two areas draw together (the region left ends larger than the region joined
  // was, so the smallest region never shrinks), but the region left may end below the optimal
  // area: constraint 2 holds for the square drawn only. Negative: never (the paper's sampler);
  // 0: from the first sweep. The distributed sampler makes them as one offer (distributed_potts.h).
  int stall_sweeps_before_piece_transfers = 100;

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

enum class PottsPhase : std::uint8_t { kHighTemperature, kLowTemperature };

// One label change, reported to an observer after it is made.
struct PottsFlip {
  PottsPhase phase = PottsPhase::kHighTemperature;
  int sweep = 0;   // within the phase
  int square = 0;  // row-major index
  int from = 0;    // the region it left
  int to = 0;      // the region it joined
  int from_area_before = 0;
  int to_area_before = 0;
  double optimal_area = 0.0;
  // The squares cut off from `from` that joined `to` with `square` (a piece transfer, see
  // PottsConfig::stall_sweeps_before_piece_transfers); empty for a flip of one square.
  std::span<const int> carried;
};

// Called after every flip with the partition as it is after the flip.
using PottsFlipObserver = std::function<void(const PottsFlip&, const Partition&)>;

struct PottsStats {
  double optimal_area = 0.0;
  int high_temperature_sweeps = 0;
  int low_temperature_sweeps = 0;
  std::int64_t high_temperature_flips = 0;
  std::int64_t low_temperature_flips = 0;
  bool equalized = false;  // the high-temperature phase reached equalized_area_spread
  int piece_transfers = 0;         // flips that carried cut-off pieces with them
  std::int64_t squares_carried = 0;  // squares those pieces held
};

// Runs the schedule on `partition` (its regions 4-contiguous if keep_regions_contiguous is to
// hold; squares with kUnclaimed keep it). Throws InputError for an invalid config.
PottsStats equalizeAreas(const FloorPlan& plan, Partition& partition, const PottsConfig& config,
                         std::mt19937_64& rng, const PottsFlipObserver& observer = {});

}  // namespace hobos::deploy
