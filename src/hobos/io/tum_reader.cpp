#include "hobos/io/tum_reader.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string_view>

#include "hobos/core/error.h"

namespace hobos::io {
namespace {

struct StampedPose {
  double timestamp_s = 0.0;
  Transform T_world_camera;
};

struct DepthEntry {
  std::size_t index = 0;
  double timestamp_s = 0.0;
  std::filesystem::path depth_path;
};

std::ifstream openText(const std::filesystem::path& file, std::string_view what) {
  std::ifstream in(file);
  if (!in) throw InputError("TUM RGB-D " + std::string(what) + " " + file.string() + " is missing");
  return in;
}

// A finite number or InputError "file:line: <what> is not finite: 'line'".
double parseFinite(std::string_view field, const std::filesystem::path& file,
                   std::size_t line_number, std::string_view what, const std::string& line) {
  const double value = detail::parseNumber(field, file, line_number, what);
  if (!std::isfinite(value)) {
    throw InputError(detail::where(file, line_number) + ": " + std::string(what) +
                     " is not finite: '" + line + "'");
  }
  return value;
}

std::vector<DepthEntry> readDepthList(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "depth.txt";
  std::ifstream in = openText(file, "depth list");
  std::vector<DepthEntry> entries;
  std::size_t line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (detail::isBlankOrComment(line)) continue;
    const auto fields = detail::splitFields(line);
    if (fields.size() != 2) {
      throw InputError(detail::where(file, line_number) +
                       ": expected 'timestamp filename', found " + std::to_string(fields.size()) +
                       " fields: '" + line + "'");
    }
    DepthEntry entry;
    entry.index = entries.size();
    entry.timestamp_s = parseFinite(fields[0], file, line_number, "timestamp", line);
    entry.depth_path = dir / std::filesystem::path(std::string(fields[1]));
    std::error_code error;
    if (!std::filesystem::is_regular_file(entry.depth_path, error)) {
      throw InputError(detail::where(file, line_number) + ": depth image " +
                       entry.depth_path.string() + " does not exist: '" + line + "'");
    }
    entries.push_back(std::move(entry));
  }
  if (entries.empty()) throw InputError(file.string() + ": lists no depth image");
  return entries;
}

// The ground-truth poses sorted by timestamp.
std::vector<StampedPose> readGroundTruth(const std::filesystem::path& dir,
                                         double quaternion_norm_tolerance) {
  const std::filesystem::path file = dir / "groundtruth.txt";
  std::ifstream in = openText(file, "ground truth");
  std::vector<StampedPose> poses;
  std::size_t line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (detail::isBlankOrComment(line)) continue;
    const auto fields = detail::splitFields(line);
    if (fields.size() != 8) {
      throw InputError(detail::where(file, line_number) +
                       ": expected 'timestamp tx ty tz qx qy qz qw', found " +
                       std::to_string(fields.size()) + " fields: '" + line + "'");
    }
    double values[8];
    for (std::size_t k = 0; k < 8; ++k) {
      values[k] =
          parseFinite(fields[k], file, line_number, k == 0 ? "timestamp" : "pose entry", line);
    }
    const Eigen::Quaterniond q(values[7], values[4], values[5], values[6]);  // w, x, y, z
    if (std::abs(q.norm() - 1.0) > quaternion_norm_tolerance) {
      throw InputError(detail::where(file, line_number) + ": quaternion norm " +
                       std::to_string(q.norm()) + " is not 1: '" + line + "'");
    }
    StampedPose pose;
    pose.timestamp_s = values[0];
    pose.T_world_camera = Transform::Identity();
    pose.T_world_camera.linear() = q.normalized().toRotationMatrix();
    pose.T_world_camera.translation() = Vec3d(values[1], values[2], values[3]);
    poses.push_back(pose);
  }
  if (poses.empty()) throw InputError(file.string() + ": holds no pose");
  std::stable_sort(poses.begin(), poses.end(), [](const StampedPose& a, const StampedPose& b) {
    return a.timestamp_s < b.timestamp_s;
  });
  return poses;
}

