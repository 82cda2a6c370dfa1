// Sensor marking: the paper's frustum rule against hand-counted and brute-force cases, the 3-D
// DDA against a brute-force box test, depth-ray marking of a flat wall at a known distance.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <set>

#include "explore/grid_reference.h"
#include "hobos/core/error.h"
#include "hobos/explore/sensor_marking.h"
#include "hobos/explore/voxel_traversal.h"
#include "hobos/sim/depth_camera.h"

namespace hobos::explore {
namespace {

using test::boxConfig;

struct Vec3iLess {
  bool operator()(const Vec3i& a, const Vec3i& b) const {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  }
};
using CellSet = std::set<Vec3i, Vec3iLess>;

TEST(SensorFrustum, DefaultsAreTheSimulatedDepthCamera) {
  const sim::DepthCameraConfig camera;
  const PinholeIntrinsics K = camera.intrinsics();
  const SensorFrustum frustum;
  EXPECT_DOUBLE_EQ(frustum.horizontal_fov_rad, camera.horizontal_fov_rad);
  EXPECT_NEAR(frustum.vertical_fov_rad, 2.0 * std::atan(0.5 * K.height_px / K.fy_px), 1e-12);
  EXPECT_NEAR(frustum.vertical_fov_rad * 180.0 / M_PI, 58.5, 0.05);
  EXPECT_EQ(frustum.min_range_m, camera.min_range_m);
  EXPECT_EQ(frustum.max_range_m, camera.max_range_m);
  EXPECT_TRUE(frustum.isValid(nullptr));
  std::string error;
  const std::vector<std::function<void(SensorFrustum&)>> breakages = {
      [](SensorFrustum& f) { f.horizontal_fov_rad = 0.0; },
      [](SensorFrustum& f) { f.vertical_fov_rad = M_PI; },
      [](SensorFrustum& f) { f.max_range_m = f.min_range_m; },
      [](SensorFrustum& f) { f.max_range_m = std::nan(""); },
      [](SensorFrustum& f) { f.min_range_m = -0.1; }};
  for (const auto& breakage : breakages) {
    SensorFrustum bad = frustum;
    breakage(bad);
    EXPECT_FALSE(bad.isValid(&error));
    EXPECT_NE(error.find("sensor frustum"), std::string::npos);
  }
}

TEST(SensorFrustum, ViewPoseIsTheRobotsCameraFrame) {
  // Optical axis (z) forward along the yaw, x to the robot's right, y down.
  const Transform T0 = viewPose(Vec3d(1, 2, 0.45), 0.0);
  EXPECT_TRUE((T0.linear().col(2) - Vec3d(1, 0, 0)).norm() < 1e-12);
  EXPECT_TRUE((T0.linear().col(0) - Vec3d(0, -1, 0)).norm() < 1e-12);
  EXPECT_TRUE((T0.linear().col(1) - Vec3d(0, 0, -1)).norm() < 1e-12);
  EXPECT_TRUE((T0.translation() - Vec3d(1, 2, 0.45)).norm() < 1e-12);
  const Transform T90 = viewPose(Vec3d::Zero(), M_PI / 2);
  EXPECT_TRUE((T90.linear().col(2) - Vec3d(0, 1, 0)).norm() < 1e-12);
  EXPECT_TRUE((T90.linear().col(0) - Vec3d(1, 0, 0)).norm() < 1e-12);
}

// A pyramid at a known pose, counted by hand: the sensor at x = -0.05 m looks along +x with
// 90 degrees horizontally (|y| <= x) and tan(vfov / 2) = 0.5 vertically (|z| <= x / 2), range
// 0-1 m. Cell centres are at x = 0.1, 0.3, ... (0.15, 0.35, ... from the sensor), y and z at
// +-0.1, +-0.3, ...; z only up to +-0.3 (the box is 0.8 m high). Per layer, the y centres in
// range: 2, 4, 6, 8, 10; the z centres: 0, 2, 2, 4, 4. In all 0 + 8 + 12 + 32 + 40 = 92. With
// the camera's axes swapped it would be 48.
TEST(MarkFrustum, MarksTheHandCountedCells) {
  ExplorationGrid grid(boxConfig(Vec3d(0, -1.2, -0.4), Vec3d(1.2, 1.2, 0.4)));
  SensorFrustum frustum;
  frustum.horizontal_fov_rad = M_PI / 2;
  frustum.vertical_fov_rad = 2.0 * std::atan(0.5);
  frustum.min_range_m = 0.0;
  frustum.max_range_m = 1.0;
  const Transform T_world_sensor = viewPose(Vec3d(-0.05, 0.0, 0.0), 0.0);
  EXPECT_EQ(markFrustum(grid, T_world_sensor, frustum), 92u);
  EXPECT_EQ(grid.numExplored(), 92u);
  EXPECT_EQ(markFrustum(grid, T_world_sensor, frustum), 0u);  // already explored
  EXPECT_TRUE(grid.isExplored(*grid.cellOf(Vec3d(0.9, 0.9, 0.3))));
  EXPECT_FALSE(grid.isExplored(*grid.cellOf(Vec3d(0.1, 0.1, 0.1))));  // |z| > x / 2
  EXPECT_FALSE(grid.isExplored(*grid.cellOf(Vec3d(1.1, 0.1, 0.1))));  // beyond 1 m
  EXPECT_FALSE(grid.isExplored(*grid.cellOf(Vec3d(0.5, 0.7, 0.1))));  // |y| > x
  test::expectConsistentWithBruteForce(grid);
}

// Brute force at a general pose: the six planes of the cut pyramid in the world frame, from
// its corners, tested on every cell centre (none lies within 1e-9 m of a plane).
TEST(MarkFrustum, EqualsABruteForcePointInPyramidTest) {
  ExplorationGrid grid(boxConfig(Vec3d(-1, -1, -0.6), Vec3d(3.2, 3.0, 1.4)));
  const SensorFrustum frustum;  // the depth camera's 70 x 58.5 degrees, 0.5-5 m
  Transform T_world_sensor = viewPose(Vec3d(0.33, -0.21, 0.47), 0.7);
  T_world_sensor.linear() =
      T_world_sensor.linear() * Eigen::AngleAxisd(0.3, Vec3d::UnitX()).matrix();
  const Vec3d apex = T_world_sensor.translation();
  const Vec3d axis = T_world_sensor.linear().col(2);
  std::array<Vec3d, 8> corners = frustum.corners_sensor();
  for (Vec3d& c : corners) c = T_world_sensor * c;
  // Side planes through the apex and two adjacent far corners (4: x-, 5: x+, 6: y-, 7: y+).
  const int sides[4][2] = {{4, 6}, {6, 7}, {7, 5}, {5, 4}};
  std::vector<Vec3d> normals;
  for (const auto& side : sides) {
    Vec3d n = (corners[side[0]] - apex).cross(corners[side[1]] - apex).normalized();
    if (n.dot(axis) < 0) n = -n;  // inward
    normals.push_back(n);
  }
  CellSet expected;
  int ambiguous = 0;
  for (CellId id = 0; id < grid.numCells(); ++id) {
    const Vec3d p = grid.centerOf(grid.cellAt(id)) - apex;
    double margin = std::min(p.dot(axis) - frustum.min_range_m, frustum.max_range_m - p.dot(axis));
    for (const Vec3d& n : normals) margin = std::min(margin, n.dot(p));
    if (std::abs(margin) < 1e-9) ++ambiguous;
    if (margin >= 0) expected.insert(grid.cellAt(id));
  }
  ASSERT_EQ(ambiguous, 0);
  ASSERT_GT(expected.size(), 1000u);
  EXPECT_EQ(markFrustum(grid, T_world_sensor, frustum), expected.size());
  CellSet marked;
  for (CellId id = 0; id < grid.numCells(); ++id)
    if (grid.status(id) & kExploredBit) marked.insert(grid.cellAt(id));
  EXPECT_EQ(marked, expected);
  test::expectConsistentWithBruteForce(grid);
}

TEST(MarkFrustum, BadPosesMarkNothingAndBadFrustumsThrow) {
  ExplorationGrid grid(boxConfig(Vec3d(-1, -1, -1), Vec3d(1, 1, 1)));
  Transform nan_pose = viewPose(Vec3d::Zero(), 0.0);
  nan_pose.translation().x() = std::nan("");
  EXPECT_EQ(markFrustum(grid, nan_pose, SensorFrustum{}), 0u);
  EXPECT_EQ(markFrustum(grid, viewPose(Vec3d(100, 0, 0), 0.0), SensorFrustum{}), 0u);  // away
  SensorFrustum bad;
  bad.min_range_m = -1.0;
  EXPECT_THROW((void)markFrustum(grid, viewPose(Vec3d::Zero(), 0.0), bad), InputError);
  EXPECT_EQ(grid.numExplored(), 0u);
}

// The cells whose closed box a segment crosses over a positive length, and its end cells.
CellSet bruteForceCells(const Vec3d& a, const Vec3d& b) {
  CellSet cells = {a.array().floor().cast<int>().matrix(), b.array().floor().cast<int>().matrix()};
  const Vec3i lo = a.cwiseMin(b).array().floor().cast<int>().matrix();
  const Vec3i hi = a.cwiseMax(b).array().floor().cast<int>().matrix();
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Vec3d c(x, y, z);
        double t0, t1;
        if (clipSegment(a, b, c, c + Vec3d::Ones(), &t0, &t1) && (t1 - t0) * (b - a).norm() > 1e-9)
          cells.insert(Vec3i(x, y, z));
      }
  return cells;
}

TEST(VoxelTraversal, WalkEqualsTheBruteForceCellsOfRandomSegments) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coordinate(-3.0, 8.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3d a(coordinate(rng), coordinate(rng), coordinate(rng));
    Vec3d b(coordinate(rng), coordinate(rng), coordinate(rng));
    if (trial % 4 == 0) b.y() = a.y();  // in a plane
    if (trial % 8 == 0) b.z() = a.z();  // along an axis
    std::vector<Vec3i> walk;
    EXPECT_TRUE(walkSegment(a, b, [&](const Vec3i& c) {
      walk.push_back(c);
      return true;
    }));
    ASSERT_EQ(walk.front(), Vec3i(a.array().floor().cast<int>()));
    ASSERT_EQ(walk.back(), Vec3i(b.array().floor().cast<int>()));
    for (std::size_t i = 1; i < walk.size(); ++i)
      ASSERT_EQ((walk[i] - walk[i - 1]).cwiseAbs().sum(), 1) << "not a face neighbour";
    const CellSet walked(walk.begin(), walk.end());
    ASSERT_EQ(walked.size(), walk.size()) << "a cell visited twice";
    ASSERT_EQ(walked, bruteForceCells(a, b)) << "trial " << trial;
  }
  // A point, and a walk stopped by the visitor.
  int visits = 0;
  walkSegment(Vec3d(0.5, 0.5, 0.5), Vec3d(0.5, 0.5, 0.5), [&](const Vec3i&) { return ++visits; });
  EXPECT_EQ(visits, 1);
  visits = 0;
  EXPECT_FALSE(walkSegment(Vec3d(0.5, 0.5, 0.5), Vec3d(9.5, 0.5, 0.5),
                           [&](const Vec3i&) { return ++visits < 3; }));
  EXPECT_EQ(visits, 3);
}

