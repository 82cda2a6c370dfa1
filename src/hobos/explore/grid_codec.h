#pragma once
// Bytes of an exploration grid and of a grid delta, for the network and for files (paper 000,
// Section V-C: the grid is broadcast to the team after each NBV).
//
// Format v1 (little-endian):
//   "HOBG" | u16 version | u16 kind (1: whole grid, 2: delta) | u64 payload size |
//   zstd frame of the payload (with zstd's content checksum) |
//   u32 crc32 (core/crc32.h) of every byte before it, so that any damage is refused.
// Payload:
//   f64 box min x, y, z | f64 box max x, y, z | f64 cell size | i32 cells along x, y, z |
//   u64 since generation | u64 generation (a whole grid: 0 and the sender's generation)
//   whole grid: one u32 status per cell in id order
//   delta:      u32 n | n x u32 id gap | n x u32 status   (cells of GridDelta)
//   then:       u32 m | m x (u32 robot | u64 epoch | u32 k | k x u32 id gap)  (intentions)
// A status carries only the shared bits of the paper's word (bit 0 Explored, bit 31
// Occupied; Occupied implies Explored): the Border bits are recomputed by the receiver and the
// intentions travel per robot, so any robot id fits. Ids are sent as gaps to the previous id
// (the first as id + 1); every gap is at least 1, so the ids strictly increase. Robots
// strictly increase too.
//
// Decoding damaged, truncated or inconsistent bytes throws InputError naming `source`, what was
// wrong and the byte offset.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hobos/explore/exploration_grid.h"
#include "hobos/explore/grid_delta.h"

namespace hobos::explore {

[[nodiscard]] std::vector<std::uint8_t> encodeGrid(const ExplorationGrid& grid, int zstd_level = 3);
// A grid with the sender's Explored and Occupied cells (borders recomputed) and intentions;
// its own generation starts afresh, the sender's is returned in *sender_generation.
[[nodiscard]] ExplorationGrid decodeGrid(std::span<const std::uint8_t> bytes,
                                         const std::string& source = "exploration grid",
                                         std::uint64_t* sender_generation = nullptr);

[[nodiscard]] std::vector<std::uint8_t> encodeGridDelta(const GridDelta& delta, int zstd_level = 3);
[[nodiscard]] GridDelta decodeGridDelta(std::span<const std::uint8_t> bytes,
                                        const std::string& source = "exploration grid delta");

}  // namespace hobos::explore
