#pragma once
// An object database from image files (HOBOS paper, "Object Recognition": "imaging the objects
// of interest from multiple viewpoints and computing the SIFT keypoints for these images").
// The vision layer takes the images as data; this reads them.

#include <filesystem>
#include <span>
#include <string>

#include "hobos/vision/object_recognition.h"
#include "hobos/vision/sift_features.h"

namespace hobos::io {

// One image file of one view of an object.
struct ObjectViewFile {
  std::string object;
  std::filesystem::path image;
};

// Reads each image (io/image_file.h), extracts its SIFT keys and adds it as a view named by its
// file. Throws InputError naming the file for a missing or unreadable image or one without
// keys, and for no files.
[[nodiscard]] vision::ObjectDatabase loadObjectDatabase(std::span<const ObjectViewFile> files,
                                                        const vision::SiftConfig& sift = {});

}  // namespace hobos::io
