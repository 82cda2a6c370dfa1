// The exported files read back by readers written from the formats' specifications
// (support/export_readers.h), not by HOBOS's own: meshes as PLY and GLB, occupancy as
// map_server PGM + YAML, trajectories in TUM format, metrics as JSON and CSV. What they read
// must be what was written.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "hobos/io/csv.h"
#include "hobos/io/gltf_writer.h"
#include "hobos/io/map_server_file.h"
#include "hobos/io/metrics_csv.h"
#include "hobos/io/ply_writer.h"
#include "hobos/io/trajectory_file.h"
#include "hobos/sim/occupancy_slice.h"
#include "support/export_readers.h"
#include "support/metrics_csv_check.h"
#include "support/temp_folder.h"
#include "support/two_rooms.h"

namespace hobos::io {
namespace {

namespace fs = std::filesystem;

// A wavy sheet of 6 x 5 vertices in the Z-up world, 2 triangles per square, with normals of
// any length (one of them zero) and a colour per vertex.
TriangleMesh sheetMesh() {
  TriangleMesh mesh;
  constexpr int kW = 6, kH = 5;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      mesh.vertices.emplace_back(-1.5f + 0.4f * x, 2.0f + 0.3f * y, 0.25f * std::sin(float(x + y)));
      mesh.normals.emplace_back(0.1f * x, -0.2f * y, 2.0f);
      mesh.colors.push_back(
          Rgb8{std::uint8_t(40 * x), std::uint8_t(60 * y), std::uint8_t(255 - x)});
    }
  mesh.normals[7] = Vec3f::Zero();
  for (int y = 0; y + 1 < kH; ++y)
    for (int x = 0; x + 1 < kW; ++x) {
      const auto v = std::uint32_t(y * kW + x);
      mesh.triangles.push_back({v, v + 1, v + kW + 1});
      mesh.triangles.push_back({v, v + kW + 1, v + kW});
    }
  return mesh;
}

// sRGB to linear, IEC 61966-2-1.
double linearOf(std::uint8_t srgb) {
  const double c = srgb / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

TEST(ExportReadback, PlyHeaderCountsAndBodyMatchTheMesh) {
  const test::TempFolder dir("hobos_export_ply");
  TriangleMesh bare = sheetMesh();
  bare.normals.clear();
  bare.colors.clear();
  for (const TriangleMesh& mesh : {sheetMesh(), bare}) {
    const fs::path path = dir.path() / "map.ply";
    writePly(path, mesh);
    const test::PlyFile ply = test::readPlyFile(path);
    EXPECT_EQ(ply.format, "binary_little_endian");
    EXPECT_EQ(ply.version, "1.0");
    ASSERT_EQ(ply.elements.size(), 2u);
    const test::PlyElement& vertex = ply.elements[0];
    const test::PlyElement& face = ply.elements[1];
    EXPECT_EQ(vertex.name, "vertex");
    EXPECT_EQ(vertex.count, mesh.vertices.size());
    EXPECT_EQ(face.name, "face");
    EXPECT_EQ(face.count, mesh.triangles.size());
    std::vector<std::string> names;
    std::size_t row_bytes = 0;
    for (const test::PlyProperty& p : vertex.properties) {
      names.push_back(p.name);
      row_bytes += test::plyTypeSize(p.type);
    }
    std::vector<std::string> expected = {"x", "y", "z"};
    if (!mesh.normals.empty()) expected.insert(expected.end(), {"nx", "ny", "nz"});
    if (!mesh.colors.empty()) expected.insert(expected.end(), {"red", "green", "blue"});
    EXPECT_EQ(names, expected);
    ASSERT_EQ(face.properties.size(), 1u);
    EXPECT_EQ(face.properties[0].name, "vertex_indices");
    EXPECT_EQ(face.properties[0].list_count_type, "uchar");
    EXPECT_EQ(face.properties[0].type, "int");
    // The body is exactly the rows the header declares.
    EXPECT_EQ(ply.body_bytes, vertex.count * row_bytes + face.count * (1 + 3 * 4));
    const auto& vertices = ply.rows.at("vertex");
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      for (int k = 0; k < 3; ++k) EXPECT_EQ(float(vertices[i][k]), mesh.vertices[i][k]);
      if (!mesh.normals.empty()) {
        for (int k = 0; k < 3; ++k) EXPECT_EQ(float(vertices[i][3 + k]), mesh.normals[i][k]);
      }
      if (!mesh.colors.empty()) {
        const std::size_t c = mesh.normals.empty() ? 3 : 6;
        EXPECT_EQ(vertices[i][c], mesh.colors[i].r);
        EXPECT_EQ(vertices[i][c + 1], mesh.colors[i].g);
        EXPECT_EQ(vertices[i][c + 2], mesh.colors[i].b);
      }
    }
    const auto& faces = ply.rows.at("face");
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      ASSERT_EQ(faces[f].size(), 4u);
      EXPECT_EQ(faces[f][0], 3.0);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(faces[f][1 + k], mesh.triangles[f][k]);
    }
  }
}

