#pragma once
// Image files for the vision layer (object database images, dataset frames): decoded by
// OpenCV's imgcodecs to grey. The one place where the vision layer reads files; the rest of it
// takes images as data.

#include <filesystem>
#include <span>
#include <string>

#include "hobos/vision/grey_image.h"
#include "hobos/vision/object_recognition.h"
#include "hobos/vision/sift_features.h"

namespace hobos::vision {

// Any format imgcodecs reads (PNG, JPEG, PGM, ...), colour converted to grey. Throws InputError
// naming the file if it is missing, unreadable or not an image.
[[nodiscard]] GreyImage readGreyImageFile(const std::filesystem::path& file);

// An object database entry on disk: one image file of one view of an object.
struct ObjectViewFile {
  std::string object;
  std::filesystem::path image;
};

// Reads each image, extracts its SIFT keys and adds it as a view (named by its file). Throws
// InputError naming the file for an unreadable image or one without keys, and for no files.
[[nodiscard]] ObjectDatabase loadObjectDatabase(std::span<const ObjectViewFile> files,
                                                const SiftConfig& sift = {});

}  // namespace hobos::vision
