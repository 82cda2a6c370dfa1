#pragma once
// Image files: sensor images written as PNG files a person can open, and images read as grey
// for the vision layer (object database views, dataset frames), which takes images as data.

#include <filesystem>

#include "hobos/core/camera.h"
#include "hobos/sim/color_camera.h"
#include "hobos/vision/grey_image.h"

namespace hobos::io {

// Any format OpenCV's imgcodecs reads (PNG, JPEG, PGM, ...), colour converted to grey. Throws
// InputError naming the file if it is missing, unreadable or not an image.
[[nodiscard]] vision::GreyImage readGreyImageFile(const std::filesystem::path& file);

// 16-bit PNG in millimetres (the 7-Scenes convention; 0 = no measurement).
void writeDepthPngMm(const std::filesystem::path& path, const DepthImage& depth);
// 8-bit grey PNG for looking at: near is bright, no measurement is black.
void writeDepthPreviewPng(const std::filesystem::path& path, const DepthImage& depth,
                          float max_depth_m);

// 8-bit RGB PNG of a simulated colour camera image.
void writeColorPng(const std::filesystem::path& path, const sim::ColorImage& image);

}  // namespace hobos::io