TEST(ExportReadback, GlbContainerAndAccessorsDecodeToTheMeshTurnedYUp) {
  const test::TempFolder dir("hobos_export_glb");
  const TriangleMesh mesh = sheetMesh();
  const fs::path path = dir.path() / "map.glb";
  writeGlb(path, mesh, "fleet map");
  const test::GlbFile glb = test::readGlbFile(path);  // magic, length, chunks, alignment
  EXPECT_EQ(glb.version, 2u);
  const nlohmann::json& j = glb.json;
  EXPECT_EQ(j.at("asset").at("version"), "2.0");
  ASSERT_EQ(j.at("buffers").size(), 1u);
  EXPECT_EQ(j["buffers"][0].at("byteLength").get<std::size_t>(), glb.bin.size());
  EXPECT_FALSE(j["buffers"][0].contains("uri"));  // the GLB's own BIN chunk
  const nlohmann::json& scene = j.at("scenes").at(j.value("scene", 0));
  ASSERT_EQ(scene.at("nodes").size(), 1u);
  const nlohmann::json& node = j.at("nodes").at(scene["nodes"][0].get<std::size_t>());
  EXPECT_EQ(node.at("name"), "fleet map");
  EXPECT_FALSE(node.contains("matrix") || node.contains("rotation"));  // turned in the data
  const nlohmann::json& primitive =
      j.at("meshes").at(node.at("mesh").get<std::size_t>()).at("primitives").at(0);
  EXPECT_EQ(primitive.value("mode", 4), 4);  // triangles
  const nlohmann::json& attributes = primitive.at("attributes");
  const nlohmann::json& material =
      j.at("materials").at(primitive.at("material").get<std::size_t>());
  EXPECT_EQ(material.at("pbrMetallicRoughness").at("metallicFactor"), 0.0);
  EXPECT_TRUE(material.at("doubleSided").get<bool>());

  // Positions: float VEC3, count and min / max as the spec requires, (x, y, z) -> (x, z, -y).
  const std::size_t position_index = attributes.at("POSITION").get<std::size_t>();
  const nlohmann::json& position = j["accessors"][position_index];
  EXPECT_EQ(position.at("componentType"), 5126);
  EXPECT_EQ(position.at("type"), "VEC3");
  const auto positions = test::glbAccessor(glb, position_index);
  ASSERT_EQ(positions.size(), mesh.vertices.size());
  std::array<float, 3> lo{1e9f, 1e9f, 1e9f}, hi{-1e9f, -1e9f, -1e9f};
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const Vec3f& v = mesh.vertices[i];
    const std::array<float, 3> expected = {v.x(), v.z(), -v.y()};
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(float(positions[i][k]), expected[k]) << i;
      lo[k] = std::min(lo[k], expected[k]);
      hi[k] = std::max(hi[k], expected[k]);
    }
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(position.at("min")[k].get<float>(), lo[k]);
    EXPECT_EQ(position.at("max")[k].get<float>(), hi[k]);
  }
  // Normals: unit, turned alike; a zero normal points up (glTF +y).
  const auto normals = test::glbAccessor(glb, attributes.at("NORMAL").get<std::size_t>());
  ASSERT_EQ(normals.size(), mesh.vertices.size());
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const Vec3f n = mesh.normals[i].norm() > 0 ? mesh.normals[i].normalized() : Vec3f(0, 0, 1);
    EXPECT_NEAR(normals[i][0], n.x(), 1e-6);
    EXPECT_NEAR(normals[i][1], n.z(), 1e-6);
    EXPECT_NEAR(normals[i][2], -n.y(), 1e-6);
  }
  // Colours: normalized, linear (glTF's vertex colours are linear, the mesh's bytes sRGB).
  const std::size_t color_index = attributes.at("COLOR_0").get<std::size_t>();
  EXPECT_TRUE(j["accessors"][color_index].value("normalized", false));
  const auto colors = test::glbAccessor(glb, color_index);
  ASSERT_EQ(colors.size(), mesh.vertices.size());
  for (std::size_t i = 0; i < colors.size(); ++i) {
    const Rgb8& c = mesh.colors[i];
    EXPECT_NEAR(colors[i][0], linearOf(c.r), 0.6 / 65535) << i;
    EXPECT_NEAR(colors[i][1], linearOf(c.g), 0.6 / 65535) << i;
    EXPECT_NEAR(colors[i][2], linearOf(c.b), 0.6 / 65535) << i;
    if (colors[i].size() == 4) {
      EXPECT_EQ(colors[i][3], 1.0);
    }
  }
  // Indices: uint32, three per triangle, the mesh's.
  const std::size_t indices_index = primitive.at("indices").get<std::size_t>();
  EXPECT_EQ(j["accessors"][indices_index].at("componentType"), 5125);
  const auto indices = test::glbAccessor(glb, indices_index);
  ASSERT_EQ(indices.size(), 3 * mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(indices[3 * f + k][0], mesh.triangles[f][k]);
  // Buffer views: in the BIN chunk, 4-byte aligned, vertex data and indices targeted apart.
  for (const nlohmann::json& view : j.at("bufferViews")) {
    EXPECT_EQ(view.value("byteOffset", 0u) % 4, 0u);
    EXPECT_LE(view.value("byteOffset", 0u) + view.at("byteLength").get<std::size_t>(),
              glb.bin.size());
  }
}

