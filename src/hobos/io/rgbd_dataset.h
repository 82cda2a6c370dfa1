#pragma once
// RGB-D datasets read frame by frame: the plain data every reader returns, the interface of a
// sequence, and the layout detection that opens a dataset folder.
//
// A reader reads its small files (intrinsics, poses, lists) when it is opened, so that a
// broken dataset is refused at once, and reads each depth image only when its frame is asked
// for: a robot's log is too big to load at once.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "hobos/core/camera.h"
#include "hobos/core/types.h"

namespace hobos::io {

// One depth frame with its pose.
struct RgbdFrame {
  std::size_t index = 0;  // the frame's number in its dataset (gaps where frames are missing)
  double timestamp_s = 0.0;
  DepthImage depth;
  Transform T_world_camera = Transform::Identity();
  std::filesystem::path depth_path;
};

// A sequence of frames in order. frame() reads from disk on each call; it changes nothing, so
// it may be called from several threads at once.
class RgbdSequence {
 public:
  virtual ~RgbdSequence() = default;

  [[nodiscard]] virtual std::size_t size() const = 0;
  [[nodiscard]] virtual PinholeIntrinsics intrinsics() const = 0;
  // Frame i of the sequence, 0 <= i < size() (std::out_of_range otherwise). Throws InputError
  // if its depth image cannot be read or is not 16-bit single channel of the intrinsics' size.
  [[nodiscard]] virtual RgbdFrame frame(std::size_t i) const = 0;
};

// Opens the dataset in dir, detecting its layout:
//  - TUM RGB-D if dir holds depth.txt (see tum_reader.h);
//  - 7-Scenes / 3DMatch if dir or dir/frames holds frame-*.depth.png (see
//    seven_scenes_reader.h; it needs camera-intrinsics.txt too).
// Readers use their default options. Throws InputError naming dir if the layout is unknown.
[[nodiscard]] std::unique_ptr<RgbdSequence> openRgbdDataset(const std::filesystem::path& dir);

// Reads a 3x3 camera matrix K written as text, three lines of three numbers ("fx 0 cx",
// "0 fy cy", "0 0 1"), and returns it with the given image size. Throws InputError naming
// the file and line if the file is missing or malformed, has skew, or its focal lengths are
// not positive.
[[nodiscard]] PinholeIntrinsics readIntrinsicsMatrixFile(const std::filesystem::path& file,
                                                         int width_px, int height_px);

// Reads a 16-bit single-channel PNG of depth: depth_m = value / depth_scale, 0 = invalid; if
// invalid_raw_value is not 0, that value is read as 0 too (7-Scenes writes 65535 where the
// sensor had no depth). If expected_width_px > 0, the image must be expected_width_px x
// expected_height_px. Throws InputError naming the file otherwise, or if it cannot be read.
[[nodiscard]] DepthImage readDepthPng(const std::filesystem::path& file, double depth_scale,
                                      int expected_width_px = 0, int expected_height_px = 0,
                                      std::uint16_t invalid_raw_value = 0);

// Text helpers shared by the readers.
namespace detail {

// The fields of a line split at spaces, tabs and carriage returns.
[[nodiscard]] std::vector<std::string_view> splitFields(std::string_view line);

// True if the line is empty, blank or a '#' comment.
[[nodiscard]] bool isBlankOrComment(std::string_view line);

// The number in field (all of it; NaN and infinities are parsed, the caller checks them).
// Throws InputError "file:line: <what> is not a number: 'field'".
[[nodiscard]] double parseNumber(std::string_view field, const std::filesystem::path& file,
                                 std::size_t line_number, std::string_view what);

// "file:line", the start of a message about that line.
[[nodiscard]] std::string where(const std::filesystem::path& file, std::size_t line_number);

}  // namespace detail
}  // namespace hobos::io
