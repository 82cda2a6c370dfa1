#include "hobos/vision/grey_image.h"

#include <string>

#include "hobos/core/error.h"

namespace hobos::vision {

GreyImage greyFromRgb(int width_px, int height_px, std::span<const std::uint8_t> rgb) {
  if (width_px <= 0 || height_px <= 0)
    throw InputError("greyFromRgb: image size " + std::to_string(width_px) + " x " +
                     std::to_string(height_px) + " is not positive");
  const std::size_t pixel_count = std::size_t(width_px) * std::size_t(height_px);
  if (rgb.size() != 3 * pixel_count)
    throw InputError("greyFromRgb: " + std::to_string(rgb.size()) + " bytes for a " +
                     std::to_string(width_px) + " x " + std::to_string(height_px) +
                     " RGB image (expected " + std::to_string(3 * pixel_count) + ")");
  GreyImage grey(width_px, height_px);
  for (std::size_t i = 0; i < pixel_count; ++i) {
    const std::uint8_t* p = &rgb[3 * i];
    grey.pixels[i] = std::uint8_t((299 * p[0] + 587 * p[1] + 114 * p[2] + 500) / 1000);
  }
  return grey;
}

}  // namespace hobos::vision
