// Coverage tours: every square of a region lies within stride - 1 squares of a stop, every
// stop is in the region, and the stops run in boustrophedon order.

#include <gtest/gtest.h>

#include <algorithm>

#include "hobos/core/error.h"
#include "hobos/deploy/coverage_tour.h"
#include "hobos/deploy/deployment.h"
#include "hobos/deploy/paper_floor_plans.h"

namespace hobos::deploy {
namespace {

TEST(CoverageTour, EverySquareOfEveryRegionIsNearAStopOfItsRegion) {
  for (const FloorPlan& plan : {uShapedFloorPlan(), floorPlanWithHoles()})
    for (const int stride : {1, 3, 6}) {
      const Deployment d = deployAgents(plan, 5);
      const FloorPlan& region_plan = d.region;
      for (int r = 0; r < 5; ++r) {
        const std::vector<int> tour = coverageTour(region_plan, d.equalized, r, stride);
        ASSERT_FALSE(tour.empty());
        for (const int stop : tour) EXPECT_EQ(d.equalized.label[std::size_t(stop)], r);
        // Brute force: the nearest stop of each region square.
        for (int s = 0; s < region_plan.size(); ++s) {
          if (d.equalized.label[std::size_t(s)] != r) continue;
          int nearest = 1 << 30;
          for (const int stop : tour)
            nearest = std::min(nearest, std::max(std::abs(region_plan.xOf(s) - region_plan.xOf(stop)),
                                                 std::abs(region_plan.yOf(s) - region_plan.yOf(stop))));
          ASSERT_LE(nearest, stride - 1) << "square " << s << " region " << r;
        }
        if (stride == 1) {  // every square a stop
          const auto areas = d.equalized.areas();
          EXPECT_EQ(int(tour.size()), areas[std::size_t(r)]);
        }
      }
    }
}

TEST(CoverageTour, StopsRunRowByRowInAlternatingDirections) {
  const FloorPlan plan(9, 6);
  Partition p;
  p.regions = 1;
  p.label.assign(std::size_t(plan.size()), 0);
  const std::vector<int> tour = coverageTour(plan, p, 0, 3);
  // Cells of 3 x 3: centres at x = 1, 4, 7 and y = 1, 4; the second row runs backwards.
  const std::vector<int> expected = {plan.index(1, 1), plan.index(4, 1), plan.index(7, 1),
                                     plan.index(7, 4), plan.index(4, 4), plan.index(1, 4)};
  EXPECT_EQ(tour, expected);
}

TEST(CoverageTour, BadArgumentsAreInputErrors) {
  const FloorPlan plan(4, 4);
  Partition p;
  p.regions = 1;
  p.label.assign(16, 0);
  EXPECT_THROW((void)coverageTour(plan, p, 0, 0), InputError);
  EXPECT_THROW((void)coverageTour(plan, p, 1, 2), InputError);
  p.label.resize(3);
  EXPECT_THROW((void)coverageTour(plan, p, 0, 2), InputError);
}

}  // namespace
}  // namespace hobos::deploy
