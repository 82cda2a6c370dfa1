#pragma once
// A grid delta: what a robot sends of its exploration grid (paper 000, Section V-C: "the
// exploration grid is broadcasted by each robot to the team once a new NBV has been planned").
// Plain data, so that what crosses the network is what crosses a function call; merged with
// applyDelta (grid_merge.h) and turned into bytes by grid_codec.h.
//
// It holds the shared bits (Explored, Occupied) of the cells of every 8x8x8 block changed after
// `since_generation` whose shared bits are not zero (zero bits add nothing to an OR merge), and
// the intention sets changed since then. Since generation 0 it is the whole grid.

#include <cstdint>
#include <vector>

#include "hobos/explore/exploration_grid.h"

namespace hobos::explore {

struct CellStatus {
  CellId id = 0;
  std::uint32_t status = 0;  // only kSharedMask bits
  friend bool operator==(const CellStatus&, const CellStatus&) = default;
};

struct RobotIntentions {
  RobotId robot = 0;
  std::uint64_t epoch = 0;
  std::vector<CellId> cells;  // sorted, unique
  friend bool operator==(const RobotIntentions&, const RobotIntentions&) = default;
};

struct GridDelta {
  ExplorationGridConfig geometry;           // the sender's box and cell size
  std::uint64_t since_generation = 0;       // the changes after this ...
  std::uint64_t generation = 0;             // ... up to this generation of the sender
  std::vector<CellStatus> cells;            // increasing ids
  std::vector<RobotIntentions> intentions;  // increasing robot ids
};

[[nodiscard]] GridDelta collectDelta(const ExplorationGrid& grid, std::uint64_t since_generation);

}  // namespace hobos::explore
