#include "hobos/io/seven_scenes_reader.h"

#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string_view>

#include "hobos/core/error.h"

namespace hobos::io {
namespace {

constexpr std::string_view kIntrinsicsName = "camera-intrinsics.txt";
constexpr std::string_view kPrefix = "frame-";
constexpr std::string_view kDepthSuffix = ".depth.png";
constexpr std::string_view kPoseSuffix = ".pose.txt";

// The frame number of "frame-<digits><suffix>", or nullopt if name is not such a name.
std::optional<std::size_t> frameNumber(std::string_view name, std::string_view suffix) {
  if (name.size() <= kPrefix.size() + suffix.size() || !name.starts_with(kPrefix) ||
      !name.ends_with(suffix)) {
    return std::nullopt;
  }
  const std::string_view digits =
      name.substr(kPrefix.size(), name.size() - kPrefix.size() - suffix.size());
  if (digits.size() > 18) return std::nullopt;  // would not fit a 64-bit number
  std::size_t number = 0;
  for (const char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
    number = number * 10 + std::size_t(c - '0');
  }
  return number;
}

bool holdsDepthFrames(const std::filesystem::path& dir) {
  std::error_code error;
  if (!std::filesystem::is_directory(dir, error)) return false;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    if (entry.is_regular_file(error) &&
        frameNumber(entry.path().filename().string(), kDepthSuffix)) {
      return true;
    }
  }
  return false;
}

}  // namespace

bool SevenScenesOptions::isValid(std::string* error) const {
  std::string problem;
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale)) {
    problem = "depth_scale must be positive and finite";
  } else if (!(frame_rate_hz > 0.0) || !std::isfinite(frame_rate_hz)) {
    problem = "frame_rate_hz must be positive and finite";
  } else if (!(pose_tolerance > 0.0) || !(pose_tolerance < 1.0)) {
    problem = "pose_tolerance must be in (0, 1)";
  }
  if (error) *error = problem;
  return problem.empty();
}

std::optional<std::filesystem::path> SevenScenesReader::findFramesFolder(
    const std::filesystem::path& dir) {
  if (holdsDepthFrames(dir)) return dir;
  if (holdsDepthFrames(dir / "frames")) return dir / "frames";
  return std::nullopt;
}

SevenScenesReader::SevenScenesReader(const std::filesystem::path& dir,
                                     const SevenScenesOptions& options)
    : options_(options) {
  std::string problem;
  if (!options_.isValid(&problem)) {
    throw InputError("invalid 7-Scenes reader options: " + problem);
  }
  const auto frames_folder = findFramesFolder(dir);
  if (!frames_folder) {
    throw InputError("7-Scenes dataset " + dir.string() +
                     ": no frame-*.depth.png in it or in its frames/ subfolder");
  }
  // The intrinsics beside the frames folder (the usual place), or inside it.
  std::filesystem::path intrinsics_file = dir / kIntrinsicsName;
  std::error_code error;
  if (!std::filesystem::is_regular_file(intrinsics_file, error) &&
      std::filesystem::is_regular_file(*frames_folder / kIntrinsicsName, error)) {
    intrinsics_file = *frames_folder / kIntrinsicsName;
  }
  if (!std::filesystem::is_regular_file(intrinsics_file, error)) {
    throw InputError("7-Scenes dataset " + dir.string() + ": camera intrinsics " +
                     intrinsics_file.string() + " is missing");
  }

  // Frame number -> (depth image, pose file), in frame-number order.
  std::map<std::size_t, std::array<std::filesystem::path, 2>> files;
  std::filesystem::directory_iterator listing(*frames_folder, error);
  if (error) {
    throw InputError("7-Scenes dataset " + dir.string() + ": cannot list " +
                     frames_folder->string() + ": " + error.message());
  }
  for (const auto& entry : listing) {
    if (!entry.is_regular_file(error)) continue;
    const std::string name = entry.path().filename().string();
    for (std::size_t kind = 0; kind < 2; ++kind) {
      const auto number = frameNumber(name, kind == 0 ? kDepthSuffix : kPoseSuffix);
      if (!number) continue;
      std::filesystem::path& slot = files[*number][kind];
      if (!slot.empty()) {
        throw InputError("7-Scenes dataset " + dir.string() + ": " + slot.filename().string() +
                         " and " + name + " have the same frame number " + std::to_string(*number));
      }
      slot = entry.path();
    }
  }
  for (const auto& [number, paths] : files) {
    if (paths[0].empty() || paths[1].empty()) continue;  // depth or pose missing: not a frame
    frames_.push_back({number, paths[0], readPoseMatrixFile(paths[1], options_.pose_tolerance)});
  }
  if (frames_.empty()) {
    throw InputError("7-Scenes dataset " + dir.string() +
                     ": no frame has both a frame-*.depth.png and a frame-*.pose.txt");
  }
  const DepthImage first = readDepthPng(frames_.front().depth_path, options_.depth_scale);
  intrinsics_ = readIntrinsicsMatrixFile(intrinsics_file, first.width_px, first.height_px);
}

