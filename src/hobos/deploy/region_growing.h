#pragma once
// The first division of the space (HOBOS paper, "Optimal Deployment"): "Once the agents have
// been placed, they claim responsibility for exploring grid squares near them iteratively
// until all grid squares have been claimed."

#include <span>

#include "hobos/deploy/floor_plan.h"
#include "hobos/deploy/partition.h"

namespace hobos::deploy {

// Region k starts at agent_squares[k]. The agents take turns (round-robin, in index order);
// in its turn an agent claims one unclaimed square, the next of its breadth-first search over
// the free 4-neighbours of its claimed squares. An agent whose search is exhausted sits out;
// the growth ends when every search is. Every free square reachable from an agent is then
// claimed and every region is contiguous (each square joins next to one of its region).
// The agent squares must be distinct free squares (asserted).
[[nodiscard]] Partition growRegions(const FloorPlan& plan, std::span<const int> agent_squares);

}  // namespace hobos::deploy
