#include "hobos/tsdf/tsdf_layer.h"

#include <cassert>
#include <cmath>

namespace hobos::tsdf {

TsdfLayer::TsdfLayer(float voxel_size_m) : voxel_size_m_(voxel_size_m) {
  assert(voxel_size_m > 0.0f);
}

TsdfLayer::TsdfLayer(const TsdfLayer& other)
    : voxel_size_m_(other.voxel_size_m_), generation_(other.generation_), removed_(other.removed_) {
  blocks_.reserve(other.blocks_.size());
  for (const auto& [index, block] : other.blocks_)
    blocks_.emplace(index, std::make_unique<Block>(*block));
}

TsdfLayer& TsdfLayer::operator=(const TsdfLayer& other) {
  if (this != &other) *this = TsdfLayer(other);
  return *this;
}

Block* TsdfLayer::findBlock(const BlockIndex& index) {
  const auto it = blocks_.find(index);
  return it == blocks_.end() ? nullptr : it->second.get();
}

const Block* TsdfLayer::findBlock(const BlockIndex& index) const {
  const auto it = blocks_.find(index);
  return it == blocks_.end() ? nullptr : it->second.get();
}

Block& TsdfLayer::allocateBlock(const BlockIndex& index) {
  auto& slot = blocks_[index];
  if (!slot) {
    slot = std::make_unique<Block>();
    removed_.erase(index);
  }
  slot->changed_generation = generation_;
  return *slot;
}

Block& TsdfLayer::insertBlock(const BlockIndex& index, std::unique_ptr<Block> block) {
  block->changed_generation = generation_;
  removed_.erase(index);
  auto& slot = blocks_[index];
  slot = std::move(block);
  return *slot;
}

bool TsdfLayer::removeBlock(const BlockIndex& index) {
  if (blocks_.erase(index) == 0) return false;
  removed_[index] = generation_;
  return true;
}

const Voxel* TsdfLayer::findVoxel(const VoxelIndex& voxel) const {
  const BlockIndex block_index = blockOfVoxel(voxel);
  const Block* block = findBlock(block_index);
  if (!block) return nullptr;
  const VoxelIndex local = voxel - block_index * kBlockVoxels;
  return &block->at(local.x(), local.y(), local.z());
}

std::size_t TsdfLayer::numObservedVoxels() const {
  std::size_t count = 0;
  for (const auto& [index, block] : blocks_)
    for (const Voxel& v : block->voxels) count += v.weight > 0.0f;
  return count;
}

std::vector<BlockIndex> TsdfLayer::blocksChangedSince(std::uint64_t generation) const {
  std::vector<BlockIndex> out;
  for (const auto& [index, block] : blocks_)
    if (block->changed_generation > generation) out.push_back(index);
  return out;
}

std::vector<BlockIndex> TsdfLayer::blocksRemovedSince(std::uint64_t generation) const {
  std::vector<BlockIndex> out;
  for (const auto& [index, removed_generation] : removed_)
    if (removed_generation > generation) out.push_back(index);
  return out;
}

BlockIndex TsdfLayer::blockIndexOf(const Vec3d& point_m) const {
  const double inv = 1.0 / blockSize();
  return {static_cast<int>(std::floor(point_m.x() * inv)),
          static_cast<int>(std::floor(point_m.y() * inv)),
          static_cast<int>(std::floor(point_m.z() * inv))};
}

Aabb TsdfLayer::bounds() const {
  Aabb box;
  for (const auto& [index, block] : blocks_) {
    box.extend(blockOrigin(index));
    box.extend(blockOrigin(index + BlockIndex::Ones()));
  }
  return box;
}

std::size_t TsdfLayer::memoryBytes() const {
  // Each node of the hash table holds the key, the pointer and the bucket link.
  const std::size_t node_bytes = sizeof(BlockIndex) + sizeof(void*) * 2 + sizeof(std::size_t);
  return blocks_.size() * (sizeof(Block) + node_bytes) + blocks_.bucket_count() * sizeof(void*);
}

}  // namespace hobos::tsdf
