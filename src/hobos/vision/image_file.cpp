#include "hobos/vision/image_file.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "hobos/core/error.h"

namespace hobos::vision {

GreyImage readGreyImageFile(const std::filesystem::path& file) {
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
  GreyImage image(grey.cols, grey.rows);
  for (int v = 0; v < grey.rows; ++v) {
    const std::uint8_t* row = grey.ptr<std::uint8_t>(v);
    std::copy(row, row + grey.cols, image.pixels.begin() + std::ptrdiff_t(v) * grey.cols);
  }
  return image;
}

ObjectDatabase loadObjectDatabase(std::span<const ObjectViewFile> files, const SiftConfig& sift) {
  if (files.empty()) throw InputError("loadObjectDatabase: no object view files");
  ObjectDatabase database;
  for (const ObjectViewFile& file : files) {
    ImageFeatures features = extractSiftFeatures(readGreyImageFile(file.image), sift);
    database.addView(file.object, file.image.string(), std::move(features));
  }
  return database;
}

}  // namespace hobos::vision
