#pragma once
// The 32-bit status of an exploration grid cell, laid out exactly as the table of paper 000,
// Section V-C:
//
//   bit     0          [1, 26]   [27, 30]                 31
//   flag    Explored   Border    Robot intention (0..3)   Occupied
//
// Border bits. Direction k (0..25) is the k-th of the 26 neighbour offsets (dx, dy, dz) in
// {-1, 0, 1}^3 \ {0} taken in lexicographic order of (dz, dy, dx), x fastest:
//   k = 0: (-1,-1,-1), k = 1: (0,-1,-1), k = 2: (1,-1,-1), k = 3: (-1,0,-1), ...,
//   k = 12: (-1,0,0), k = 13: (1,0,0), ..., k = 25: (1,1,1)   (kNeighbourOffsets below).
// With n = 9 (dz+1) + 3 (dy+1) + (dx+1): k = n for n < 13 and k = n - 1 for n > 13.
// The opposite of direction k is 25 - k. Bit 1 + k of a cell is set iff the cell is explored,
// not occupied, and its neighbour in direction k lies inside the grid and is unexplored;
// neighbours outside the grid count as not unexplored. A cell is a border (frontier) cell iff
// any Border bit is set ("the free cells that are located at the border of any unexplored
// cell").
//
// Occupied implies Explored in HOBOS: an obstacle found by a TSDF request or a depth hit is
// known space (so it is never a border cell and never counted as unexplored).

#include <array>
#include <cstdint>

#include "hobos/core/types.h"

namespace hobos::explore {

inline constexpr std::uint32_t kExploredBit = 1u << 0;
inline constexpr int kFirstBorderBit = 1;
inline constexpr int kNumNeighbours = 26;
inline constexpr std::uint32_t kBorderMask = ((1u << kNumNeighbours) - 1u) << kFirstBorderBit;
inline constexpr int kFirstIntentionBit = 27;
// Robots 0..3 have a bit of their own; other robot ids live in the grid's side table.
inline constexpr int kNumIntentionBits = 4;
inline constexpr std::uint32_t kIntentionMask = ((1u << kNumIntentionBits) - 1u)
                                                << kFirstIntentionBit;
inline constexpr std::uint32_t kOccupiedBit = 1u << 31;
// The bits a grid sends to its peers: the rest is derived (Border) or sent per robot
// (intentions).
inline constexpr std::uint32_t kSharedMask = kExploredBit | kOccupiedBit;

static_assert(kBorderMask == 0x07FF'FFFEu);
static_assert(kIntentionMask == 0x7800'0000u);
static_assert((kExploredBit | kBorderMask | kIntentionMask | kOccupiedBit) == 0xFFFF'FFFFu);

[[nodiscard]] constexpr std::uint32_t borderBit(int direction) {
  return 1u << (kFirstBorderBit + direction);
}
[[nodiscard]] constexpr std::uint32_t intentionBit(int robot) {
  return 1u << (kFirstIntentionBit + robot);
}
[[nodiscard]] constexpr int oppositeDirection(int direction) {
  return kNumNeighbours - 1 - direction;
}

// The 26 neighbour offsets in the order of the Border bits.
inline constexpr std::array<std::array<int, 3>, kNumNeighbours> kNeighbourOffsets = [] {
  std::array<std::array<int, 3>, kNumNeighbours> offsets{};
  int k = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx != 0 || dy != 0 || dz != 0) offsets[k++] = {dx, dy, dz};
  return offsets;
}();

[[nodiscard]] inline Vec3i neighbourOffset(int direction) {
  const auto& o = kNeighbourOffsets[direction];
  return {o[0], o[1], o[2]};
}

}  // namespace hobos::explore
