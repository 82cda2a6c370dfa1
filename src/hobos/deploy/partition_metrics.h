#pragma once
// How good a partition is for deployment (HOBOS paper, "Deployment Problem": the cover time is
// least when every agent covers an equal area): area imbalance, contiguity, boundary length.

#include <vector>

#include "hobos/deploy/floor_plan.h"
#include "hobos/deploy/partition.h"

namespace hobos::deploy {

struct PartitionMetrics {
  std::vector<int> areas;  // squares per region
  int min_area = 0;
  int max_area = 0;
  double mean_area = 0.0;
  double imbalance = 0.0;  // max_area / min_area (infinite when a region is empty)
  double area_cv = 0.0;    // coefficient of variation: population std. dev. / mean of areas
  // Eq. (7)'s cost, sum of squared areas (in squares^2), least for equal areas.
  double sum_squared_areas = 0.0;
  bool contiguous = false;     // every region non-empty and one 4-connected piece
  int fragmented_regions = 0;  // regions that are empty or in more than one piece
  // Grid edges between 4-adjacent free squares of different regions (in square sides).
  int boundary_length = 0;
  int unclaimed_free_squares = 0;  // free squares with no region
};

[[nodiscard]] PartitionMetrics measurePartition(const FloorPlan& plan, const Partition& partition);

}  // namespace hobos::deploy
