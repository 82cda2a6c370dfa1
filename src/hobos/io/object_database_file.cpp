#include "hobos/io/object_database_file.h"

#include "hobos/core/error.h"
#include "hobos/io/image_file.h"

namespace hobos::io {

vision::ObjectDatabase loadObjectDatabase(std::span<const ObjectViewFile> files,
                                          const vision::SiftConfig& sift) {
  if (files.empty()) throw InputError("loadObjectDatabase: no object view files");
  vision::ObjectDatabase database;
  for (const ObjectViewFile& file : files) {
    vision::ImageFeatures features =
        vision::extractSiftFeatures(readGreyImageFile(file.image), sift);
    database.addView(file.object, file.image.string(), std::move(features));
  }
  return database;
}

}  // namespace hobos::io
