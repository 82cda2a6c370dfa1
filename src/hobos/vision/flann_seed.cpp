#include "hobos/vision/flann_seed.h"

#include <opencv2/core.hpp>

namespace hobos::vision {

FlannSeed::FlannSeed(std::uint64_t seed) : saved_state_(cv::theRNG().state) {
  cv::theRNG() = cv::RNG(seed);
}

FlannSeed::~FlannSeed() { cv::theRNG().state = saved_state_; }

}  // namespace hobos::vision
