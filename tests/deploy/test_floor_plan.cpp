// The floor plan: parsing and its errors, the paper maps' analytic free counts, and the
// connected parts of the free space against hand counts.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/deploy/connectivity.h"
#include "hobos/deploy/floor_plan.h"
#include "hobos/deploy/paper_floor_plans.h"

namespace hobos::deploy {
namespace {

// The message of the InputError that f throws ("" when it throws none).
template <typename F>
std::string inputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FloorPlan, ParsesRowsAndWritesThemBack) {
  const std::vector<std::string> rows = {"..#.", "#...", "...."};
  const FloorPlan plan = FloorPlan::fromRows(rows);
  EXPECT_EQ(plan.width(), 4);
  EXPECT_EQ(plan.height(), 3);
  EXPECT_EQ(plan.freeCount(), 10);
  EXPECT_FALSE(plan.isFree(2, 0));
  EXPECT_FALSE(plan.isFree(0, 1));
  EXPECT_TRUE(plan.isFree(3, 2));
  EXPECT_FALSE(plan.isFree(4, 0));  // out of bounds is not free
  EXPECT_EQ(plan.toRows(), rows);
}

TEST(FloorPlan, NeighboursAreTheFreeFourNeighbours) {
  const FloorPlan plan = FloorPlan::fromRows(std::vector<std::string>{".#.", "...", "..#"});
  std::vector<int> around_centre;
  plan.forEachFreeNeighbour(plan.index(1, 1), [&](int n) { around_centre.push_back(n); });
  EXPECT_EQ(around_centre,
            (std::vector<int>{plan.index(2, 1), plan.index(0, 1), plan.index(1, 2)}));
  std::vector<int> around_corner;
  plan.forEachFreeNeighbour(plan.index(0, 0), [&](int n) { around_corner.push_back(n); });
  EXPECT_EQ(around_corner, (std::vector<int>{plan.index(0, 1)}));
}

TEST(FloorPlan, MalformedPlansAreInputErrors) {
  EXPECT_NE(
      inputErrorOf([] { (void)FloorPlan::fromRows(std::vector<std::string>{}); }).find("no rows"),
      std::string::npos);
  EXPECT_NE(inputErrorOf([] {
              (void)FloorPlan::fromRows(std::vector<std::string>{""});
            }).find("row 0 is empty"),
            std::string::npos);
  EXPECT_NE(inputErrorOf([] {
              (void)FloorPlan::fromRows(std::vector<std::string>{"...", ".."});
            }).find("row 1 has 2 squares"),
            std::string::npos);
  EXPECT_NE(inputErrorOf([] {
              (void)FloorPlan::fromRows(std::vector<std::string>{"...", ".x."});
            }).find("row 1, column 1"),
            std::string::npos);
  EXPECT_THROW(FloorPlan(0, 5), InputError);
  EXPECT_THROW(FloorPlan(5, -1), InputError);
}

TEST(FloorPlan, PaperMapsHaveTheirAnalyticFreeCountsAndAreConnected) {
  const FloorPlan u = uShapedFloorPlan();
  EXPECT_EQ(u.freeCount(), 60 * 45 - 20 * 30);
  EXPECT_FALSE(u.isFree(20, 0));
  EXPECT_FALSE(u.isFree(39, 29));
  EXPECT_TRUE(u.isFree(39, 30));
  EXPECT_TRUE(u.isFree(19, 0));
  const FloorPlan holes = floorPlanWithHoles();
  EXPECT_EQ(holes.freeCount(), 60 * 45 - 6 * 48);
  EXPECT_EQ(findFreeSpaceParts(u).size, std::vector<int>{u.freeCount()});
  EXPECT_EQ(findFreeSpaceParts(holes).size, std::vector<int>{holes.freeCount()});
}

TEST(FreeSpaceParts, CountsHandDrawnParts) {
  const FloorPlan plan = FloorPlan::fromRows(std::vector<std::string>{"..#...",  //
                                                                      "..#.#.",  //
                                                                      "###.#.",  //
                                                                      ".#..#."});
  const FreeSpaceParts parts = findFreeSpaceParts(plan);
  // Parts by first square: the 2x2 top-left block, the middle column and its foot, the right
  // column (joined to the middle one through the top row), the lone square at (0, 3).
  EXPECT_EQ(parts.size, (std::vector<int>{4, 10, 1}));
  EXPECT_EQ(parts.part_of[static_cast<std::size_t>(plan.index(0, 3))], 2);
  EXPECT_EQ(parts.part_of[static_cast<std::size_t>(plan.index(2, 0))], kUnclaimed);
  const FloorPlan kept = keepOnlyPart(plan, parts, 1);
  EXPECT_EQ(kept.freeCount(), 10);
  EXPECT_FALSE(kept.isFree(0, 0));
  EXPECT_TRUE(kept.isFree(5, 3));
}

}  // namespace
}  // namespace hobos::deploy
