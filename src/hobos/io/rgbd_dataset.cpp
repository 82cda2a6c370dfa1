#include "hobos/io/rgbd_dataset.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "hobos/core/error.h"
#include "hobos/io/seven_scenes_reader.h"
#include "hobos/io/tum_reader.h"

namespace hobos::io {
namespace detail {

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  constexpr std::string_view kSpaces = " \t\r\n\v\f";
  std::size_t begin = line.find_first_not_of(kSpaces);
  while (begin != std::string_view::npos) {
    const std::size_t end = line.find_first_of(kSpaces, begin);
    fields.push_back(line.substr(begin, end == std::string_view::npos ? end : end - begin));
    begin = end == std::string_view::npos ? end : line.find_first_not_of(kSpaces, end);
  }
  return fields;
}

bool isBlankOrComment(std::string_view line) {
  const std::size_t first = line.find_first_not_of(" \t\r\n\v\f");
  return first == std::string_view::npos || line[first] == '#';
}

double parseNumber(std::string_view field, const std::filesystem::path& file,
                   std::size_t line_number, std::string_view what) {
  std::string_view digits = field;
  // from_chars takes no leading '+'; a second sign after it ("+-1") stays and is refused.
  if (digits.size() > 1 && digits[0] == '+' && digits[1] != '-' && digits[1] != '+') {
    digits.remove_prefix(1);
  }
  double value = 0.0;
  const char* const last = digits.data() + digits.size();
  const auto [end, error] = std::from_chars(digits.data(), last, value);
  if (digits.empty() || error != std::errc() || end != last) {
    throw InputError(where(file, line_number) + ": " + std::string(what) + " is not a number: '" +
                     std::string(field) + "'");
  }
  return value;
}

std::string where(const std::filesystem::path& file, std::size_t line_number) {
  return file.string() + ":" + std::to_string(line_number);
}

}  // namespace detail

std::unique_ptr<RgbdSequence> openRgbdDataset(const std::filesystem::path& dir) {
  std::error_code error;
  if (!std::filesystem::is_directory(dir, error)) {
    throw InputError("RGB-D dataset folder " + dir.string() + " does not exist or is not a folder");
  }
  const bool is_tum = std::filesystem::is_regular_file(dir / "depth.txt", error);
  const bool is_seven_scenes = SevenScenesReader::findFramesFolder(dir).has_value();
  if (is_tum && is_seven_scenes) {
    throw InputError("RGB-D dataset folder " + dir.string() +
                     " is ambiguous: it holds both depth.txt (TUM RGB-D) and frame-*.depth.png "
                     "(7-Scenes)");
  }
  if (is_tum) return std::make_unique<TumReader>(dir);
  if (is_seven_scenes) return std::make_unique<SevenScenesReader>(dir);
  throw InputError("RGB-D dataset folder " + dir.string() +
                   " has no known layout: expected depth.txt (TUM RGB-D) or frame-*.depth.png "
                   "in it or in frames/ (7-Scenes / 3DMatch)");
}

PinholeIntrinsics readIntrinsicsMatrixFile(const std::filesystem::path& file, int width_px,
                                           int height_px) {
  std::ifstream in(file);
  if (!in) throw InputError("cannot open camera intrinsics " + file.string());
  double K[3][3] = {};
  std::size_t rows = 0;
  std::size_t line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (detail::isBlankOrComment(line)) continue;
    const auto fields = detail::splitFields(line);
    if (rows == 3) {
      throw InputError(detail::where(file, line_number) +
                       ": a 3x3 camera matrix has only 3 rows; extra line: '" + line + "'");
    }
    if (fields.size() != 3) {
      throw InputError(detail::where(file, line_number) + ": expected 3 numbers, found " +
                       std::to_string(fields.size()) + ": '" + line + "'");
    }
    for (std::size_t c = 0; c < 3; ++c) {
      K[rows][c] = detail::parseNumber(fields[c], file, line_number, "matrix entry");
      if (!std::isfinite(K[rows][c])) {
        throw InputError(detail::where(file, line_number) + ": matrix entry is not finite: '" +
                         line + "'");
      }
    }
    ++rows;
  }
  if (rows != 3) {
    throw InputError(file.string() +
                     ": expected a 3x3 camera matrix (3 lines of 3 numbers), found " +
                     std::to_string(rows) + " lines");
  }
  constexpr double kTolerance = 1e-9;
  if (std::abs(K[2][0]) > kTolerance || std::abs(K[2][1]) > kTolerance ||
      std::abs(K[2][2] - 1.0) > kTolerance || std::abs(K[1][0]) > kTolerance) {
    throw InputError(file.string() +
                     ": not a pinhole camera matrix: expected 'fx 0 cx', '0 fy cy', '0 0 1'");
  }
  if (std::abs(K[0][1]) > kTolerance) {
    throw InputError(file.string() + ": camera matrix has skew " + std::to_string(K[0][1]) +
                     "; only zero skew is supported");
  }
  PinholeIntrinsics intrinsics;
  intrinsics.width_px = width_px;
  intrinsics.height_px = height_px;
  intrinsics.fx_px = K[0][0];
  intrinsics.fy_px = K[1][1];
  intrinsics.cx_px = K[0][2];
  intrinsics.cy_px = K[1][2];
  std::string problem;
  if (!intrinsics.isValid(&problem)) {
    throw InputError(file.string() + ": invalid camera intrinsics: " + problem);
  }
  return intrinsics;
}

DepthImage readDepthPng(const std::filesystem::path& file, double depth_scale,
                        int expected_width_px, int expected_height_px,
                        std::uint16_t invalid_raw_value) {
  const cv::Mat raw = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (raw.empty()) throw InputError("cannot read depth image " + file.string());
  if (raw.type() != CV_16UC1) {
    throw InputError("depth image " + file.string() + " is " + std::to_string(raw.elemSize1() * 8) +
                     "-bit with " + std::to_string(raw.channels()) +
                     " channel(s); expected 16-bit single channel");
  }
  if (expected_width_px > 0 && (raw.cols != expected_width_px || raw.rows != expected_height_px)) {
    throw InputError("depth image " + file.string() + " is " + std::to_string(raw.cols) + "x" +
                     std::to_string(raw.rows) + " pixels; expected " +
                     std::to_string(expected_width_px) + "x" + std::to_string(expected_height_px));
  }
  DepthImage depth(raw.cols, raw.rows);
  for (int v = 0; v < raw.rows; ++v) {
    const std::uint16_t* row = raw.ptr<std::uint16_t>(v);
    float* out = depth.depth_m.data() + std::size_t(v) * raw.cols;
    for (int u = 0; u < raw.cols; ++u) {
      const std::uint16_t value = row[u] == invalid_raw_value ? 0 : row[u];
      out[u] = static_cast<float>(value / depth_scale);
    }
  }
  return depth;
}

}  // namespace hobos::io
