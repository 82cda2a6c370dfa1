#include "hobos/vision/view_map_index.h"

#include <algorithm>
#include <cmath>
#include <opencv2/flann.hpp>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/vision/flann_seed.h"

namespace hobos::vision {

bool ViewMapIndexConfig::isValid(std::string* error) const {
  auto fail = [error](const char* why) {
    if (error != nullptr) *error = std::string("ViewMapIndexConfig: ") + why;
    return false;
  };
  if (!(max_distance_ratio > 0.0 && max_distance_ratio <= 1.0))
    return fail("max_distance_ratio must be in (0, 1]");
  if (neighbours < 2) return fail("neighbours must be >= 2");
  if (trees < 1 || checks < 1) return fail("trees and checks must be >= 1");
  return true;
}

struct ViewMapIndex::Forest {
  cv::Mat descriptors;  // all views' keys, one row each
  std::vector<int> view_of_row;
  cv::flann::Index index;
};

ViewMapIndex::ViewMapIndex(const ViewMap& map, const ViewMapIndexConfig& config)
    : map_(&map), config_(config), forest_(std::make_unique<Forest>()) {
  std::string error;
  if (!config.isValid(&error)) throw InputError(error);
  std::size_t rows = 0;
  for (const MapView& v : map.views()) rows += v.features.size();
  forest_->descriptors.create(int(rows), kSiftDescriptorLength, CV_32F);
  forest_->view_of_row.reserve(rows);
  int row = 0;
  for (int v = 0; v < map.viewCount(); ++v) {
    const ImageFeatures& f = map.view(v).features;
    std::copy(f.descriptors.begin(), f.descriptors.end(), forest_->descriptors.ptr<float>(row));
    row += int(f.size());
    forest_->view_of_row.insert(forest_->view_of_row.end(), f.size(), v);
  }
  if (rows >= 2) {
    const FlannSeed seed;
    forest_->index.build(forest_->descriptors, cv::flann::KDTreeIndexParams(config.trees),
                         cvflann::FLANN_DIST_L2);
  }
}

ViewMapIndex::~ViewMapIndex() = default;
ViewMapIndex::ViewMapIndex(ViewMapIndex&&) noexcept = default;
ViewMapIndex& ViewMapIndex::operator=(ViewMapIndex&&) noexcept = default;

ViewMapCorrespondences ViewMapIndex::match(const ImageFeatures& query) const {
  std::vector<int> view_matches(std::size_t(map_->viewCount()), 0);
  const int rows = forest_->descriptors.rows;
  const int k = std::min(config_.neighbours, rows);
  if (!query.empty() && rows >= 2) {
    const cv::Mat q(int(query.size()), kSiftDescriptorLength, CV_32F,
                    const_cast<float*>(query.descriptors.data()));
    cv::Mat indices(q.rows, k, CV_32S), squared(q.rows, k, CV_32F);
    forest_->index.knnSearch(q, indices, squared, k, cv::flann::SearchParams(config_.checks));
    const double ratio = config_.max_distance_ratio;
    std::vector<int> seen;  // views met in this key's list, in order of distance
    std::vector<float> first;
    std::vector<char> decided;
    for (int i = 0; i < q.rows; ++i) {
      const int* idx = indices.ptr<int>(i);
      const float* d2 = squared.ptr<float>(i);
      seen.clear();
      first.clear();
      decided.clear();
      // FLANN pads a short list with -1; the last real distance bounds every unseen key.
      int found = 0;
      while (found < k && idx[found] >= 0) ++found;
      if (found == 0) continue;
      const double last = std::sqrt(double(d2[found - 1]));
      for (int j = 0; j < found; ++j) {
        const int v = forest_->view_of_row[std::size_t(idx[j])];
        const double d = std::sqrt(double(std::max(d2[j], 0.0f)));
        const auto it = std::find(seen.begin(), seen.end(), v);
        if (it == seen.end()) {
          seen.push_back(v);
          first.push_back(float(d));
          decided.push_back(0);
          continue;
        }
        const std::size_t s = std::size_t(it - seen.begin());
        if (decided[s]) continue;
        decided[s] = 1;  // d is the view's second nearest key
        if (double(first[s]) < ratio * d) ++view_matches[std::size_t(v)];
      }
      // Views met once: their second nearest key lies beyond the list (unless the list holds
      // the whole map, and the view has no second key).
      for (std::size_t s = 0; s < seen.size(); ++s)
        if (!decided[s] && found == k && k < rows && double(first[s]) < ratio * last)
          ++view_matches[std::size_t(seen[s])];
    }
  }
  return correspondencesFromViewMatches(view_matches, map_->locationOfView(),
                                        map_->locationCount());
}

}  // namespace hobos::vision
