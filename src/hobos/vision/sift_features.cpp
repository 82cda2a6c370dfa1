#include "hobos/vision/sift_features.h"

#include <algorithm>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "hobos/core/error.h"

namespace hobos::vision {

bool SiftConfig::isValid(std::string* error) const {
  auto fail = [&](const char* message) {
    if (error) *error = message;
    return false;
  };
  if (max_features < 0) return fail("SiftConfig: max_features must be >= 0 (0: all)");
  if (octave_layers < 1) return fail("SiftConfig: octave_layers must be >= 1");
  if (!(contrast_threshold > 0.0)) return fail("SiftConfig: contrast_threshold must be > 0");
  if (!(edge_threshold > 0.0)) return fail("SiftConfig: edge_threshold must be > 0");
  if (!(sigma > 0.0)) return fail("SiftConfig: sigma must be > 0");
  return true;
}

ImageFeatures extractSiftFeatures(const GreyImage& image, const SiftConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw InputError(error);
  if (image.empty())
    throw InputError("extractSiftFeatures: the image is empty (" + std::to_string(image.width_px) +
                     " x " + std::to_string(image.height_px) + ")");
  if (image.pixels.size() != std::size_t(image.width_px) * std::size_t(image.height_px))
    throw InputError("extractSiftFeatures: " + std::to_string(image.pixels.size()) +
                     " pixels for a " + std::to_string(image.width_px) + " x " +
                     std::to_string(image.height_px) + " image");
  // A header over the caller's pixels; cv::SIFT only reads them.
  const cv::Mat grey(image.height_px, image.width_px, CV_8UC1,
                     const_cast<std::uint8_t*>(image.pixels.data()));
  // One detector per call keeps this thread-safe; creating it costs microseconds.
  const cv::Ptr<cv::SIFT> sift =
      cv::SIFT::create(config.max_features, config.octave_layers, config.contrast_threshold,
                       config.edge_threshold, config.sigma);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  sift->detectAndCompute(grey, cv::noArray(), keypoints, descriptors);

  ImageFeatures features;
  if (keypoints.empty()) return features;
  CV_Assert(descriptors.type() == CV_32F && descriptors.cols == kSiftDescriptorLength &&
            descriptors.rows == int(keypoints.size()));
  features.keypoints.reserve(keypoints.size());
  for (const cv::KeyPoint& k : keypoints)
    features.keypoints.push_back({k.pt.x, k.pt.y, k.size, k.angle, k.response, k.octave});
  features.descriptors.resize(keypoints.size() * kSiftDescriptorLength);
  for (int r = 0; r < descriptors.rows; ++r) {
    const float* row = descriptors.ptr<float>(r);
    std::copy(row, row + kSiftDescriptorLength,
              features.descriptors.begin() + std::ptrdiff_t(r) * kSiftDescriptorLength);
  }
  return features;
}

ImageFeatures strongestKeypoints(const ImageFeatures& features, int count) {
  if (count <= 0 || int(features.size()) <= count) return features;
  std::vector<std::size_t> order(features.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::nth_element(order.begin(), order.begin() + count, order.end(),
                   [&](std::size_t a, std::size_t b) {
                     return features.keypoints[a].response > features.keypoints[b].response;
                   });
  order.resize(std::size_t(count));
  std::sort(order.begin(), order.end());  // keep the extraction's order
  ImageFeatures kept;
  for (const std::size_t k : order) {
    kept.keypoints.push_back(features.keypoints[k]);
    const auto d = features.descriptor(k);
    kept.descriptors.insert(kept.descriptors.end(), d.begin(), d.end());
  }
  return kept;
}

}  // namespace hobos::vision