// A second, independent loader: Debian's gltfpack (meshoptimizer, loading by cgltf with its
// validation) reads the file and counts what it holds.
TEST(ExportReadback, GltfpackLoadsTheGlb) {
  constexpr const char* kGltfpack = "/usr/bin/gltfpack";
  if (!fs::exists(kGltfpack))
    GTEST_SKIP() << kGltfpack << " is absent: install Debian's gltfpack (scripts/setup does)";
  const test::TempFolder dir("hobos_export_gltfpack");
  const TriangleMesh mesh = sheetMesh();
  writeGlb(dir.path() / "map.glb", mesh);
  const fs::path log = dir.path() / "gltfpack.log";
  const std::string command = std::string(kGltfpack) + " -v -i " +
                              (dir.path() / "map.glb").string() + " -o " +
                              (dir.path() / "packed.glb").string() + " > " + log.string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << test::fileText(log);
  const std::string expected = "input: 1 mesh primitives (" +
                               std::to_string(mesh.triangles.size()) + " triangles, " +
                               std::to_string(mesh.vertices.size()) + " vertices)";
  EXPECT_NE(test::fileText(log).find(expected), std::string::npos) << test::fileText(log);
  // It refuses a file cut short, so its success above means something.
  const std::vector<std::uint8_t> bytes = test::fileBytes(dir.path() / "map.glb");
  std::ofstream(dir.path() / "cut.glb", std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size() - 8));
  const std::string cut = std::string(kGltfpack) + " -i " + (dir.path() / "cut.glb").string() +
                          " -o " + (dir.path() / "cut_packed.glb").string() + " > /dev/null 2>&1";
  EXPECT_NE(std::system(cut.c_str()), 0);
}

TEST(ExportReadback, GlbOfAnEmptyMeshIsAValidEmptyScene) {
  const test::TempFolder dir("hobos_export_glb_empty");
  writeGlb(dir.path() / "empty.glb", TriangleMesh{});
  const test::GlbFile glb = test::readGlbFile(dir.path() / "empty.glb");
  EXPECT_EQ(glb.version, 2u);
  EXPECT_EQ(glb.json.at("asset").at("version"), "2.0");
  EXPECT_TRUE(glb.bin.empty());
  EXPECT_FALSE(glb.json.contains("buffers") || glb.json.contains("accessors"));
  EXPECT_FALSE(glb.json.at("scenes").at(0).contains("nodes"));  // nodes, if given, not empty
  EXPECT_THROW(writeGlb(dir.path() / "bad.glb", TriangleMesh{{Vec3f::Zero()}, {}, {}, {{0, 1, 2}}}),
               std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir.path() / "bad.glb"));
}

