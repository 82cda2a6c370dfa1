// The utility U of a view (paper 000, Eq. (5)): unexplored cells it would observe, with other
// robots' intentions counted as explored; frustum and visibility models against brute force.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "explore/grid_reference.h"
#include "hobos/core/error.h"
#include "hobos/explore/sensor_marking.h"
#include "hobos/explore/view_utility.h"

namespace hobos::explore {
namespace {

using test::boxConfig;

class ViewUtility : public ::testing::Test {
 protected:
  // 8 x 6 x 2.4 m at 0.2 m.
  ExplorationGrid grid_{boxConfig(Vec3d(-2, -3, 0), Vec3d(6, 3, 2.4))};
  SensorFrustum frustum_;
  Vec3d position_ = Vec3d(0.03, 0.05, 0.45);  // the robot's camera height
  double yaw_ = 0.1;

  // Brute force: cells whose centre is in the pyramid at the view, unexplored, and not in the
  // intention set of a robot other than `robot`.
  std::vector<Vec3i> bruteForce(const Vec3d& position, double yaw, RobotId robot) const {
    const Transform T_sensor_world = viewPose(position, yaw).inverse();
    std::vector<Vec3i> cells;
    for (CellId id = 0; id < grid_.numCells(); ++id) {
      const Vec3i cell = grid_.cellAt(id);
      if (!frustum_.containsPoint(T_sensor_world * grid_.centerOf(cell))) continue;
      if (grid_.status(id) & kExploredBit) continue;
      bool intended = false;
      for (const auto& [owner, set] : grid_.intentions())
        intended |= owner != robot && std::binary_search(set.cells.begin(), set.cells.end(), id);
      if (!intended) cells.push_back(cell);
    }
    return cells;
  }
};

TEST_F(ViewUtility, FrustumModeCountsTheUnexploredCellsInThePyramid) {
  const std::vector<Vec3i> expected = bruteForce(position_, yaw_, 0);
  ASSERT_GT(expected.size(), 2000u);
  EXPECT_EQ(cellsVisibleFrom(grid_, position_, yaw_, frustum_, 0), expected);
  EXPECT_EQ(countUnexploredVisible(grid_, position_, yaw_, frustum_, 0), expected.size());
  // Explore part of it: those no longer count.
  (void)markFrustum(grid_, viewPose(position_ + Vec3d(0, 0.8, 0), yaw_ + 0.5), frustum_);
  const std::vector<Vec3i> rest = bruteForce(position_, yaw_, 0);
  EXPECT_LT(rest.size(), expected.size());
  EXPECT_EQ(countUnexploredVisible(grid_, position_, yaw_, frustum_, 0), rest.size());
  (void)markFrustum(grid_, viewPose(position_, yaw_), frustum_);
  EXPECT_EQ(countUnexploredVisible(grid_, position_, yaw_, frustum_, 0), 0u);
}

TEST_F(ViewUtility, IntentionsOfOthersLowerTheCount) {
  const std::size_t alone = countUnexploredVisible(grid_, position_, yaw_, frustum_, 0);
  // Robot 1 plans a view overlapping robot 0's and sets its intentions (Algorithm 2); robot 9,
  // beyond the paper's four bits, another one.
  const std::vector<Vec3i> robot1 =
      cellsVisibleFrom(grid_, position_ + Vec3d(0.6, 0.4, 0), yaw_ + 0.6, frustum_, 1);
  grid_.setIntentions(1, robot1);
  const std::size_t with_one = countUnexploredVisible(grid_, position_, yaw_, frustum_, 0);
  EXPECT_LT(with_one, alone);
  EXPECT_EQ(with_one, bruteForce(position_, yaw_, 0).size());
  // A robot's own intentions do not count as explored for itself.
  EXPECT_EQ(countUnexploredVisible(grid_, position_, yaw_, frustum_, 1), alone);
  grid_.setIntentions(
      9, cellsVisibleFrom(grid_, position_ + Vec3d(0.5, -0.6, 0), yaw_ - 0.5, frustum_, 9));
  const std::size_t with_two = countUnexploredVisible(grid_, position_, yaw_, frustum_, 0);
  EXPECT_LT(with_two, with_one);
  EXPECT_EQ(with_two, bruteForce(position_, yaw_, 0).size());
  EXPECT_EQ(cellsVisibleFrom(grid_, position_, yaw_, frustum_, 0), bruteForce(position_, yaw_, 0));
  // Robot 9's count ignores its own set but not robot 1's.
  EXPECT_EQ(countUnexploredVisible(grid_, position_, yaw_, frustum_, 9),
            bruteForce(position_, yaw_, 9).size());
  // The same in the visibility model.
  ExplorationGrid empty(grid_.config());
  const std::size_t visible_alone =
      countUnexploredVisible(empty, position_, yaw_, frustum_, 0, ViewMode::kVisibility);
  const std::size_t visible_with =
      countUnexploredVisible(grid_, position_, yaw_, frustum_, 0, ViewMode::kVisibility);
  EXPECT_LT(visible_with, visible_alone);
}

// Visibility model in open space: it sees the pyramid's cells (those well inside it) and only
// cells near the pyramid.
TEST_F(ViewUtility, VisibilityModeInOpenSpaceSeesThePyramid) {
  const std::vector<Vec3i> seen =
      cellsVisibleFrom(grid_, position_, yaw_, frustum_, 0, ViewMode::kVisibility);
  EXPECT_EQ(seen.size(),
            countUnexploredVisible(grid_, position_, yaw_, frustum_, 0, ViewMode::kVisibility));
  const Transform T_sensor_world = viewPose(position_, yaw_).inverse();
  const double diag = std::sqrt(3.0) * grid_.cellSize();
  const double tx = std::tan(0.5 * frustum_.horizontal_fov_rad);
  const double ty = std::tan(0.5 * frustum_.vertical_fov_rad);
  for (const Vec3i& cell : seen) {
    const Vec3d p = T_sensor_world * grid_.centerOf(cell);
    ASSERT_TRUE(p.z() >= -diag && p.z() <= frustum_.max_range_m + diag &&
                std::abs(p.x()) <= tx * p.z() + diag * (1 + tx) &&
                std::abs(p.y()) <= ty * p.z() + diag * (1 + ty))
        << "far from the pyramid: " << cell.transpose();
  }
  // Every cell whose corners are all well inside the pyramid (by a cell) is seen.
  SensorFrustum inner = frustum_;
  inner.min_range_m += diag;
  inner.max_range_m -= diag;
  std::set<CellId> seen_ids;
  for (const Vec3i& cell : seen) seen_ids.insert(grid_.idOf(cell));
  std::size_t inside = 0;
  for (CellId id = 0; id < grid_.numCells(); ++id) {
    const Vec3i cell = grid_.cellAt(id);
    const Vec3d p = T_sensor_world * grid_.centerOf(cell);
    if (!inner.containsPoint(p) || std::abs(p.x()) > tx * p.z() - diag * (1 + tx) ||
        std::abs(p.y()) > ty * p.z() - diag * (1 + ty))
      continue;
    ++inside;
    ASSERT_TRUE(seen_ids.count(id)) << "not seen: " << cell.transpose();
  }
  EXPECT_GT(inside, 1000u);
}

// A wall of occupied cells across the view: the visibility model does not count the cells
// behind it; the paper's frustum model does.
TEST_F(ViewUtility, VisibilityModeStopsAtOccupiedCells) {
  for (int z = 0; z < grid_.dims().z(); ++z)
    for (int y = 0; y < grid_.dims().y(); ++y)
      grid_.setOccupied(Vec3i(20, y, z), true);  // x 2.0-2.2
  const std::vector<Vec3i> seen =
      cellsVisibleFrom(grid_, position_, yaw_, frustum_, 0, ViewMode::kVisibility);
  const std::vector<Vec3i> pyramid = cellsVisibleFrom(grid_, position_, yaw_, frustum_, 0);
  std::size_t behind_in_pyramid = 0;
  for (const Vec3i& cell : pyramid) behind_in_pyramid += cell.x() > 20;
  EXPECT_GT(behind_in_pyramid, 1000u);
  ASSERT_GT(seen.size(), 300u);
  for (const Vec3i& cell : seen) ASSERT_LT(cell.x(), 20) << cell.transpose();
  EXPECT_LT(seen.size(), pyramid.size());
}

TEST_F(ViewUtility, BadViewsCountNothing) {
  EXPECT_EQ(countUnexploredVisible(grid_, Vec3d(std::nan(""), 0, 0), 0.0, frustum_, 0), 0u);
  EXPECT_EQ(
      countUnexploredVisible(grid_, position_, std::nan(""), frustum_, 0, ViewMode::kVisibility),
      0u);
  EXPECT_TRUE(cellsVisibleFrom(grid_, Vec3d(100, 100, 0), 0.0, frustum_, 0).empty());
  EXPECT_EQ(
      countUnexploredVisible(grid_, Vec3d(100, 100, 0), 0.0, frustum_, 0, ViewMode::kVisibility),
      0u);
  SensorFrustum bad = frustum_;
  bad.horizontal_fov_rad = -1.0;
  EXPECT_THROW((void)countUnexploredVisible(grid_, position_, yaw_, bad, 0), InputError);
}

}  // namespace
}  // namespace hobos::explore
