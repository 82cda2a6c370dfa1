#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <thread>

#include "hobos/query/obstacle_query.h"
#include "hobos/query/occupancy_grid.h"
#include "hobos/query/shared_map.h"
#include "query/query_scene.h"
#include "support/scenes.h"

namespace hobos::query {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Vec3d analyticGradient(const sim::AnalyticScene& scene, const Vec3d& p) {
  Vec3d g;
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3d h = Vec3d::Unit(axis) * 1e-5;
    g[axis] = (scene.signedDistance(p + h) - scene.signedDistance(p - h)) / 2e-5;
  }
  return g;
}

// Eq. (4) as written, over every voxel of every patch.
bool bruteForceCollision(const manifold::ManifoldMap& map, const ObstacleQuery& query,
                         const Vec3d& p, double d_des, double alpha_z) {
  const Mat3d M =
      Vec3d(1.0 / (d_des * d_des), 1.0 / (d_des * d_des), 1.0 / (alpha_z * d_des * alpha_z * d_des))
          .asDiagonal();
  for (const manifold::Patch* patch : map.allPatches())
    for (const auto& [index, block] : patch->tsdf.blocks())
      for (int i = 0; i < tsdf::kVoxelsPerBlock; ++i) {
        if (!query.isOccupied(block->voxels[i])) continue;
        const Vec3d c =
            patch->T_world_patch * patch->tsdf.voxelCenter(tsdf::globalVoxelIndex(index, i));
        const double d_obs = (c - p).norm();
        if (d_obs == 0.0) return true;
        const Vec3d n = (c - p) / d_obs;
        if (n.dot(M * n) <= 1.0 / (d_obs * d_obs)) return true;
      }
  return false;
}

class QueryTest : public ::testing::Test {
 protected:
  sim::AnalyticScene scene_ = test::sphereAndWall();
  manifold::ManifoldMap map_ = test::analyticMap(scene_);
};

TEST_F(QueryTest, DistanceAndDirectionInsideTheBand) {
  ObstacleQuery query(map_);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  while (checked < 300) {
    const Vec3d p(u(rng) * 1.4, u(rng) * 1.0, u(rng) * 0.6);
    const double d = scene_.signedDistance(p);
    // Well inside the band, away from the ridge between the sphere and the wall.
    const Vec3d to_sphere = p - Vec3d(0.02, -0.01, 0.03);
    const double d_sphere = to_sphere.norm() - 0.4, d_wall = 1.2 - p.x();
    if (d < 0.05 || d > 0.2 || std::abs(d_sphere - d_wall) < 0.1) continue;
    ++checked;
    const auto info = query.closestObstacle(p);
    ASSERT_TRUE(info);
    EXPECT_TRUE(info->known);
    EXPECT_NEAR(info->distance_m, d, 0.05) << p.transpose();
    const Vec3d expected = -analyticGradient(scene_, p).normalized();
    EXPECT_GT(info->direction_world.dot(expected), std::cos(10.0 * M_PI / 180.0)) << p.transpose();
  }
}

TEST_F(QueryTest, DistanceAndDirectionBeyondTheBand) {
  ObstacleQueryConfig walking;
  walking.index_occupied = false;
  const ObstacleQuery query(map_, walking), indexed(map_);
  for (const Vec3d& p : {Vec3d(-0.9, 0.0, 0.0), Vec3d(-0.6, 0.6, 0.2), Vec3d(0.1, -0.85, 0.1)}) {
    const double d = scene_.signedDistance(p);
    ASSERT_GT(d, 0.3);
    const auto info = query.closestObstacle(p);
    const auto info_indexed = indexed.closestObstacle(p);
    ASSERT_TRUE(info_indexed);
    EXPECT_EQ(info_indexed->distance_m, info->distance_m);
    ASSERT_TRUE(info);
    EXPECT_NEAR(info->distance_m, d, 0.05) << p.transpose();
    const Vec3d expected = -analyticGradient(scene_, p).normalized();
    EXPECT_GT(info->direction_world.dot(expected), std::cos(10.0 * M_PI / 180.0));
  }
  // Nothing within the search box: infinite distance.
  ObstacleQueryConfig small;
  small.search_half_extent_m = 0.2;
  const auto none = ObstacleQuery(map_, small).closestObstacle(Vec3d(-1.0, 0.0, 0.0));
  ASSERT_TRUE(none);
  EXPECT_TRUE(std::isinf(none->distance_m));
  EXPECT_EQ(none->direction_world, Vec3d::Zero());
}

