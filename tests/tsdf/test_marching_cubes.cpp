#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "hobos/tsdf/marching_cubes.h"

namespace hobos::tsdf {
namespace {

using Field = std::function<float(const Vec3d&)>;

// Writes d = field(voxel centre), weight 1, into every voxel of [lo, hi] with |d| <= band_m.
void fillField(TsdfLayer& layer, const VoxelIndex& lo, const VoxelIndex& hi, const Field& field,
               float band_m = std::numeric_limits<float>::infinity()) {
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const VoxelIndex v(x, y, z);
        const float d = field(layer.voxelCenter(v));
        if (!(std::abs(d) <= band_m)) continue;
        const BlockIndex b = blockOfVoxel(v);
        const VoxelIndex local = v - b * kBlockVoxels;
        Voxel& voxel = layer.allocateBlock(b).at(local.x(), local.y(), local.z());
        voxel.distance_m = d;
        voxel.weight = 1.0f;
      }
}

Voxel* mutableVoxel(TsdfLayer& layer, const VoxelIndex& v) {
  const BlockIndex b = blockOfVoxel(v);
  Block* block = layer.findBlock(b);
  if (block == nullptr) return nullptr;
  const VoxelIndex local = v - b * kBlockVoxels;
  return &block->at(local.x(), local.y(), local.z());
}

// Every directed edge is used by exactly one triangle and its reverse by exactly one other:
// the mesh is closed, every edge has two faces, and the orientation is consistent.
::testing::AssertionResult isClosedAndOriented(const TriangleMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      return ::testing::AssertionFailure() << "triangle with a repeated vertex";
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    if (count != 1)
      return ::testing::AssertionFailure() << "directed edge " << edge.first << "->" << edge.second
                                           << " used " << count << " times";
    const auto reverse = directed.find({edge.second, edge.first});
    if (reverse == directed.end() || reverse->second != 1)
      return ::testing::AssertionFailure()
             << "edge " << edge.first << "-" << edge.second << " has no opposite half-edge";
  }
  return ::testing::AssertionSuccess();
}

// Signed volume enclosed by a closed mesh (divergence theorem); positive when the face normals
// point outwards.
double enclosedVolume(const TriangleMesh& mesh) {
  double volume = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vec3d a = mesh.vertices[t[0]].cast<double>();
    const Vec3d b = mesh.vertices[t[1]].cast<double>();
    const Vec3d c = mesh.vertices[t[2]].cast<double>();
    volume += a.dot(b.cross(c)) / 6.0;
  }
  return volume;
}

std::size_t countDuplicatePositions(const TriangleMesh& mesh) {
  std::vector<std::array<float, 3>> positions;
  for (const Vec3f& v : mesh.vertices) positions.push_back({v.x(), v.y(), v.z()});
  std::sort(positions.begin(), positions.end());
  return positions.size() -
         std::size_t(std::unique(positions.begin(), positions.end()) - positions.begin());
}

// A triangle as its three positions, rotated so the smallest comes first (keeps orientation).
using TrianglePositions = std::array<std::array<float, 3>, 3>;

TrianglePositions canonicalTriangle(const TriangleMesh& mesh,
                                    const std::array<std::uint32_t, 3>& t) {
  TrianglePositions p;
  for (int k = 0; k < 3; ++k) {
    const Vec3f& v = mesh.vertices[t[k]];
    p[k] = {v.x(), v.y(), v.z()};
  }
  const int first = int(std::min_element(p.begin(), p.end()) - p.begin());
  std::rotate(p.begin(), p.begin() + first, p.end());
  return p;
}

// The cube (its minimum corner voxel) a triangle of the mesh came from: the one holding its
// centroid.
VoxelIndex cubeOfTriangle(const TriangleMesh& mesh, const std::array<std::uint32_t, 3>& t,
                          float voxel_m) {
  const Vec3d centroid = (mesh.vertices[t[0]].cast<double>() + mesh.vertices[t[1]].cast<double>() +
                          mesh.vertices[t[2]].cast<double>()) /
                         3.0;
  return (centroid / voxel_m - Vec3d::Constant(0.5)).array().floor().cast<int>();
}

std::vector<TrianglePositions> sortedTriangles(const TriangleMesh& mesh,
                                               const std::function<bool(const VoxelIndex&)>& keep,
                                               float voxel_m) {
  std::vector<TrianglePositions> out;
  for (const auto& t : mesh.triangles)
    if (keep(cubeOfTriangle(mesh, t, voxel_m))) out.push_back(canonicalTriangle(mesh, t));
  std::sort(out.begin(), out.end());
  return out;
}