// A flat wall facing the camera at a known distance: depth is the same for every pixel.
class WallScene : public ::testing::Test {
 protected:
  // Cells are 0.2 m; the wall at x = 2.1 m is in the middle of the slab of cells [2.0, 2.2).
  ExplorationGrid grid_{boxConfig(Vec3d(0, -2.4, -2.0), Vec3d(4.0, 2.4, 2.0))};
  PinholeIntrinsics K_ = sim::DepthCameraConfig{}.intrinsics();
  Transform T_world_sensor_ = viewPose(Vec3d(0.13, 0.07, 0.05), 0.0);
  double wall_x_m_ = 2.1;

  DepthImage wallDepth() const {
    DepthImage depth(K_.width_px, K_.height_px);
    for (float& d : depth.depth_m) d = float(wall_x_m_ - T_world_sensor_.translation().x());
    return depth;
  }
  // Whether all corners of a cell are inside (+1) or outside (-1) the cone of the sampled
  // pixels (stride 4: u in [0, 636], v in [0, 508]) with an angular margin; 0 otherwise.
  int coneSide(const Vec3i& cell, double margin = 0.02) const {
    const double u_lo = (0 - K_.cx_px) / K_.fx_px, u_hi = (636 - K_.cx_px) / K_.fx_px;
    const double v_lo = (0 - K_.cy_px) / K_.fy_px, v_hi = (508 - K_.cy_px) / K_.fy_px;
    int inside = 0;
    bool all_x_low = true, all_x_high = true, all_y_low = true, all_y_high = true;
    for (int i = 0; i < 8; ++i) {
      const Vec3d corner = grid_.origin_world() +
                           (cell + Vec3i(i & 1, (i >> 1) & 1, (i >> 2) & 1)).cast<double>() * 0.2;
      const Vec3d p = T_world_sensor_.inverse() * corner;
      if (p.z() <= 0.05) return 0;
      const double x = p.x() / p.z(), y = p.y() / p.z();
      inside += (x > u_lo + margin && x < u_hi - margin && y > v_lo + margin && y < v_hi - margin);
      all_x_low &= x < u_lo - margin;
      all_x_high &= x > u_hi + margin;
      all_y_low &= y < v_lo - margin;
      all_y_high &= y > v_hi + margin;
    }
    if (inside == 8) return 1;
    return (all_x_low || all_x_high || all_y_low || all_y_high) ? -1 : 0;
  }
};

