#pragma once
// A block of kBlockVoxels^3 TSDF voxels, the unit of allocation of the spatially hashed
// TSDF (paper 000, Section III-A: "chunks" allocated on the fly, keyed by 3-D coordinates).

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>

#include "hobos/core/types.h"

namespace hobos::tsdf {

// One voxel: signed distance d(v) in metres (positive in front of the surface) and weight
// w(v) of Eq. (1). A voxel with zero weight has never been observed.
struct Voxel {
  float distance_m = 0.0f;
  float weight = 0.0f;
};
static_assert(sizeof(Voxel) == 8);

inline constexpr int kBlockVoxels = 8;  // voxels per block side
inline constexpr int kVoxelsPerBlock = kBlockVoxels * kBlockVoxels * kBlockVoxels;

using BlockIndex = Eigen::Vector3i;  // integer block coordinates in the layer frame
using VoxelIndex = Eigen::Vector3i;  // global integer voxel coordinates in the layer frame

struct BlockIndexHash {
  std::size_t operator()(const BlockIndex& index) const noexcept {
    const auto x = static_cast<std::uint64_t>(static_cast<std::uint32_t>(index.x()));
    const auto y = static_cast<std::uint64_t>(static_cast<std::uint32_t>(index.y()));
    const auto z = static_cast<std::uint64_t>(static_cast<std::uint32_t>(index.z()));
    return std::hash<std::uint64_t>{}((x * 73856093u) ^ (y * 19349669u) ^ (z * 83492791u));
  }
};

// Linear index of a voxel inside its block (x fastest).
[[nodiscard]] inline constexpr int linearVoxelIndex(int x, int y, int z) {
  return x + kBlockVoxels * (y + kBlockVoxels * z);
}

// Local coordinates of the voxel at a linear index, and its global index in a block.
[[nodiscard]] inline VoxelIndex localVoxelIndex(int linear) {
  return {linear % kBlockVoxels, (linear / kBlockVoxels) % kBlockVoxels,
          linear / (kBlockVoxels * kBlockVoxels)};
}
[[nodiscard]] inline VoxelIndex globalVoxelIndex(const BlockIndex& block, int linear) {
  return block * kBlockVoxels + localVoxelIndex(linear);
}

struct Block {
  std::array<Voxel, kVoxelsPerBlock> voxels{};
  std::uint64_t changed_generation = 0;  // layer generation of the last change

  [[nodiscard]] Voxel& at(int x, int y, int z) { return voxels[linearVoxelIndex(x, y, z)]; }
  [[nodiscard]] const Voxel& at(int x, int y, int z) const {
    return voxels[linearVoxelIndex(x, y, z)];
  }
  [[nodiscard]] bool anyObserved() const {
    for (const Voxel& v : voxels)
      if (v.weight > 0.0f) return true;
    return false;
  }
};

// Floor division for block and voxel coordinates (C++ '/' truncates towards zero).
[[nodiscard]] inline constexpr int floorDiv(int a, int b) {
  return a / b - ((a % b != 0) && ((a < 0) != (b < 0)));
}

[[nodiscard]] inline BlockIndex blockOfVoxel(const VoxelIndex& voxel) {
  return {floorDiv(voxel.x(), kBlockVoxels), floorDiv(voxel.y(), kBlockVoxels),
          floorDiv(voxel.z(), kBlockVoxels)};
}

}  // namespace hobos::tsdf
