#pragma once
// FLANN's randomized kd-trees (view_map_index.h, feature_matching.h) shuffle and split by
// OpenCV's per-thread generator, whose state is whatever ran on that thread before: the
// mission's robots share a thread pool, so the same map built twice gave other trees, other
// approximate matches and another hunt. A forest built while a FlannSeed lives is the same
// every time; the thread's generator is put back afterwards.

#include <cstdint>

namespace hobos::vision {

class FlannSeed {
 public:
  explicit FlannSeed(std::uint64_t seed = 1);
  ~FlannSeed();
  FlannSeed(const FlannSeed&) = delete;
  FlannSeed& operator=(const FlannSeed&) = delete;

 private:
  std::uint64_t saved_state_;
};

}  // namespace hobos::vision
