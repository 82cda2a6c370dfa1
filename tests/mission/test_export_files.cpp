// What the missions export, read back by the tests' own readers (support/export_readers.h):
// an exploration's and a scavenger hunt's outputs, made from hand-made results whose meshes,
// trajectories, plans and figures are known. map.glb holds map.ply's mesh turned Y-up, the TUM
// files the trajectories, metrics.csv every leaf of metrics.json, the floor plan its squares.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "hobos/deploy/partition_metrics.h"
#include "hobos/manifold/manifold_map.h"
#include "hobos/mission/explore_outputs.h"
#include "hobos/mission/scavenge_outputs.h"
#include "support/export_readers.h"
#include "support/metrics_csv_check.h"
#include "support/temp_folder.h"

namespace hobos::mission {
namespace {

namespace fs = std::filesystem;

// An axis-aligned box of 8 vertices and 12 triangles in one colour.
TriangleMesh boxMesh(const Vec3f& min, const Vec3f& max, Rgb8 color) {
  TriangleMesh mesh;
  for (int k = 0; k < 8; ++k) {
    mesh.vertices.emplace_back(k & 1 ? max.x() : min.x(), k & 2 ? max.y() : min.y(),
                               k & 4 ? max.z() : min.z());
    mesh.normals.push_back((mesh.vertices.back() - (min + max) / 2).normalized());
    mesh.colors.push_back(color);
  }
  mesh.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

std::vector<StampedPose> line(double x0, double y0, double yaw_rate) {
  std::vector<StampedPose> poses;
  for (int k = 0; k <= 50; ++k) {
    const double t = 0.2 * k;
    Transform T = Transform::Identity();
    T.linear() = Eigen::AngleAxisd(yaw_rate * t, Vec3d::UnitZ()).toRotationMatrix();
    T.translation() = Vec3d(x0 + 0.1 * t, y0 + 0.05 * t, 0.0);
    poses.push_back({t, T});
  }
  return poses;
}

ExploreMissionResult handMadeExploration() {
  ExploreMissionResult r;
  r.world = "two boxes";
  r.strategy = "nbv";
  r.end_reason = "stop coverage reached";
  r.sim_time_s = 10.0;
  r.stop_time_s = 9.5;
  for (int i = 0; i < 2; ++i) {
    ExplorerRun run;
    run.name = "r" + std::to_string(i + 1);
    run.start = {1.0 + i, 2.0, 0.0};
    run.true_trajectory = line(1.0 + i, 2.0, 0.1 * (i + 1));
    run.estimated_trajectory = line(1.02 + i, 2.01, 0.1 * (i + 1));
    run.distance_m = 1.1;
    run.views_planned = 3 + i;
    run.nbv_times_s = {0.01, 0.02 + i};
    run.mesh = boxMesh(Vec3f(2.0f + 3 * i, 1.0f, 0.0f), Vec3f(2.5f + 3 * i, 1.5f, 1.2f),
                       manifold::robotColor(RobotId(i)));
    for (int k = 0; k <= 10; ++k) run.samples.push_back({double(k), 0.04 * k, 0, 0});
    r.robots.push_back(std::move(run));
  }
  for (const ExplorerRun& run : r.robots) manifold::appendMesh(r.merged_mesh, run.mesh);
  for (int k = 0; k <= 10; ++k) r.coverage.push_back({double(k), 0.09 * k, 0.085 * k});
  r.box_cells = 1000;
  r.observable_cells = 800;
  return r;
}

// map.glb decodes to map.ply's mesh, (x, y, z) -> (x, z, -y).
void expectGlbHoldsPly(const fs::path& glb_path, const fs::path& ply_path) {
  const test::PlyFile ply = test::readPlyFile(ply_path);
  const test::GlbFile glb = test::readGlbFile(glb_path);
  ASSERT_EQ(glb.version, 2u);
  const nlohmann::json& primitive = glb.json.at("meshes").at(0).at("primitives").at(0);
  const auto positions =
      test::glbAccessor(glb, primitive.at("attributes").at("POSITION").get<std::size_t>());
  const auto indices = test::glbAccessor(glb, primitive.at("indices").get<std::size_t>());
  const auto& vertices = ply.rows.at("vertex");
  const auto& faces = ply.rows.at("face");
  ASSERT_EQ(positions.size(), vertices.size()) << glb_path;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    EXPECT_EQ(positions[i][0], vertices[i][0]);
    EXPECT_EQ(positions[i][1], vertices[i][2]);
    EXPECT_EQ(positions[i][2], -vertices[i][1]);
  }
  ASSERT_EQ(indices.size(), 3 * faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(indices[3 * f + k][0], faces[f][1 + k]);
}

void expectTumHolds(const fs::path& path, const std::vector<StampedPose>& poses) {
  const std::vector<test::TumPose> back = test::readTumFile(path);
  ASSERT_EQ(back.size(), poses.size()) << path;
  for (std::size_t k = 0; k < back.size(); ++k) {
    if (k > 0) {
      EXPECT_GT(back[k].t, back[k - 1].t);
    }
    EXPECT_NEAR(back[k].t, poses[k].time_s, 1e-6);
    EXPECT_NEAR(back[k].tx, poses[k].T_world_robot.translation().x(), 1e-6);
    EXPECT_NEAR(back[k].ty, poses[k].T_world_robot.translation().y(), 1e-6);
    const Eigen::Quaterniond q(back[k].qw, back[k].qx, back[k].qy, back[k].qz);
    EXPECT_NEAR(q.norm(), 1.0, 1e-5);
    EXPECT_LT((q.normalized().toRotationMatrix() - poses[k].T_world_robot.linear()).norm(), 1e-5);
  }
}

TEST(ExportFiles, ExplorationWritesGlbTumAndCsvThatOtherToolsRead) {
  const test::TempFolder folder("hobos_export_explore");
  const fs::path& dir = folder.path();
  const ExploreMissionResult result = handMadeExploration();
  writeExploreOutputs(dir, result, ExploreMissionConfig{});

  expectGlbHoldsPly(dir / "map.glb", dir / "map.ply");
  EXPECT_EQ(test::readPlyFile(dir / "map.ply").rows.at("face").size(), 24u);
  for (const ExplorerRun& run : result.robots) {
    EXPECT_TRUE(fs::exists(dir / run.name / "map.ply"));
    EXPECT_FALSE(fs::exists(dir / run.name / "map.glb"));  // the merged map's only
    expectTumHolds(dir / run.name / "trajectory_true.tum", run.true_trajectory);
    expectTumHolds(dir / run.name / "trajectory_estimated.tum", run.estimated_trajectory);
  }
  // The merged map's colours are the robots'.
  const test::GlbFile glb = test::readGlbFile(dir / "map.glb");
  const auto colors = test::glbAccessor(
      glb, glb.json["meshes"][0]["primitives"][0]["attributes"].at("COLOR_0").get<std::size_t>());
  const test::PlyFile ply = test::readPlyFile(dir / "map.ply");
  const auto& vertices = ply.rows.at("vertex");
  ASSERT_EQ(colors.size(), vertices.size());
  for (std::size_t i = 0; i < colors.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double srgb = vertices[i][6 + c] / 255.0;
      const double linear = srgb <= 0.04045 ? srgb / 12.92 : std::pow((srgb + 0.055) / 1.055, 2.4);
      EXPECT_NEAR(colors[i][c], linear, 1e-4);
    }

  EXPECT_GT(test::expectMetricsCsvHoldsJson(dir / "metrics.json", dir / "metrics.csv"), 30u);
  // coverage.csv: RFC 4180, its header and the samples.
  const auto coverage = test::parseCsv(test::fileText(dir / "coverage.csv"));
  ASSERT_EQ(coverage.size(), 1 + result.coverage.size());
  EXPECT_EQ(coverage[0], (std::vector<std::string>{"time_s", "grid_coverage", "truth_coverage"}));
  for (std::size_t k = 0; k < result.coverage.size(); ++k) {
    EXPECT_NEAR(std::stod(coverage[1 + k][1]), result.coverage[k].grid, 1e-6);
    EXPECT_NEAR(std::stod(coverage[1 + k][2]), result.coverage[k].truth, 1e-6);
  }
}

// A hunt on a 12 x 6 plan of 0.25 m squares with a wall piece, two robots, an object found
// (its name needs CSV quotes) and one not.
ScavengeMissionResult handMadeHunt() {
  ScavengeMissionResult r;
  r.world = "plan";
  const std::vector<std::string> rows = {"............", "....#.......", "....#.......",
                                         "....#...##..", "............", "............"};
  r.floor_plan = deploy::FloorPlan::fromRows(rows);
  r.plan_origin_x_m = -1.0;
  r.plan_origin_y_m = 0.5;
  r.regions.regions = 2;
  for (int s = 0; s < r.floor_plan.size(); ++s)
    r.regions.label.push_back(!r.floor_plan.isFree(s) ? -1 : r.floor_plan.xOf(s) < 6 ? 0 : 1);
  r.deployment = deploy::measurePartition(r.floor_plan, r.regions);
  for (int i = 0; i < 2; ++i) {
    ScavengerRun run;
    run.name = "r" + std::to_string(i + 1);
    run.region = i;
    run.true_trajectory = line(-0.5 + 1.5 * i, 1.0, 0.2);
    run.estimated_trajectory = line(-0.45 + 1.5 * i, 1.0, 0.2);
    run.odometry_trajectory = line(-0.4 + 1.5 * i, 1.1, 0.21);
    run.tour_world = {{0.5, 1.0}, {1.5, 1.0}, {2.5, 1.5}};
    run.stops_done = {{agent::StopOutcome::kReached, 0.0, 6.5, 1.2},
                      {agent::StopOutcome::kTookTooLong, 6.55, 50.0, 4.0}};
    run.localization_log = {{.time_s = 0.5,
                             .right_location = 3,
                             .hmm_location = 3,
                             .naive_location = 3,
                             .hmm_same_place = true,
                             .naive_same_place = true,
                             .hmm_probability = 0.8,
                             .fixed = true,
                             .rays = 2,
                             .outliers = 1,
                             .fix = {0.1, 1.0, 0.5 * M_PI},
                             .truth = {0.12, 1.01, 0.49 * M_PI},
                             .why_not = ""},
                            {.time_s = 1.0,
                             .right_location = 4,
                             .hmm_location = 2,
                             .naive_location = 4,
                             .naive_same_place = true,
                             .hmm_probability = 0.3,
                             .outliers = 2,
                             .truth = {0.3, 1.0, 0.5 * M_PI},
                             .why_not = "outliers, all of them"}};
    r.robots.push_back(std::move(run));
  }
  ObjectReport found;
  found.name = "box, red";
  found.found = true;
  found.robot = 1;
  found.time_s = 7.5;
  found.estimated_world = Vec3d(1.6, 1.1, 0.15);
  found.true_world = Vec3d(1.5, 1.0, 0.15);
  found.error_m = (found.estimated_world - found.true_world).head<2>().norm();
  ObjectReport missed;
  missed.name = "blue_box";
  missed.true_world = Vec3d(0.5, 1.2, 0.15);
  r.objects = {found, missed};
  r.sim_time_s = 10.0;
  r.end_reason = "time limit reached";
  return r;
}

TEST(ExportFiles, ScavengerHuntWritesAFloorPlanMapServerReadsAndCsvs) {
  const test::TempFolder folder("hobos_export_scavenge");
  const fs::path& dir = folder.path();
  const ScavengeMissionResult result = handMadeHunt();
  ScavengeMissionConfig config;
  config.robots = 2;
  writeScavengeOutputs(dir, result, config);

  // The plan as map_server reads it: the squares' size and corner, '#' occupied, '.' free.
  const test::MapServerRead plan = test::readMapServerFiles(dir / "floor_plan.yaml");
  EXPECT_EQ(plan.resolution, config.plan_square_m);
  EXPECT_EQ(plan.origin, (std::vector<double>{-1.0, 0.5, 0.0}));
  ASSERT_EQ(plan.width, 12);
  ASSERT_EQ(plan.height, 6);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 12; ++x)
      EXPECT_EQ(plan.cells[std::size_t(y) * 12 + x], result.floor_plan.isFree(x, y) ? 0 : 100)
          << x << ", " << y;

  for (const ScavengerRun& run : result.robots) {
    expectTumHolds(dir / run.name / "trajectory_true.tum", run.true_trajectory);
    expectTumHolds(dir / run.name / "trajectory_estimated.tum", run.estimated_trajectory);
    expectTumHolds(dir / run.name / "trajectory_odometry.tum", run.odometry_trajectory);
  }
  EXPECT_GT(test::expectMetricsCsvHoldsJson(dir / "metrics.json", dir / "metrics.csv"), 30u);
  // objects.csv: one row per object, names quoted where they must be.
  const auto objects = test::parseCsv(test::fileText(dir / "objects.csv"));
  ASSERT_EQ(objects.size(), 3u);
  EXPECT_EQ(objects[0][0], "object");
  EXPECT_EQ(objects[1][0], "box, red");
  EXPECT_EQ(objects[1][3], "r2");
  EXPECT_EQ(objects[2][0], "blue_box");
  for (const auto& row : objects) EXPECT_EQ(row.size(), objects[0].size());
  // localization.csv: a row per image, the fix empty where there was none.
  const auto log = test::parseCsv(test::fileText(dir / "r1" / "localization.csv"));
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log[0][2], "hmm_location");
  EXPECT_EQ(log[1][2], "3");
  EXPECT_EQ(log[0][5], "hmm_same_place");
  EXPECT_EQ(log[2][5], "0");                       // the HMM's location 2 is not the place
  EXPECT_EQ(log[2][6], "1");                       // the naive 4 is
  EXPECT_EQ(log[1][7], "1");                       // fixed
  EXPECT_NEAR(std::stod(log[1][12]), 90.0, 1e-9);  // fix_yaw_deg
  EXPECT_NEAR(std::stod(log[1][15]), 88.2, 1e-9);  // true_yaw_deg
  EXPECT_EQ(log[2][7], "0");
  EXPECT_EQ(log[2][10], "");
  EXPECT_EQ(log[2][16], "outliers, all of them");
  for (const auto& row : log) EXPECT_EQ(row.size(), log[0].size());
  // stops.csv: a row per stop of the tour, how and when it ended, empty for one not done.
  const auto stops = test::parseCsv(test::fileText(dir / "r1" / "stops.csv"));
  ASSERT_EQ(stops.size(), 4u);
  EXPECT_EQ(stops[0][3], "outcome");
  EXPECT_EQ(stops[1][3], "reached");
  EXPECT_EQ(stops[2][3], "took too long");
  EXPECT_NEAR(std::stod(stops[2][5]), 50.0, 1e-9);  // ended_s
  EXPECT_EQ(stops[3][3], "not done");
  EXPECT_EQ(stops[3][4], "");
  for (const auto& row : stops) EXPECT_EQ(row.size(), stops[0].size());
  // metrics.json: the stops by how they ended, the robot's shares of its logged images.
  const auto r1 = nlohmann::json::parse(test::fileText(dir / "metrics.json"))["robots"][0];
  EXPECT_EQ(r1["stops_reached"], 1);
  EXPECT_EQ(r1["stops_skipped"], 1);
  EXPECT_EQ(r1["stops_skipped_because"]["took_too_long"], 1);
  EXPECT_EQ(r1["stops_skipped_because"]["no_progress"], 0);
  const auto& vision = r1["vision"];
  EXPECT_EQ(vision["images_localized"], 2);
  EXPECT_EQ(vision["hmm_right_location"], 0.5);
  EXPECT_EQ(vision["naive_right_location"], 1.0);
  EXPECT_EQ(vision["hmm_same_place"], 0.5);
  EXPECT_EQ(vision["naive_same_place"], 1.0);
  EXPECT_EQ(vision["fixes"], 1);
}

}  // namespace
}  // namespace hobos::mission
