#pragma once
// Delta serialization of a TSDF layer (paper 000, Section IV-B: "we serialize only updated
// voxels"): the blocks changed and removed since a generation, as zstd-compressed bytes.
//
// Format v1 (little-endian): "HOBD" | u16 version | u16 0 | u64 payload size |
// u32 crc32 of the zstd frame | zstd frame (with its content checksum). Payload: f32 voxel size |
// u16 block voxels | u16 0 | u64 since generation | u64 generation | u32 removed | u32 blocks |
// removed: 3 x i32 | blocks: 3 x i32 then kVoxelsPerBlock x (f32 distance, f32 weight).

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "hobos/tsdf/tsdf_layer.h"

namespace hobos::tsdf {

struct LayerDelta {
  float voxel_size_m = 0.0f;
  std::uint64_t since_generation = 0;  // the delta holds the changes after this ...
  std::uint64_t generation = 0;        // ... up to this generation of the sender
  std::vector<BlockIndex> removed;
  std::vector<std::pair<BlockIndex, Block>> blocks;
};

[[nodiscard]] LayerDelta collectDelta(const TsdfLayer& layer, std::uint64_t since_generation);

[[nodiscard]] std::vector<std::uint8_t> encodeDelta(const LayerDelta& delta, int zstd_level = 1);
[[nodiscard]] std::vector<std::uint8_t> encodeDelta(const TsdfLayer& layer,
                                                    std::uint64_t since_generation,
                                                    int zstd_level = 1);

// Throws InputError (naming `source` and the byte offset) on corrupt or truncated bytes.
[[nodiscard]] LayerDelta decodeDelta(std::span<const std::uint8_t> bytes,
                                     const std::string& source = "delta");

// Applies a decoded delta; throws InputError and changes nothing if its voxel size differs.
void applyDelta(TsdfLayer& layer, const LayerDelta& delta);
// decodeDelta + applyDelta: the layer is unchanged unless the bytes are entirely valid.
void applyDelta(TsdfLayer& layer, std::span<const std::uint8_t> bytes,
                const std::string& source = "delta");

}  // namespace hobos::tsdf
