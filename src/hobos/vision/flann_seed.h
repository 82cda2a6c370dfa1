#pragma once
// FLANN's randomized kd-trees (view_map_index.h, feature_matching.h) shuffle and split by
// OpenCV's per-thread generator, whose state is whatever drew from it before on that thread:
// a view map indexed again gave other trees and other approximate matches, so a hunt depended
// on the missions run before it in the process (`hobos bench scavenge --robots 1,2` gave
// another 2-robot hunt than `--robots 2`). A forest built while a FlannSeed lives is the same
// every time; the thread's generator is put back afterwards.

#include <cstdint>

namespace hobos::vision {

class FlannSeed {
 public:
  explicit FlannSeed(std::uint64_t seed = 0xFFFFFFFFu);  // OpenCV's state on a new thread
  ~FlannSeed();
  FlannSeed(const FlannSeed&) = delete;
  FlannSeed& operator=(const FlannSeed&) = delete;

 private:
  std::uint64_t saved_state_;
};

}  // namespace hobos::vision