TEST_F(WallScene, CellsInFrontAreExploredTheWallOccupiedAndBehindUnexplored) {
  const VisibleMarkingSummary summary = markVisible(grid_, wallDepth(), K_, T_world_sensor_);
  EXPECT_EQ(summary.rays, 160u * 128u);
  int in_front = 0, wall = 0, behind = 0;
  for (CellId id = 0; id < grid_.numCells(); ++id) {
    const Vec3i cell = grid_.cellAt(id);
    const double x_min = grid_.origin_world().x() + 0.2 * cell.x();
    const std::uint32_t s = grid_.status(id);
    const int side = coneSide(cell);
    if (x_min >= 2.2 - 1e-9) {
      ASSERT_EQ(s, 0u) << "behind the wall: " << cell.transpose();
      ++behind;
    } else if (x_min >= 2.0 - 1e-9) {  // the slab holding the wall
      if (side == 1) {
        ASSERT_EQ(s & kSharedMask, kExploredBit | kOccupiedBit) << cell.transpose();
        ++wall;
      }
    } else {
      ASSERT_EQ(s & kOccupiedBit, 0u) << "free space marked occupied: " << cell.transpose();
      if (side == 1) {
        ASSERT_TRUE(s & kExploredBit) << "in front of the wall: " << cell.transpose();
        ++in_front;
      }
    }
    if (side == -1) {
      ASSERT_EQ(s, 0u) << "outside the view: " << cell.transpose();
    }
  }
  EXPECT_GT(in_front, 200);
  EXPECT_GT(wall, 90);
  EXPECT_GT(behind, 4000);
  EXPECT_EQ(summary.newly_explored, grid_.numExplored());
  EXPECT_EQ(summary.newly_occupied, grid_.numOccupied());
  // Occupied cells are exactly wall cells, and they close the frontier towards the wall.
  for (CellId id = 0; id < grid_.numCells(); ++id)
    if (grid_.status(id) & kOccupiedBit) {
      ASSERT_NEAR(grid_.centerOf(grid_.cellAt(id)).x(), 2.1, 1e-9);
    }
  test::expectConsistentWithBruteForce(grid_);
}

