#pragma once
// The spatially hashed TSDF layer: blocks allocated on the fly, keyed by block coordinates
// (paper 000, Section III-A). Every change is stamped with a generation so that the blocks
// changed since any generation can be found (for meshing and for network deltas).

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "hobos/core/aabb.h"
#include "hobos/tsdf/block.h"

namespace hobos::tsdf {

class TsdfLayer {
 public:
  using BlockMap = std::unordered_map<BlockIndex, std::unique_ptr<Block>, BlockIndexHash>;

  explicit TsdfLayer(float voxel_size_m);
  TsdfLayer(const TsdfLayer& other);
  TsdfLayer& operator=(const TsdfLayer& other);
  TsdfLayer(TsdfLayer&&) noexcept = default;
  TsdfLayer& operator=(TsdfLayer&&) noexcept = default;

  [[nodiscard]] float voxelSize() const { return voxel_size_m_; }
  [[nodiscard]] float blockSize() const { return voxel_size_m_ * kBlockVoxels; }

  // Generations: every batch of changes first calls beginChange(), which returns the new
  // generation; blocks changed in the batch are stamped with it.
  [[nodiscard]] std::uint64_t generation() const { return generation_; }
  std::uint64_t beginChange() { return ++generation_; }

  [[nodiscard]] Block* findBlock(const BlockIndex& index);
  [[nodiscard]] const Block* findBlock(const BlockIndex& index) const;
  // Returns the block, creating an unobserved one if needed; stamps it as changed.
  Block& allocateBlock(const BlockIndex& index);
  // Inserts a whole block (replacing any), stamped as changed now.
  Block& insertBlock(const BlockIndex& index, std::unique_ptr<Block> block);
  void markChanged(Block& block) { block.changed_generation = generation_; }
  // Removes a block and remembers the removal for deltas. Returns false if it was absent.
  bool removeBlock(const BlockIndex& index);

  [[nodiscard]] const Voxel* findVoxel(const VoxelIndex& voxel) const;

  [[nodiscard]] std::size_t numBlocks() const { return blocks_.size(); }
  [[nodiscard]] std::size_t numObservedVoxels() const;
  [[nodiscard]] const BlockMap& blocks() const { return blocks_; }
  [[nodiscard]] BlockMap& blocks() { return blocks_; }

  [[nodiscard]] std::vector<BlockIndex> blocksChangedSince(std::uint64_t generation) const;
  [[nodiscard]] std::vector<BlockIndex> blocksRemovedSince(std::uint64_t generation) const;

  // Block and voxel geometry in the layer frame (metres).
  [[nodiscard]] BlockIndex blockIndexOf(const Vec3d& point_m) const;
  [[nodiscard]] Vec3d blockOrigin(const BlockIndex& index) const {
    return index.cast<double>() * blockSize();
  }
  [[nodiscard]] Vec3d voxelCenter(const VoxelIndex& voxel) const {
    return (voxel.cast<double>().array() + 0.5).matrix() * double(voxel_size_m_);
  }
  // Box of all allocated blocks (empty if none).
  [[nodiscard]] Aabb bounds() const;

  // Approximate heap bytes held by blocks and the hash table.
  [[nodiscard]] std::size_t memoryBytes() const;

 private:
  float voxel_size_m_;
  std::uint64_t generation_ = 1;  // 0 means "before anything": deltas since 0 hold all
  BlockMap blocks_;
  std::unordered_map<BlockIndex, std::uint64_t, BlockIndexHash> removed_;  // index -> gen
};

}  // namespace hobos::tsdf
