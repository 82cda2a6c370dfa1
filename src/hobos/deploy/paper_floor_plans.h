#pragma once
// The two kinds of space of the HOBOS paper's deployment results, drawn to this project's
// measure (the paper gives no sizes): Fig. 9's U-shaped non-convex space and Fig. 10's space
// with holes. For tests, benchmarks and examples.

#include "hobos/deploy/floor_plan.h"

namespace hobos::deploy {

// 60 x 45 squares, all free but the notch between the arms, x in [20, 40), y in [0, 30):
// two 20-square-wide arms joined by a 15-square-high base; 2100 free squares.
[[nodiscard]] FloorPlan uShapedFloorPlan();

// 60 x 45 squares, all free but six rectangular holes, three 8 x 6 in the upper row
// (x from 8, 26, 44; y from 8) and three 6 x 8 in the lower row (x from 12, 27, 42; y from
// 27); 2700 - 6 * 48 = 2412 free squares.
[[nodiscard]] FloorPlan floorPlanWithHoles();

}  // namespace hobos::deploy
