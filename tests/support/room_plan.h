#pragma once
// The floor plan of the navigation tests: an 8 m x 4 m room on a 0.1 m plan, its walls
// blocked, nothing else.

#include "hobos/plan/grid_map.h"

namespace hobos::test {

inline plan::GridMap roomPlan() {
  plan::GridMap map(80, 40);
  map.setGeometry(0.1, 0.0, 0.0);
  for (int x = 0; x < 80; ++x) {
    map.set({x, 0}, plan::CellState::kOccupied);
    map.set({x, 39}, plan::CellState::kOccupied);
  }
  for (int y = 0; y < 40; ++y) {
    map.set({0, y}, plan::CellState::kOccupied);
    map.set({79, y}, plan::CellState::kOccupied);
  }
  return map;
}

}  // namespace hobos::test
