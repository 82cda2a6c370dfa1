// Grid codec: round trips of whole grids and deltas, every single bit flip and truncation of a
// small encoded grid refused with InputError, messages naming the source.

#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "explore/grid_reference.h"
#include "hobos/core/error.h"
#include "hobos/explore/grid_codec.h"
#include "hobos/explore/grid_merge.h"

namespace hobos::explore {
namespace {

using test::boxConfig;

ExplorationGrid randomGrid(const ExplorationGridConfig& config, unsigned seed, int operations) {
  std::mt19937 rng(seed);
  ExplorationGrid grid(config);
  test::randomOperations(grid, rng, operations);
  for (const RobotId robot : {0u, 2u, 5u, 4000000000u})
    grid.setIntentions(robot, test::randomCells(grid, rng, 1 + int(rng() % 30)));
  grid.setIntentions(2, test::randomCells(grid, rng, 12));  // epoch 2
  grid.setIntentions(7, {});                                // an empty set travels too
  return grid;
}

TEST(GridCodec, WholeGridRoundTrip) {
  const ExplorationGrid grid =
      randomGrid(boxConfig(Vec3d(-3.1, 0.4, -0.2), Vec3d(2.9, 5.0, 2.2)), 1, 900);
  const std::vector<std::uint8_t> bytes = encodeGrid(grid);
  std::uint64_t generation = 0;
  const ExplorationGrid decoded = decodeGrid(bytes, "test", &generation);
  EXPECT_EQ(generation, grid.generation());
  test::expectSameGrid(decoded, grid);  // all 32 bits of every cell, every intention set
  EXPECT_EQ(decoded.config().box_world.max, grid.config().box_world.max);
  EXPECT_EQ(decoded.numExplored(), grid.numExplored());
  EXPECT_EQ(decoded.numOccupied(), grid.numOccupied());
  EXPECT_EQ(decoded.numBorder(), grid.numBorder());
  test::expectConsistentWithBruteForce(decoded);
  // zstd makes the 32-bit words cheap: far below 4 bytes per cell.
  EXPECT_LT(bytes.size(), grid.numCells());
  // Decoding the same bytes again gives the same grid; an empty grid round-trips too.
  test::expectSameGrid(decodeGrid(bytes), decoded);
  const ExplorationGrid empty(grid.config());
  test::expectSameGrid(decodeGrid(encodeGrid(empty)), empty);
}

TEST(GridCodec, DeltaRoundTripAndReplay) {
  const ExplorationGridConfig config = boxConfig(Vec3d(0, 0, 0), Vec3d(4.0, 3.0, 1.6));
  ExplorationGrid sender = randomGrid(config, 2, 300);
  ExplorationGrid receiver(config);
  std::mt19937 rng(9);
  std::uint64_t sent = 0;
  for (int step = 0; step < 5; ++step) {
    const GridDelta delta = collectDelta(sender, sent);
    const GridDelta decoded = decodeGridDelta(encodeGridDelta(delta));
    EXPECT_EQ(decoded.since_generation, delta.since_generation);
    EXPECT_EQ(decoded.generation, delta.generation);
    EXPECT_EQ(decoded.cells, delta.cells);
    EXPECT_EQ(decoded.intentions, delta.intentions);
    EXPECT_TRUE(decoded.geometry.box_world.min == config.box_world.min &&
                decoded.geometry.box_world.max == config.box_world.max &&
                decoded.geometry.cell_size_m == config.cell_size_m);
    applyDelta(receiver, decoded);
    sent = delta.generation;
    test::randomOperations(sender, rng, 30, /*grow_only=*/true);
    sender.setIntentions(RobotId(step), test::randomCells(sender, rng, 10));
  }
  applyDelta(receiver, decodeGridDelta(encodeGridDelta(collectDelta(sender, sent))));
  test::expectSameGrid(receiver, sender);
}

TEST(GridCodec, EveryBitFlipAndTruncationOfASmallGridIsRefused) {
  const ExplorationGrid grid = randomGrid(boxConfig(Vec3d(0, 0, 0), Vec3d(1.2, 1.0, 0.8)), 3, 40);
  const std::vector<std::uint8_t> bytes = encodeGrid(grid);
  ASSERT_LT(bytes.size(), 1000u);
  int undetected = 0;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<std::uint8_t> flipped = bytes;
      flipped[i] ^= std::uint8_t(1u << bit);
      try {
        (void)decodeGrid(flipped);
        ++undetected;
      } catch (const InputError&) {
      }
    }
  }
  EXPECT_EQ(undetected, 0) << "of " << bytes.size() * 8 << " flips";
  for (std::size_t cut = 0; cut < bytes.size(); ++cut)
    EXPECT_THROW((void)decodeGrid(std::span(bytes).first(cut)), InputError) << cut;
  std::vector<std::uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_THROW((void)decodeGrid(longer), InputError);
  // The same for a delta.
  const std::vector<std::uint8_t> delta = encodeGridDelta(collectDelta(grid, 0));
  for (std::size_t i = 0; i < delta.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<std::uint8_t> flipped = delta;
      flipped[i] ^= std::uint8_t(1u << bit);
      EXPECT_THROW((void)decodeGridDelta(flipped), InputError) << i << ":" << bit;
    }
}

