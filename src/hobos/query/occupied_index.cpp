#include "hobos/query/occupied_index.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hobos::query {

namespace {

// Centres beyond this are not indexed (the queries refuse such points too).
constexpr double kMaxCoordinate_m = 1e6;

}  // namespace

OccupiedIndex::OccupiedIndex(double cell_m, IsOccupied is_occupied)
    : cell_m_(cell_m), is_occupied_(std::move(is_occupied)) {
  if (!(cell_m > 0.0) || !std::isfinite(cell_m))
    throw std::invalid_argument("OccupiedIndex: cell_m must be positive and finite");
  if (!is_occupied_) throw std::invalid_argument("OccupiedIndex: empty occupancy test");
}

void OccupiedIndex::dropBlock(BlockEntry& block) {
  for (const Vec3i& cell : block.cells) {
    const auto it = cells_.find(cell);
    if (it == cells_.end()) continue;
    const std::size_t before = it->second.size();
    std::erase_if(it->second, [&](const Point& p) { return p.slot == block.slot; });
    points_ -= before - it->second.size();
    if (it->second.empty()) cells_.erase(it);
  }
  block.cells.clear();
  free_slots_.push_back(block.slot);
}

void OccupiedIndex::addBlock(const manifold::Patch& patch, const tsdf::BlockIndex& index,
                             PatchEntry& entry) {
  const tsdf::Block* block = patch.tsdf.findBlock(index);
  if (block == nullptr) return;
  std::uint32_t slot = next_slot_;
  if (!free_slots_.empty()) {
    slot = free_slots_.back();
    free_slots_.pop_back();
  } else {
    ++next_slot_;
  }
  BlockEntry& added = entry.blocks[index];
  added.slot = slot;
  for (int i = 0; i < tsdf::kVoxelsPerBlock; ++i) {
    if (!is_occupied_(block->voxels[i])) continue;
    const Vec3d c = patch.T_world_patch * patch.tsdf.voxelCenter(tsdf::globalVoxelIndex(index, i));
    if (!c.allFinite() || c.cwiseAbs().maxCoeff() > kMaxCoordinate_m) continue;
    const Vec3i cell = cellOf(c);
    if (std::find(added.cells.begin(), added.cells.end(), cell) == added.cells.end())
      added.cells.push_back(cell);
    cells_[cell].push_back({c, slot});
    ++points_;
  }
}

OccupiedIndexStats OccupiedIndex::update(const manifold::ManifoldMap& map) {
  OccupiedIndexStats stats;
  for (auto& [key, entry] : patches_) entry.seen = false;
  for (const manifold::Patch* patch : map.allPatches()) {
    PatchEntry& entry = patches_[patch->key];
    entry.seen = true;
    const std::uint64_t generation = patch->tsdf.generation();
    const bool moved = entry.T_world_patch.matrix() != patch->T_world_patch.matrix();
    if (!moved && entry.generation == generation) continue;
    if (moved || entry.generation == 0) {
      // New or moved: every block.
      for (auto& [index, block] : entry.blocks) dropBlock(block);
      stats.blocks_dropped += entry.blocks.size();
      entry.blocks.clear();
      entry.T_world_patch = patch->T_world_patch;
      for (const auto& [index, block] : patch->tsdf.blocks()) addBlock(*patch, index, entry);
      stats.blocks_reindexed += patch->tsdf.numBlocks();
      ++stats.patches_reindexed;
    } else {
      for (const tsdf::BlockIndex& index : patch->tsdf.blocksRemovedSince(entry.generation)) {
        const auto it = entry.blocks.find(index);
        if (it == entry.blocks.end()) continue;
        dropBlock(it->second);
        entry.blocks.erase(it);
        ++stats.blocks_dropped;
      }
      for (const tsdf::BlockIndex& index : patch->tsdf.blocksChangedSince(entry.generation)) {
        if (const auto it = entry.blocks.find(index); it != entry.blocks.end()) {
          dropBlock(it->second);
          entry.blocks.erase(it);
        }
        addBlock(*patch, index, entry);
        ++stats.blocks_reindexed;
      }
    }
    entry.generation = generation;
  }
  for (auto it = patches_.begin(); it != patches_.end();) {
    if (it->second.seen) {
      ++it;
      continue;
    }
    for (auto& [index, block] : it->second.blocks) dropBlock(block);
    stats.blocks_dropped += it->second.blocks.size();
    it = patches_.erase(it);
  }
  return stats;
}

}  // namespace hobos::query
