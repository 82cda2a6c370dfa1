#pragma once
// What a robot broadcasts about one of its patches (paper 000, Section IV-B): its key, pose
// and state, and the TSDF blocks changed since the last update it sent.
//
// Bytes v1 (little-endian): "HOBP" | u16 version | u16 flags (bit 0: active) | u32 robot |
// u32 patch | 12 x f64 pose (3x4 row-major) | f64 first time | f64 last time | u64 frames |
// u32 crc32 of all of the above | TSDF delta (hobos/tsdf/delta_codec.h) to the end.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hobos/manifold/patch.h"
#include "hobos/tsdf/delta_codec.h"

namespace hobos::manifold {

struct PatchUpdate {
  PatchKey key;
  Transform T_world_patch = Transform::Identity();
  bool active = false;
  PatchLifetime lifetime;
  tsdf::LayerDelta delta;
};

[[nodiscard]] PatchUpdate makePatchUpdate(const Patch& patch, std::uint64_t since_generation);

[[nodiscard]] std::vector<std::uint8_t> encodePatchUpdate(const PatchUpdate& update);
// The key of an encoded update, from its header alone (checked with its checksum), without
// decoding the TSDF delta. Throws InputError naming `source` on corrupt or truncated bytes.
[[nodiscard]] PatchKey decodePatchUpdateKey(std::span<const std::uint8_t> bytes,
                                            const std::string& source = "patch update");
// Throws InputError naming `source` on corrupt or truncated bytes.
[[nodiscard]] PatchUpdate decodePatchUpdate(std::span<const std::uint8_t> bytes,
                                            const std::string& source = "patch update");

}  // namespace hobos::manifold
