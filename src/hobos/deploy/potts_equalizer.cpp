#include "hobos/deploy/potts_equalizer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/deploy/potts_conditional.h"
#include "hobos/deploy/region_cut.h"

namespace hobos::deploy {
namespace {

// The sampler's running state: areas and centre-of-mass sums per region, updated per flip.
class PottsSampler {
 public:
  PottsSampler(const FloorPlan& plan, Partition& partition, const PottsConfig& config,
               std::mt19937_64& rng, const PottsFlipObserver& observer)
      : plan_(plan),
        partition_(partition),
        config_(config),
        rng_(rng),
        observer_(observer),
        regions_(static_cast<std::size_t>(partition.regions)) {
    int claimed = 0;
    for (int s = 0; s < plan.size(); ++s) {
      const int l = label(s);
      if (l < 0) continue;
      add(s, l, +1);
      ++claimed;
    }
    // Constraint 2's optimal area: "counting the number of grid squares in the search region
    // and dividing by the number of agents".
    optimal_area_ = partition.regions > 0 ? static_cast<double>(claimed) / partition.regions : 0.0;
  }

  [[nodiscard]] double optimalArea() const { return optimal_area_; }

  [[nodiscard]] int areaSpread() const { return largestArea() - smallestArea(); }
  [[nodiscard]] int smallestArea() const {
    int a = regions_.empty() ? 0 : regions_.front().area;
    for (const Region& r : regions_) a = std::min(a, r.area);
    return a;
  }
  [[nodiscard]] int largestArea() const {
    int a = 0;
    for (const Region& r : regions_) a = std::max(a, r.area);
    return a;
  }

  // One sequential scan over every square (the paper's pseudocode); returns the flips made.
  std::int64_t sweep(double beta, double min_area_exclusive, PottsPhase phase, int sweep_index) {
    std::int64_t flips = 0;
    for (int s = 0; s < plan_.size(); ++s) {
      const int from = label(s);
      if (from < 0) continue;
      // Constraint 2: only squares of a region larger than the optimal area (less the slack).
      if (!(regions_[static_cast<std::size_t>(from)].area > min_area_exclusive)) continue;
      // The histogram of the labels in N(i), the 4-neighbours.
      const NeighbourLabels h = neighbourLabels(plan_, s, from, [&](int n) { return label(n); });
      // Constraint 1: only squares on a border between regions.
      if (!h.border) continue;
      // Constraint 3: squares far from their region's centre of mass are visited more often.
      if (uniform_(rng_) >= visitProbability(s, from)) continue;
      const int to = drawPottsLabel(h, beta, uniform_(rng_));  // Eq. (8)
      if (to == from) continue;
      carried_.clear();
      if (config_.keep_regions_contiguous && wouldCutRegion(s, from) &&
          !(piece_transfers_on_ && cutOffPiecesMayGo(s, from, to)))
        continue;
      PottsFlip flip{phase,
                     sweep_index,
                     s,
                     from,
                     to,
                     regions_[static_cast<std::size_t>(from)].area,
                     regions_[static_cast<std::size_t>(to)].area,
                     optimal_area_,
                     carried_};
      move(s, from, to);
      for (const int c : carried_) move(c, from, to);
      if (!carried_.empty()) {
        ++piece_transfers_;
        squares_carried_ += static_cast<std::int64_t>(carried_.size());
      }
      ++flips;
      if (observer_) observer_(flip, partition_);
    }
    return flips;
  }

  // From now on a flip that cuts its region may carry the cut-off pieces with it.
  void allowPieceTransfers() { piece_transfers_on_ = true; }
  [[nodiscard]] int pieceTransfers() const { return piece_transfers_; }
  [[nodiscard]] std::int64_t squaresCarried() const { return squares_carried_; }

 private:
  struct Region {
    int area = 0;
    double sum_x = 0.0, sum_y = 0.0, sum_xx_yy = 0.0;
  };

  [[nodiscard]] int label(int s) const { return partition_.label[static_cast<std::size_t>(s)]; }

  void move(int s, int from, int to) {
    add(s, from, -1);
    add(s, to, +1);
    partition_.label[static_cast<std::size_t>(s)] = to;
  }

  // PottsConfig::stall_sweeps_before_piece_transfers: whether square s may leave `from` for
  // `to` with every piece of `from` but the largest that it cuts off (kept in carried_).
  [[nodiscard]] bool cutOffPiecesMayGo(int s, int from, int to) {
    const std::vector<std::vector<int>> pieces =
        cut_check_.piecesWithout(plan_, s, [&](int n) { return label(n) == from; });
    std::size_t moved = 1;
    for (std::size_t p = 1; p < pieces.size(); ++p) moved += pieces[p].size();
    // The region joined must end smaller than the region left was (and so the region left
    // larger than the region joined was).
    if (regions_[static_cast<std::size_t>(to)].area + static_cast<int>(moved) >=
        regions_[static_cast<std::size_t>(from)].area)
      return false;
    for (std::size_t p = 1; p < pieces.size(); ++p)
      carried_.insert(carried_.end(), pieces[p].begin(), pieces[p].end());
    return true;
  }

  void add(int s, int l, int sign) {
    Region& r = regions_[static_cast<std::size_t>(l)];
    const double x = plan_.xOf(s);
    const double y = plan_.yOf(s);
    r.area += sign;
    r.sum_x += sign * x;
    r.sum_y += sign * y;
    r.sum_xx_yy += sign * (x * x + y * y);
  }