TEST(GridCodec, RandomBytesWrongKindsAndMessages) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<std::uint8_t> noise(rng() % 3000);
    for (auto& b : noise) b = std::uint8_t(rng());
    if (trial % 2 && noise.size() >= 4) std::copy_n("HOBG", 4, noise.begin());
    EXPECT_THROW((void)decodeGrid(noise), InputError);
    EXPECT_THROW((void)decodeGridDelta(noise), InputError);
  }
  const ExplorationGrid grid = randomGrid(boxConfig(Vec3d(0, 0, 0), Vec3d(1, 1, 1)), 5, 20);
  const std::vector<std::uint8_t> whole = encodeGrid(grid);
  const std::vector<std::uint8_t> delta = encodeGridDelta(collectDelta(grid, 0));
  // The header is pinned: magic, version 1, kind.
  EXPECT_EQ(std::vector<std::uint8_t>(whole.begin(), whole.begin() + 8),
            (std::vector<std::uint8_t>{'H', 'O', 'B', 'G', 1, 0, 1, 0}));
  EXPECT_EQ(delta[6], 2);
  auto message = [](auto&& decode) {
    try {
      decode();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(
      message([&] { (void)decodeGrid(delta, "robot 3 link"); }).find("robot 3 link: a grid delta"),
      std::string::npos);
  EXPECT_NE(message([&] { (void)decodeGridDelta(whole, "robot 3 link"); }).find("not a delta"),
            std::string::npos);
  std::vector<std::uint8_t> damaged = whole;
  damaged[whole.size() / 2] ^= 0x10;
  EXPECT_NE(message([&] { (void)decodeGrid(damaged, "file x"); }).find("file x: checksum"),
            std::string::npos);
  EXPECT_NE(message([&] {
              (void)decodeGrid(std::vector<std::uint8_t>{'H', 'O'}, "f");
            }).find("truncated"),
            std::string::npos);
}

// Bytes with a valid checksum but inconsistent content (a forged or buggy sender) are refused
// by the payload checks.
TEST(GridCodec, InconsistentContentIsRefused) {
  const ExplorationGrid grid = randomGrid(boxConfig(Vec3d(0, 0, 0), Vec3d(1, 1, 1)), 6, 30);
  const GridDelta good = collectDelta(grid, 0);
  ASSERT_GE(good.cells.size(), 2u);
  ASSERT_GE(good.intentions.size(), 2u);
  const std::vector<std::function<void(GridDelta&)>> breakages = {
      [](GridDelta& d) { std::swap(d.cells[0], d.cells[1]); },             // out of order
      [](GridDelta& d) { d.cells[1].id = d.cells[0].id; },                 // twice
      [&](GridDelta& d) { d.cells.back().id = CellId(grid.numCells()); },  // outside
      [](GridDelta& d) { d.cells[0].status = kOccupiedBit; },              // occupied, unexplored
      [](GridDelta& d) { d.cells[0].status = 0u; },                        // nothing to merge
      [](GridDelta& d) { d.intentions[0].epoch = 0; },
      [](GridDelta& d) { std::swap(d.intentions[0], d.intentions[1]); },  // robot order
      [&](GridDelta& d) { d.intentions[0].cells.push_back(CellId(grid.numCells())); },
      [](GridDelta& d) { d.geometry.cell_size_m = 0.0; },
      [](GridDelta& d) { d.geometry.box_world.max.x() = d.geometry.box_world.min.x(); },
      [](GridDelta& d) { d.since_generation = d.generation + 1; }};
  EXPECT_NO_THROW((void)decodeGridDelta(encodeGridDelta(good)));
  for (std::size_t i = 0; i < breakages.size(); ++i) {
    GridDelta bad = good;
    breakages[i](bad);
    EXPECT_THROW((void)decodeGridDelta(encodeGridDelta(bad)), InputError) << "breakage " << i;
  }
}

}  // namespace
}  // namespace hobos::explore