constexpr float kVoxel = 0.05f;
constexpr double kRadius = 0.5;
const Vec3d kCentre(0.0131, -0.0217, 0.0072);  // off the voxel grid

// Positive outside: the free side (d > 0) is outside the sphere.
TsdfLayer sphereLayer(double sign = 1.0) {
  TsdfLayer layer(kVoxel);
  const int extent = int(std::ceil((kRadius + 0.3) / kVoxel));
  fillField(
      layer, VoxelIndex::Constant(-extent), VoxelIndex::Constant(extent),
      [sign](const Vec3d& p) { return float(sign * ((p - kCentre).norm() - kRadius)); },
      3.0f * kVoxel);
  return layer;
}

TEST(MarchingCubes, SphereIsClosedAccurateAndOutwardOriented) {
  const TsdfLayer layer = sphereLayer();
  ASSERT_GT(layer.numBlocks(), 50u);  // the band spans many blocks
  const TriangleMesh mesh = extractMesh(layer);
  ASSERT_GT(mesh.triangles.size(), 1000u);
  ASSERT_EQ(mesh.normals.size(), mesh.vertices.size());
  EXPECT_TRUE(mesh.colors.empty());

  EXPECT_TRUE(isClosedAndOriented(mesh));
  EXPECT_EQ(countDuplicatePositions(mesh), 0u);
  // A closed surface of genus 0: V - E + F = 2 with E = 3F / 2.
  EXPECT_EQ(std::int64_t(mesh.vertices.size()) - std::int64_t(mesh.triangles.size()) / 2, 2);

  double max_radial_error = 0.0, min_normal_dot = 1.0;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3d radial = mesh.vertices[i].cast<double>() - kCentre;
    max_radial_error = std::max(max_radial_error, std::abs(radial.norm() - kRadius));
    EXPECT_NEAR(mesh.normals[i].norm(), 1.0f, 1e-5f);
    min_normal_dot =
        std::min(min_normal_dot, mesh.normals[i].cast<double>().dot(radial.normalized()));
  }
  EXPECT_LT(max_radial_error, 0.1 * kVoxel);
  EXPECT_GT(min_normal_dot, 0.9);

  // Every face normal points outwards (towards positive distance).
  int inward_faces = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3d a = mesh.vertices[t[0]].cast<double>();
    const Vec3d face =
        (mesh.vertices[t[1]].cast<double>() - a).cross(mesh.vertices[t[2]].cast<double>() - a);
    inward_faces += face.dot(a - kCentre) <= 0.0;
  }
  EXPECT_EQ(inward_faces, 0);

  const double sphere_volume = 4.0 / 3.0 * M_PI * std::pow(kRadius, 3);
  EXPECT_NEAR(enclosedVolume(mesh), sphere_volume, 0.02 * sphere_volume);
}

TEST(MarchingCubes, NegativeOutsideFlipsOrientation) {
  const TriangleMesh mesh = extractMesh(sphereLayer(-1.0));
  EXPECT_TRUE(isClosedAndOriented(mesh));
  const double sphere_volume = 4.0 / 3.0 * M_PI * std::pow(kRadius, 3);
  EXPECT_NEAR(enclosedVolume(mesh), -sphere_volume, 0.02 * sphere_volume);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    EXPECT_LT(mesh.normals[i].cast<double>().dot(
                  (mesh.vertices[i].cast<double>() - kCentre).normalized()),
              -0.9);
}

