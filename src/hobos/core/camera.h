#pragma once
// Pinhole camera intrinsics and a depth image in metres (0 or NaN: no measurement).

#include <cmath>
#include <string>
#include <vector>

namespace hobos {

struct PinholeIntrinsics {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;

  [[nodiscard]] bool isValid(std::string* error) const {
    if (width_px <= 0 || height_px <= 0) {
      if (error) *error = "image size must be positive";
      return false;
    }
    if (!(fx_px > 0.0) || !(fy_px > 0.0) || !std::isfinite(cx_px) || !std::isfinite(cy_px)) {
      if (error) *error = "focal lengths must be positive and the principal point finite";
      return false;
    }
    return true;
  }
};

struct DepthImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<float> depth_m;  // row-major, width_px * height_px

  DepthImage() = default;
  DepthImage(int width, int height)
      : width_px(width), height_px(height), depth_m(std::size_t(width) * height, 0.0f) {}
  [[nodiscard]] float at(int u_px, int v_px) const {
    return depth_m[std::size_t(v_px) * width_px + u_px];
  }
  float& at(int u_px, int v_px) { return depth_m[std::size_t(v_px) * width_px + u_px]; }
};

}  // namespace hobos
