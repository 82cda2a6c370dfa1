#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "hobos/core/error.h"
#include "hobos/io/map_server_file.h"

namespace hobos::io {
namespace {

namespace fs = std::filesystem;

class MapServerFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("hobos_map_server_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static MapServerMap randomMap() {
    MapServerMap map;
    map.width = 37;
    map.height = 23;
    map.resolution_m = 0.2;
    map.origin_x_m = -3.4;
    map.origin_y_m = 1.25;
    map.origin_yaw_rad = 0.1;
    std::mt19937 rng(3);
    for (int i = 0; i < map.width * map.height; ++i) {
      const int r = int(rng() % 3);
      map.cells.push_back(r == 0 ? kMapFree : r == 1 ? kMapOccupied : kMapUnknown);
    }
    return map;
  }

  void writeText(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
  }

  // Expects readMapServer to throw an InputError whose message holds `needle`.
  void expectRefused(const fs::path& yaml, const std::string& needle) {
    try {
      (void)readMapServer(yaml);
      ADD_FAILURE() << "accepted " << yaml;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }

  fs::path dir_;
};

TEST_F(MapServerFileTest, RoundTripIsIdentical) {
  const MapServerMap map = randomMap();
  const fs::path yaml = dir_ / "map.yaml";
  writeMapServer(yaml, map);
  EXPECT_TRUE(fs::exists(dir_ / "map.pgm"));
  const MapServerMap back = readMapServer(yaml);
  EXPECT_EQ(back, map);
}

TEST_F(MapServerFileTest, PixelsFollowMapServerConventions) {
  MapServerMap map;
  map.width = 3;
  map.height = 2;
  map.cells = {kMapOccupied, kMapFree, kMapUnknown, kMapFree, kMapFree, kMapFree};
  writeMapServer(dir_ / "m.yaml", map);
  std::ifstream in(dir_ / "m.pgm", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  ASSERT_GE(bytes.size(), 6u);
  EXPECT_EQ(bytes.substr(0, 3), "P5\n");
  const std::string pixels = bytes.substr(bytes.size() - 6);
  // Top image row is the highest y (row 1): all free, then row 0.
  EXPECT_EQ(pixels, std::string("\xfe\xfe\xfe\x00\xfe\xcd", 6));
  std::ifstream yaml_in(dir_ / "m.yaml");
  const std::string yaml((std::istreambuf_iterator<char>(yaml_in)), {});
  for (const char* key : {"image: m.pgm", "resolution: 0.2", "origin: [0, 0, 0]", "negate: 0",
                          "occupied_thresh: 0.65", "free_thresh: 0.196"})
    EXPECT_NE(yaml.find(key), std::string::npos) << key;
}

TEST_F(MapServerFileTest, BadMapsAreNotWritten) {
  MapServerMap map = randomMap();
  map.cells.pop_back();
  EXPECT_THROW(writeMapServer(dir_ / "a.yaml", map), InputError);
  map = randomMap();
  map.cells[4] = 50;
  EXPECT_THROW(writeMapServer(dir_ / "a.yaml", map), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "a.yaml"));
}

TEST_F(MapServerFileTest, BrokenFilesAreRefused) {
  const MapServerMap map = randomMap();
  const fs::path yaml = dir_ / "map.yaml";
  writeMapServer(yaml, map);
  const std::string good_yaml =
      "image: map.pgm\nresolution: 0.2\norigin: [0, 0, 0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n";

  writeText(yaml,
            "image: map.pgm\nresolution: 0.2\norigin: [0, 0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  expectRefused(yaml, "map.yaml:3");
  writeText(yaml,
            "image: map.pgm\nresolution: -1\norigin: [0, 0, 0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  expectRefused(yaml, "map.yaml:2");
  writeText(yaml, "image: map.pgm\nresolution: 0.2\norigin: [0, 0, 0]\n");
  expectRefused(yaml, "negate");
  writeText(yaml, "image: map.pgm\nresolution: [oops\n");
  expectRefused(yaml, "map.yaml:");
  writeText(yaml, "image: missing.pgm\n" + good_yaml.substr(good_yaml.find('\n') + 1));
  expectRefused(yaml, "missing.pgm");

  writeText(yaml, good_yaml);
  writeText(dir_ / "map.pgm", "P2\n3 2\n255\n");
  expectRefused(yaml, "map.pgm:1");
  writeText(dir_ / "map.pgm", "P5\n# comment\n3 x\n255\n");
  expectRefused(yaml, "map.pgm:3");
  writeText(dir_ / "map.pgm", "P5\n3 2\n255\n\x01\x02");
  expectRefused(yaml, "pixel bytes");
  writeText(dir_ / "map.pgm", "P5\n3 2\n");
  expectRefused(yaml, "map.pgm:3");
}

// Empty floor plans: an empty YAML, one of comments only, an empty PGM and one of no pixels.
TEST_F(MapServerFileTest, EmptyFilesAreRefused) {
  const fs::path yaml = dir_ / "plan.yaml";
  writeText(yaml, "");
  expectRefused(yaml, "plan.yaml:1: expected a map of keys");
  writeText(yaml, "# nothing here\n");
  expectRefused(yaml, "plan.yaml:1: expected a map of keys");
  writeText(yaml,
            "image: plan.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  writeText(dir_ / "plan.pgm", "");
  expectRefused(yaml, "plan.pgm:1: unexpected end of the PGM header");
  writeText(dir_ / "plan.pgm", "P5\n0 0\n255\n");
  expectRefused(yaml, "plan.pgm:2: bad PGM width '0'");
}

}  // namespace
}  // namespace hobos::io