// The pose with the timestamp nearest to t (the earlier one on a tie); poses is sorted.
const StampedPose& nearestPose(const std::vector<StampedPose>& poses, double t) {
  const auto after = std::lower_bound(
      poses.begin(), poses.end(), t,
      [](const StampedPose& pose, double time) { return pose.timestamp_s < time; });
  if (after == poses.begin()) return *after;
  const auto before = std::prev(after);
  if (after == poses.end()) return *before;
  return (after->timestamp_s - t < t - before->timestamp_s) ? *after : *before;
}

}  // namespace

bool TumOptions::isValid(std::string* error) const {
  std::string problem;
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale)) {
    problem = "depth_scale must be positive and finite";
  } else if (!(max_time_difference_s >= 0.0) || !std::isfinite(max_time_difference_s)) {
    problem = "max_time_difference_s must be non-negative and finite";
  } else if (!(quaternion_norm_tolerance > 0.0) || !(quaternion_norm_tolerance < 1.0)) {
    problem = "quaternion_norm_tolerance must be in (0, 1)";
  } else if (std::string why; !default_intrinsics.isValid(&why)) {
    problem = "default_intrinsics: " + why;
  }
  if (error) *error = problem;
  return problem.empty();
}

TumReader::TumReader(const std::filesystem::path& dir, const TumOptions& options)
    : options_(options) {
  std::string problem;
  if (!options_.isValid(&problem)) throw InputError("invalid TUM reader options: " + problem);

  const std::vector<DepthEntry> depth_entries = readDepthList(dir);
  const std::vector<StampedPose> poses = readGroundTruth(dir, options_.quaternion_norm_tolerance);
  for (const DepthEntry& entry : depth_entries) {
    const StampedPose& pose = nearestPose(poses, entry.timestamp_s);
    if (std::abs(pose.timestamp_s - entry.timestamp_s) > options_.max_time_difference_s) {
      ++skipped_frame_count_;
      continue;
    }
    frames_.push_back({entry.index, entry.timestamp_s, entry.depth_path, pose.T_world_camera});
  }
  if (frames_.empty()) {
    throw InputError("TUM RGB-D dataset " + dir.string() + ": none of the " +
                     std::to_string(depth_entries.size()) +
                     " depth images of depth.txt has a pose in groundtruth.txt within " +
                     std::to_string(options_.max_time_difference_s) + " s");
  }

  const std::filesystem::path intrinsics_file = dir / "camera-intrinsics.txt";
  std::error_code error;
  if (std::filesystem::is_regular_file(intrinsics_file, error)) {
    // The image size is the first depth image's.
    const DepthImage first = readDepthPng(frames_.front().depth_path, options_.depth_scale);
    intrinsics_ = readIntrinsicsMatrixFile(intrinsics_file, first.width_px, first.height_px);
  } else {
    intrinsics_ = options_.default_intrinsics;
    // Refuse a wrong image size now rather than at the first frame.
    (void)readDepthPng(frames_.front().depth_path, options_.depth_scale, intrinsics_.width_px,
                       intrinsics_.height_px);
  }
}

RgbdFrame TumReader::frame(std::size_t i) const {
  if (i >= frames_.size()) {
    throw std::out_of_range("TumReader::frame: " + std::to_string(i) + " >= size " +
                            std::to_string(frames_.size()));
  }
  const FrameEntry& entry = frames_[i];
  RgbdFrame frame;
  frame.index = entry.index;
  frame.timestamp_s = entry.timestamp_s;
  frame.depth = readDepthPng(entry.depth_path, options_.depth_scale, intrinsics_.width_px,
                             intrinsics_.height_px);
  frame.T_world_camera = entry.T_world_camera;
  frame.depth_path = entry.depth_path;
  return frame;
}

}  // namespace hobos::io
