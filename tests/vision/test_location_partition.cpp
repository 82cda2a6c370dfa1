// The location partition (HOBOS paper, "Environmental Representation": same location if at
// least 4% and at least 6 keypoints match the previous image) on synthetic match counts, and
// the view map built from synthetic descriptors.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/vision/location_partition.h"
#include "hobos/vision/view_map.h"

namespace hobos::vision {
namespace {

// Both conditions, each failing alone, and their exact bounds.
TEST(LocationPartitionTest, BothThresholdsMustHoldToStayInALocation) {
  const std::vector<ConsecutiveMatch> matches{
      {40, 200},  // 20%, 40: same location
      {6, 150},   // exactly 4% and exactly 6: same
      {5, 100},   // 5% but only 5 matches: new location (count fails)
      {50, 300},  // same
      {15, 500},  // 15 matches but 3%: new location (fraction fails)
      {7, 175},   // exactly 4%, 7: same
      {3, 200},   // both fail: new location
      {0, 0},     // no keypoints: new location
  };
  EXPECT_EQ(partitionIntoLocations(matches), (std::vector<int>{0, 0, 0, 1, 1, 2, 2, 3, 4}));
  EXPECT_TRUE(sameLocation({6, 150}));
  EXPECT_FALSE(sameLocation({5, 100}));
  EXPECT_FALSE(sameLocation({15, 500}));
  EXPECT_FALSE(sameLocation({5, 150}));  // 3.3% and 5

  // Issue 8's wording (a new location only when both fail) joins the two one-sided cases.
  LocationPartitionConfig lenient;
  lenient.rule = NewLocationRule::kBothBelow;
  EXPECT_EQ(partitionIntoLocations(matches, lenient),
            (std::vector<int>{0, 0, 0, 0, 0, 0, 0, 1, 2}));

  // Other thresholds.
  LocationPartitionConfig strict;
  strict.min_matched_fraction = 0.25;
  strict.min_matched_keypoints = 20;
  EXPECT_EQ(partitionIntoLocations(matches, strict), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(partitionIntoLocations({}), (std::vector<int>{0}));
}

TEST(LocationPartitionTest, ImpossibleCountsAndConfigsAreRefused) {
  EXPECT_THROW((void)partitionIntoLocations(std::vector<ConsecutiveMatch>{{10, 5}}), InputError);
  EXPECT_THROW((void)partitionIntoLocations(std::vector<ConsecutiveMatch>{{-1, 5}}), InputError);
  LocationPartitionConfig bad;
  bad.min_matched_fraction = 1.5;
  std::string error;
  EXPECT_FALSE(bad.isValid(&error));
  EXPECT_NE(error.find("min_matched_fraction"), std::string::npos);
  EXPECT_THROW((void)partitionIntoLocations({}, bad), InputError);
}

// Synthetic SIFT-like descriptors: random non-negative unit vectors. Random 128-D vectors
// never pass the ratio test against each other (their nearest and second nearest are almost
// equally far); a copy with a little noise always does.
struct DescriptorFactory {
  std::mt19937_64 rng{5};
  std::vector<float> random() {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<float> d(kSiftDescriptorLength);
    for (float& x : d) x = u(rng);
    return normalized(d);
  }
  std::vector<float> perturbed(std::span<const float> d) {
    std::normal_distribution<float> n(0.0f, 0.01f);
    std::vector<float> out(d.begin(), d.end());
    for (float& x : out) x = std::max(0.0f, x + n(rng));
    return normalized(out);
  }
  static std::vector<float> normalized(std::vector<float> d) {
    float norm = 0.0f;
    for (const float x : d) norm += x * x;
    for (float& x : d) x /= std::sqrt(norm);
    return d;
  }
};

void append(ImageFeatures& f, const std::vector<float>& descriptor) {
  f.keypoints.push_back({float(f.size()), 0.0f, 2.0f, 0.0f, 1.0f, 0});
  f.descriptors.insert(f.descriptors.end(), descriptor.begin(), descriptor.end());
}

// A mapping run of 12 views of 100 keypoints: within a place each view keeps 40 keypoints of
// the previous one; views 4 and 8 show new places. View 10 also sees 30 keypoints of view 1
// (the run comes back near the first place).
std::vector<MapView> syntheticRun() {
  DescriptorFactory factory;
  std::vector<MapView> views;
  for (int v = 0; v < 12; ++v) {
    MapView view;
    const bool new_place = v == 0 || v == 4 || v == 8;
    int kept = 0;
    if (!new_place)
      for (; kept < 40; ++kept)
        append(view.features,
               factory.perturbed(views.back().features.descriptor(std::size_t(kept))));
    if (v == 10)
      for (int k = 0; k < 30; ++k, ++kept)
        append(view.features, factory.perturbed(views[1].features.descriptor(std::size_t(50 + k))));
    while (view.features.size() < 100) append(view.features, factory.random());
    Transform T = Transform::Identity();
    T.translation() = Vec3d(0.5 * v, 0.0, 0.0);
    view.T_world_camera = T;
    views.push_back(std::move(view));
  }
  return views;
}

TEST(ViewMapTest, BuildsLocationsFromConsecutiveMatches) {
  const ViewMap map = ViewMap::build(syntheticRun());
  EXPECT_EQ(map.locationOfView(), (std::vector<int>{0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2}));
  ASSERT_EQ(map.consecutiveMatches().size(), 11u);
  for (int k = 1; k < 12; ++k) {
    const ConsecutiveMatch& m = map.consecutiveMatches()[std::size_t(k - 1)];
    EXPECT_EQ(m.keypoints, 100);
    if (k == 4 || k == 8) {
      EXPECT_LT(m.matched_keypoints, 6) << k;
    } else {
      EXPECT_GE(m.matched_keypoints, 38) << k;  // the kept 40, a noisy copy may miss
      EXPECT_LE(m.matched_keypoints, 40) << k;
    }
  }
  EXPECT_EQ(map.locationCount(), 3);
  EXPECT_EQ(map.viewsOf(1), (std::vector<int>{4, 5, 6, 7}));
  EXPECT_TRUE(map.graph().areNeighbours(0, 1));
  EXPECT_TRUE(map.graph().areNeighbours(1, 2));
  EXPECT_FALSE(map.graph().areNeighbours(0, 2));
  EXPECT_TRUE(map.view(5).T_world_camera.has_value());

  // Linking overlapping locations: view 10 matches view 1, so locations 2 and 0 neighbour.
  ViewMapConfig linking;
  linking.link_overlapping_locations = true;
  const ViewMap linked = ViewMap::build(syntheticRun(), linking);
  EXPECT_TRUE(linked.graph().areNeighbours(0, 2));
  EXPECT_EQ(linked.locationOfView(), map.locationOfView());
}

TEST(ViewMapTest, LocationsWithViewsRecordedNearEachOtherCanBeLinked) {
  // View 11 (location 2) recorded back near the start: 0.45 m from view 1, 0.5 m from view 0
  // (location 0). View 10 has no recorded pose.
  std::vector<MapView> views = syntheticRun();
  views[11].T_world_camera->translation() = Vec3d(0.3, 0.4, 0.0);
  views[10].T_world_camera.reset();
  ViewMapConfig near;
  near.link_views_within_m = 0.46;
  const ViewMap linked = ViewMap::build(views, near);
  EXPECT_TRUE(linked.graph().areNeighbours(0, 2));
  EXPECT_EQ(linked.graph().neighbours(1), (std::vector<int>{0, 2}));  // as in the chain
  near.link_views_within_m = 0.44;
  EXPECT_FALSE(ViewMap::build(views, near).graph().areNeighbours(0, 2));
  // The same links added to a map built without them (the mission's compared HMMs).
  const ViewMap plain = ViewMap::build(views);
  EXPECT_FALSE(plain.graph().areNeighbours(0, 2));
  EXPECT_TRUE(linkedByPose(plain, 0.46, M_PI).areNeighbours(0, 2));
  EXPECT_FALSE(linkedByPose(plain, 0.44, M_PI).areNeighbours(0, 2));
  EXPECT_EQ(linkedByPose(plain, 0.46, M_PI).transitionMatrix(), linked.graph().transitionMatrix());
  // Near enough, but looking the other way.
  near.link_views_within_m = 0.46;
  near.link_views_within_rad = M_PI / 4;
  views[11].T_world_camera->linear() = Eigen::AngleAxisd(M_PI, Vec3d::UnitY()).toRotationMatrix();
  EXPECT_FALSE(ViewMap::build(views, near).graph().areNeighbours(0, 2));
  near.link_views_within_rad = M_PI;
  EXPECT_TRUE(ViewMap::build(views, near).graph().areNeighbours(0, 2));
  near.link_views_within_m = -1.0;
  EXPECT_THROW((void)ViewMap::build(views, near), InputError);
}

TEST(ViewMapTest, EmptyMapsAndViewsWithoutKeypointsAreRefused) {
  EXPECT_THROW((void)ViewMap::build({}), InputError);
  std::vector<MapView> views = syntheticRun();
  views[3].features = ImageFeatures{};
  try {
    (void)ViewMap::build(std::move(views));
    FAIL() << "a view without keypoints was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("view 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ViewMap({}, {}, LocationGraph(0)), InputError);
  EXPECT_THROW(ViewMap(syntheticRun(), std::vector<int>(12, 1), LocationGraph(1)), InputError);
  EXPECT_THROW(ViewMap(syntheticRun(), std::vector<int>(12, 0), LocationGraph(2)), InputError);
}

}  // namespace
}  // namespace hobos::vision
