#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <queue>
#include <string>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/sim/counter_rng.h"
#include "hobos/sim/mesh_shapes.h"
#include "hobos/sim/occupancy_truth.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/sim/world_generators.h"

namespace hobos::sim {
namespace {

template <typename T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool identical(const World& a, const World& b) {
  if (!sameBytes(a.mesh.vertices, b.mesh.vertices)) return false;
  if (!sameBytes(a.mesh.triangles, b.mesh.triangles)) return false;
  if (!sameBytes(a.mesh.surface_ids, b.mesh.surface_ids)) return false;
  if (a.mesh.surface_names != b.mesh.surface_names) return false;
  if (a.robot_starts.size() != b.robot_starts.size()) return false;
  for (std::size_t i = 0; i < a.robot_starts.size(); ++i)
    if (a.robot_starts[i].name != b.robot_starts[i].name ||
        a.robot_starts[i].position_world != b.robot_starts[i].position_world ||
        a.robot_starts[i].yaw_rad != b.robot_starts[i].yaw_rad)
      return false;
  if (a.objects.size() != b.objects.size()) return false;
  for (std::size_t i = 0; i < a.objects.size(); ++i)
    if (a.objects[i].position_world != b.objects[i].position_world) return false;
  return a.explore_box.min == b.explore_box.min && a.explore_box.max == b.explore_box.max;
}

Vec3d horizontal(double angle) { return Vec3d(std::cos(angle), std::sin(angle), 0.0); }

class EachGenerator : public ::testing::TestWithParam<std::string> {};

TEST_P(EachGenerator, SameSeedGivesIdenticalWorld) {
  const World a = generateWorld(GetParam(), 11);
  const World b = generateWorld(GetParam(), 11);
  EXPECT_EQ(a.name, GetParam());
  EXPECT_TRUE(identical(a, b));
  EXPECT_EQ(a.mesh.triangles.size(), a.mesh.surface_ids.size());
  for (const std::uint32_t id : a.mesh.surface_ids) ASSERT_LT(id, a.mesh.surface_names.size());
  for (const auto& t : a.mesh.triangles)
    for (const std::uint32_t v : t) ASSERT_LT(v, a.mesh.vertices.size());
}

TEST_P(EachGenerator, HasSeveralStartsAndObjectsInsideTheExploreBox) {
  const World world = generateWorld(GetParam(), 3);
  EXPECT_GE(world.robot_starts.size(), 6u);
  EXPECT_GE(world.objects.size(), 4u);
  EXPECT_FALSE(world.explore_box.empty());
  for (const RobotStart& start : world.robot_starts)
    EXPECT_TRUE(world.explore_box.contains(start.position_world)) << start.name;
  for (const ObjectToFind& object : world.objects)
    EXPECT_TRUE(world.explore_box.contains(object.position_world)) << object.name;
}

// No triangle within 0.3 m horizontally of a start, a floor right under it, and walls all
// around: horizontal rays from it hit something inside the world's bounds in every direction.
TEST_P(EachGenerator, StartsAreFreeOnAFloorAndEnclosed) {
  for (const std::uint64_t seed : {0ull, 1ull, 2ull, 3ull, 12345ull}) {
    const World world = generateWorld(GetParam(), seed);
    const RayCaster caster(world.mesh);
    Aabb bounds = world.mesh.bounds();
    bounds.min -= Vec3d::Constant(1e-3);
    bounds.max += Vec3d::Constant(1e-3);
    for (const RobotStart& start : world.robot_starts) {
      SCOPED_TRACE(GetParam() + " seed " + std::to_string(seed) + " " + start.name);
      for (const double height : {0.05, 0.2, 0.5, 1.0}) {
        const Vec3d center = start.position_world + Vec3d(0, 0, height);
        for (int i = 0; i < 72; ++i) {
          const Vec3d direction = horizontal(2.0 * M_PI * i / 72);
          EXPECT_FALSE(caster.castRay(center, direction, 0.3)) << "height " << height;
          const auto far = caster.castRay(center, direction);
          ASSERT_TRUE(far) << "ray " << i << " leaves the world";
          EXPECT_TRUE(bounds.contains(center + far->distance_m * direction));
        }
      }
      const Vec3d above = start.position_world + Vec3d(0, 0, 0.2);
      const auto floor = caster.castRay(above, -Vec3d::UnitZ());
      ASSERT_TRUE(floor);
      EXPECT_NEAR(floor->distance_m, 0.2, 1e-5);
    }
  }
}

TEST_P(EachGenerator, ObjectsStandOnTheFloorInFreeSpace) {
  const World world = generateWorld(GetParam(), 5);
  const RayCaster caster(world.mesh);
  for (const ObjectToFind& object : world.objects) {
    const Vec3d center = object.position_world;
    EXPECT_NEAR(center.z(), object.size_m.z() / 2, 1e-12);
    for (int i = 0; i < 36; ++i)
      EXPECT_FALSE(caster.castRay(center, horizontal(2.0 * M_PI * i / 36), 0.3)) << object.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Worlds, EachGenerator, ::testing::ValuesIn(worldGeneratorNames()),
                         [](const auto& info) { return info.param; });

TEST(WorldGenerators, NamesAreTheSevenWorlds) {
  EXPECT_EQ(worldGeneratorNames(),
            (std::vector<std::string>{"carpark", "storage", "office", "conference", "maze",
                                      "hobos_u", "hobos_holes"}));
}

TEST(WorldGenerators, UnknownNameListsTheValidOnes) {
  try {
    (void)generateWorld("parking", 0);
    FAIL() << "no error";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("'parking'"), std::string::npos) << message;
    for (const std::string& name : worldGeneratorNames())
      EXPECT_NE(message.find(name), std::string::npos) << message;
  }
}

TEST(WorldGenerators, SeedsChangeTheRandomWorlds) {
  for (const std::string name : {"carpark", "storage", "office", "conference", "maze"})
    EXPECT_FALSE(identical(generateWorld(name, 1), generateWorld(name, 2))) << name;
}

TEST(WorldGenerators, FootprintsMatchThePapers) {
  struct Expected {
    std::string name;
    Vec3d min, max;
  };
  // Paper 000 Section V: car park 22 m x 15 m, storage area 50 m x 25 m (walls inside; floor
  // and ceiling slabs 0.2 m thick).
  const std::vector<Expected> expected = {
      {"carpark", Vec3d(0, 0, -0.2), Vec3d(22, 15, 2.7)},
      {"storage", Vec3d(0, 0, -0.2), Vec3d(50, 25, 8.2)},
      {"office", Vec3d(0, 0, -0.2), Vec3d(24, 16, 2.9)},
      {"conference", Vec3d(0, 0, -0.2), Vec3d(14, 9, 2.9)},
      {"maze", Vec3d(-0.075, -0.075, -0.2), Vec3d(16.075, 12.075, 2.0)},
      {"hobos_u", Vec3d(-0.3, -0.3, -0.2), Vec3d(20.3, 20.3, 2.5)},
      {"hobos_holes", Vec3d(-0.3, -0.3, -0.2), Vec3d(24.3, 18.3, 2.5)},
  };
  for (const Expected& e : expected) {
    const Aabb bounds = generateWorld(e.name, 4).mesh.bounds();
    EXPECT_LT((bounds.min - e.min).cwiseAbs().maxCoeff(), 1e-5) << e.name;
    EXPECT_LT((bounds.max - e.max).cwiseAbs().maxCoeff(), 1e-5) << e.name;
  }
}

// The car park has a low ceiling right above its aisle and pillars in rows; the storage hall's
// ceiling is high.
TEST(WorldGenerators, CeilingsAreWhereTheBuildingsHaveThem) {
  const World carpark = generateCarpark(0);
  const RayCaster carpark_caster(carpark.mesh);
  const RobotStart& start = carpark.robot_starts.front();
  const auto up = carpark_caster.castRay(start.position_world + Vec3d(0, 0, 0.5), Vec3d::UnitZ());
  ASSERT_TRUE(up);
  EXPECT_LE(up->distance_m + 0.5, 2.5 + 1e-5);
  int pillars = 0;
  for (const std::string& name : carpark.mesh.surface_names)
    pillars += name.rfind("pillar_", 0) == 0 ? 1 : 0;
  EXPECT_GE(pillars, 6);

  const World storage = generateStorage(0);
  const RayCaster storage_caster(storage.mesh);
  const auto high =
      storage_caster.castRay(Vec3d(27.5, 12.0, 0.5), Vec3d::UnitZ());  // the main aisle
  ASSERT_TRUE(high);
  EXPECT_NEAR(high->distance_m + 0.5, 8.0, 1e-5);

  const World maze = generateMaze(0);  // open top
  EXPECT_FALSE(RayCaster(maze.mesh).castRay(maze.robot_starts[0].position_world + Vec3d(0, 0, 0.5),
                                            Vec3d::UnitZ()));
}

// A perfect maze: every cell reachable, and exactly cells - 1 openings (a spanning tree).
TEST(WorldGenerators, MazeIsAPerfectMaze) {
  for (const std::uint64_t seed : {0ull, 7ull, 99ull}) {
    const World maze = generateMaze(seed);
    const RayCaster caster(maze.mesh);
    constexpr int kColumns = 8, kRows = 6;
    auto center = [](int c, int r) { return Vec3d((c + 0.5) * 2.0, (r + 0.5) * 2.0, 1.0); };
    std::vector<bool> reached(kColumns * kRows, false);
    std::queue<std::pair<int, int>> queue;
    queue.push({0, 0});
    reached[0] = true;
    int openings = 0;
    for (int c = 0; c < kColumns; ++c)
      for (int r = 0; r < kRows; ++r) {
        if (c + 1 < kColumns && !caster.occluded(center(c, r), center(c + 1, r))) ++openings;
        if (r + 1 < kRows && !caster.occluded(center(c, r), center(c, r + 1))) ++openings;
      }
    EXPECT_EQ(openings, kColumns * kRows - 1) << "seed " << seed;
    while (!queue.empty()) {
      const auto [c, r] = queue.front();
      queue.pop();
      for (const auto& [dc, dr] :
           {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
        const int nc = c + dc, nr = r + dr;
        if (nc < 0 || nc >= kColumns || nr < 0 || nr >= kRows || reached[nr * kColumns + nc])
          continue;
        if (caster.occluded(center(c, r), center(nc, nr))) continue;
        reached[nr * kColumns + nc] = true;
        queue.push({nc, nr});
      }
    }
    for (int i = 0; i < kColumns * kRows; ++i) EXPECT_TRUE(reached[i]) << "cell " << i;
  }
}

TEST(WorldGenerators, HobosMapsHaveTheirShapes) {
  const World u = generateHobosU(0);
  const RayCaster u_caster(u.mesh);
  // Both arms are open from the base to the top; the middle is blocked by the notch at 7 m.
  EXPECT_FALSE(u_caster.occluded(Vec3d(3.5, 1, 1), Vec3d(3.5, 19, 1)));
  EXPECT_FALSE(u_caster.occluded(Vec3d(16.5, 1, 1), Vec3d(16.5, 19, 1)));
  const auto notch = u_caster.castRay(Vec3d(10, 1, 1), Vec3d::UnitY());
  ASSERT_TRUE(notch);
  EXPECT_NEAR(notch->distance_m, 6.0, 1e-5);

  const World holes = generateHobosHoles(0);
  int blocks = 0;
  for (const std::string& name : holes.mesh.surface_names)
    blocks += name.rfind("block_", 0) == 0 ? 1 : 0;
  EXPECT_EQ(blocks, 5);  // the notch and four holes
  const RayCaster holes_caster(holes.mesh);
  const auto hole = holes_caster.castRay(Vec3d(6, 1, 1), Vec3d::UnitY());
  ASSERT_TRUE(hole);
  EXPECT_NEAR(hole->distance_m, 3.0, 1e-5);  // the hole [4, 8] x [4, 7]
}

// ---- occupancy truth -------------------------------------------------------------------

TEST(OccupancyTruth, BoxSurfaceMatchesTheAnalyticVoxels) {
  struct Case {
    Vec3d min, max;
    Aabb bounds;
    double resolution;
  };
  Aabb grid_a;
  grid_a.min = Vec3d(0, 0, 0);
  grid_a.max = Vec3d(1.6, 1.0, 1.2);
  Aabb grid_b;
  grid_b.min = Vec3d(-1.013, -0.507, 0.021);
  grid_b.max = Vec3d(1.0, 1.0, 1.0);
  const std::vector<Case> cases = {
      {Vec3d(0.23, 0.11, 0.31), Vec3d(1.37, 0.86, 0.92), grid_a, 0.1},
      {Vec3d(-0.61, -0.22, 0.18), Vec3d(0.44, 0.71, 0.83), grid_b, 0.05},
      {Vec3d(-2.0, 0.33, 0.47), Vec3d(0.52, 0.37, 0.49), grid_b, 0.05},  // thin, clipped
  };
  for (const Case& c : cases) {
    const WorldMesh box = boxMesh(c.min, c.max, "box");
    const OccupancyGrid grid = voxelizeSurface(box, c.bounds, c.resolution);
    // The box's corners as stored (float) decide, as the voxelizer sees them.
    const Vec3d lo = box.bounds().min, hi = box.bounds().max;
    std::size_t expected_count = 0;
    for (std::size_t i = 0; i < grid.voxelCount(); ++i) {
      const Vec3i v = grid.voxel(i);
      ASSERT_EQ(grid.index(v), i);
      const Aabb voxel = grid.voxelBox(v);
      const bool touches =
          (voxel.min.array() <= hi.array()).all() && (voxel.max.array() >= lo.array()).all();
      const bool interior =
          (voxel.min.array() > lo.array()).all() && (voxel.max.array() < hi.array()).all();
      const bool expected = touches && !interior;
      expected_count += expected;
      ASSERT_EQ(grid.isOccupied(v), expected) << v.transpose();
    }
    EXPECT_EQ(grid.occupiedCount(), expected_count);
    EXPECT_GT(expected_count, 0u);
  }
}

TEST(OccupancyTruth, GridCoversTheBoundsAndIndexesConsistently) {
  Aabb bounds;
  bounds.min = Vec3d(-1, -2, 0);
  bounds.max = Vec3d(1.01, 2, 0.5);
  const OccupancyGrid grid = voxelizeSurface(WorldMesh{}, bounds, 0.1);
  EXPECT_EQ(grid.size, Vec3i(21, 40, 5));
  EXPECT_EQ(grid.occupiedCount(), 0u);
  EXPECT_EQ(grid.voxelOf(Vec3d(-0.95, -1.95, 0.05)), Vec3i(0, 0, 0));
  EXPECT_EQ(grid.voxelOf(Vec3d(0.96, 1.99, 0.49)), Vec3i(19, 39, 4));
  EXPECT_FALSE(grid.inside(grid.voxelOf(Vec3d(-1.01, 0, 0))));
  EXPECT_TRUE(grid.center(Vec3i(0, 0, 0)).isApprox(Vec3d(-0.95, -1.95, 0.05)));
}

// The exact test against a sampled reference: points of the triangle inside the box prove an
// overlap; a reported overlap has sample points near the box.
TEST(OccupancyTruth, TriangleBoxTestAgreesWithSampling) {
  CounterRng random(2024);
  Aabb box;
  box.min = Vec3d(0, 0, 0);
  box.max = Vec3d(1, 1, 1);
  int overlaps = 0, separated = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Vec3d p[3];
    for (Vec3d& q : p)
      q = Vec3d(random.uniform(), random.uniform(), random.uniform()) * 3.0 - Vec3d::Constant(1.0);
    const bool exact = triangleIntersectsBox(p[0], p[1], p[2], box);
    bool inside = false;
    double nearest = 1e30;
    constexpr int kSteps = 60;
    for (int i = 0; i <= kSteps; ++i)
      for (int j = 0; i + j <= kSteps; ++j) {
        const double a = double(i) / kSteps, b = double(j) / kSteps;
        const Vec3d q = p[0] + a * (p[1] - p[0]) + b * (p[2] - p[0]);
        const Vec3d outside = (box.min - q).cwiseMax(q - box.max).cwiseMax(Vec3d::Zero());
        nearest = std::min(nearest, outside.norm());
        inside = inside || outside.norm() == 0.0;
      }
    if (inside) {
      EXPECT_TRUE(exact) << "trial " << trial;
    }
    if (exact) {
      EXPECT_LT(nearest, 0.1) << "trial " << trial;
    }
    exact ? ++overlaps : ++separated;
  }
  EXPECT_GT(overlaps, 100);
  EXPECT_GT(separated, 100);
}

TEST(OccupancyTruth, TriangleNearACornerIsSeparatedByAnEdgeAxis) {
  // Its bounding box overlaps the unit box, its plane cuts the box, yet it misses the box.
  Aabb box;
  box.min = Vec3d(0, 0, 0);
  box.max = Vec3d(1, 1, 1);
  EXPECT_FALSE(
      triangleIntersectsBox(Vec3d(1.5, 0.9, 0.5), Vec3d(0.9, 1.5, 0.5), Vec3d(1.5, 1.5, 0.5), box));
  EXPECT_TRUE(
      triangleIntersectsBox(Vec3d(1.2, 0.7, 0.5), Vec3d(0.7, 1.2, 0.5), Vec3d(1.5, 1.5, 0.5), box));
  // Touching counts: the closed boxes.
  EXPECT_TRUE(triangleIntersectsBox(Vec3d(1, 0, 0), Vec3d(2, 0, 0), Vec3d(2, 1, 1), box));
}

TEST(OccupancyTruth, CarparkPillarsAreOccupied) {
  const World carpark = generateCarpark(0);
  const OccupancyGrid grid = voxelizeSurface(carpark.mesh, carpark.explore_box, 0.2);
  // The face of the south pillar at x = 3.5 (bays 2.5 m from x = 1), y in [4.9, 5.3].
  EXPECT_TRUE(grid.isOccupied(grid.voxelOf(Vec3d(3.31, 5.1, 1.1))));
  EXPECT_FALSE(grid.isOccupied(grid.voxelOf(Vec3d(11.0, 7.5, 1.1))));  // the aisle
}

}  // namespace
}  // namespace hobos::sim
