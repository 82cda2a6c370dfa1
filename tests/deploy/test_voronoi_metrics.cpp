// The geodesic Voronoi (Lloyd) baseline against brute-force geodesic distances, and the
// partition metrics against hand counts and a brute-force boundary count.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/deploy/agent_placement.h"
#include "hobos/deploy/geodesic_voronoi.h"
#include "hobos/deploy/paper_floor_plans.h"
#include "hobos/deploy/partition_metrics.h"

namespace hobos::deploy {
namespace {

// Geodesic distances from one square through squares with allowed(square) (-1: unreachable).
template <typename Allowed>
std::vector<int> bfsDistances(const FloorPlan& plan, int source, Allowed&& allowed) {
  std::vector<int> d(static_cast<std::size_t>(plan.size()), -1);
  std::vector<int> queue = {source};
  d[static_cast<std::size_t>(source)] = 0;
  for (std::size_t h = 0; h < queue.size(); ++h)
    plan.forEachFreeNeighbour(queue[h], [&](int n) {
      if (d[static_cast<std::size_t>(n)] >= 0 || !allowed(n)) return;
      d[static_cast<std::size_t>(n)] = d[static_cast<std::size_t>(queue[h])] + 1;
      queue.push_back(n);
    });
  return d;
}

TEST(GeodesicVoronoi, EverySquareGoesToAGeodesicallyNearestGenerator) {
  const FloorPlan plan = uShapedFloorPlan();
  std::mt19937_64 rng(5);
  const std::vector<int> generators = sampleAgentSquares(plan, 7, rng);
  const Partition p = assignNearestGenerator(plan, generators);
  std::vector<std::vector<int>> distance;
  for (const int g : generators)
    distance.push_back(bfsDistances(plan, g, [](int) { return true; }));
  for (int s = 0; s < plan.size(); ++s) {
    if (!plan.isFree(s)) continue;
    int nearest = std::numeric_limits<int>::max();
    for (const auto& d : distance) nearest = std::min(nearest, d[static_cast<std::size_t>(s)]);
    const int l = p.label[static_cast<std::size_t>(s)];
    ASSERT_GE(l, 0);
    EXPECT_EQ(distance[static_cast<std::size_t>(l)][static_cast<std::size_t>(s)], nearest)
        << "square " << s;
  }
  // Across the notch the geodesic regions differ from straight-line ones: a generator at the
  // top of the left arm does not take the top of the right arm, however close in a line.
  const std::vector<int> arms = {plan.index(19, 0), plan.index(59, 44)};
  const Partition q = assignNearestGenerator(plan, arms);
  EXPECT_EQ(q.label[static_cast<std::size_t>(plan.index(40, 0))], 1);
}

TEST(GeodesicVoronoi, CentroidMinimizesSquaredGeodesicDistances) {
  const FloorPlan plan = floorPlanWithHoles();
  std::mt19937_64 rng(2);
  const Partition p = assignNearestGenerator(plan, sampleAgentSquares(plan, 12, rng));
  for (int region = 0; region < 12; region += 5) {
    std::int64_t best = std::numeric_limits<std::int64_t>::max();
    int best_square = -1;
    for (int s = 0; s < plan.size(); ++s) {
      if (p.label[static_cast<std::size_t>(s)] != region) continue;
      const auto d = bfsDistances(
          plan, s, [&](int n) { return p.label[static_cast<std::size_t>(n)] == region; });
      std::int64_t cost = 0;
      for (int q = 0; q < plan.size(); ++q)
        if (p.label[static_cast<std::size_t>(q)] == region)
          cost += static_cast<std::int64_t>(d[static_cast<std::size_t>(q)]) *
                  d[static_cast<std::size_t>(q)];
      if (cost < best) {
        best = cost;
        best_square = s;
      }
    }
    EXPECT_EQ(geodesicCentroid(plan, p, region), best_square) << "region " << region;
  }
}

TEST(GeodesicVoronoi, LloydSplitsACorridorInHalves) {
  // Generators at x = 0 and 1 of a 20-square corridor: Lloyd's iteration ends with halves of
  // 10 squares and generators at their centres (4, tied with 5, and 14, tied with 15: the
  // lower index).
  const FloorPlan plan(20, 1);
  const VoronoiResult r = geodesicVoronoi(plan, {0, 1});
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.partition.areas(), (std::vector<int>{10, 10}));
  EXPECT_EQ(r.generators, (std::vector<int>{4, 14}));
}

TEST(GeodesicVoronoi, BadGeneratorsAreInputErrors) {
  const FloorPlan plan = FloorPlan::fromRows(std::vector<std::string>{"..#", "..."});
  EXPECT_THROW((void)geodesicVoronoi(plan, {}), InputError);
  EXPECT_THROW((void)geodesicVoronoi(plan, {2}), InputError);
  EXPECT_THROW((void)geodesicVoronoi(plan, {0, 0}), InputError);
  EXPECT_THROW((void)geodesicVoronoi(plan, {0, 99}), InputError);
  VoronoiConfig config;
  config.max_iterations = -1;
  EXPECT_THROW((void)geodesicVoronoi(plan, {0}, config), InputError);
}

TEST(PartitionMetrics, HandCountedPartition) {
  // Rows "0011" / "0#11" / "2211" (# blocked): areas 3, 6, 2.
  const FloorPlan plan = FloorPlan::fromRows(std::vector<std::string>{"....", ".#..", "...."});
  Partition p;
  p.regions = 3;
  p.label = {0, 0, 1, 1, 0, kUnclaimed, 1, 1, 2, 2, 1, 1};
  const PartitionMetrics m = measurePartition(plan, p);
  EXPECT_EQ(m.areas, (std::vector<int>{3, 6, 2}));
  EXPECT_EQ(m.min_area, 2);
  EXPECT_EQ(m.max_area, 6);
  EXPECT_DOUBLE_EQ(m.imbalance, 3.0);
  const double mean = 11.0 / 3.0;
  const double sd = std::sqrt(
      ((3 - mean) * (3 - mean) + (6 - mean) * (6 - mean) + (2 - mean) * (2 - mean)) / 3.0);
  EXPECT_NEAR(m.area_cv, sd / mean, 1e-12);
  EXPECT_DOUBLE_EQ(m.sum_squared_areas, 9 + 36 + 4);
  EXPECT_TRUE(m.contiguous);
  // Edges: 0|1 on row 0; 0 above 2 (x = 0); 2|1 on row 2 (x = 1|2). The blocked square has none.
  EXPECT_EQ(m.boundary_length, 3);
  EXPECT_EQ(m.unclaimed_free_squares, 0);
  // Region 2 in two pieces (diagonal squares), one free square unclaimed, region 0 empty.
  p.label = {1, 1, 1, 1, 2, kUnclaimed, 1, 1, kUnclaimed, 2, 1, 1};
  const PartitionMetrics broken = measurePartition(plan, p);
  EXPECT_FALSE(broken.contiguous);
  EXPECT_EQ(broken.fragmented_regions, 2);
  EXPECT_EQ(broken.unclaimed_free_squares, 1);
  EXPECT_TRUE(std::isinf(broken.imbalance));
}

TEST(PartitionMetrics, BoundaryLengthMatchesBruteForce) {
  const FloorPlan plan = floorPlanWithHoles();
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<int> pick(-1, 3);
  Partition p;
  p.regions = 4;
  p.label.assign(static_cast<std::size_t>(plan.size()), kUnclaimed);
  for (int s = 0; s < plan.size(); ++s)
    if (plan.isFree(s)) p.label[static_cast<std::size_t>(s)] = pick(rng);
  // Every ordered pair of 4-adjacent claimed squares with different labels, halved.
  int ordered = 0;
  for (int s = 0; s < plan.size(); ++s) {
    const int l = p.label[static_cast<std::size_t>(s)];
    if (l < 0) continue;
    plan.forEachFreeNeighbour(s, [&](int n) {
      const int ln = p.label[static_cast<std::size_t>(n)];
      if (ln >= 0 && ln != l) ++ordered;
    });
  }
  EXPECT_EQ(measurePartition(plan, p).boundary_length, ordered / 2);
}

}  // namespace
}  // namespace hobos::deploy