TEST_F(QueryTest, InsideAnObstacle) {
  const auto info = ObstacleQuery(map_).closestObstacle(Vec3d(0.3, 0.0, 0.03));
  ASSERT_TRUE(info);
  EXPECT_TRUE(info->inside_obstacle);
  EXPECT_NEAR(info->distance_m, 0.12, 0.05);
  EXPECT_GT(info->direction_world.x(), 0.9);  // towards the surface
}

TEST_F(QueryTest, BadPositionsGiveNoAnswer) {
  ObstacleQuery query(map_);
  EXPECT_FALSE(query.closestObstacle(Vec3d(kNaN, 0, 0)));
  EXPECT_FALSE(query.closestObstacle(Vec3d(0, kInf, 0)));
  EXPECT_FALSE(query.closestObstacle(Vec3d(0, 0, 1e300)));
  const auto outside = query.closestObstacle(Vec3d(50, 50, 50));
  ASSERT_TRUE(outside);
  EXPECT_FALSE(outside->known);
  EXPECT_TRUE(std::isinf(outside->distance_m));
}

TEST_F(QueryTest, EllipsoidMatchesBruteForce) {
  ObstacleQueryConfig walking;
  walking.index_occupied = false;
  const ObstacleQuery query(map_, walking), indexed(map_);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0), axis(0.05, 0.6), alpha(0.3, 2.5);
  int collisions = 0;
  for (int i = 0; i < 500; ++i) {
    const Vec3d p(u(rng) * 1.7, u(rng) * 1.3, u(rng) * 0.9);
    const double d_des = axis(rng), alpha_z = alpha(rng);
    const bool expected = bruteForceCollision(map_, query, p, d_des, alpha_z);
    ASSERT_EQ(query.inCollision(p, d_des, alpha_z), expected)
        << p.transpose() << " d_des " << d_des << " alpha " << alpha_z;
    ASSERT_EQ(indexed.inCollision(p, d_des, alpha_z), expected) << p.transpose();
    collisions += expected;
  }
  EXPECT_GT(collisions, 50);
  EXPECT_LT(collisions, 450);
}

TEST_F(QueryTest, EllipsoidAxesMatter) {
  ObstacleQuery query(map_);
  // 0.5 m above the sphere top (z = 0.43): free for a flat ellipsoid, hit for a tall one.
  const Vec3d p(0.02, -0.01, 0.75);
  EXPECT_FALSE(query.inCollision(p, 0.25, 1.0));
  EXPECT_TRUE(query.inCollision(p, 0.25, 1.6));
}

TEST_F(QueryTest, BadCollisionInputsAreCollisions) {
  ObstacleQuery query(map_);
  const Vec3d p(-1.0, 0.0, 0.0);
  ASSERT_FALSE(query.inCollision(p, 0.2, 1.0));
  EXPECT_TRUE(query.inCollision(Vec3d(kNaN, 0, 0), 0.2, 1.0));
  EXPECT_TRUE(query.inCollision(p, 0.0, 1.0));
  EXPECT_TRUE(query.inCollision(p, -0.2, 1.0));
  EXPECT_TRUE(query.inCollision(p, 0.2, 0.0));
  EXPECT_TRUE(query.inCollision(p, 0.2, -1.0));
  EXPECT_TRUE(query.inCollision(p, kNaN, 1.0));
  EXPECT_TRUE(query.inCollision(p, 0.2, kInf));
  EXPECT_TRUE(query.segmentInCollision(p, p + Vec3d(0.1, 0, 0), 0.2, 1.0, 0.0));
  EXPECT_TRUE(query.segmentInCollision(p, p + Vec3d(0.1, 0, 0), 0.2, 1.0, kNaN));
  EXPECT_TRUE(query.segmentInCollision(p, p + Vec3d(1e5, 0, 0), 0.2, 1.0, 1e-3));
  EXPECT_FALSE(query.pathInCollision({}, 0.2, 1.0, 0.05));
}

TEST_F(QueryTest, SegmentsAndPaths) {
  ObstacleQuery query(map_);
  const Vec3d a(-1.0, -0.9, 0.0), b(-1.0, 0.9, 0.0), c(0.9, 0.0, 0.0);
  EXPECT_FALSE(query.segmentInCollision(a, b, 0.2, 1.0, 0.05));
  EXPECT_TRUE(query.segmentInCollision(a, c, 0.2, 1.0, 0.05));  // through the sphere
  const std::vector<Vec3d> free_path{a, b, Vec3d(-0.8, 0.9, 0.0)};
  EXPECT_FALSE(query.pathInCollision(free_path, 0.2, 1.0, 0.05));
  const std::vector<Vec3d> hit_path{a, b, c};
  EXPECT_TRUE(query.pathInCollision(hit_path, 0.2, 1.0, 0.05));
}

