#pragma once
// SIFT keypoints and descriptors (HOBOS paper, "SIFT Keypoints"; Lowe 2004), computed by
// OpenCV's cv::SIFT and returned as plain data: a view of the map, an object view and a query
// image are each one ImageFeatures.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hobos/vision/grey_image.h"

namespace hobos::vision {

inline constexpr int kSiftDescriptorLength = 128;

struct SiftKeypoint {
  float u_px = 0.0f;  // column, pixel centres at integers (OpenCV's convention)
  float v_px = 0.0f;  // row
  float size_px = 0.0f;
  float angle_deg = 0.0f;
  float response = 0.0f;
  int octave = 0;
};

struct ImageFeatures {
  std::vector<SiftKeypoint> keypoints;
  std::vector<float> descriptors;  // keypoints.size() x kSiftDescriptorLength, row-major

  [[nodiscard]] std::size_t size() const { return keypoints.size(); }
  [[nodiscard]] bool empty() const { return keypoints.empty(); }
  [[nodiscard]] std::span<const float> descriptor(std::size_t i) const {
    return {descriptors.data() + i * kSiftDescriptorLength, std::size_t(kSiftDescriptorLength)};
  }
};

// cv::SIFT's parameters (its defaults), and a cap on the number of keypoints.
struct SiftConfig {
  int max_features = 0;  // 0: all; otherwise the strongest max_features keypoints
  int octave_layers = 3;
  double contrast_threshold = 0.04;
  double edge_threshold = 10.0;
  double sigma = 1.6;

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

// Keypoints and descriptors of an image; an image without texture gives none (not an error
// here: a blank query is an observation with no matches). Thread-safe. Throws InputError for an
// empty image, a pixel buffer that does not match the size, or an invalid config.
[[nodiscard]] ImageFeatures extractSiftFeatures(const GreyImage& image,
                                                const SiftConfig& config = {});

// The `count` keys of strongest response (all of them when count <= 0 or there are fewer).
[[nodiscard]] ImageFeatures strongestKeypoints(const ImageFeatures& features, int count);

}  // namespace hobos::vision
