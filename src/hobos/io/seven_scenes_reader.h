#pragma once
// The Microsoft 7-Scenes / 3DMatch RGB-D layout:
//   camera-intrinsics.txt        3x3 camera matrix K as text (3 lines of 3 numbers)
//   [frames/]frame-NNNNNN.depth.png  16-bit PNG, depth in millimetres, 0 or 65535 = invalid
//   [frames/]frame-NNNNNN.pose.txt   4x4 camera-to-world matrix T_world_camera (metres),
//                                    4 lines of 4 numbers
// The frames lie in the folder itself or in its frames/ subfolder. The sequence is the frames
// that have both a depth image and a pose, in frame-number order; a frame's index is its
// number (so a subsampled dataset has gaps) and its timestamp is number / frame rate. The
// image size is the first depth image's.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "hobos/io/rgbd_dataset.h"

namespace hobos::io {

struct SevenScenesOptions {
  double depth_scale = 1000.0;   // PNG units per metre (millimetres)
  double frame_rate_hz = 30.0;   // timestamp_s = frame number / frame_rate_hz
  double pose_tolerance = 1e-3;  // largest |R^T R - I| entry and last-row error accepted
  // A raw depth value that means "no measurement" besides 0 (0: none). 7-Scenes writes 65535.
  std::uint16_t invalid_raw_depth = 65535;

  [[nodiscard]] bool isValid(std::string* error) const;
};

class SevenScenesReader final : public RgbdSequence {
 public:
  // Lists the frames and reads the intrinsics, every pose and the first depth image's size.
  // Throws InputError naming the file (and line) on a missing intrinsics file, a malformed or
  // non-rigid pose, or no frame with both depth and pose; and on invalid options.
  explicit SevenScenesReader(const std::filesystem::path& dir,
                             const SevenScenesOptions& options = {});

  [[nodiscard]] std::size_t size() const override { return frames_.size(); }
  [[nodiscard]] PinholeIntrinsics intrinsics() const override { return intrinsics_; }
  [[nodiscard]] RgbdFrame frame(std::size_t i) const override;

  // The folder that holds the frames: dir if it holds frame-*.depth.png, else dir/frames if
  // that does; nullopt if neither.
  [[nodiscard]] static std::optional<std::filesystem::path> findFramesFolder(
      const std::filesystem::path& dir);

 private:
  struct FrameEntry {
    std::size_t number = 0;
    std::filesystem::path depth_path;
    Transform T_world_camera;
  };

  SevenScenesOptions options_;
  PinholeIntrinsics intrinsics_;
  std::vector<FrameEntry> frames_;
};

// Reads a 4x4 rigid transform written as 4 lines of 4 numbers. The rotation must be
// orthonormal with determinant +1 and the last row 0 0 0 1, both within tolerance; the
// rotation is re-orthonormalised. Throws InputError naming the file and line otherwise.
[[nodiscard]] Transform readPoseMatrixFile(const std::filesystem::path& file,
                                           double tolerance = 1e-3);

}  // namespace hobos::io