TEST_F(QueryTest, OccupancyGridMatchesAnalyticOccupancy) {
  OccupancyGridConfig config;
  config.resolution_m = 0.2;
  Aabb box;
  box.min = Vec3d(-1.4, -1.0, -0.6);
  box.max = Vec3d(1.4, 1.0, 0.6);
  const OccupancyGrid3D grid = buildOccupancyGrid(map_, box, config);
  EXPECT_EQ(grid.size(), Vec3i(14, 10, 6));
  const double half_diagonal = 0.5 * std::sqrt(3.0) * 0.2;
  int occupied = 0, free = 0;
  for (int z = 0; z < 6; ++z)
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 14; ++x) {
        const Vec3d c = grid.cellCenter({x, y, z});
        const double d = scene_.signedDistance(c);
        const CellState s = grid.at({x, y, z});
        EXPECT_NE(s, CellState::kUnknown);
        if (d <= 0.0) {
          EXPECT_EQ(s, CellState::kOccupied) << c.transpose();
        }
        if (d > half_diagonal + 0.05) {
          EXPECT_EQ(s, CellState::kFree) << c.transpose();
        }
        occupied += s == CellState::kOccupied;
        free += s == CellState::kFree;
      }
  EXPECT_GT(occupied, 20);
  EXPECT_GT(free, 300);

  // Outside the map: unknown.
  Aabb far;
  far.min = Vec3d(10, 10, 10);
  far.max = Vec3d(10.4, 10.4, 10.4);
  const OccupancyGrid3D far_grid = buildOccupancyGrid(map_, far, config);
  for (CellState s : far_grid.cells()) EXPECT_EQ(s, CellState::kUnknown);

  // Inflation by 0.4 m: every cell whose centre is within 0.4 m of an occupied one.
  config.safety_margin_m = 0.4;
  const OccupancyGrid3D inflated = buildOccupancyGrid(map_, box, config);
  for (int z = 0; z < 6; ++z)
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 14; ++x) {
        if (grid.at({x, y, z}) != CellState::kOccupied) continue;
        EXPECT_EQ(inflated.at({x, y, z}), CellState::kOccupied);
        for (const Vec3i& o : {Vec3i(2, 0, 0), Vec3i(0, -2, 0), Vec3i(1, 1, 0)}) {
          const Vec3i n = Vec3i(x, y, z) + o;
          if (inflated.inside(n)) {
            EXPECT_EQ(inflated.at(n), CellState::kOccupied);
          }
        }
      }

  // A slice at the sphere's centre height holds the sphere's disc and the wall.
  const OccupancyGrid2D slice = sliceHeightBand(grid, -0.05, 0.05);
  ASSERT_EQ(slice.width, 14);
  ASSERT_EQ(slice.height, 10);
  EXPECT_EQ(slice.at(7, 5), CellState::kOccupied);  // centre (0.1, 0.1)
  EXPECT_EQ(slice.at(1, 1), CellState::kFree);
  EXPECT_EQ(slice.at(13, 5), CellState::kOccupied);  // x = 1.3 behind the wall
  const auto ros = slice.rosValues();
  EXPECT_EQ(ros[5 * 14 + 7], 100);
  EXPECT_EQ(ros[1 * 14 + 1], 0);
  const OccupancyGrid2D empty_band = sliceHeightBand(grid, 1.0, 0.0);
  for (CellState s : empty_band.cells) EXPECT_EQ(s, CellState::kUnknown);

  OccupancyGridConfig bad;
  bad.resolution_m = 0.0;
  EXPECT_THROW((void)buildOccupancyGrid(map_, box, bad), std::invalid_argument);
  Aabb nan_box;
  nan_box.min = Vec3d(kNaN, 0, 0);
  nan_box.max = Vec3d(1, 1, 1);
  EXPECT_THROW((void)buildOccupancyGrid(map_, nan_box, config), std::invalid_argument);
}

