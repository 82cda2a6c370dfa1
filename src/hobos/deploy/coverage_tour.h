#pragma once
// How one robot covers its region (HOBOS paper, "Optimal Deployment": each robot explores the
// region it was given): the plan is cut into lattice cells of stride x stride squares, and each
// cell holding squares of the region gets one stop, the region's square nearest the cell's
// centre; the stops are visited in boustrophedon order (row by row of cells, alternating
// direction). So every square of the region is within stride - 1 squares (Chebyshev) of a stop.

#include <vector>

#include "hobos/deploy/floor_plan.h"
#include "hobos/deploy/partition.h"

namespace hobos::deploy {

// The stops (square indices) of region `region`, in visiting order. Throws InputError for a
// stride below 1, a region label not in the partition, or a partition that does not fit the
// plan.
[[nodiscard]] std::vector<int> coverageTour(const FloorPlan& plan, const Partition& partition,
                                            int region, int stride);

}  // namespace hobos::deploy