TEST(MarchingCubes, PlaneVerticesAreExactOnALinearField) {
  const float voxel = 0.1f;
  TsdfLayer layer(voxel);
  const Vec3d normal = Vec3d(0.2, -0.3, 1.0).normalized();
  const double offset = 0.0123;
  const VoxelIndex lo(-5, -9, -12), hi(12, 7, 14);
  fillField(layer, lo, hi, [&](const Vec3d& p) { return float(normal.dot(p) - offset); });
  const TriangleMesh mesh = extractMesh(layer);
  ASSERT_FALSE(mesh.empty());
  EXPECT_EQ(countDuplicatePositions(mesh), 0u);

  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    EXPECT_NEAR(normal.dot(mesh.vertices[i].cast<double>()), offset, 1e-5);
    EXPECT_GT(mesh.normals[i].cast<double>().dot(normal), 1.0 - 1e-5);
  }
  double area = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vec3d a = mesh.vertices[t[0]].cast<double>();
    const Vec3d face =
        (mesh.vertices[t[1]].cast<double>() - a).cross(mesh.vertices[t[2]].cast<double>() - a);
    EXPECT_GT(face.dot(normal), 0.0);  // counter-clockwise seen from the positive side
    area += 0.5 * face.norm();
  }
  // Within each cube the level set of a linear field is the convex polygon of the edge
  // crossings, so the mesh is exactly the plane over the cubes' x-y extent (the plane leaves
  // the box through its vertical sides only).
  const double extent_x = (hi.x() - lo.x()) * double(voxel);
  const double extent_y = (hi.y() - lo.y()) * double(voxel);
  EXPECT_NEAR(area, extent_x * extent_y / normal.z(), 1e-4 * area);
}

TEST(MarchingCubes, SubsetOfBlocksGivesExactlyTheirCubes) {
  TsdfLayer layer = sphereLayer();
  const TriangleMesh full = extractMesh(layer);

  // Mark some blocks changed; mesh just those (plus a duplicate and an absent block).
  const std::uint64_t before = layer.beginChange();
  std::vector<BlockIndex> chosen;
  for (const auto& [index, block] : layer.blocks())
    if ((index.x() + 2 * index.y() + 3 * index.z()) % 3 == 0) chosen.push_back(index);
  ASSERT_GT(chosen.size(), 10u);
  layer.beginChange();
  for (const BlockIndex& index : chosen) layer.allocateBlock(index);
  std::vector<BlockIndex> changed = layer.blocksChangedSince(before);
  ASSERT_EQ(changed.size(), chosen.size());
  changed.push_back(changed.front());
  changed.push_back(BlockIndex(1000, 1000, 1000));

  const TriangleMesh partial = extractMesh(layer, changed);
  ASSERT_FALSE(partial.empty());
  EXPECT_EQ(countDuplicatePositions(partial), 0u);
  for (const Vec3f& n : partial.normals) EXPECT_NEAR(n.norm(), 1.0f, 1e-5f);

  auto in_chosen = [&](const VoxelIndex& cube) {
    const BlockIndex b = blockOfVoxel(cube);
    return std::find(chosen.begin(), chosen.end(), b) != chosen.end();
  };
  const auto expected = sortedTriangles(full, in_chosen, kVoxel);
  const auto actual = sortedTriangles(
      partial, [](const VoxelIndex&) { return true; }, kVoxel);
  EXPECT_EQ(actual.size(), expected.size());
  EXPECT_TRUE(actual == expected);
  // All of the partial mesh's triangles come from the chosen blocks' cubes.
  for (const auto& t : partial.triangles)
    EXPECT_TRUE(in_chosen(cubeOfTriangle(partial, t, kVoxel)));

  // Meshing every block through the list gives the full mesh.
  std::vector<BlockIndex> all;
  for (const auto& [index, block] : layer.blocks()) all.push_back(index);
  const TriangleMesh again = extractMesh(layer, all);
  EXPECT_EQ(again.vertices, full.vertices);
  EXPECT_EQ(again.triangles, full.triangles);
}

