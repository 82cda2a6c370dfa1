#include "hobos/io/seven_scenes_writer.h"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "hobos/core/error.h"
#include "hobos/io/atomic_file.h"
#include "hobos/io/image_file.h"

namespace hobos::io {
namespace fs = std::filesystem;

namespace {
std::string frameStem(std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame-%06zu", index);
  return name;
}
}  // namespace

void writeSevenScenesIntrinsics(const fs::path& dir, const PinholeIntrinsics& K) {
  writeFileAtomically(dir / "camera-intrinsics.txt", [&](std::ostream& out) {
    out << std::setprecision(17) << K.fx_px << " 0 " << K.cx_px << "\n0 " << K.fy_px << " "
        << K.cy_px << "\n0 0 1\n";
  });
}

void writeSevenScenesFrame(const fs::path& dir, std::size_t index, const DepthImage& depth,
                           const Transform& T_world_camera) {
  writeDepthPngMm(dir / (frameStem(index) + ".depth.png"), depth);
  writeFileAtomically(dir / (frameStem(index) + ".pose.txt"), [&](std::ostream& out) {
    out << std::setprecision(17);
    for (int row = 0; row < 4; ++row)
      for (int col = 0; col < 4; ++col)
        out << T_world_camera.matrix()(row, col) << (col == 3 ? "\n" : " ");
  });
}

}  // namespace hobos::io
