#pragma once
// Seeded world generators: the paper's two test sites, an office, a conference space, a maze
// and the two 2-D deployment maps of HOBOS, built from axis-aligned boxes. The same name and
// seed give the same mesh, byte for byte, on every run. Every world has its robots' start
// poses in free space (at least kStartClearance_m from any geometry) and a floor under them.
//
//   carpark      22 m x 15 m underground car park, 2.5 m ceiling (paper 000, Section V):
//                parking bays on both sides of a central aisle, two rows of pillars, parked
//                cars (boxes of boxes) in the bays with gaps chosen by the seed.
//   storage      50 m x 25 m railway storage hall, 8 m ceiling (paper 000, Section V): rows
//                of pallet racks with boxes on their shelves, a yard of shipping containers
//                (some stacked) chosen by the seed.
//   office       24 m x 16 m floor, 2.7 m ceiling: rooms off a long and a cross corridor,
//                door gaps, desks and cabinets; room widths, doors and furniture by seed.
//   conference   14 m x 9 m, 2.7 m ceiling: the HOBOS scavenger hunt's conference space, a
//                hall with four tables and a poster room with three boards behind two doors.
//   maze         8 x 6 cells of 2 m, walls 2 m high, open top; a perfect maze drawn by a
//                randomized depth-first search (recursive backtracker) from the seed.
//   hobos_u      the U-shaped region of HOBOS Fig. 9, 20 m x 20 m, extruded to 2.5 m walls.
//   hobos_holes  the region with holes of HOBOS Fig. 10, 24 m x 18 m with a notch and four
//                holes, extruded to 2.5 m walls.
// In the two HOBOS maps (which the paper gives without dimensions) the geometry is fixed and
// the seed draws the robot starts and the objects.

#include <cstdint>
#include <string>
#include <vector>

#include "hobos/sim/world.h"

namespace hobos::sim {

// The least horizontal distance from a generated robot start to any geometry.
inline constexpr double kStartClearance_m = 0.6;

// The generator names, in a fixed order.
[[nodiscard]] std::vector<std::string> worldGeneratorNames();

// Builds the named world. Throws InputError naming the valid names if `name` is unknown.
[[nodiscard]] World generateWorld(const std::string& name, std::uint64_t seed);

[[nodiscard]] World generateCarpark(std::uint64_t seed);
[[nodiscard]] World generateStorage(std::uint64_t seed);
[[nodiscard]] World generateOffice(std::uint64_t seed);
[[nodiscard]] World generateConference(std::uint64_t seed);
[[nodiscard]] World generateMaze(std::uint64_t seed);
[[nodiscard]] World generateHobosU(std::uint64_t seed);
[[nodiscard]] World generateHobosHoles(std::uint64_t seed);

}  // namespace hobos::sim
