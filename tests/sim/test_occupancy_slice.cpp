// Floor plans sliced from a world: a room with a pillar and a table top above the slice
// gives blocked cells exactly where its walls and pillar pass, against the analytic layout.

#include <gtest/gtest.h>

#include "hobos/sim/mesh_shapes.h"
#include "hobos/sim/occupancy_slice.h"

namespace hobos::sim {
namespace {

TEST(OccupancySlice, BlocksTheCellsOfWallsAndPillarsNotWhatIsAboveTheSlice) {
  // A 6 m x 4 m room (inward walls at x = 0, 6 and y = 0, 4), a pillar on [2.1, 2.9] x
  // [1.1, 1.9], and a slab from 1.5 m to 1.6 m up (above the slice: not on the plan).
  WorldMesh mesh = boxMesh(Vec3d(0, 0, 0), Vec3d(6, 4, 2.5), "room", /*inward=*/true);
  mesh.append(boxMesh(Vec3d(2.1, 1.1, 0), Vec3d(2.9, 1.9, 2.5), "pillar"));
  mesh.append(boxMesh(Vec3d(3.6, 2.2, 1.5), Vec3d(5.4, 3.4, 1.6), "shelf"));
  Aabb box;
  box.extend(Vec3d(-0.25, -0.25, 0));
  box.extend(Vec3d(6.25, 4.25, 2.5));
  const OccupancySlice slice = occupancySlice(mesh, box, 0.5, 0.05, 1.2);
  ASSERT_EQ(slice.width, 13);
  ASSERT_EQ(slice.height, 9);
  for (int y = 0; y < slice.height; ++y)
    for (int x = 0; x < slice.width; ++x) {
      const Eigen::Vector2d c = slice.center(x, y);
      // Cells [c - 0.25, c + 0.25]: a wall plane or the pillar's sides pass through them.
      const auto crosses = [](double lo, double hi, double v) { return lo <= v && v <= hi; };
      const double x0 = c.x() - 0.25, x1 = c.x() + 0.25, y0 = c.y() - 0.25, y1 = c.y() + 0.25;
      const bool in_room_y = y1 >= 0.0 && y0 <= 4.0, in_room_x = x1 >= 0.0 && x0 <= 6.0;
      bool expected = (in_room_y && (crosses(x0, x1, 0.0) || crosses(x0, x1, 6.0))) ||
                      (in_room_x && (crosses(y0, y1, 0.0) || crosses(y0, y1, 4.0)));
      const bool pillar_x = x1 >= 2.1 && x0 <= 2.9, pillar_y = y1 >= 1.1 && y0 <= 1.9;
      expected = expected || (pillar_y && (crosses(x0, x1, 2.1) || crosses(x0, x1, 2.9))) ||
                 (pillar_x && (crosses(y0, y1, 1.1) || crosses(y0, y1, 1.9)));
      EXPECT_EQ(slice.isBlocked(x, y), expected) << "cell " << x << ", " << y;
    }
  EXPECT_TRUE(slice.isBlocked(-1, 0));  // outside: blocked
}

}  // namespace
}  // namespace hobos::sim
