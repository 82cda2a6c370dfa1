#pragma once
// The TUM RGB-D benchmark layout (Sturm et al., IROS 2012):
//   depth.txt        lines "timestamp filename" (filename relative to the folder), '#' comments
//   groundtruth.txt  lines "timestamp tx ty tz qx qy qz qw" (T_world_camera), '#' comments
//   depth/*.png      16-bit PNG, depth_m = value / 5000, 0 = invalid
//   camera-intrinsics.txt  optional 3x3 camera matrix (as in 7-Scenes); without it the TUM
//                    default (fx = fy = 525, cx = 319.5, cy = 239.5, 640x480) is used
// Each depth frame takes the ground-truth pose with the nearest timestamp; frames with no pose
// within max_time_difference_s are skipped. A frame's index is its position among the entries
// of depth.txt (so skipped frames leave gaps), its timestamp is depth.txt's.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "hobos/io/rgbd_dataset.h"

namespace hobos::io {

struct TumOptions {
  double depth_scale = 5000.0;              // PNG units per metre
  double max_time_difference_s = 0.02;      // largest |t_depth - t_groundtruth| accepted
  double quaternion_norm_tolerance = 1e-3;  // largest | |q| - 1 | accepted (q is normalised)
  // Used when the folder has no camera-intrinsics.txt; depth images must have its size.
  PinholeIntrinsics default_intrinsics{640, 480, 525.0, 525.0, 319.5, 239.5};

  [[nodiscard]] bool isValid(std::string* error) const;
};

class TumReader final : public RgbdSequence {
 public:
  // Reads depth.txt, groundtruth.txt and the intrinsics, and associates the frames with
  // poses; checks that every listed depth image exists. Throws InputError naming file and
  // line on a malformed line, a missing file, or no frame with a pose; and on invalid options.
  explicit TumReader(const std::filesystem::path& dir, const TumOptions& options = {});

  [[nodiscard]] std::size_t size() const override { return frames_.size(); }
  [[nodiscard]] PinholeIntrinsics intrinsics() const override { return intrinsics_; }
  [[nodiscard]] RgbdFrame frame(std::size_t i) const override;

  // Number of entries of depth.txt skipped for want of a ground-truth pose.
  [[nodiscard]] std::size_t skippedFrameCount() const { return skipped_frame_count_; }

 private:
  struct FrameEntry {
    std::size_t index = 0;
    double timestamp_s = 0.0;
    std::filesystem::path depth_path;
    Transform T_world_camera;
  };

  TumOptions options_;
  PinholeIntrinsics intrinsics_;
  std::vector<FrameEntry> frames_;
  std::size_t skipped_frame_count_ = 0;
};

}  // namespace hobos::io
