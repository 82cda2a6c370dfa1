#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/io/ply_writer.h"
#include "support/temp_folder.h"

namespace hobos::io {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test (folder_), removed afterwards.
class PlyTest : public ::testing::Test {
 protected:
  test::TempFolder temp_{"hobos_ply"};
  const fs::path& folder_ = temp_.path();
};

TriangleMesh randomMesh(bool normals, bool colors, std::uint32_t seed = 7) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> coordinate(-10.0f, 10.0f);
  std::uniform_int_distribution<int> byte(0, 255);
  TriangleMesh mesh;
  const int num_vertices = 500;
  for (int i = 0; i < num_vertices; ++i) {
    mesh.vertices.emplace_back(coordinate(random), coordinate(random), coordinate(random));
    if (normals)
      mesh.normals.push_back(Vec3f(coordinate(random), coordinate(random), 1.0f).normalized());
    if (colors)
      mesh.colors.push_back(
          Rgb8{std::uint8_t(byte(random)), std::uint8_t(byte(random)), std::uint8_t(byte(random))});
  }
  std::uniform_int_distribution<std::uint32_t> index(0, num_vertices - 1);
  for (int i = 0; i < 900; ++i)
    mesh.triangles.push_back({index(random), index(random), index(random)});
  return mesh;
}

void expectEqual(const TriangleMesh& a, const TriangleMesh& b) {
  EXPECT_EQ(a.vertices, b.vertices);  // bit-exact: floats are written as they are
  EXPECT_EQ(a.normals, b.normals);
  ASSERT_EQ(a.colors.size(), b.colors.size());
  for (std::size_t i = 0; i < a.colors.size(); ++i) {
    EXPECT_EQ(a.colors[i].r, b.colors[i].r);
    EXPECT_EQ(a.colors[i].g, b.colors[i].g);
    EXPECT_EQ(a.colors[i].b, b.colors[i].b);
  }
  EXPECT_EQ(a.triangles, b.triangles);
}

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeText(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

TEST_F(PlyTest, RoundTripIsExactForEveryAttributeCombination) {
  for (const bool normals : {false, true})
    for (const bool colors : {false, true}) {
      SCOPED_TRACE(::testing::Message() << "normals " << normals << " colours " << colors);
      const TriangleMesh mesh = randomMesh(normals, colors);
      const fs::path path = folder_ / "mesh.ply";
      writePly(path, mesh);
      expectEqual(readPly(path), mesh);
    }
  // An empty mesh too.
  writePly(folder_ / "empty.ply", TriangleMesh{});
  const TriangleMesh empty = readPly(folder_ / "empty.ply");
  EXPECT_TRUE(empty.vertices.empty());
  EXPECT_TRUE(empty.triangles.empty());
}

TEST_F(PlyTest, HeaderAndBodyAreValidBinaryPly) {
  const TriangleMesh mesh = randomMesh(true, true);
  const fs::path path = folder_ / "mesh.ply";
  writePly(path, mesh);
  const std::string bytes = readText(path);
  const std::string end_marker = "end_header\n";
  const std::size_t end = bytes.find(end_marker);
  ASSERT_NE(end, std::string::npos);
  const std::string header = bytes.substr(0, end + end_marker.size());

  std::istringstream lines(header);
  std::vector<std::string> non_comment;
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("comment", 0) != 0) non_comment.push_back(line);
  const std::vector<std::string> expected = {
      "ply",
      "format binary_little_endian 1.0",
      "element vertex 500",
      "property float x",
      "property float y",
      "property float z",
      "property float nx",
      "property float ny",
      "property float nz",
      "property uchar red",
      "property uchar green",
      "property uchar blue",
      "element face 900",
      "property list uchar int vertex_indices",
      "end_header",
  };
  EXPECT_EQ(non_comment, expected);

  // The body is exactly the declared rows: 27 bytes per vertex, 13 per triangle.
  EXPECT_EQ(bytes.size() - header.size(), 500u * 27u + 900u * 13u);
  // First vertex, little-endian float x, and the first face's count and first index.
  float x = 0.0f;
  std::memcpy(&x, bytes.data() + header.size(), 4);
  EXPECT_EQ(x, mesh.vertices[0].x());
  const std::size_t face0 = header.size() + 500u * 27u;
  EXPECT_EQ(static_cast<unsigned char>(bytes[face0]), 3u);
  std::int32_t index = -1;
  std::memcpy(&index, bytes.data() + face0 + 1, 4);
  EXPECT_EQ(std::uint32_t(index), mesh.triangles[0][0]);

  // Without normals and colours the header has only x, y, z.
  writePly(path, randomMesh(false, false));
  const std::string plain = readText(path);
  EXPECT_EQ(plain.find("property float nx"), std::string::npos);
  EXPECT_EQ(plain.find("property uchar red"), std::string::npos);
}

TEST_F(PlyTest, ReplacesAnExistingFileAndLeavesNoTemporaries) {
  const fs::path path = folder_ / "mesh.ply";
  writeText(path, "old contents");
  const TriangleMesh mesh = randomMesh(true, false);
  writePly(path, mesh);
  expectEqual(readPly(path), mesh);
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder_)) ++files;
  EXPECT_EQ(files, 1);
}

