#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "hobos/core/error.h"
#include "hobos/io/atomic_file.h"
#include "hobos/io/map_file.h"
#include "support/scenes.h"
#include "support/temp_folder.h"

namespace hobos::io {
namespace {
namespace fs = std::filesystem;

struct MapFile : ::testing::Test {
  // Private patches (the last one active) and one public patch from another robot.
  manifold::ManifoldMap makeMap() {
    manifold::PrivateMapConfig config;
    config.integrator.truncation_m = 0.2f;
    manifold::ManifoldMap map(4, config), other(9, config);
    const auto scene = test::sphereScene();
    const auto K = test::smallCamera(64, 48);
    const auto poses = test::orbit(5, 1.5);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const DepthImage depth = scene.renderDepth(K, poses[i]);
      map.privateMap().integrate({depth, K, poses[i], double(i)});
      if (i < 2) other.privateMap().integrate({depth, K, poses[i], double(i)});
    }
    map.publicMap().apply(manifold::makePatchUpdate(*other.privateMap().find({9, 0}), 0));
    return map;
  }
  test::TempFolder temp{"hobos_map"};
  const fs::path& dir = temp.path();
};

void expectSameMaps(const manifold::ManifoldMap& a, const manifold::ManifoldMap& b) {
  EXPECT_EQ(a.robot(), b.robot());
  EXPECT_EQ(a.privateMap().nextPatchId(), b.privateMap().nextPatchId());
  const auto pa = a.allPatches(), pb = b.allPatches();
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa[i]->key, pb[i]->key);
    EXPECT_EQ(pa[i]->T_world_patch.matrix(), pb[i]->T_world_patch.matrix());
    EXPECT_EQ(pa[i]->lifetime.frames, pb[i]->lifetime.frames);
    ASSERT_EQ(pa[i]->tsdf.numBlocks(), pb[i]->tsdf.numBlocks());
    for (const auto& [index, block] : pa[i]->tsdf.blocks()) {
      const tsdf::Block* other = pb[i]->tsdf.findBlock(index);
      ASSERT_NE(other, nullptr);
      for (int v = 0; v < tsdf::kVoxelsPerBlock; ++v) {
        ASSERT_EQ(block->voxels[v].distance_m, other->voxels[v].distance_m);
        ASSERT_EQ(block->voxels[v].weight, other->voxels[v].weight);
      }
    }
  }
}

TEST_F(MapFile, RoundTripIsExact) {
  const auto map = makeMap();
  ASSERT_EQ(map.privateMap().size(), 3u);  // 144 degrees of turn end the first two patches
  ASSERT_EQ(map.publicMap().size(), 1u);
  const fs::path path = dir / "robot4.hmap";
  saveMap(path, map);
  const auto loaded = loadMap(path);
  expectSameMaps(map, loaded);
  EXPECT_EQ(loaded.publicMap().size(), 1u);
  // No temporary file is left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
}

TEST_F(MapFile, DamagedFilesAreRefusedNamingTheFile) {
  const fs::path path = dir / "map.hmap";
  saveMap(path, makeMap());
  const std::vector<std::uint8_t> good = readFileBytes(path);
  std::mt19937 rng(3);
  auto expectRefused = [&](const std::vector<std::uint8_t>& bytes) {
    writeFileAtomically(path, bytes);
    try {
      (void)loadMap(path);
      ADD_FAILURE() << "damaged map accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
  };
  expectRefused({});
  expectRefused(std::vector<std::uint8_t>(good.begin(), good.begin() + good.size() / 3));
  for (int trial = 0; trial < 30; ++trial) {
    auto flipped = good;
    flipped[rng() % flipped.size()] ^= std::uint8_t(1u << (rng() % 8));
    expectRefused(flipped);
  }
  EXPECT_THROW((void)loadMap(dir / "missing.hmap"), InputError);
}

TEST_F(MapFile, FailedWriteLeavesTheOldFile) {
  const fs::path path = dir / "map.hmap";
  saveMap(path, makeMap());
  const auto before = readFileBytes(path);
  EXPECT_THROW(writeFileAtomically(path,
                                   [](std::ostream& out) {
                                     out << "half a map";
                                     throw InputError("disk full");
                                   }),
               InputError);
  EXPECT_EQ(readFileBytes(path), before);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  EXPECT_THROW(saveMap(dir / "no" / "such" / "folder.hmap", makeMap()), InputError);
}

}  // namespace
}  // namespace hobos::io
