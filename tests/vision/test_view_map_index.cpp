// The view map index against brute-force matching of every view (view_correspondences.h), on
// views rendered by the simulator along a drive through two textured rooms.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/sim/analytic_scene.h"
#include "hobos/sim/color_camera.h"
#include "hobos/sim/ray_caster.h"
#include "hobos/vision/grey_image.h"
#include "hobos/vision/view_map_index.h"
#include "support/two_rooms.h"

namespace hobos::vision {
namespace {

ImageFeatures viewAt(const sim::RayCaster& caster, double x, double y, double yaw) {
  const sim::ColorCamera camera(sim::ColorCameraConfig{});
  const Vec3d eye(x, y, 0.8);
  const Vec3d ahead = eye + Vec3d(std::cos(yaw), std::sin(yaw), 0.0);
  const sim::ColorImage rgb = camera.render(caster, sim::SurfaceImages{}, sim::lookAt(eye, ahead));
  return extractSiftFeatures(greyFromRgb(rgb.width_px, rgb.height_px, rgb.rgb));
}

TEST(ViewMapIndexTest, AgreesWithMatchingEveryView) {
  const sim::World world = test::twoRooms({}, /*pillar=*/false);
  const sim::RayCaster caster(world.mesh);
  // The mapping run: along y = 2.5 from x = 1 to 11 (through the door) facing +x, a view every 0.5
  // m.
  std::vector<MapView> views;
  for (double x = 1.0; x <= 11.0; x += 0.5) views.push_back({viewAt(caster, x, 2.5, 0.0), {}});
  ViewMapConfig map_config;
  map_config.partition.min_matched_fraction = 0.5;  // driving at the end wall: several locations
  const ViewMap map = ViewMap::build(std::move(views), map_config);
  ASSERT_GT(map.locationCount(), 1);
  const ViewMapIndex index(map);

  // Queries 0.3 m beside the run, between its views, turned a little.
  int best_view_agrees = 0, best_location_agrees = 0, queries = 0;
  double brute_total = 0.0, difference_total = 0.0;
  for (double x = 1.25; x <= 10.8; x += 1.0) {
    const ImageFeatures query = viewAt(caster, x, 2.2, 0.1);
    const ViewMapCorrespondences exact = matchAgainstViewMap(map, query);
    const ViewMapCorrespondences fast = index.match(query);
    ASSERT_EQ(fast.view_matches.size(), exact.view_matches.size());
    for (std::size_t v = 0; v < exact.view_matches.size(); ++v) {
      brute_total += exact.view_matches[v];
      difference_total += std::abs(exact.view_matches[v] - fast.view_matches[v]);
    }
    // The best view may be a neighbour with almost as many matches: count within 10%.
    const int exact_best = exact.view_matches[std::size_t(exact.best_view)];
    best_view_agrees +=
        fast.best_view >= 0 && exact.view_matches[std::size_t(fast.best_view)] >= 0.9 * exact_best;
    best_location_agrees += fast.best_location == exact.best_location;
    ++queries;
  }
  std::printf("%d locations; |index - brute force| / brute force = %.0f / %.0f\n",
              map.locationCount(), difference_total, brute_total);
  EXPECT_GT(brute_total, 1000.0);
  EXPECT_LT(difference_total / brute_total, 0.08) << difference_total << " / " << brute_total;
  EXPECT_GE(best_view_agrees, queries - 1);
  EXPECT_GE(best_location_agrees, queries - 1);
}

// The forest's trees come from OpenCV's per-thread generator: an index built again, after
// something else drew from it, matches the same (a hunt does not depend on what ran before).
TEST(ViewMapIndexTest, AnIndexBuiltAgainMatchesTheSame) {
  const sim::World world = test::twoRooms({}, /*pillar=*/false);
  const sim::RayCaster caster(world.mesh);
  std::vector<MapView> views;
  for (double x = 1.0; x <= 11.0; x += 1.0) views.push_back({viewAt(caster, x, 2.5, 0.0), {}});
  const ViewMap map = ViewMap::build(std::move(views));
  const ImageFeatures query = viewAt(caster, 4.3, 2.2, 0.1);
  ViewMapIndexConfig config;
  config.checks = 8;  // few checks: the approximate search depends on the trees
  const ViewMapCorrespondences first = ViewMapIndex(map, config).match(query);
  for (int i = 0; i < 1000; ++i) cv::theRNG().next();
  const ViewMapCorrespondences second = ViewMapIndex(map, config).match(query);
  EXPECT_GT(first.view_matches[std::size_t(first.best_view)], 20);
  EXPECT_EQ(first.view_matches, second.view_matches);
}

TEST(ViewMapIndexTest, AnEmptyQueryMatchesNothingAndBadConfigsAreRefused) {
  const sim::World world = test::twoRooms({}, /*pillar=*/false);
  const sim::RayCaster caster(world.mesh);
  std::vector<MapView> views{{viewAt(caster, 2.0, 2.5, 0.0), {}},
                             {viewAt(caster, 2.3, 2.5, 0.0), {}}};
  const ViewMap map = ViewMap::build(std::move(views));
  const ViewMapIndex index(map);
  const ViewMapCorrespondences none = index.match(ImageFeatures{});
  EXPECT_FALSE(none.anyMatch());
  EXPECT_EQ(none.view_matches, (std::vector<int>{0, 0}));
  ViewMapIndexConfig bad;
  bad.neighbours = 1;
  EXPECT_THROW(ViewMapIndex(map, bad), InputError);
  bad = {};
  bad.max_distance_ratio = 0.0;
  EXPECT_THROW(ViewMapIndex(map, bad), InputError);
}

}  // namespace
}  // namespace hobos::vision