TEST_F(WallScene, HitsCanBeLeftFree) {
  VisibleMarkingConfig config;
  config.mark_hits_occupied = false;
  ExplorationGrid occupied_run = grid_;
  (void)markVisible(occupied_run, wallDepth(), K_, T_world_sensor_);
  const VisibleMarkingSummary summary =
      markVisible(grid_, wallDepth(), K_, T_world_sensor_, config);
  EXPECT_EQ(summary.newly_occupied, 0u);
  EXPECT_EQ(grid_.numOccupied(), 0u);
  for (CellId id = 0; id < grid_.numCells(); ++id)
    ASSERT_EQ(grid_.status(id) & kExploredBit, occupied_run.status(id) & kExploredBit);
}

TEST_F(WallScene, AWallOutsideTheGridLeavesOnlyFreeSpace) {
  wall_x_m_ = 4.6;  // beyond the grid's x = 4 m, within the 5 m range
  const VisibleMarkingSummary summary = markVisible(grid_, wallDepth(), K_, T_world_sensor_);
  EXPECT_EQ(summary.newly_occupied, 0u);
  EXPECT_GT(summary.newly_explored, 1000u);
  EXPECT_TRUE(grid_.isExplored(*grid_.cellOf(Vec3d(3.9, 0.07, 0.05))));
}

TEST_F(WallScene, MissingDepthAndBadInput) {
  DepthImage depth = wallDepth();
  for (float& d : depth.depth_m) d = 0.0f;
  depth.at(3, 3) = std::nanf("");
  depth.at(8, 8) = 6.0f;    // beyond the range
  depth.at(12, 12) = 0.3f;  // below it
  EXPECT_EQ(markVisible(grid_, depth, K_, T_world_sensor_).rays, 0u);
  Transform nan_pose = T_world_sensor_;
  nan_pose.linear()(0, 0) = std::nan("");
  EXPECT_EQ(markVisible(grid_, wallDepth(), K_, nan_pose).newly_explored, 0u);
  EXPECT_EQ(grid_.numExplored(), 0u);
  const DepthImage small(10, 10);
  EXPECT_THROW((void)markVisible(grid_, small, K_, T_world_sensor_), InputError);
  VisibleMarkingConfig config;
  config.pixel_stride = 0;
  EXPECT_THROW((void)markVisible(grid_, wallDepth(), K_, T_world_sensor_, config), InputError);
  PinholeIntrinsics bad = K_;
  bad.fx_px = 0.0;
  EXPECT_THROW((void)markVisible(grid_, wallDepth(), bad, T_world_sensor_), InputError);
  EXPECT_EQ(grid_.numExplored(), 0u);
}

}  // namespace
}  // namespace hobos::explore
