#include <gtest/gtest.h>

#include <random>

#include "hobos/core/error.h"
#include "hobos/tsdf/delta_codec.h"
#include "hobos/tsdf/integrator.h"
#include "hobos/tsdf/weight_filter.h"
#include "support/scenes.h"

namespace hobos::tsdf {
namespace {

void expectSameVoxels(const TsdfLayer& a, const TsdfLayer& b) {
  ASSERT_EQ(a.numBlocks(), b.numBlocks());
  for (const auto& [index, block] : a.blocks()) {
    const Block* other = b.findBlock(index);
    ASSERT_NE(other, nullptr);
    for (int i = 0; i < kVoxelsPerBlock; ++i) {
      ASSERT_EQ(block->voxels[i].distance_m, other->voxels[i].distance_m);
      ASSERT_EQ(block->voxels[i].weight, other->voxels[i].weight);
    }
  }
}

class DeltaTest : public ::testing::Test {
 protected:
  void integrate(int first, int count) {
    for (int i = first; i < first + count; ++i)
      integrator_.integrateDepth(layer_, scene_.renderDepth(K_, poses_[i]), K_, poses_[i]);
  }
  sim::AnalyticScene scene_ = test::sphereScene();
  PinholeIntrinsics K_ = test::smallCamera(80, 60);
  std::vector<Transform> poses_ = test::orbit(8, 1.5);
  TsdfIntegrator integrator_{IntegratorConfig{}};
  TsdfLayer layer_{0.05f};
};

TEST_F(DeltaTest, LayerRebuiltFromDeltasEqualsTheOriginal) {
  TsdfLayer copy(0.05f);
  std::uint64_t sent = 0;
  for (int step = 0; step < 4; ++step) {
    integrate(2 * step, 2);
    if (step == 2) filterByWeight(layer_, 0.2f);  // removals travel too
    applyDelta(copy, encodeDelta(layer_, sent));
    sent = layer_.generation();
    SCOPED_TRACE(step);
    expectSameVoxels(layer_, copy);
  }
}

TEST_F(DeltaTest, HoldsOnlyBlocksChangedAfterTheGeneration) {
  integrate(0, 4);
  const std::uint64_t g = layer_.generation();
  const std::size_t blocks_before = layer_.numBlocks();
  integrate(4, 1);
  const LayerDelta delta = decodeDelta(encodeDelta(layer_, g));
  const auto changed = layer_.blocksChangedSince(g);
  ASSERT_EQ(delta.blocks.size(), changed.size());
  EXPECT_LT(delta.blocks.size(), layer_.numBlocks());
  EXPECT_GT(layer_.numBlocks(), blocks_before - 1);
  for (const auto& [index, block] : delta.blocks)
    EXPECT_GT(layer_.findBlock(index)->changed_generation, g);
  EXPECT_TRUE(decodeDelta(encodeDelta(layer_, layer_.generation())).blocks.empty());
}

TEST_F(DeltaTest, DamagedBytesAreRejectedAndChangeNothing) {
  integrate(0, 3);
  const std::vector<std::uint8_t> bytes = encodeDelta(layer_, 0);
  TsdfLayer target(0.05f);
  integrate(3, 1);
  applyDelta(target, encodeDelta(layer_, 0));
  const TsdfLayer before = target;

  auto expectRejected = [&](const std::vector<std::uint8_t>& damaged, const char* what) {
    EXPECT_THROW(applyDelta(target, damaged), InputError) << what;
    expectSameVoxels(before, target);
  };
  for (std::size_t cut :
       {std::size_t(0), std::size_t(3), std::size_t(10), bytes.size() / 2, bytes.size() - 1})
    expectRejected(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + cut), "truncated");
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::uint8_t> flipped = bytes;
    flipped[rng() % flipped.size()] ^= std::uint8_t(1u << (rng() % 8));
    expectRejected(flipped, "bit flip");
  }
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<std::uint8_t> noise(rng() % 5000);
    for (auto& b : noise) b = std::uint8_t(rng());
    expectRejected(noise, "random bytes");
  }
  TsdfLayer other_voxel_size(0.1f);
  EXPECT_THROW(applyDelta(other_voxel_size, bytes), InputError);
  EXPECT_EQ(other_voxel_size.numBlocks(), 0u);
}

TEST_F(DeltaTest, MessageNamesTheSource) {
  try {
    (void)decodeDelta(std::vector<std::uint8_t>{'H', 'O'}, "robot 3 link");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot 3 link"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos);
  }
}

}  // namespace
}  // namespace hobos::tsdf