TEST_F(PlyTest, UnwritablePathGivesInputErrorNamingIt) {
  const TriangleMesh mesh = randomMesh(false, false);
  const fs::path missing_folder = folder_ / "no_such_folder" / "mesh.ply";
  try {
    writePly(missing_folder, mesh);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing_folder.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(missing_folder));

  // A folder in the way of the file: nothing is replaced, and no temporary is left behind.
  const fs::path folder_in_the_way = folder_ / "taken.ply";
  fs::create_directories(folder_in_the_way);
  EXPECT_THROW(writePly(folder_in_the_way, mesh), InputError);
  EXPECT_TRUE(fs::is_directory(folder_in_the_way));
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder_)) ++files;
  EXPECT_EQ(files, 1);
}

TEST_F(PlyTest, InconsistentMeshIsRejectedBeforeWriting) {
  TriangleMesh mesh = randomMesh(true, false);
  mesh.normals.pop_back();
  const fs::path path = folder_ / "mesh.ply";
  EXPECT_THROW(writePly(path, mesh), std::invalid_argument);
  mesh = randomMesh(false, false);
  mesh.triangles.push_back({0, 1, 500});
  EXPECT_THROW(writePly(path, mesh), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(PlyTest, TruncatedFileGivesInputErrorNamingIt) {
  const fs::path path = folder_ / "mesh.ply";
  writePly(path, randomMesh(true, true));
  const auto full_size = fs::file_size(path);
  // Cut in the faces, in the vertices, and in the header.
  for (const auto size : {full_size - 1, full_size / 2, std::uintmax_t(40)}) {
    SCOPED_TRACE(::testing::Message() << "size " << size);
    fs::resize_file(path, size);
    try {
      (void)readPly(path);
      FAIL() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
  }
}

TEST_F(PlyTest, MalformedInputGivesInputErrorSayingWhat) {
  const fs::path path = folder_ / "bad.ply";
  const std::string start = "ply\nformat binary_little_endian 1.0\n";
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  struct Case {
    std::string bytes, reason;
  };
  const std::vector<Case> cases = {
      {"", "does not start with 'ply'"},
      {"PLY\n", "does not start with 'ply'"},
      {"ply\nformat ascii 1.0\nelement vertex 0\nend_header\n", "format 'ascii'"},
      {"ply\nelement vertex 0\nend_header\n", "no format line"},
      {start + "element vertex 1\nproperty float x\nend_header\n0000", "lacks x, y or z"},
      {start + "element vertex -1\nend_header\n", "bad count"},
      {start + "element vertex 1\nproperty quad x\nend_header\n", "unknown property type"},
      {start + "element vertex 1000000000000\n" + xyz + "end_header\n", "truncated"},
      {start + "element vertex 0\n" + xyz +
           "element face 1\nproperty list uchar int vertex_indices\nend_header\n" +
           std::string("\x03\x00\x00\x00\x00\x01\x00\x00\x00\x02\x00\x00\x00", 13),
       "out of range"},
      {start + "element vertex 0\n" + xyz +
           "element face 1\nproperty list uchar int vertex_indices\nend_header\n" +
           std::string("\x02\x00\x00\x00\x00\x00\x00\x00\x00", 9),
       "fewer than 3"},
      {start + "element vertex 3\n" + xyz, "no end_header"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::Message() << "expecting '" << c.reason << "'");
    writeText(path, c.bytes);
    try {
      (void)readPly(path);
      ADD_FAILURE() << "expected InputError";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(path.string()), std::string::npos) << message;
      EXPECT_NE(message.find(c.reason), std::string::npos) << message;
    }
  }
  EXPECT_THROW((void)readPly(folder_ / "missing.ply"), InputError);
}

TEST_F(PlyTest, ReadsPolygonsAndExtraPropertiesFromOtherWriters) {
  // A quad with a double coordinate type, an extra vertex property and an extra element.
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\ncomment other writer\n"
      "element vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
      "property float confidence\n"
      "element face 1\nproperty list uchar uint vertex_indices\nproperty uchar flags\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  auto append = [&bytes](const auto value) {
    const char* p = reinterpret_cast<const char*>(&value);
    bytes.append(p, sizeof(value));
  };
  const double corners[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (const auto& c : corners) {
    append(c[0]);
    append(c[1]);
    append(c[2]);
    append(0.5f);
  }
  append(std::uint8_t(4));
  for (std::uint32_t i = 0; i < 4; ++i) append(i);
  append(std::uint8_t(9));
  append(std::int32_t(0));
  append(std::int32_t(1));
  const fs::path path = folder_ / "quad.ply";
  writeText(path, bytes);
  const TriangleMesh mesh = readPly(path);
  ASSERT_EQ(mesh.vertices.size(), 4u);
  EXPECT_EQ(mesh.vertices[2], Vec3f(1, 1, 0));
  EXPECT_TRUE(mesh.normals.empty());
  const std::vector<std::array<std::uint32_t, 3>> expected = {{0, 1, 2}, {0, 2, 3}};
  EXPECT_EQ(mesh.triangles, expected);
}

}  // namespace
}  // namespace hobos::io
