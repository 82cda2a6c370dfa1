// The Potts-model area equalization (Eq. 8): the paper's three constraints and contiguity
// checked at every flip against brute-force recomputations; every region contiguous, every
// square claimed and the imbalance bounded on the paper's two maps for 2..50 agents; the
// result against the grown start and the geodesic Voronoi baseline.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/deploy/connectivity.h"
#include "hobos/deploy/deployment.h"
#include "hobos/deploy/geodesic_voronoi.h"
#include "hobos/deploy/paper_floor_plans.h"
#include "hobos/deploy/partition_metrics.h"
#include "hobos/deploy/potts_equalizer.h"

namespace hobos::deploy {
namespace {

FloorPlan paperMap(const std::string& name) {
  return name == "U" ? uShapedFloorPlan() : floorPlanWithHoles();
}

// Whether region l of the labels is one 4-connected piece (breadth-first search).
bool regionConnected(const FloorPlan& plan, const std::vector<int>& label, int l) {
  Partition p;
  p.regions = l + 1;
  p.label = label;
  return countRegionPieces(plan, p)[static_cast<std::size_t>(l)] == 1;
}

// Distance of square s from the centre of mass of region l, over the region's radius of
// gyration, computed from scratch.
double distanceOverGyration(const FloorPlan& plan, const std::vector<int>& label, int l, int s) {
  double n = 0, sx = 0, sy = 0, sq = 0;
  for (int q = 0; q < plan.size(); ++q) {
    if (label[static_cast<std::size_t>(q)] != l) continue;
    const double x = plan.xOf(q), y = plan.yOf(q);
    n += 1;
    sx += x;
    sy += y;
    sq += x * x + y * y;
  }
  const double cx = sx / n, cy = sy / n;
  const double rg = std::sqrt(std::max(1e-12, sq / n - cx * cx - cy * cy));
  return std::hypot(plan.xOf(s) - cx, plan.yOf(s) - cy) / rg;
}

// Checks every flip against a shadow copy of the labels that the test keeps itself.
class ConstraintChecker {
 public:
  ConstraintChecker(const FloorPlan& plan, const Partition& start) : plan_(plan) {
    labels_ = start.label;
    areas_ = start.areas();
    min_area_ = *std::min_element(areas_.begin(), areas_.end());
  }

  void check(const PottsFlip& flip, const Partition& after) {
    ++flips_;
    const auto s = static_cast<std::size_t>(flip.square);
    ASSERT_EQ(labels_[s], flip.from) << "flip " << flips_;
    ASSERT_NE(flip.from, flip.to);
    // The reported areas are the true ones.
    ASSERT_EQ(areas_[static_cast<std::size_t>(flip.from)], flip.from_area_before);
    ASSERT_EQ(areas_[static_cast<std::size_t>(flip.to)], flip.to_area_before);
    // Constraint 2: the square leaves a region larger than the optimal area, so the region
    // keeps at least floor(optimal area) squares and the smallest region never shrinks (a
    // piece transfer, below, may take the region left lower).
    const int moved = 1 + static_cast<int>(flip.carried.size());
    ASSERT_GT(flip.from_area_before, flip.optimal_area) << "flip " << flips_;
    if (moved == 1) {
      ASSERT_GE(flip.from_area_before - 1, static_cast<int>(std::floor(flip.optimal_area)));
    }
    // Constraint 1: a border square, next to the region it joins.
    bool next_to_new_region = false;
    plan_.forEachFreeNeighbour(flip.square, [&](int n) {
      next_to_new_region = next_to_new_region || labels_[static_cast<std::size_t>(n)] == flip.to;
    });
    ASSERT_TRUE(next_to_new_region) << "flip " << flips_;
    if (flip.phase == PottsPhase::kHighTemperature)
      far_ratio_sum_ += distanceOverGyration(plan_, labels_, flip.from, flip.square);
    // Apply it to the shadow copy: the partition changed in these squares only.
    labels_[s] = flip.to;
    for (const int c : flip.carried) {
      ASSERT_EQ(labels_[static_cast<std::size_t>(c)], flip.from) << "flip " << flips_;
      labels_[static_cast<std::size_t>(c)] = flip.to;
    }
    if (!flip.carried.empty()) {
      ++transfers_;
      // The pair's squared deviation from the optimal area falls: the region joined stays
      // smaller than the region left was.
      ASSERT_LT(flip.to_area_before + moved, flip.from_area_before) << "flip " << flips_;
    }
    areas_[static_cast<std::size_t>(flip.from)] -= moved;
    areas_[static_cast<std::size_t>(flip.to)] += moved;
    ASSERT_EQ(after.label, labels_) << "flip " << flips_;
    const int min_now = *std::min_element(areas_.begin(), areas_.end());
    ASSERT_GE(min_now, min_area_) << "flip " << flips_;
    min_area_ = min_now;
    // Contiguity: the region left and the region joined stay one piece.
    ASSERT_TRUE(regionConnected(plan_, labels_, flip.from)) << "flip " << flips_;
    ASSERT_TRUE(regionConnected(plan_, labels_, flip.to)) << "flip " << flips_;
  }

