// Walkers: positions along their routes against hand-computed ones, and the mesh the sensors
// see where they are.

#include <gtest/gtest.h>

#include "hobos/sim/moving_people.h"
#include "hobos/sim/ray_caster.h"

namespace hobos::sim {
namespace {

TEST(MovingPeople, WalkersGoThereAndBackOrRoundAtTheirSpeed) {
  Walker w;
  w.waypoints_world = {{0, 0}, {4, 0}, {4, 2}};  // 6 m of route
  w.speed_mps = 2.0;
  EXPECT_TRUE(walkerPosition(w, 0.0).isApprox(Eigen::Vector2d(0, 0)));
  EXPECT_TRUE(walkerPosition(w, 1.0).isApprox(Eigen::Vector2d(2, 0)));
  EXPECT_TRUE(walkerPosition(w, 2.5).isApprox(Eigen::Vector2d(4, 1)));
  EXPECT_TRUE(walkerPosition(w, 4.0).isApprox(Eigen::Vector2d(4, 0)));  // on the way back
  EXPECT_TRUE(walkerPosition(w, 6.0).isApprox(Eigen::Vector2d(0, 0)));  // back at the start
  w.closed = true;  // 6 m + the diagonal back, sqrt(20) m
  const double lap = (6.0 + std::sqrt(20.0)) / 2.0;
  EXPECT_TRUE(walkerPosition(w, lap + 1.0).isApprox(Eigen::Vector2d(2, 0)));
  EXPECT_TRUE(walkerPosition(w, 3.0 + 0.5 * std::sqrt(20.0) / 2.0).isApprox(Eigen::Vector2d(2, 1)));
  w.waypoints_world = {{1, 1}};  // standing
  EXPECT_TRUE(walkerPosition(w, 7.0).isApprox(Eigen::Vector2d(1, 1)));
}

TEST(MovingPeople, TheMeshStandsWhereTheWalkerIs) {
  Walker w;
  w.name = "ada";
  w.waypoints_world = {{0, 0}, {10, 0}};
  w.speed_mps = 1.0;
  w.radius_m = 0.25;
  const WorldMesh mesh = peopleMesh({w}, 3.0);
  ASSERT_EQ(mesh.surface_names, (std::vector<std::string>{"person:ada"}));
  const RayCaster caster(mesh);
  // A ray from (3, -2) towards +y at knee height meets the cylinder's side near y = -0.25.
  const auto hit = caster.castRay(Vec3d(3, -2, 0.5), Vec3d(0, 1, 0));
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance_m, 1.75, 0.01);
  EXPECT_FALSE(caster.castRay(Vec3d(5, -2, 0.5), Vec3d(0, 1, 0)));  // not there yet
}

}  // namespace
}  // namespace hobos::sim