// The map_server files of a hand-made grid and of the two rooms' floor plan, read as map_server
// reads them: every cell back as written, and the rooms' wall where the world has it.
TEST(ExportReadback, MapServerPgmAndYamlReadAsMapServerDoes) {
  const test::TempFolder dir("hobos_export_map_server");
  MapServerMap hand;
  hand.width = 7;
  hand.height = 3;
  hand.resolution_m = 0.05;
  hand.origin_x_m = -1.25;
  hand.origin_y_m = 0.5;
  hand.cells = {0,   0,  100, -1, -1,  0, 100,  // y = 0 (bottom image row)
                0,   -1, 100, 0,  0,   0, 0,    //
                100, 0,  100, 0,  100, 0, -1};  // y = 2 (top image row)
  // The rooms' walls between 5 cm and 1.2 m above the floor, on 0.25 m cells.
  const sim::World world = test::twoRooms({});
  const sim::OccupancySlice slice =
      sim::occupancySlice(world.mesh, world.explore_box, 0.25, 0.05, 1.2);
  MapServerMap rooms;
  rooms.width = slice.width;
  rooms.height = slice.height;
  rooms.resolution_m = slice.cell_m;
  rooms.origin_x_m = slice.origin_x_m;
  rooms.origin_y_m = slice.origin_y_m;
  for (const std::uint8_t blocked : slice.blocked)
    rooms.cells.push_back(blocked ? kMapOccupied : kMapFree);

  for (const auto& [name, map] : {std::pair{"hand", hand}, std::pair{"rooms", rooms}}) {
    const fs::path yaml = dir.path() / (std::string(name) + ".yaml");
    writeMapServer(yaml, map);
    const test::MapServerRead back = test::readMapServerFiles(yaml);
    EXPECT_EQ(back.image, std::string(name) + ".pgm");
    EXPECT_EQ(back.resolution, map.resolution_m);
    EXPECT_EQ(back.origin, (std::vector<double>{map.origin_x_m, map.origin_y_m, 0.0}));
    EXPECT_EQ(back.negate, 0);
    EXPECT_GT(back.occupied_thresh, back.free_thresh);
    if (back.mode) {
      EXPECT_EQ(*back.mode, "trinary");
    }
    EXPECT_EQ(back.maxval, 255);
    EXPECT_EQ(back.width, map.width);
    EXPECT_EQ(back.height, map.height);
    EXPECT_EQ(back.cells, map.cells) << name;
  }
  // The two rooms: 12 m x 5 m of 0.25 m squares; the wall at x = 6 is blocked but for the door
  // (1.8 m to 3.2 m), the middle of each room free.
  const test::MapServerRead back = test::readMapServerFiles(dir.path() / "rooms.yaml");
  const auto cellAt = [&](double x_m, double y_m) {
    const int x = int(std::floor((x_m - back.origin[0]) / back.resolution));
    const int y = int(std::floor((y_m - back.origin[1]) / back.resolution));
    return back.cells.at(std::size_t(y) * back.width + x);
  };
  EXPECT_EQ(cellAt(6.0, 1.0), 100);
  EXPECT_EQ(cellAt(6.0, 4.2), 100);
  EXPECT_EQ(cellAt(6.0, 2.5), 0);
  EXPECT_EQ(cellAt(1.5, 1.0), 0);
  EXPECT_EQ(cellAt(9.0, 2.5), 0);
}

TEST(ExportReadback, TumLinesHoldTheTimesAndPosesWritten) {
  const test::TempFolder dir("hobos_export_tum");
  std::vector<std::pair<double, Transform>> poses;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 40; ++k) {
    Transform T = Transform::Identity();
    T.linear() = (Eigen::AngleAxisd(3.0 * u(rng), Vec3d::UnitZ()) *
                  Eigen::AngleAxisd(0.3 * u(rng), Vec3d(u(rng), u(rng), 1.0).normalized()))
                     .toRotationMatrix();
    T.translation() = Vec3d(10 * u(rng), 10 * u(rng), u(rng));
    poses.emplace_back(0.1 * k + 0.05, T);
  }
  writeTumTrajectory(dir.path() / "trajectory.tum", poses);
  EXPECT_EQ(test::fileText(dir.path() / "trajectory.tum")[0], '#');
  const std::vector<test::TumPose> back = test::readTumFile(dir.path() / "trajectory.tum");
  ASSERT_EQ(back.size(), poses.size());
  for (std::size_t k = 0; k < back.size(); ++k) {
    const test::TumPose& p = back[k];
    if (k > 0) {
      EXPECT_GT(p.t, back[k - 1].t);
    }
    EXPECT_NEAR(p.t, poses[k].first, 1e-9);
    const Vec3d t = poses[k].second.translation();
    EXPECT_NEAR(p.tx, t.x(), 1e-6);
    EXPECT_NEAR(p.ty, t.y(), 1e-6);
    EXPECT_NEAR(p.tz, t.z(), 1e-6);
    const Eigen::Quaterniond q(p.qw, p.qx, p.qy, p.qz);
    EXPECT_NEAR(q.norm(), 1.0, 1e-5);
    const Eigen::Matrix3d R = poses[k].second.linear();
    EXPECT_LT((q.normalized().toRotationMatrix() - R).norm(), 1e-5) << k;
  }
}