RgbdFrame SevenScenesReader::frame(std::size_t i) const {
  if (i >= frames_.size()) {
    throw std::out_of_range("SevenScenesReader::frame: " + std::to_string(i) + " >= size " +
                            std::to_string(frames_.size()));
  }
  const FrameEntry& entry = frames_[i];
  RgbdFrame frame;
  frame.index = entry.number;
  frame.timestamp_s = double(entry.number) / options_.frame_rate_hz;
  frame.depth = readDepthPng(entry.depth_path, options_.depth_scale, intrinsics_.width_px,
                             intrinsics_.height_px, options_.invalid_raw_depth);
  frame.T_world_camera = entry.T_world_camera;
  frame.depth_path = entry.depth_path;
  return frame;
}

Transform readPoseMatrixFile(const std::filesystem::path& file, double tolerance) {
  std::ifstream in(file);
  if (!in) throw InputError("cannot open pose " + file.string());
  Eigen::Matrix4d matrix;
  std::array<std::size_t, 4> row_lines{};  // the line each row was read from
  std::size_t rows = 0;
  std::size_t line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (detail::isBlankOrComment(line)) continue;
    if (rows == 4) {
      throw InputError(detail::where(file, line_number) +
                       ": a 4x4 pose matrix has only 4 rows; extra line: '" + line + "'");
    }
    const auto fields = detail::splitFields(line);
    if (fields.size() != 4) {
      throw InputError(detail::where(file, line_number) + ": expected 4 numbers, found " +
                       std::to_string(fields.size()) + ": '" + line + "'");
    }
    for (int c = 0; c < 4; ++c) {
      const double value = detail::parseNumber(fields[c], file, line_number, "pose entry");
      if (!std::isfinite(value)) {
        throw InputError(detail::where(file, line_number) + ": pose entry is not finite: '" + line +
                         "'");
      }
      matrix(int(rows), c) = value;
    }
    row_lines[rows++] = line_number;
  }
  if (rows != 4) {
    throw InputError(file.string() + ": expected a 4x4 pose matrix (4 lines of 4 numbers), found " +
                     std::to_string(rows) + " lines");
  }
  const Eigen::RowVector4d last_row_error = matrix.row(3) - Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0);
  if (last_row_error.cwiseAbs().maxCoeff() > tolerance) {
    throw InputError(detail::where(file, row_lines[3]) +
                     ": last row of a rigid transform must be 0 0 0 1");
  }
  const Mat3d rotation = matrix.topLeftCorner<3, 3>();
  const double orthonormality_error =
      (rotation.transpose() * rotation - Mat3d::Identity()).cwiseAbs().maxCoeff();
  const std::string rotation_lines =
      detail::where(file, row_lines[0]) + "-" + std::to_string(row_lines[2]);
  if (orthonormality_error > tolerance) {
    throw InputError(rotation_lines + ": rotation is not orthonormal (largest |R^T R - I| entry " +
                     std::to_string(orthonormality_error) + ", tolerance " +
                     std::to_string(tolerance) + ")");
  }
  if (rotation.determinant() < 0.0) {
    throw InputError(rotation_lines + ": rotation is a reflection (determinant -1)");
  }
  // The nearest rotation: R = U V^T from R = U S V^T.
  const Eigen::JacobiSVD<Mat3d> svd(rotation, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Transform T = Transform::Identity();
  T.linear() = svd.matrixU() * svd.matrixV().transpose();
  T.translation() = matrix.topRightCorner<3, 1>();
  return T;
}

}  // namespace hobos::io