TEST(MarchingCubes, SingleCubeAcrossEightBlocks) {
  // The cube with minimum corner voxel (-1, -1, -1) has its corners in eight blocks.
  const float voxel = 0.1f;
  TsdfLayer layer(voxel);
  const VoxelIndex negative_corner(-1, -1, -1);
  fillField(layer, VoxelIndex(-1, -1, -1), VoxelIndex(0, 0, 0), [&](const Vec3d& p) {
    return (p - layer.voxelCenter(negative_corner)).norm() < 1e-9 ? -voxel / 3.0f : voxel;
  });
  ASSERT_EQ(layer.numBlocks(), 8u);
  const TriangleMesh mesh = extractMesh(layer);
  ASSERT_EQ(mesh.triangles.size(), 1u);
  ASSERT_EQ(mesh.vertices.size(), 3u);
  // t = d0 / (d0 - d1) = (-1/3) / (-1/3 - 1) = 1/4 of the way from the negative corner.
  const Vec3f corner = layer.voxelCenter(negative_corner).cast<float>();
  for (const Vec3f& v : mesh.vertices) {
    const Vec3f offset = v - corner;
    EXPECT_NEAR(offset.norm(), 0.25f * voxel, 1e-6f);
    EXPECT_NEAR(offset.maxCoeff(), 0.25f * voxel, 1e-6f);
  }
  const auto& t = mesh.triangles[0];
  const Vec3f face =
      (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
  EXPECT_GT(face.dot(mesh.vertices[t[0]] - corner), 0.0f);  // towards the positive corners
  for (const Vec3f& n : mesh.normals) EXPECT_GT(n.dot(Vec3f::Ones().normalized()), 0.999f);

  // One unobserved corner removes the cube.
  TsdfLayer unobserved = layer;
  mutableVoxel(unobserved, VoxelIndex(0, -1, 0))->weight = 0.0f;
  EXPECT_TRUE(extractMesh(unobserved).empty());
  EXPECT_TRUE(extractMesh(unobserved).vertices.empty());

  // The weight threshold is min_weight.
  TsdfLayer light = layer;
  for (auto& [index, block] : light.blocks())
    for (Voxel& v : block->voxels) v.weight *= 0.5f;
  MeshingConfig strict;
  strict.min_weight = 0.6f;
  EXPECT_TRUE(extractMesh(light, strict).empty());
  MeshingConfig lenient;
  lenient.min_weight = 0.4f;
  EXPECT_EQ(extractMesh(light, lenient).triangles.size(), 1u);
  MeshingConfig no_normals;
  no_normals.compute_normals = false;
  EXPECT_TRUE(extractMesh(layer, no_normals).normals.empty());
}

TEST(MarchingCubes, UnobservedVoxelRemovesExactlyItsEightCubes) {
  TsdfLayer layer = sphereLayer();
  const TriangleMesh full = extractMesh(layer);
  // A voxel next to the surface.
  const VoxelIndex hole =
      ((kCentre + Vec3d(kRadius, 0.0, 0.0)) / kVoxel).array().floor().cast<int>();
  Voxel* voxel = mutableVoxel(layer, hole);
  ASSERT_NE(voxel, nullptr);
  ASSERT_GT(voxel->weight, 0.0f);
  voxel->weight = 0.0f;
  const TriangleMesh holed = extractMesh(layer);

  auto touches_hole = [&](const VoxelIndex& cube) {
    const VoxelIndex offset = hole - cube;
    return (offset.array() >= 0).all() && (offset.array() <= 1).all();
  };
  const auto expected = sortedTriangles(
      full, [&](const VoxelIndex& c) { return !touches_hole(c); }, kVoxel);
  const auto actual = sortedTriangles(
      holed, [](const VoxelIndex&) { return true; }, kVoxel);
  EXPECT_LT(actual.size(), full.triangles.size());
  EXPECT_TRUE(actual == expected);
  EXPECT_FALSE(isClosedAndOriented(holed));
}

// All 256 sign configurations of a 2x2x2 block of voxels inside positive voxels: every case
// and its neighbours must join into a closed, consistently oriented surface.
TEST(MarchingCubes, EveryCaseGivesAClosedOrientedSurface) {
  const float voxel = 0.1f;
  for (int case_index = 1; case_index < 256; ++case_index) {
    TsdfLayer layer(voxel);
    // Voxels 6..9 straddle the block border at 8.
    fillField(layer, VoxelIndex::Constant(6), VoxelIndex::Constant(9), [&](const Vec3d& p) {
      const VoxelIndex v = (p / voxel).array().floor().cast<int>();
      const VoxelIndex inner = v - VoxelIndex::Constant(7);
      if ((inner.array() < 0).any() || (inner.array() > 1).any()) return voxel;
      const int corner = inner.x() + 2 * inner.y() + 4 * inner.z();
      return ((case_index >> corner) & 1) ? -0.5f * voxel : 0.7f * voxel;
    });
    const TriangleMesh mesh = extractMesh(layer);
    ASSERT_FALSE(mesh.empty()) << "case " << case_index;
    EXPECT_TRUE(isClosedAndOriented(mesh)) << "case " << case_index;
    EXPECT_EQ(countDuplicatePositions(mesh), 0u) << "case " << case_index;
    EXPECT_GT(enclosedVolume(mesh), 0.0) << "case " << case_index;
  }
}

// Random sign fields (random magnitudes) inside a positive shell: closed and oriented, and the
// enclosed volume is positive.
TEST(MarchingCubes, RandomFieldsGiveClosedOrientedSurfaces) {
  std::mt19937 random(12345);
  std::uniform_real_distribution<float> magnitude(0.05f, 1.0f);
  std::bernoulli_distribution is_negative(0.5);
  const float voxel = 0.1f;
  for (int trial = 0; trial < 40; ++trial) {
    TsdfLayer layer(voxel);
    const VoxelIndex lo(-7, -3, -5), hi(6, 9, 4);
    fillField(layer, lo, hi, [&](const Vec3d& p) {
      const VoxelIndex v = (p / voxel).array().floor().cast<int>();
      const bool border = (v.array() == lo.array()).any() || (v.array() == hi.array()).any();
      const float d = magnitude(random) * voxel;
      return (!border && is_negative(random)) ? -d : d;
    });
    const TriangleMesh mesh = extractMesh(layer);
    ASSERT_FALSE(mesh.empty());
    EXPECT_TRUE(isClosedAndOriented(mesh)) << "trial " << trial;
    EXPECT_EQ(countDuplicatePositions(mesh), 0u) << "trial " << trial;
    EXPECT_GT(enclosedVolume(mesh), 0.0) << "trial " << trial;
    for (const Vec3f& n : mesh.normals) ASSERT_NEAR(n.norm(), 1.0f, 1e-5f);
  }
}

// The parallel path (chunks of slabs, merged) gives exactly the single-threaded mesh.
TEST(MarchingCubes, ThreadCountDoesNotChangeTheMesh) {
  for (const double sign : {1.0, -1.0}) {
    const TsdfLayer layer = sphereLayer(sign);
    MeshingConfig serial;
    serial.num_threads = 1;
    const TriangleMesh reference = extractMesh(layer, serial);
    for (const int threads : {0, 2}) {
      SCOPED_TRACE(::testing::Message() << "threads " << threads);
      MeshingConfig parallel;
      parallel.num_threads = threads;
      const TriangleMesh mesh = extractMesh(layer, parallel);
      EXPECT_EQ(mesh.vertices, reference.vertices);
      EXPECT_EQ(mesh.triangles, reference.triangles);
      ASSERT_EQ(mesh.normals.size(), reference.normals.size());
      float max_difference = 0.0f;
      for (std::size_t i = 0; i < mesh.normals.size(); ++i)
        max_difference = std::max(max_difference, (mesh.normals[i] - reference.normals[i]).norm());
      EXPECT_LT(max_difference, 1e-5f);  // sums added in another grouping
    }
  }
  // A layer long along x (the major axis then is x) with a surface crossing every slab.
  TsdfLayer bar(0.05f);
  fillField(
      bar, VoxelIndex(-200, -12, -9), VoxelIndex(210, 11, 13),
      [](const Vec3d& p) {
        return float(std::hypot(p.y(), p.z()) - 0.3 - 0.1 * std::sin(7.0 * p.x()));
      },
      0.2f);
  MeshingConfig serial;
  serial.num_threads = 1;
  MeshingConfig parallel;
  parallel.num_threads = 2;
  const TriangleMesh a = extractMesh(bar, serial);
  const TriangleMesh b = extractMesh(bar, parallel);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(countDuplicatePositions(b), 0u);
  // A subset with gaps between its slabs.
  std::vector<BlockIndex> subset;
  for (const auto& [index, block] : bar.blocks())
    if (index.x() % 3 != 0) subset.push_back(index);
  const TriangleMesh c = extractMesh(bar, subset, serial);
  const TriangleMesh d = extractMesh(bar, subset, parallel);
  ASSERT_FALSE(c.empty());
  EXPECT_EQ(c.vertices, d.vertices);
  EXPECT_EQ(c.triangles, d.triangles);
}

TEST(MarchingCubes, EmptyLayerAndConfigValidation) {
  const TsdfLayer layer(0.1f);
  EXPECT_TRUE(extractMesh(layer).empty());
  EXPECT_TRUE(extractMesh(layer, std::vector<BlockIndex>{BlockIndex(0, 0, 0)}).empty());
  std::string error;
  EXPECT_TRUE(MeshingConfig{}.isValid(&error));
  MeshingConfig bad;
  bad.min_weight = 0.0f;
  EXPECT_FALSE(bad.isValid(&error));
  EXPECT_NE(error.find("min_weight"), std::string::npos);
  bad = MeshingConfig{};
  bad.num_threads = -1;
  EXPECT_FALSE(bad.isValid(&error));
  EXPECT_NE(error.find("num_threads"), std::string::npos);
}

}  // namespace
}  // namespace hobos::tsdf
