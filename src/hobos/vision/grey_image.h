#pragma once
// An 8-bit grey image, the input of the vision layer: the simulator's colour images and image
// files become one of these, so that no OpenCV type crosses the layer's interface.

#include <cstdint>
#include <span>
#include <vector>

namespace hobos::vision {

struct GreyImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> pixels;  // row-major, width_px * height_px

  GreyImage() = default;
  GreyImage(int width, int height, std::uint8_t value = 0)
      : width_px(width), height_px(height), pixels(std::size_t(width) * height, value) {}

  [[nodiscard]] bool empty() const { return width_px <= 0 || height_px <= 0; }
  [[nodiscard]] std::uint8_t at(int u_px, int v_px) const {
    return pixels[std::size_t(v_px) * width_px + u_px];
  }
  std::uint8_t& at(int u_px, int v_px) { return pixels[std::size_t(v_px) * width_px + u_px]; }
};

// Grey levels (BT.601 luma, 0.299 R + 0.587 G + 0.114 B) of an RGB image stored row-major with
// 3 bytes per pixel (sim::ColorImage's layout). Throws InputError if rgb does not hold
// width_px * height_px * 3 bytes or the size is not positive.
[[nodiscard]] GreyImage greyFromRgb(int width_px, int height_px, std::span<const std::uint8_t> rgb);

}  // namespace hobos::vision
