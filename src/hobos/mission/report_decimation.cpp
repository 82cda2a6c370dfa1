#include "hobos/mission/report_decimation.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

namespace hobos::mission {

namespace {

struct CellKey {
  std::int64_t x, y, z;
  std::uint32_t color;
  bool operator==(const CellKey&) const = default;
};

struct CellKeyHash {
  std::size_t operator()(const CellKey& k) const {
    std::uint64_t h = std::uint64_t(k.x) * 0x9E3779B97F4A7C15ULL;
    h ^= std::uint64_t(k.y) * 0xC2B2AE3D27D4EB4FULL + (h << 6) + (h >> 2);
    h ^= std::uint64_t(k.z) * 0x165667B19E3779F9ULL + (h << 6) + (h >> 2);
    h ^= std::uint64_t(k.color) + (h << 6) + (h >> 2);
    return std::size_t(h);
  }
};

struct TriangleHash {
  std::size_t operator()(const std::array<std::uint32_t, 3>& t) const {
    return (std::size_t(t[0]) * 73856093U) ^ (std::size_t(t[1]) * 19349663U) ^
           (std::size_t(t[2]) * 83492791U);
  }
};

std::uint32_t packColor(const Rgb8& c) {
  return (std::uint32_t(c.r) << 16) | (std::uint32_t(c.g) << 8) | std::uint32_t(c.b);
}

// Distance from p to the segment a-b.
double distanceToSegment(const Vec3d& p, const Vec3d& a, const Vec3d& b) {
  const Vec3d ab = b - a;
  const double length2 = ab.squaredNorm();
  if (length2 == 0.0) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

}  // namespace

TriangleMesh clusterVertices(const TriangleMesh& mesh, double cell_m) {
  assert(cell_m > 0.0);
  const bool colored = mesh.colors.size() == mesh.vertices.size();
  std::unordered_map<CellKey, std::uint32_t, CellKeyHash> cell_of;
  std::vector<std::uint32_t> cluster(mesh.vertices.size());
  std::vector<Vec3d> sums;
  std::vector<std::uint32_t> counts;
  TriangleMesh out;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3f& v = mesh.vertices[i];
    const CellKey key{
        std::int64_t(std::floor(v.x() / cell_m)), std::int64_t(std::floor(v.y() / cell_m)),
        std::int64_t(std::floor(v.z() / cell_m)), colored ? packColor(mesh.colors[i]) : 0U};
    const auto [it, added] = cell_of.try_emplace(key, std::uint32_t(sums.size()));
    if (added) {
      sums.emplace_back(Vec3d::Zero());
      counts.push_back(0);
      if (colored) out.colors.push_back(mesh.colors[i]);
    }
    sums[it->second] += v.cast<double>();
    ++counts[it->second];
    cluster[i] = it->second;
  }
  out.vertices.reserve(sums.size());
  for (std::size_t c = 0; c < sums.size(); ++c)
    out.vertices.push_back((sums[c] / double(counts[c])).cast<float>());
  std::unordered_set<std::array<std::uint32_t, 3>, TriangleHash> seen;
  for (const auto& t : mesh.triangles) {
    std::array<std::uint32_t, 3> c{cluster[t[0]], cluster[t[1]], cluster[t[2]]};
    if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
    // The same triangle starts at its smallest index, whichever corner it was listed from.
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    if (seen.insert(c).second) out.triangles.push_back(c);
  }
  return out;
}

std::vector<Vec3d> simplifyPolyline(std::span<const Vec3d> points, double tolerance_m) {
  if (points.size() <= 2) return {points.begin(), points.end()};
  std::vector<char> keep(points.size(), 0);
  keep.front() = keep.back() = 1;
  // Iterative, so that long trajectories cannot overflow the stack.
  std::vector<std::pair<std::size_t, std::size_t>> spans{{0, points.size() - 1}};
  while (!spans.empty()) {
    const auto [first, last] = spans.back();
    spans.pop_back();
    double farthest_m = -1.0;
    std::size_t farthest = first;
    for (std::size_t k = first + 1; k < last; ++k) {
      const double d = distanceToSegment(points[k], points[first], points[last]);
      if (d > farthest_m) farthest_m = d, farthest = k;
    }
    if (farthest_m > tolerance_m) {
      keep[farthest] = 1;
      spans.emplace_back(first, farthest);
      spans.emplace_back(farthest, last);
    }
  }
  std::vector<Vec3d> out;
  for (std::size_t k = 0; k < points.size(); ++k)
    if (keep[k]) out.push_back(points[k]);
  return out;
}

}  // namespace hobos::mission
