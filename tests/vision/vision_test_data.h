#pragma once
// Where the vision tests find the shared real data (images and the 7-Scenes sequence): the
// folder named by the environment variable HOBOS_DATA, else ../shared/data beside the source
// tree (HOBOS_DEFAULT_DATA_DIR, set by tests/CMakeLists.txt). Tests that need a file that is
// not there skip with GTEST_SKIP().

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "hobos/core/types.h"

namespace hobos::vision::testing {

inline std::filesystem::path dataDir() {
  if (const char* dir = std::getenv("HOBOS_DATA"); dir && *dir) return dir;
#ifdef HOBOS_DEFAULT_DATA_DIR
  return HOBOS_DEFAULT_DATA_DIR;
#else
  return "../shared/data";
#endif
}

inline std::filesystem::path featureImage(const std::string& name) {
  return dataDir() / "feature-images" / "opencv" / name;
}

inline std::filesystem::path sevenScenesFrame(int frame, const std::string& suffix) {
  char name[64];
  std::snprintf(name, sizeof(name), "frame-%06d.%s", frame, suffix.c_str());
  return dataDir() / "7scenes-redkitchen" / "frames" / name;
}

// A 7-Scenes pose file (4 lines of 4 numbers, T_world_camera); false if unreadable.
inline bool readSevenScenesPose(int frame, Transform* T_world_camera) {
  std::ifstream in(sevenScenesFrame(frame, "pose.txt"));
  Eigen::Matrix4d M;
  for (int i = 0; i < 16; ++i)
    if (!(in >> M(i / 4, i % 4))) return false;
  T_world_camera->matrix() = M;
  return true;
}

}  // namespace hobos::vision::testing

// Skips the current test unless every listed file exists.
#define HOBOS_SKIP_WITHOUT(...)                                                         \
  do {                                                                                  \
    for (const std::filesystem::path& required : {__VA_ARGS__})                         \
      if (!std::filesystem::exists(required))                                           \
        GTEST_SKIP() << "real data not found: " << required.string()                    \
                     << " (set HOBOS_DATA to the shared data folder to run this test)"; \
  } while (false)
