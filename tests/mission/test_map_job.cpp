// The `hobos map` job end to end: the demo room written as a 7-Scenes dataset, read back,
// mapped, and the outputs checked against the analytic ground truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "hobos/io/map_file.h"
#include "hobos/io/ply_writer.h"
#include "hobos/io/seven_scenes_writer.h"
#include "hobos/mission/map_job.h"
#include "hobos/sim/demo_world.h"
#include "support/demo_dataset.h"
#include "support/export_readers.h"
#include "support/metrics_csv_check.h"
#include "support/temp_folder.h"

namespace hobos::mission {
namespace {
namespace fs = std::filesystem;

TEST(MapJob, DemoRoomMappedOnTheTruthAndWrittenOut) {
  const test::TempFolder temp("hobos_map_job");
  const fs::path& dir = temp.path();
  const fs::path dataset = dir / "dataset";
  const sim::AnalyticScene scene = sim::demoRoom();
  const auto poses = test::writeDemoDataset(dataset, 24);

  MapJobConfig config;
  config.map.integrator.truncation_m = 0.2f;
  const auto sequence = io::openRgbdDataset(dataset);
  ASSERT_EQ(sequence->size(), poses.size());
  manifold::ManifoldMap map(0, config.map);
  std::size_t progress_calls = 0;
  MapJobResult result =
      integrateSequence(*sequence, config, map, [&](std::size_t done, std::size_t total) {
        EXPECT_EQ(done, ++progress_calls);
        EXPECT_EQ(total, poses.size());
      });
  EXPECT_EQ(result.frames, poses.size());
  EXPECT_GE(result.patches, 2u);  // the loop is longer than 3 m
  EXPECT_EQ(result.patches, map.privateMap().size());
  for (const auto& [key, patch] : map.privateMap().patches()) EXPECT_FALSE(patch->active);

  writeMapOutputs(dir / "out", map, config, result);
  const TriangleMesh mesh = io::readPly(dir / "out" / "map.ply");
  ASSERT_EQ(mesh.triangles.size(), result.mesh_triangles);
  ASSERT_GT(mesh.vertices.size(), 10000u);
  std::vector<double> errors_m;
  for (const Vec3f& v : mesh.vertices)
    errors_m.push_back(std::abs(scene.signedDistance(v.cast<double>())));
  std::sort(errors_m.begin(), errors_m.end());
  // Depth is stored in whole millimetres; the voxels are 5 cm.
  EXPECT_LT(errors_m[errors_m.size() / 2], 0.005);
  EXPECT_LT(errors_m[errors_m.size() * 99 / 100], 0.025);

  std::ifstream stats_file(dir / "out" / "stats.json");
  const nlohmann::json stats = nlohmann::json::parse(stats_file);
  EXPECT_EQ(stats["frames"], result.frames);
  EXPECT_EQ(stats["patches"], result.patches);
  EXPECT_EQ(stats["observed_voxels"], result.observed_voxels);
  EXPECT_EQ(stats["bytes"]["map_file"], fs::file_size(dir / "out" / "map.hmap"));
  EXPECT_EQ(io::loadMap(dir / "out" / "map.hmap").privateMap().size(), result.patches);
  std::size_t patch_files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir / "out" / "patches"))
    ++patch_files;
  EXPECT_EQ(patch_files, result.patches);

  // map.glb: the same mesh, Y-up; stats.csv: every figure of stats.json.
  const test::GlbFile glb = test::readGlbFile(dir / "out" / "map.glb");
  const nlohmann::json& primitive = glb.json.at("meshes").at(0).at("primitives").at(0);
  const auto positions =
      test::glbAccessor(glb, primitive.at("attributes").at("POSITION").get<std::size_t>());
  const auto indices = test::glbAccessor(glb, primitive.at("indices").get<std::size_t>());
  ASSERT_EQ(positions.size(), mesh.vertices.size());
  for (std::size_t i = 0; i < positions.size(); i += 97) {
    EXPECT_EQ(float(positions[i][0]), mesh.vertices[i].x());
    EXPECT_EQ(float(positions[i][1]), mesh.vertices[i].z());
    EXPECT_EQ(float(positions[i][2]), -mesh.vertices[i].y());
  }
  ASSERT_EQ(indices.size(), 3 * mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); f += 89)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(indices[3 * f + k][0], mesh.triangles[f][k]);
  test::expectMetricsCsvHoldsJson(dir / "out" / "stats.json", dir / "out" / "stats.csv");
}

}  // namespace
}  // namespace hobos::mission