// One thread integrates rendered depth frames while another queries: run under
// ThreadSanitizer (-DHOBOS_TSAN=ON) to check there is no data race. The integrator's TBB
// workers are turned off here: libtbb is not instrumented, so TSan reports its internal task
// hand-offs as races (false positives); the race under test is writer vs. reader thread.
TEST(SharedMapTest, QueriesWhileIntegrating) {
  const tbb::global_control serial(tbb::global_control::max_allowed_parallelism, 1);
  const sim::AnalyticScene scene = test::sphereScene();
  manifold::PrivateMapConfig config;
  config.voxel_size_m = 0.05f;
  config.integrator.truncation_m = 0.2f;
  SharedMap shared(1, config);
  const PinholeIntrinsics K = test::smallCamera(64, 48);
  const std::vector<Transform> poses = test::orbit(24, 1.5);
  // One query for the whole run: its index is refreshed under the writer's lock.
  std::optional<ObstacleQuery> query;
  shared.write([&](manifold::ManifoldMap& map) { query.emplace(map); });
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (const Transform& T : poses) {
      const DepthImage depth = scene.renderDepth(K, T);
      shared.write([&](manifold::ManifoldMap& map) {
        (void)map.privateMap().integrate({depth, K, T, 0.0});
        query->refresh();
      });
    }
    done = true;
  });
  int queries = 0, hits = 0;
  while (!done || queries < 50) {
    hits += shared.read([&](const manifold::ManifoldMap&) {
      const auto info = query->closestObstacle(Vec3d(0.0, 0.0, 0.7));
      return int(query->inCollision(Vec3d(0.7, 0.0, 0.0), 0.3, 1.0)) + int(info && info->known);
    });
    ++queries;
  }
  writer.join();
  const bool final_hit = shared.read([&](const manifold::ManifoldMap& map) {
    EXPECT_EQ(query->inCollision(Vec3d(0.7, 0.0, 0.0), 0.3, 1.0),
              ObstacleQuery(map).inCollision(Vec3d(0.7, 0.0, 0.0), 0.3, 1.0));
    return query->inCollision(Vec3d(0.7, 0.0, 0.0), 0.3, 1.0);
  });
  EXPECT_TRUE(final_hit);
  EXPECT_GE(queries, 50);
  EXPECT_GE(hits, 0);
}

// Every indexed centre, sorted, for comparing two indexes.
std::vector<std::array<double, 3>> indexedCentres(const OccupiedIndex& index) {
  std::vector<std::array<double, 3>> out;
  Aabb all;
  all.min = Vec3d::Constant(-1e6);
  all.max = Vec3d::Constant(1e6);
  index.forEachInBox(all, [&](const Vec3d& c) {
    out.push_back({c.x(), c.y(), c.z()});
    return false;
  });
  std::sort(out.begin(), out.end());
  return out;
}

TEST(OccupiedIndexTest, IncrementalEqualsRebuiltThroughIntegrationMovesAndRemovals) {
  const sim::AnalyticScene scene = test::sphereScene();
  manifold::PrivateMapConfig config;
  config.voxel_size_m = 0.05f;
  config.integrator.truncation_m = 0.2f;
  config.lifetime.max_frames = 6;  // several patches, terminated along the way
  manifold::ManifoldMap map(1, config);
  const auto occupied = [](const tsdf::Voxel& v) { return v.weight > 0.0f && v.distance_m < 0.0f; };
  OccupiedIndex incremental(0.4, occupied);
  const PinholeIntrinsics K = test::smallCamera(64, 48);
  std::size_t reindexed_blocks = 0, total_blocks = 0;
  for (const Transform& T : test::orbit(20, 1.5)) {
    (void)map.privateMap().integrate({scene.renderDepth(K, T), K, T, 0.0});
    reindexed_blocks += incremental.update(map).blocks_reindexed;
    for (const manifold::Patch* patch : map.allPatches()) total_blocks += patch->tsdf.numBlocks();
    OccupiedIndex rebuilt(0.4, occupied);
    rebuilt.update(map);
    ASSERT_EQ(indexedCentres(incremental), indexedCentres(rebuilt));
  }
  ASSERT_GE(map.allPatches().size(), 3U);
  // Terminated patches are not read again: far fewer blocks than rebuilding every frame.
  EXPECT_LT(reindexed_blocks, total_blocks / 2);
  // A terminated patch moved by alignment, then one removed.
  const PatchKey first = map.allPatches().front()->key;
  Transform moved = map.allPatches().front()->T_world_patch;
  moved.translation() += Vec3d(0.3, -0.2, 0.1);
  ASSERT_TRUE(map.privateMap().movePatch(first, moved));
  EXPECT_EQ(incremental.update(map).patches_reindexed, 1U);
  OccupiedIndex rebuilt(0.4, occupied);
  rebuilt.update(map);
  EXPECT_EQ(indexedCentres(incremental), indexedCentres(rebuilt));
  ASSERT_TRUE(map.privateMap().erase(first));
  EXPECT_GT(incremental.update(map).blocks_dropped, 0U);
  OccupiedIndex rebuilt2(0.4, occupied);
  rebuilt2.update(map);
  EXPECT_EQ(indexedCentres(incremental), indexedCentres(rebuilt2));
  EXPECT_EQ(incremental.size(), rebuilt2.size());
  EXPECT_THROW(OccupiedIndex(0.0, occupied), std::invalid_argument);
}

}  // namespace
}  // namespace hobos::query