  // Constraint 3's law: d / (ratio * r_g), clamped to [min_visit_probability, 1].
  [[nodiscard]] double visitProbability(int s, int l) const {
    const Region& r = regions_[static_cast<std::size_t>(l)];
    const double cx = r.sum_x / r.area;
    const double cy = r.sum_y / r.area;
    const double gyration_sq = std::max(0.0, r.sum_xx_yy / r.area - cx * cx - cy * cy);
    const double dx = plan_.xOf(s) - cx;
    const double dy = plan_.yOf(s) - cy;
    const double reference = config_.far_distance_ratio * std::sqrt(gyration_sq);
    if (reference <= 0.0) return 1.0;
    return std::clamp(std::sqrt(dx * dx + dy * dy) / reference, config_.min_visit_probability, 1.0);
  }

  [[nodiscard]] bool holds(int x, int y, int l) const {
    return plan_.isFree(x, y) && label(plan_.index(x, y)) == l;
  }

  // Whether taking square s out of region l leaves l in more than one piece.
  [[nodiscard]] bool wouldCutRegion(int s, int l) {
    return !cut_check_.removalKeepsConnected(plan_, s, [&](int n) { return label(n) == l; });
  }

  const FloorPlan& plan_;
  Partition& partition_;
  const PottsConfig& config_;
  std::mt19937_64& rng_;
  const PottsFlipObserver& observer_;
  std::vector<Region> regions_;
  double optimal_area_ = 0.0;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  RegionCutCheck cut_check_;
  bool piece_transfers_on_ = false;
  std::vector<int> carried_;
  int piece_transfers_ = 0;
  std::int64_t squares_carried_ = 0;
};

}  // namespace

bool PottsConfig::isValid(std::string* error) const {
  auto fail = [error](const char* why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!std::isfinite(high_temperature_beta) || high_temperature_beta < 0.0)
    return fail("high_temperature_beta must be finite and >= 0");
  if (!std::isfinite(low_temperature_beta) || low_temperature_beta < 0.0)
    return fail("low_temperature_beta must be finite and >= 0");
  if (max_high_temperature_sweeps < 0) return fail("max_high_temperature_sweeps must be >= 0");
  if (low_temperature_sweeps < 0) return fail("low_temperature_sweeps must be >= 0");
  if (low_temperature_area_slack < 0) return fail("low_temperature_area_slack must be >= 0");
  if (equalized_area_spread < 0) return fail("equalized_area_spread must be >= 0");
  if (!std::isfinite(far_distance_ratio) || far_distance_ratio <= 0.0)
    return fail("far_distance_ratio must be finite and > 0");
  if (!(min_visit_probability >= 0.0 && min_visit_probability <= 1.0))
    return fail("min_visit_probability must be in [0, 1]");
  return true;
}

PottsStats equalizeAreas(const FloorPlan& plan, Partition& partition, const PottsConfig& config,
                         std::mt19937_64& rng, const PottsFlipObserver& observer) {
  std::string error;
  if (!config.isValid(&error)) throw InputError("Potts config: " + error);
  if (partition.label.size() != static_cast<std::size_t>(plan.size()))
    throw InputError("Potts: the partition has " + std::to_string(partition.label.size()) +
                     " labels for a plan of " + std::to_string(plan.size()) + " squares");
  for (const int l : partition.label)
    if (l >= partition.regions)
      throw InputError("Potts: label " + std::to_string(l) + " but only " +
                       std::to_string(partition.regions) + " regions");
  PottsSampler sampler(plan, partition, config, rng, observer);
  PottsStats stats;
  stats.optimal_area = sampler.optimalArea();
  // High temperature (small beta) until the areas are nearly equal.
  const int stall = config.stall_sweeps_before_piece_transfers;
  if (stall == 0) sampler.allowPieceTransfers();
  int largest_smallest = sampler.smallestArea();
  int largest_smallest_sweep = 0;
  while (sampler.areaSpread() > config.equalized_area_spread &&
         stats.high_temperature_sweeps < config.max_high_temperature_sweeps) {
    stats.high_temperature_flips +=
        sampler.sweep(config.high_temperature_beta, stats.optimal_area,
                      PottsPhase::kHighTemperature, stats.high_temperature_sweeps);
    ++stats.high_temperature_sweeps;
    if (sampler.smallestArea() > largest_smallest) {
      largest_smallest = sampler.smallestArea();
      largest_smallest_sweep = stats.high_temperature_sweeps;
    } else if (stall > 0 && stats.high_temperature_sweeps - largest_smallest_sweep >= stall) {
      sampler.allowPieceTransfers();
    }
  }
  stats.equalized = sampler.areaSpread() <= config.equalized_area_spread;
  // Low temperature (high beta) smooths the borders.
  for (; stats.low_temperature_sweeps < config.low_temperature_sweeps;
       ++stats.low_temperature_sweeps)
    stats.low_temperature_flips += sampler.sweep(
        config.low_temperature_beta, stats.optimal_area - config.low_temperature_area_slack,
        PottsPhase::kLowTemperature, stats.low_temperature_sweeps);
  stats.piece_transfers = sampler.pieceTransfers();
  stats.squares_carried = sampler.squaresCarried();
  return stats;
}

}  // namespace hobos::deploy
