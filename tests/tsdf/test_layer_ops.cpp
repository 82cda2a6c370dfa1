// Weight filter, trilinear interpolation and generations of the TSDF layer.
#include <gtest/gtest.h>

#include "hobos/tsdf/interpolation.h"
#include "hobos/tsdf/weight_filter.h"

namespace hobos::tsdf {
namespace {

// Fills every voxel of the blocks in [lo, hi] with a field f(p) and weight 1.
template <typename Field>
void fill(TsdfLayer& layer, const BlockIndex& lo, const BlockIndex& hi, Field f) {
  layer.beginChange();
  for (int bz = lo.z(); bz <= hi.z(); ++bz)
    for (int by = lo.y(); by <= hi.y(); ++by)
      for (int bx = lo.x(); bx <= hi.x(); ++bx) {
        Block& block = layer.allocateBlock({bx, by, bz});
        for (int z = 0; z < kBlockVoxels; ++z)
          for (int y = 0; y < kBlockVoxels; ++y)
            for (int x = 0; x < kBlockVoxels; ++x) {
              const Vec3d p =
                  layer.voxelCenter(BlockIndex(bx, by, bz) * kBlockVoxels + VoxelIndex(x, y, z));
              block.at(x, y, z) = Voxel{float(f(p)), 1.0f};
            }
      }
}

TEST(Interpolation, ExactOnLinearFields) {
  TsdfLayer layer(0.1f);
  auto field = [](const Vec3d& p) { return 0.3 * p.x() - 0.2 * p.y() + 0.7 * p.z() + 0.05; };
  fill(layer, {-1, -1, -1}, {0, 0, 0}, field);
  for (const Vec3d& p : {Vec3d(0.0, 0.0, 0.0), Vec3d(-0.33, 0.21, -0.4), Vec3d(0.61, -0.7, 0.05),
                         Vec3d(-0.749, 0.749, 0.1)}) {
    const auto sample = interpolate(layer, p);
    ASSERT_TRUE(sample.has_value()) << p.transpose();
    EXPECT_NEAR(sample->distance_m, field(p), 1e-6);
    EXPECT_NEAR(sample->weight, 1.0, 1e-6);
  }
  // Beyond the outermost voxel centres a neighbour is missing: no value.
  EXPECT_FALSE(interpolate(layer, Vec3d(0.77, 0.0, 0.0)).has_value());
}

TEST(Interpolation, NoneWhereANeighbourIsUnobserved) {
  TsdfLayer layer(0.1f);
  fill(layer, {0, 0, 0}, {0, 0, 0}, [](const Vec3d&) { return 0.1; });
  EXPECT_TRUE(interpolate(layer, Vec3d(0.3, 0.3, 0.3)).has_value());
  layer.findBlock({0, 0, 0})->at(3, 3, 3) = Voxel{};
  EXPECT_FALSE(interpolate(layer, Vec3d(0.3, 0.3, 0.3)).has_value());
  EXPECT_FALSE(nearestVoxel(layer, Vec3d(0.35, 0.35, 0.35)).has_value());
  EXPECT_TRUE(nearestVoxel(layer, Vec3d(0.45, 0.35, 0.35)).has_value());
}

TEST(WeightFilter, DeletesLightVoxelsThenEmptyBlocks) {
  TsdfLayer layer(0.1f);
  fill(layer, {0, 0, 0}, {1, 0, 0}, [](const Vec3d&) { return 0.0; });
  for (Voxel& v : layer.findBlock({1, 0, 0})->voxels) v.weight = 0.01f;  // all light
  layer.findBlock({0, 0, 0})->at(1, 2, 3).weight = 0.02f;                // one light voxel
  const std::uint64_t before = layer.generation();
  const auto stats = filterByWeight(layer, 0.05f);
  EXPECT_EQ(stats.removed_voxels, std::size_t(kVoxelsPerBlock + 1));
  EXPECT_EQ(stats.removed_blocks, 1u);
  EXPECT_EQ(layer.numBlocks(), 1u);
  EXPECT_EQ(layer.findBlock({0, 0, 0})->at(1, 2, 3).weight, 0.0f);
  EXPECT_EQ(layer.numObservedVoxels(), std::size_t(kVoxelsPerBlock - 1));
  EXPECT_EQ(layer.blocksRemovedSince(before), std::vector<BlockIndex>{BlockIndex(1, 0, 0)});
  EXPECT_EQ(layer.blocksChangedSince(before), std::vector<BlockIndex>{BlockIndex(0, 0, 0)});
}

TEST(Layer, GenerationsTrackChanges) {
  TsdfLayer layer(0.05f);
  fill(layer, {0, 0, 0}, {2, 0, 0}, [](const Vec3d&) { return 0.0; });
  const std::uint64_t g = layer.generation();
  EXPECT_EQ(layer.blocksChangedSince(0).size(), 3u);
  EXPECT_TRUE(layer.blocksChangedSince(g).empty());
  fill(layer, {1, 0, 0}, {1, 0, 0}, [](const Vec3d&) { return 0.1; });
  EXPECT_EQ(layer.blocksChangedSince(g), std::vector<BlockIndex>{BlockIndex(1, 0, 0)});
  EXPECT_EQ(layer.blockIndexOf(Vec3d(-0.01, 0.39, 0.41)), BlockIndex(-1, 0, 1));
  EXPECT_EQ(blockOfVoxel(VoxelIndex(-1, -8, -9)), BlockIndex(-1, -1, -2));
}

}  // namespace
}  // namespace hobos::tsdf
