#pragma once
// Writes RGB-D frames in the 7-Scenes layout that SevenScenesReader reads:
// camera-intrinsics.txt, frame-NNNNNN.depth.png (16-bit, millimetres) and
// frame-NNNNNN.pose.txt (camera-to-world 4x4).

#include <cstddef>
#include <filesystem>

#include "hobos/core/camera.h"
#include "hobos/core/types.h"

namespace hobos::io {

void writeSevenScenesIntrinsics(const std::filesystem::path& dir, const PinholeIntrinsics& K);
// Depth beyond 65.535 m or invalid is written as 0 (no measurement).
void writeSevenScenesFrame(const std::filesystem::path& dir, std::size_t index,
                           const DepthImage& depth, const Transform& T_world_camera);

}  // namespace hobos::io
