// SIFT features and the ratio-test matcher: against a brute-force reference on synthetic
// descriptors, on real images with a ground-truth homography (graf1 -> graf3), and bad input.

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <random>
#include <set>

#include "hobos/core/error.h"
#include "hobos/io/image_file.h"
#include "hobos/vision/feature_matching.h"
#include "hobos/vision/grey_image.h"
#include "hobos/vision/sift_features.h"
#include "vision_test_data.h"

namespace hobos::vision {
namespace {

ImageFeatures randomFeatures(int count, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  ImageFeatures f;
  for (int i = 0; i < count; ++i) {
    f.keypoints.push_back({float(i), 0.0f, 2.0f, 0.0f, 1.0f, 0});
    for (int k = 0; k < kSiftDescriptorLength; ++k) f.descriptors.push_back(u(rng));
  }
  return f;
}

// The reference: every distance by hand, d1 < ratio * d2.
std::set<std::pair<int, int>> bruteForceRatioMatches(const ImageFeatures& query,
                                                     const ImageFeatures& train, double ratio) {
  std::set<std::pair<int, int>> matches;
  for (std::size_t q = 0; q < query.size(); ++q) {
    double d1 = INFINITY, d2 = INFINITY;
    int best = -1;
    for (std::size_t t = 0; t < train.size(); ++t) {
      double sum = 0.0;
      for (int k = 0; k < kSiftDescriptorLength; ++k)
        sum += std::pow(
            double(query.descriptor(q)[std::size_t(k)]) - train.descriptor(t)[std::size_t(k)], 2);
      const double d = std::sqrt(sum);
      if (d < d1) {
        d2 = d1;
        d1 = d;
        best = int(t);
      } else if (d < d2) {
        d2 = d;
      }
    }
    if (d1 < ratio * d2) matches.insert({int(q), best});
  }
  return matches;
}

TEST(FeatureMatchingTest, RatioTestAgreesWithBruteForce) {
  std::mt19937_64 rng(3);
  ImageFeatures train = randomFeatures(120, rng);
  ImageFeatures query = randomFeatures(80, rng);
  // Half the query descriptors are noisy copies of train descriptors, at growing noise, so
  // that some pass the ratio test and some do not.
  std::normal_distribution<float> noise(0.0f, 1.0f);
  for (int q = 0; q < 40; ++q)
    for (int k = 0; k < kSiftDescriptorLength; ++k)
      query.descriptors[std::size_t(q * kSiftDescriptorLength + k)] =
          train.descriptor(std::size_t(2 * q))[std::size_t(k)] +
          0.6f * float(q) / 40.0f * noise(rng);
  for (const double ratio : {0.6, 0.8, 0.9}) {
    MatchConfig config;
    config.max_distance_ratio = ratio;
    std::set<std::pair<int, int>> found;
    for (const FeatureMatch& m : matchFeatures(query, train, config)) {
      found.insert({m.query_index, m.train_index});
      EXPECT_LT(m.distance, ratio * m.second_distance);
    }
    const auto reference = bruteForceRatioMatches(query, train, ratio);
    EXPECT_EQ(found, reference) << ratio;
    EXPECT_GT(reference.size(), 5u);
    // FLANN is approximate: it finds nearly all of them.
    config.matcher = MatcherKind::kFlann;
    int agreed = 0;
    for (const FeatureMatch& m : matchFeatures(query, train, config))
      agreed += reference.count({m.query_index, m.train_index});
    EXPECT_GE(agreed, int(0.9 * double(reference.size()))) << ratio;
  }
  // The paper's 0.6 keeps fewer than a looser ratio.
  MatchConfig loose;
  loose.max_distance_ratio = 0.9;
  EXPECT_LT(matchFeatures(query, train).size(), matchFeatures(query, train, loose).size());
}

// FLANN's trees are randomized by OpenCV's per-thread generator: a forest must not depend on
// what drew from it before on the thread, and must put it back.
TEST(FeatureMatchingTest, FlannForestsAreTheSameWhateverRanBeforeOnTheThread) {
  std::mt19937_64 rng(3);
  const ImageFeatures train = randomFeatures(2000, rng), query = randomFeatures(300, rng);
  MatchConfig config;
  config.matcher = MatcherKind::kFlann;
  config.max_distance_ratio = 1.0;  // every nearest neighbour found
  const std::vector<FeatureMatch> first = FeatureMatcher(train, config).match(query);
  for (int i = 0; i < 1000; ++i) cv::theRNG().next();  // something else drew from it
  const std::uint64_t state = cv::theRNG().state;
  const std::vector<FeatureMatch> second = FeatureMatcher(train, config).match(query);
  EXPECT_EQ(cv::theRNG().state, state);
  ASSERT_EQ(first.size(), second.size());
  ASSERT_GT(first.size(), 250u);
  int differ = 0;
  for (std::size_t i = 0; i < first.size(); ++i)
    differ += first[i].query_index != second[i].query_index ||
              first[i].train_index != second[i].train_index;
  EXPECT_EQ(differ, 0);
}

TEST(FeatureMatchingTest, NoRatioWithoutTwoCandidates) {
  std::mt19937_64 rng(4);
  const ImageFeatures one = randomFeatures(1, rng), many = randomFeatures(10, rng);
  EXPECT_TRUE(matchFeatures(many, one).empty());
  EXPECT_TRUE(matchFeatures(ImageFeatures{}, many).empty());
  EXPECT_TRUE(matchFeatures(many, ImageFeatures{}).empty());
  MatchConfig bad;
  bad.max_distance_ratio = 0.0;
  EXPECT_THROW((void)matchFeatures(many, many, bad), InputError);
}

TEST(SiftFeaturesTest, BlankImagesHaveNoFeaturesAndBadImagesAreRefused) {
  EXPECT_TRUE(extractSiftFeatures(GreyImage(320, 240, 128)).empty());
  EXPECT_THROW((void)extractSiftFeatures(GreyImage{}), InputError);
  GreyImage torn(100, 100);
  torn.pixels.resize(50);
  EXPECT_THROW((void)extractSiftFeatures(torn), InputError);
  SiftConfig bad;
  bad.octave_layers = 0;
  EXPECT_THROW((void)extractSiftFeatures(GreyImage(64, 64), bad), InputError);
  EXPECT_THROW((void)greyFromRgb(4, 4, std::vector<std::uint8_t>(47)), InputError);
  const GreyImage grey = greyFromRgb(1, 2, std::vector<std::uint8_t>{255, 0, 0, 10, 200, 30});
  EXPECT_EQ(grey.pixels, (std::vector<std::uint8_t>{76, 124}));  // BT.601 luma
}

TEST(SiftFeaturesTest, DescriptorsAreTheFullSift128AndMaxFeaturesCaps) {
  // A checkerboard with blobs: plenty of corners and blobs for SIFT.
  GreyImage image(256, 256);
  for (int v = 0; v < 256; ++v)
    for (int u = 0; u < 256; ++u)
      image.at(u, v) = std::uint8_t(((u / 32 + v / 32) % 2) * 150 + 50 +
                                    40 * std::sin(u * 0.3) * std::cos(v * 0.2));
  const ImageFeatures all = extractSiftFeatures(image);
  ASSERT_GT(all.size(), 50u);
  EXPECT_EQ(all.descriptors.size(), all.size() * kSiftDescriptorLength);
  SiftConfig capped;
  capped.max_features = 20;
  EXPECT_LE(extractSiftFeatures(image, capped).size(), 22u);  // OpenCV keeps ties
  // An image matches itself completely.
  EXPECT_GT(matchFeatures(all, all).size(), 0.9 * double(all.size()));
}

// graf1 -> graf3 (Oxford graffiti, a 40-degree viewpoint change) with its ground-truth
// homography: nearly all ratio-test matches land within a few pixels of where H sends them.
TEST(FeatureMatchingTest, RealMatchesAgreeWithTheGroundTruthHomography) {
  using testing::featureImage;
  HOBOS_SKIP_WITHOUT(featureImage("graf1.png"), featureImage("graf3.png"),
                     featureImage("H1to3p.xml"));
  cv::FileStorage storage(featureImage("H1to3p.xml").string(), cv::FileStorage::READ);
  cv::Mat H;
  storage["H13"] >> H;
  ASSERT_EQ(H.rows, 3);
  const ImageFeatures first = extractSiftFeatures(io::readGreyImageFile(featureImage("graf1.png")));
  const ImageFeatures third = extractSiftFeatures(io::readGreyImageFile(featureImage("graf3.png")));
  const auto matches = matchFeatures(first, third);
  ASSERT_GT(matches.size(), 100u);
  int within_5px = 0, within_10px = 0;
  for (const FeatureMatch& m : matches) {
    const SiftKeypoint& a = first.keypoints[std::size_t(m.query_index)];
    const SiftKeypoint& b = third.keypoints[std::size_t(m.train_index)];
    const cv::Mat p = H * (cv::Mat_<double>(3, 1) << a.u_px, a.v_px, 1.0);
    const double du = p.at<double>(0) / p.at<double>(2) - b.u_px;
    const double dv = p.at<double>(1) / p.at<double>(2) - b.v_px;
    const double error_px = std::hypot(du, dv);
    within_5px += error_px < 5.0;
    within_10px += error_px < 10.0;
  }
  // Measured: 206 matches, median error 1.0 px, 80% within 5.2 px, 8 beyond 10 px (large
  // keypoints under the strong affine change are localized to a few pixels only).
  EXPECT_GT(double(within_5px) / double(matches.size()), 0.75) << within_5px;
  EXPECT_GT(double(within_10px) / double(matches.size()), 0.9) << within_10px;
}

}  // namespace
}  // namespace hobos::vision
