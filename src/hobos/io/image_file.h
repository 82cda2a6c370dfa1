#pragma once
// Sensor images as PNG files a person can open.

#include <filesystem>

#include "hobos/core/camera.h"
#include "hobos/sim/color_camera.h"

namespace hobos::io {

// 16-bit PNG in millimetres (the 7-Scenes convention; 0 = no measurement).
void writeDepthPngMm(const std::filesystem::path& path, const DepthImage& depth);
// 8-bit grey PNG for looking at: near is bright, no measurement is black.
void writeDepthPreviewPng(const std::filesystem::path& path, const DepthImage& depth,
                          float max_depth_m);

// 8-bit RGB PNG of a simulated colour camera image.
void writeColorPng(const std::filesystem::path& path, const sim::ColorImage& image);

}  // namespace hobos::io