  [[nodiscard]] long flips() const { return flips_; }
  [[nodiscard]] int transfers() const { return transfers_; }
  [[nodiscard]] double meanFarRatio(long high_flips) const {
    return far_ratio_sum_ / static_cast<double>(high_flips);
  }

 private:
  const FloorPlan& plan_;
  std::vector<int> labels_;
  std::vector<int> areas_;
  int min_area_ = 0;
  long flips_ = 0;
  int transfers_ = 0;
  double far_ratio_sum_ = 0.0;
};

class PottsConstraints : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(PottsConstraints, HoldAtEveryFlip) {
  const auto& [map, agents] = GetParam();
  const FloorPlan plan = paperMap(map);
  DeploymentConfig config;
  config.seed = 3;
  // The start that deployAgents will grow (same seed), to seed the checker.
  const Deployment reference = deployAgents(plan, agents, config);
  ConstraintChecker checker(plan, reference.grown);
  const Deployment d =
      deployAgents(plan, agents, config, [&](const PottsFlip& f, const Partition& p) {
        checker.check(f, p);
        if (::testing::Test::HasFatalFailure()) throw std::runtime_error("constraint broken");
      });
  EXPECT_EQ(checker.flips(), d.potts.high_temperature_flips + d.potts.low_temperature_flips);
  // Unless the grown start is already equal to within a square, the high temperature flips.
  const std::vector<int> start = reference.grown.areas();
  if (*std::max_element(start.begin(), start.end()) -
          *std::min_element(start.begin(), start.end()) >
      config.potts.equalized_area_spread) {
    EXPECT_GT(d.potts.high_temperature_flips, 0);
  }
  // Replays the same for a seed.
  EXPECT_EQ(d.equalized.label, reference.equalized.label);
}

INSTANTIATE_TEST_SUITE_P(PaperMaps, PottsConstraints,
                         ::testing::Combine(::testing::Values("U", "holes"),
                                            ::testing::Values(2, 3, 5, 10, 20, 50)));

TEST(PottsConstraints, FarSquaresAreVisitedMoreOften) {
  // Constraint 3: the squares that flip at high temperature lie further from their region's
  // centre of mass (in radii of gyration) than when every border square is visited alike.
  const FloorPlan plan = uShapedFloorPlan();
  double mean_ratio[2] = {0.0, 0.0};
  for (int uniform = 0; uniform < 2; ++uniform) {
    double sum = 0.0;
    long flips = 0;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      DeploymentConfig config;
      config.seed = seed;
      config.potts.low_temperature_sweeps = 0;
      if (uniform == 1) config.potts.min_visit_probability = 1.0;
      const Deployment reference = deployAgents(plan, 10, config);
      ConstraintChecker checker(plan, reference.grown);
      const Deployment d = deployAgents(
          plan, 10, config, [&](const PottsFlip& f, const Partition& p) { checker.check(f, p); });
      sum += checker.meanFarRatio(d.potts.high_temperature_flips) *
             static_cast<double>(d.potts.high_temperature_flips);
      flips += d.potts.high_temperature_flips;
    }
    mean_ratio[uniform] = sum / static_cast<double>(flips);
  }
  std::printf("mean d / r_g of flipped squares: constraint 3 %.3f, uniform visits %.3f\n",
              mean_ratio[0], mean_ratio[1]);
  EXPECT_GT(mean_ratio[0], mean_ratio[1] + 0.05);
}

TEST(PottsConstraints, VisitLawGatesEveryFlip) {
  // With every visit probability 0 (a huge reference distance, no floor) nothing flips.
  DeploymentConfig config;
  config.potts.far_distance_ratio = 1e12;
  config.potts.min_visit_probability = 0.0;
  const Deployment d = deployAgents(uShapedFloorPlan(), 5, config);
  EXPECT_EQ(d.potts.high_temperature_flips + d.potts.low_temperature_flips, 0);
  EXPECT_EQ(d.equalized.label, d.grown.label);
}

// The imbalance bound. The high-temperature phase ends at a spread (largest minus smallest
// area) of at most one square (equalized, asserted). When the free squares are a multiple of
// the agents (the U map for every count here, the holes map for 2 and 3), that means equal
// areas, and then no region is larger than the optimal area, so smoothing cannot flip anything:
// spread 0, imbalance 1 exactly. Otherwise smoothing moves squares out of regions above the
// optimal area only, so the smallest region keeps floor(optimal) squares, but a region can gain:
// measured over seeds 1-100 (default config), the worst spread was 8 squares (holes, 20
// agents, 120.6 squares each) and the worst imbalance 1.125 (holes, 50 agents, 48.24 each).
// Asserted with margin: a spread of at most 12 squares and an imbalance of at most 1.25.
constexpr int kMaxAreaSpread = 12;
constexpr double kMaxImbalance = 1.25;

class PottsOnPaperMaps : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(PottsOnPaperMaps, ContiguousCompleteBalancedAndBetterThanVoronoi) {
  const auto& [map, agents] = GetParam();
  const FloorPlan plan = paperMap(map);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    DeploymentConfig config;
    config.seed = seed;
    const Deployment d = deployAgents(plan, agents, config);
    const PartitionMetrics start = measurePartition(plan, d.grown);
    const PartitionMetrics potts = measurePartition(plan, d.equalized);
    const VoronoiResult v = geodesicVoronoi(plan, d.agent_squares);
    const PartitionMetrics voronoi = measurePartition(plan, v.partition);
    std::printf("%s %2d agents seed %d: spread %d imbalance %.3f (start %.3f, Voronoi %.3f)\n",
                map.c_str(), agents, static_cast<int>(seed), potts.max_area - potts.min_area,
                potts.imbalance, start.imbalance, voronoi.imbalance);
    EXPECT_TRUE(d.potts.equalized);
    EXPECT_TRUE(potts.contiguous);
    EXPECT_EQ(potts.unclaimed_free_squares, 0);
    EXPECT_TRUE(voronoi.contiguous);
    EXPECT_EQ(voronoi.unclaimed_free_squares, 0);
    // The optimal area is free squares / agents; the smallest region keeps at least its floor.
    const double optimal = static_cast<double>(plan.freeCount()) / agents;
    EXPECT_DOUBLE_EQ(d.potts.optimal_area, optimal);
    EXPECT_GE(potts.min_area, std::min(start.min_area, static_cast<int>(std::floor(optimal))));
    if (plan.freeCount() % agents == 0) {
      EXPECT_EQ(potts.max_area, potts.min_area);
      EXPECT_EQ(d.potts.low_temperature_flips, 0);
    }
    EXPECT_LE(potts.max_area - potts.min_area, kMaxAreaSpread);
    EXPECT_LE(potts.imbalance, kMaxImbalance);
    // Better than or equal to the grown start, and to the Voronoi baseline (Eq. 7's cost too).
    EXPECT_LE(potts.imbalance, start.imbalance);
    EXPECT_LE(potts.area_cv, start.area_cv);
    EXPECT_LE(potts.imbalance, voronoi.imbalance);
    EXPECT_LE(potts.sum_squared_areas, voronoi.sum_squared_areas);
  }
}

