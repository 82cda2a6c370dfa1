#pragma once
// A division of a floor plan's free squares among agents: a region label per square.

#include <vector>

namespace hobos::deploy {

// The label of blocked squares and of free squares that no region holds.
inline constexpr int kUnclaimed = -1;

struct Partition {
  int regions = 0;         // labels are 0 .. regions - 1
  std::vector<int> label;  // per square of the floor plan (row-major)

  // Squares held by each region.
  [[nodiscard]] std::vector<int> areas() const;
};

}  // namespace hobos::deploy
