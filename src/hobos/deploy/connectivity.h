#pragma once
// 4-connectivity on a floor plan: the connected parts of its free space and the connected
// pieces of a partition's regions (breadth-first searches).

#include <vector>

#include "hobos/deploy/floor_plan.h"
#include "hobos/deploy/partition.h"

namespace hobos::deploy {

struct FreeSpaceParts {
  std::vector<int> part_of;  // per square: its part, kUnclaimed for blocked squares
  std::vector<int> size;     // squares per part; parts numbered by their first square
};

[[nodiscard]] FreeSpaceParts findFreeSpaceParts(const FloorPlan& plan);

// The plan with only the free squares of one part left free.
[[nodiscard]] FloorPlan keepOnlyPart(const FloorPlan& plan, const FreeSpaceParts& parts, int part);

// Number of 4-connected pieces of each region (0 for an empty region); a region is
// contiguous when it has exactly one.
[[nodiscard]] std::vector<int> countRegionPieces(const FloorPlan& plan, const Partition& partition);

}  // namespace hobos::deploy