INSTANTIATE_TEST_SUITE_P(PaperMaps, PottsOnPaperMaps,
                         ::testing::Combine(::testing::Values("U", "holes"),
                                            ::testing::Values(2, 3, 5, 10, 20, 50)));

TEST(Potts, InvalidConfigsAndPartitionsAreInputErrors) {
  const FloorPlan plan = uShapedFloorPlan();
  std::mt19937_64 rng(1);
  Partition partition;
  partition.regions = 2;
  partition.label.assign(static_cast<std::size_t>(plan.size()), 0);
  PottsConfig config;
  config.high_temperature_beta = -1.0;
  EXPECT_THROW(equalizeAreas(plan, partition, config, rng), InputError);
  config = {};
  config.min_visit_probability = 1.5;
  EXPECT_THROW(equalizeAreas(plan, partition, config, rng), InputError);
  config = {};
  config.far_distance_ratio = 0.0;
  EXPECT_THROW(equalizeAreas(plan, partition, config, rng), InputError);
  config = {};
  Partition short_partition = partition;
  short_partition.label.resize(10);
  EXPECT_THROW(equalizeAreas(plan, short_partition, config, rng), InputError);
  partition.label[0] = 5;
  EXPECT_THROW(equalizeAreas(plan, partition, config, rng), InputError);
}

}  // namespace
}  // namespace hobos::deploy