// A metrics.json of the shapes the missions write: fleet figures, robots with nested objects
// and arrays, null, booleans, text that CSV must quote.
nlohmann::json sampleMetrics() {
  nlohmann::json m = {
      {"world", "carpark, level \"B\""},
      {"ended_because", "stop coverage reached"},
      {"stop_coverage", 0.9},
      {"time_to_stop_coverage_s", nullptr},
      {"nbv_time_median_s", 0.0125},
      {"messages", {{"patches", 12}, {"bytes", 123456789012LL}}},
      {"regions_m2", {10.5, 11.25, 9.0}},
      {"empty", nlohmann::json::array()},
      {"note", "two\nlines"},
  };
  m["robots"] = nlohmann::json::array();
  for (int i = 0; i < 3; ++i)
    m["robots"].push_back(
        {{"name", "r" + std::to_string(i + 1)},
         {"start", {1.2 * i, -0.5, 3.14159}},
         {"collided", i == 1},
         {"distance_m", 10.0 / 3.0 * (i + 1)},
         {"nbv_time_median_s", 0.01 * i},
         {"stopped_because", i == 2 ? "no frontier, done" : ""},
         {"pose_error", {{"odometry", {{"rmse_m", 0.031 * i}}}, {"corrected", nullptr}}}});
  m["robots"][1]["network"] = {{"bytes_sent", 4096}};  // one robot only
  return m;
}

TEST(ExportReadback, MetricsCsvHoldsEveryLeafOfMetricsJson) {
  const test::TempFolder dir("hobos_export_metrics");
  const nlohmann::json metrics = sampleMetrics();
  writeMetricsFiles(dir.path() / "metrics.json", metrics);
  const nlohmann::json json = nlohmann::json::parse(test::fileText(dir.path() / "metrics.json"));
  EXPECT_EQ(json, metrics);
  // Every leaf: the fleet's in its column, each robot's in its own.
  EXPECT_GT(
      test::expectMetricsCsvHoldsJson(dir.path() / "metrics.json", dir.path() / "metrics.csv"),
      20u);
  const auto rows = test::parseCsv(test::fileText(dir.path() / "metrics.csv"));
  ASSERT_GE(rows.size(), 2u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"metric", "fleet", "r1", "r2", "r3"}));
  std::map<std::string, std::vector<std::string>> by_metric;
  for (std::size_t r = 1; r < rows.size(); ++r) by_metric[rows[r][0]] = rows[r];
  test::JsonLeaves fleet;
  nlohmann::json without_robots = json;
  without_robots.erase("robots");
  test::jsonLeaves(without_robots, "", fleet);
  // A metric the fleet and the robots share is one row; one that a robot lacks is empty there.
  EXPECT_EQ(by_metric["nbv_time_median_s"],
            (std::vector<std::string>{"nbv_time_median_s", "0.0125", "0.0", "0.01", "0.02"}));
  EXPECT_EQ(by_metric["network.bytes_sent"],
            (std::vector<std::string>{"network.bytes_sent", "", "", "4096", ""}));
  // Rows that are not the fleet's or the robots' leaves: none.
  EXPECT_EQ(by_metric.size(), fleet.size() + 9);
}

TEST(ExportReadback, MetricsWithoutRobotsAreMetricValueRows) {
  const nlohmann::json stats = {{"frames", 120}, {"seconds", {{"read", 0.5}, {"mesh", 1.25}}}};
  const auto rows = test::parseCsv(metricsCsv(stats));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"metric", "value"}));
  EXPECT_EQ(rows[1], (std::vector<std::string>{"frames", "120"}));
  EXPECT_EQ(rows[2], (std::vector<std::string>{"seconds.mesh", "1.25"}));
  EXPECT_EQ(rows[3], (std::vector<std::string>{"seconds.read", "0.5"}));
}

TEST(ExportReadback, CsvFieldsAreQuotedAsRfc4180Says) {
  EXPECT_EQ(csvField("plain"), "plain");
  EXPECT_EQ(csvField(""), "");
  EXPECT_EQ(csvField("a,b"), "\"a,b\"");
  EXPECT_EQ(csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csvField(" padded"), "\" padded\"");
  const auto rows = test::parseCsv(csvLine({"a,b", "say \"hi\"", "two\r\nlines", "", "x"}));
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"a,b", "say \"hi\"", "two\r\nlines", "", "x"}));
}

}  // namespace
}  // namespace hobos::io
