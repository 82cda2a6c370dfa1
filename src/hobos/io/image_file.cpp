#include "hobos/io/image_file.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "hobos/core/error.h"
#include "hobos/io/atomic_file.h"

namespace hobos::io {
namespace {

void writePng(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", image, bytes)) throw InputError("cannot encode " + path.string());
  writeFileAtomically(path, bytes);
}

}  // namespace

vision::GreyImage readGreyImageFile(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw InputError("image file " + file.string() + ": not found or not a regular file");
  cv::Mat grey;
  try {
    grey = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    throw InputError("image file " + file.string() + ": cannot be decoded (" + e.what() + ")");
  }
  if (grey.empty() || grey.type() != CV_8UC1)
    throw InputError("image file " + file.string() + ": unreadable or not an image");
  vision::GreyImage image(grey.cols, grey.rows);
  for (int v = 0; v < grey.rows; ++v) {
    const std::uint8_t* row = grey.ptr<std::uint8_t>(v);
    std::copy(row, row + grey.cols, image.pixels.begin() + std::ptrdiff_t(v) * grey.cols);
  }
  return image;
}

void writeDepthPngMm(const std::filesystem::path& path, const DepthImage& depth) {
  cv::Mat mm(depth.height_px, depth.width_px, CV_16UC1);
  for (int v = 0; v < depth.height_px; ++v)
    for (int u = 0; u < depth.width_px; ++u) {
      const double z_mm = std::round(double(depth.at(u, v)) * 1000.0);
      mm.at<std::uint16_t>(v, u) = (z_mm > 0.0 && z_mm < 65535.0) ? std::uint16_t(z_mm) : 0;
    }
  writePng(path, mm);
}

void writeDepthPreviewPng(const std::filesystem::path& path, const DepthImage& depth,
                          float max_depth_m) {
  cv::Mat grey(depth.height_px, depth.width_px, CV_8UC1);
  for (int v = 0; v < depth.height_px; ++v)
    for (int u = 0; u < depth.width_px; ++u) {
      const float z = depth.at(u, v);
      grey.at<std::uint8_t>(v, u) =
          z > 0.0f ? std::uint8_t(255.0f - 200.0f * std::min(z / max_depth_m, 1.0f)) : 0;
    }
  writePng(path, grey);
}

void writeColorPng(const std::filesystem::path& path, const sim::ColorImage& image) {
  cv::Mat bgr(image.height_px, image.width_px, CV_8UC3);
  for (int v = 0; v < image.height_px; ++v)
    for (int u = 0; u < image.width_px; ++u) {
      const std::uint8_t* rgb = &image.rgb[(std::size_t(v) * image.width_px + u) * 3];
      bgr.at<cv::Vec3b>(v, u) = cv::Vec3b(rgb[2], rgb[1], rgb[0]);
    }
  writePng(path, bgr);
}

}  // namespace hobos::io
