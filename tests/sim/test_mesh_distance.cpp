#include <gtest/gtest.h>

#include <random>

#include "hobos/sim/mesh_distance.h"

namespace hobos::sim {
namespace {

TEST(ClosestPointOnTriangle, MatchesDenseSampling) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vec3d p = 2.0 * Vec3d(u(rng), u(rng), u(rng));
    const Vec3d q = closestPointOnTriangle(p, a, b, c);
    double best = 1e30;  // the reference: a fine barycentric grid over the triangle
    const int n = 200;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const Vec3d s = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
        best = std::min(best, (s - p).norm());
      }
    EXPECT_LE((q - p).norm(), best + 1e-12);
    EXPECT_GT((q - p).norm(), best - 0.01);  // grid spacing bounds the reference's error
  }
}

TEST(MeshDistance, MatchesBruteForceOverATriangleSoup) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f), small(-0.4f, 0.4f);
  WorldMesh mesh;
  mesh.surface_names = {"soup"};
  for (int t = 0; t < 300; ++t) {
    const Vec3f base(u(rng), u(rng), u(rng));
    for (int k = 0; k < 3; ++k)
      mesh.vertices.push_back(base + Vec3f(small(rng), small(rng), small(rng)));
    const auto i = std::uint32_t(3 * t);
    mesh.triangles.push_back({i, i + 1, i + 2});
    mesh.surface_ids.push_back(0);
  }
  const MeshDistance distance(mesh);
  for (int q = 0; q < 300; ++q) {
    const Vec3d p(u(rng), u(rng), u(rng));
    double best = 1e30;
    for (const auto& t : mesh.triangles)
      best = std::min(best, (closestPointOnTriangle(p, mesh.vertices[t[0]].cast<double>(),
                                                    mesh.vertices[t[1]].cast<double>(),
                                                    mesh.vertices[t[2]].cast<double>()) -
                             p)
                                .norm());
    const auto hit = distance.closest(p);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->distance_m, best, 1e-6);
    EXPECT_NEAR((hit->point_world - p).norm(), hit->distance_m, 1e-9);
  }
  EXPECT_FALSE(distance.closest(Vec3d(100, 100, 100), 1.0).has_value());
}

}  // namespace
}  // namespace hobos::sim
