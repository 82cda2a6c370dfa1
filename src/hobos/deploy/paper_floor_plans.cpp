#include "hobos/deploy/paper_floor_plans.h"

namespace hobos::deploy {
namespace {

void block(FloorPlan& plan, int x0, int y0, int width, int height) {
  for (int y = y0; y < y0 + height; ++y)
    for (int x = x0; x < x0 + width; ++x) plan.setFree(x, y, false);
}

}  // namespace

FloorPlan uShapedFloorPlan() {
  FloorPlan plan(60, 45);
  block(plan, 20, 0, 20, 30);
  return plan;
}

FloorPlan floorPlanWithHoles() {
  FloorPlan plan(60, 45);
  for (const int x : {8, 26, 44}) block(plan, x, 8, 8, 6);
  for (const int x : {12, 27, 42}) block(plan, x, 27, 6, 8);
  return plan;
}

}  // namespace hobos::deploy
