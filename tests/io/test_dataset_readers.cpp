// Tests of the RGB-D dataset readers (7-Scenes / 3DMatch and TUM RGB-D) on small datasets
// written into a temporary folder.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/io/rgbd_dataset.h"
#include "hobos/io/seven_scenes_reader.h"
#include "hobos/io/tum_reader.h"

namespace hobos::io {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 8;
constexpr int kHeight = 6;

// A fresh folder under the system's temporary folder, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::random_device seed;
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string name = std::string("hobos_io_") + (test ? test->name() : "test") + "_" +
                             std::to_string(seed()) + std::to_string(seed());
    path_ = fs::temp_directory_path() / name;
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code error;
    fs::remove_all(path_, error);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void writeText(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream out(file);
  out << text;
  ASSERT_TRUE(out.good()) << file;
}

// Raw depth value at pixel (u, v) of frame n; pixel (0, 0) has no measurement.
std::uint16_t rawDepth(int u, int v, std::size_t n) {
  if (u == 0 && v == 0) return 0;
  return static_cast<std::uint16_t>(500 + 100 * n + 10 * v + u);
}

void writeDepthPng(const fs::path& file, std::size_t n, int width = kWidth, int height = kHeight) {
  fs::create_directories(file.parent_path());
  cv::Mat image(height, width, CV_16UC1);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) image.at<std::uint16_t>(v, u) = rawDepth(u, v, n);
  }
  ASSERT_TRUE(cv::imwrite(file.string(), image)) << file;
}

void write8BitPng(const fs::path& file) {
  cv::Mat image(kHeight, kWidth, CV_8UC1, cv::Scalar(7));
  ASSERT_TRUE(cv::imwrite(file.string(), image)) << file;
}

void expectDepth(const DepthImage& depth, std::size_t n, double depth_scale) {
  ASSERT_EQ(depth.width_px, kWidth);
  ASSERT_EQ(depth.height_px, kHeight);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      EXPECT_EQ(depth.at(u, v), static_cast<float>(rawDepth(u, v, n) / depth_scale))
          << "pixel " << u << "," << v << " of frame " << n;
    }
  }
  EXPECT_EQ(depth.at(0, 0), 0.0f);
}

// A distinct rigid pose per frame: rotation about a tilted axis, translation (n, 2n, -n) / 10.
Transform framePose(std::size_t n) {
  Transform T = Transform::Identity();
  T.linear() = Eigen::AngleAxisd(0.1 * double(n) + 0.05, Vec3d(1.0, 2.0, 3.0).normalized())
                   .toRotationMatrix();
  T.translation() = Vec3d(double(n), 2.0 * double(n), -double(n)) / 10.0;
  return T;
}

std::string matrixText(const Eigen::Matrix4d& matrix) {
  std::ostringstream out;
  out << std::setprecision(17) << std::scientific;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out << matrix(r, c) << (c == 3 ? "\n" : " ");
  }
  return out.str();
}

std::string frameName(std::size_t n, const std::string& suffix) {
  std::ostringstream out;
  out << "frame-" << std::setw(6) << std::setfill('0') << n << suffix;
  return out.str();
}

constexpr const char* kIntrinsics7 =
    "5.850000000000000000e+02 0.000000000000000000e+00 3.200000000000000000e+02\n"
    "0.000000000000000000e+00 5.800000000000000000e+02 2.400000000000000000e+02\n"
    "0.000000000000000000e+00 0.000000000000000000e+00 1.000000000000000000e+00\n";

// A 7-Scenes dataset in dir (frames in dir/frames if in_subfolder) with depth images for
// depth_frames and poses for pose_frames.
void writeSevenScenes(const fs::path& dir, const std::vector<std::size_t>& depth_frames,
                      const std::vector<std::size_t>& pose_frames, bool in_subfolder = true) {
  writeText(dir / "camera-intrinsics.txt", kIntrinsics7);
  const fs::path frames = in_subfolder ? dir / "frames" : dir;
  for (const std::size_t n : depth_frames) writeDepthPng(frames / frameName(n, ".depth.png"), n);
  for (const std::size_t n : pose_frames) {
    writeText(frames / frameName(n, ".pose.txt"), matrixText(framePose(n).matrix()));
  }
}

void expectPoseNear(const Transform& actual, const Transform& expected, double tolerance) {
  EXPECT_LT((actual.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), tolerance)
      << "actual\n"
      << actual.matrix() << "\nexpected\n"
      << expected.matrix();
}

// The message of the InputError that fn throws (fails the test if it throws none).
std::string inputErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return {};
}

// ---------------------------------------------------------------- 7-Scenes

TEST(SevenScenesReader, ReadsFramesWithBothDepthAndPoseInFrameOrder) {
  TempDir tmp;
  // Depth for 0, 1, 2, 4, 10, 7; poses for 0..5 and 10: frame 7 has no pose, 3 and 5 no depth.
  writeSevenScenes(tmp.path(), {10, 0, 1, 2, 4, 7}, {0, 1, 2, 3, 4, 5, 10});
  const SevenScenesReader reader(tmp.path());

  const PinholeIntrinsics K = reader.intrinsics();
  EXPECT_EQ(K.width_px, kWidth);
  EXPECT_EQ(K.height_px, kHeight);
  EXPECT_EQ(K.fx_px, 585.0);
  EXPECT_EQ(K.fy_px, 580.0);
  EXPECT_EQ(K.cx_px, 320.0);
  EXPECT_EQ(K.cy_px, 240.0);

  const std::vector<std::size_t> expected_numbers = {0, 1, 2, 4, 10};
  ASSERT_EQ(reader.size(), expected_numbers.size());
  for (std::size_t i = 0; i < reader.size(); ++i) {
    const std::size_t n = expected_numbers[i];
    const RgbdFrame frame = reader.frame(i);
    EXPECT_EQ(frame.index, n);
    EXPECT_EQ(frame.timestamp_s, double(n) / 30.0);
    EXPECT_EQ(frame.depth_path, tmp.path() / "frames" / frameName(n, ".depth.png"));
    expectDepth(frame.depth, n, 1000.0);
    expectPoseNear(frame.T_world_camera, framePose(n), 1e-12);
  }
  EXPECT_THROW((void)reader.frame(reader.size()), std::out_of_range);
}

TEST(SevenScenesReader, ReadsFramesDirectlyInTheFolderWithOptions) {
  TempDir tmp;
  writeSevenScenes(tmp.path(), {3, 5}, {3, 5}, /*in_subfolder=*/false);
  SevenScenesOptions options;
  options.depth_scale = 5000.0;
  options.frame_rate_hz = 15.0;
  const SevenScenesReader reader(tmp.path(), options);
  ASSERT_EQ(reader.size(), 2u);
  const RgbdFrame frame = reader.frame(1);
  EXPECT_EQ(frame.index, 5u);
  EXPECT_EQ(frame.timestamp_s, 5.0 / 15.0);
  EXPECT_EQ(frame.depth_path, tmp.path() / frameName(5, ".depth.png"));
  expectDepth(frame.depth, 5, 5000.0);
}

TEST(SevenScenesReader, ReadsTheRaw65535AsNoMeasurement) {
  TempDir tmp;
  writeSevenScenes(tmp.path(), {}, {0});
  cv::Mat image(kHeight, kWidth, CV_16UC1, cv::Scalar(1500));
  image.at<std::uint16_t>(2, 3) = 65535;
  fs::create_directories(tmp.path() / "frames");
  ASSERT_TRUE(cv::imwrite((tmp.path() / "frames" / frameName(0, ".depth.png")).string(), image));

  const DepthImage depth = SevenScenesReader(tmp.path()).frame(0).depth;
  EXPECT_EQ(depth.at(3, 2), 0.0f);
  EXPECT_EQ(depth.at(4, 2), 1.5f);

  SevenScenesOptions keep_all;
  keep_all.invalid_raw_depth = 0;
  EXPECT_EQ(SevenScenesReader(tmp.path(), keep_all).frame(0).depth.at(3, 2),
            static_cast<float>(65535 / 1000.0));
}

TEST(SevenScenesReader, ReorthonormalisesANearlyOrthonormalRotation) {
  TempDir tmp;
  writeSevenScenes(tmp.path(), {0}, {});
  Eigen::Matrix4d matrix = framePose(0).matrix();
  matrix(0, 0) += 2e-4;  // within the 1e-3 tolerance
  writeText(tmp.path() / "frames" / frameName(0, ".pose.txt"), matrixText(matrix));
  const SevenScenesReader reader(tmp.path());
  const Mat3d R = reader.frame(0).T_world_camera.linear();
  EXPECT_LT((R.transpose() * R - Mat3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  expectPoseNear(reader.frame(0).T_world_camera, framePose(0), 1e-3);
}

TEST(SevenScenesReader, RefusesAMissingIntrinsicsFile) {
  TempDir tmp;
  writeSevenScenes(tmp.path(), {0}, {0});
  fs::remove(tmp.path() / "camera-intrinsics.txt");
  const std::string message = inputErrorOf([&] { (void)SevenScenesReader(tmp.path()); });
  EXPECT_NE(message.find("camera-intrinsics.txt"), std::string::npos) << message;
  EXPECT_NE(message.find("missing"), std::string::npos) << message;
  // The layout is still recognised as 7-Scenes, so the message says what is missing.
  const std::string opened = inputErrorOf([&] { (void)openRgbdDataset(tmp.path()); });
  EXPECT_NE(opened.find("camera-intrinsics.txt"), std::string::npos) << opened;
}

TEST(SevenScenesReader, RefusesAMalformedIntrinsicsFile) {
  TempDir tmp;
  writeSevenScenes(tmp.path(), {0}, {0});
  writeText(tmp.path() / "camera-intrinsics.txt", "585 0 320\n0 585\n0 0 1\n");
  const std::string message = inputErrorOf([&] { (void)SevenScenesReader(tmp.path()); });
  EXPECT_NE(message.find("camera-intrinsics.txt:2"), std::string::npos) << message;
  EXPECT_NE(message.find("'0 585'"), std::string::npos) << message;
}

TEST(SevenScenesReader, RefusesAPoseLineWithThreeNumbers) {
  TempDir tmp;
  writeSevenScenes(tmp.path(), {0, 1}, {0});
  const fs::path pose_file = tmp.path() / "frames" / frameName(1, ".pose.txt");
  writeText(pose_file, "1 0 0 0\n0 1 0\n0 0 1 0\n0 0 0 1\n");
  const std::string message = inputErrorOf([&] { (void)SevenScenesReader(tmp.path()); });
  EXPECT_NE(message.find(pose_file.string() + ":2"), std::string::npos) << message;
  EXPECT_NE(message.find("expected 4 numbers, found 3"), std::string::npos) << message;
}

TEST(SevenScenesReader, RefusesANaNInAPose) {
  TempDir tmp;
  writeSevenScenes(tmp.path(), {0}, {});
  const fs::path pose_file = tmp.path() / "frames" / frameName(0, ".pose.txt");
  writeText(pose_file, "1 0 0 0\n0 1 0 0\n0 0 1 nan\n0 0 0 1\n");
  const std::string message = inputErrorOf([&] { (void)SevenScenesReader(tmp.path()); });
  EXPECT_NE(message.find(pose_file.string() + ":3"), std::string::npos) << message;
  EXPECT_NE(message.find("not finite"), std::string::npos) << message;
}

TEST(SevenScenesReader, RefusesAWordInAPose) {
  TempDir tmp;
  writeSevenScenes(tmp.path(), {0}, {});
  const fs::path pose_file = tmp.path() / "frames" / frameName(0, ".pose.txt");
  writeText(pose_file, "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 zero 1\n");
  const std::string message = inputErrorOf([&] { (void)SevenScenesReader(tmp.path()); });
  EXPECT_NE(message.find(pose_file.string() + ":4"), std::string::npos) << message;
  EXPECT_NE(message.find("'zero'"), std::string::npos) << message;
}

TEST(SevenScenesReader, RefusesANonOrthonormalRotation) {
  TempDir tmp;
  writeSevenScenes(tmp.path(), {0}, {});
  const fs::path pose_file = tmp.path() / "frames" / frameName(0, ".pose.txt");
  writeText(pose_file, "1.1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
  const std::string message = inputErrorOf([&] { (void)SevenScenesReader(tmp.path()); });
  EXPECT_NE(message.find(pose_file.string() + ":1-3"), std::string::npos) << message;
  EXPECT_NE(message.find("not orthonormal"), std::string::npos) << message;
}

TEST(SevenScenesReader, RefusesAReflection) {
  TempDir tmp;
  writeSevenScenes(tmp.path(), {0}, {});
  const fs::path pose_file = tmp.path() / "frames" / frameName(0, ".pose.txt");
  writeText(pose_file, "-1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
  const std::string message = inputErrorOf([&] { (void)SevenScenesReader(tmp.path()); });
  EXPECT_NE(message.find(pose_file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("reflection"), std::string::npos) << message;
}

TEST(SevenScenesReader, RefusesABadLastRowAndMissingOrExtraRows) {
  TempDir tmp;
  writeSevenScenes(tmp.path(), {0}, {});
  const fs::path pose_file = tmp.path() / "frames" / frameName(0, ".pose.txt");

  writeText(pose_file, "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0.5 0 1\n");
  std::string message = inputErrorOf([&] { (void)SevenScenesReader(tmp.path()); });
  EXPECT_NE(message.find(pose_file.string() + ":4"), std::string::npos) << message;
  EXPECT_NE(message.find("0 0 0 1"), std::string::npos) << message;

  writeText(pose_file, "1 0 0 0\n0 1 0 0\n0 0 1 0\n");
  message = inputErrorOf([&] { (void)SevenScenesReader(tmp.path()); });
  EXPECT_NE(message.find(pose_file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("found 3 lines"), std::string::npos) << message;

  writeText(pose_file, "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n1 2 3 4\n");
  message = inputErrorOf([&] { (void)SevenScenesReader(tmp.path()); });
  EXPECT_NE(message.find(pose_file.string() + ":5"), std::string::npos) << message;
}

TEST(SevenScenesReader, RefusesAnEightBitDepthImage) {
  TempDir tmp;
  writeSevenScenes(tmp.path(), {0, 1}, {0, 1});
  const fs::path bad = tmp.path() / "frames" / frameName(1, ".depth.png");
  write8BitPng(bad);
  const SevenScenesReader reader(tmp.path());
  ASSERT_EQ(reader.size(), 2u);
  const std::string message = inputErrorOf([&] { (void)reader.frame(1); });
  EXPECT_NE(message.find(bad.string()), std::string::npos) << message;
  EXPECT_NE(message.find("8-bit"), std::string::npos) << message;
  EXPECT_NE(message.find("expected 16-bit single channel"), std::string::npos) << message;

  // As the first frame it is refused when the dataset is opened.
  fs::remove(tmp.path() / "frames" / frameName(0, ".depth.png"));
  const std::string opened = inputErrorOf([&] { (void)SevenScenesReader(tmp.path()); });
  EXPECT_NE(opened.find(bad.string()), std::string::npos) << opened;
}

TEST(SevenScenesReader, RefusesADepthImageOfAnotherSize) {
  TempDir tmp;
  writeSevenScenes(tmp.path(), {0, 1, 2}, {0, 1, 2});
  const fs::path bad = tmp.path() / "frames" / frameName(2, ".depth.png");
  writeDepthPng(bad, 2, kWidth - 1, kHeight);
  const SevenScenesReader reader(tmp.path());
  EXPECT_NO_THROW((void)reader.frame(1));
  const std::string message = inputErrorOf([&] { (void)reader.frame(2); });
  EXPECT_NE(message.find(bad.string()), std::string::npos) << message;
  EXPECT_NE(message.find("is 7x6 pixels; expected 8x6"), std::string::npos) << message;
}

TEST(SevenScenesReader, RefusesADatasetWithNoFrameHavingBothDepthAndPose) {
  TempDir tmp;
  writeSevenScenes(tmp.path(), {0, 2}, {1, 3});
  const std::string message = inputErrorOf([&] { (void)SevenScenesReader(tmp.path()); });
  EXPECT_NE(message.find(tmp.path().string()), std::string::npos) << message;
  EXPECT_NE(message.find("no frame has both"), std::string::npos) << message;
}

TEST(SevenScenesReader, RefusesInvalidOptions) {
  TempDir tmp;
  writeSevenScenes(tmp.path(), {0}, {0});
  SevenScenesOptions options;
  options.depth_scale = 0.0;
  std::string problem;
  EXPECT_FALSE(options.isValid(&problem));
  EXPECT_NE(problem.find("depth_scale"), std::string::npos);
  EXPECT_THROW((void)SevenScenesReader(tmp.path(), options), InputError);
}

// ---------------------------------------------------------------- TUM RGB-D

// A TUM ground-truth line for framePose(n) at time t.
std::string groundTruthLine(const std::string& t, std::size_t n) {
  const Transform T = framePose(n);
  const Eigen::Quaterniond q(T.linear());
  std::ostringstream out;
  out << t << std::setprecision(17) << " " << T.translation().x() << " " << T.translation().y()
      << " " << T.translation().z() << " " << q.x() << " " << q.y() << " " << q.z() << " " << q.w()
      << "\n";
  return out.str();
}

const std::string kGroundTruth =
    "# ground truth trajectory\n"
    "# timestamp tx ty tz qx qy qz qw\n" +
    groundTruthLine("1305031102.000", 0) + groundTruthLine("1305031102.010", 1) +
    groundTruthLine("1305031102.030", 3) +  // out of order: the reader sorts by time
    groundTruthLine("1305031102.020", 2) + "\n" + groundTruthLine("1305031102.040", 4);

// depth.txt lines: entry 0 at .004 (nearest pose 0), entry 1 at .017 (pose 2), entry 2 at .5
// (no pose within 0.02 s), entry 3 at .041 (pose 4), entry 4 at .0245 (pose 2, 3 at .0055).
const std::string kDepthList =
    "# depth maps\n"
    "# timestamp filename\n"
    "1305031102.004 depth/a.png\n"
    "1305031102.017 depth/b.png\n"
    "\n"
    "1305031102.500 depth/c.png\n"
    "1305031102.041 depth/d.png\n"
    "1305031102.0245 depth/e.png\n";

void writeTum(const fs::path& dir, bool with_intrinsics = true) {
  writeText(dir / "depth.txt", kDepthList);
  writeText(dir / "groundtruth.txt", kGroundTruth);
  if (with_intrinsics) {
    writeText(dir / "camera-intrinsics.txt", "517.3 0 318.6\n0 516.5 255.3\n0 0 1\n");
  }
  const char* names[] = {"a", "b", "c", "d", "e"};
  for (std::size_t n = 0; n < 5; ++n) {
    writeDepthPng(dir / "depth" / (std::string(names[n]) + ".png"), n);
  }
}

TEST(TumReader, AssociatesEachDepthImageWithTheNearestPose) {
  TempDir tmp;
  writeTum(tmp.path());
  const TumReader reader(tmp.path());

  const PinholeIntrinsics K = reader.intrinsics();
  EXPECT_EQ(K.width_px, kWidth);
  EXPECT_EQ(K.height_px, kHeight);
  EXPECT_EQ(K.fx_px, 517.3);
  EXPECT_EQ(K.fy_px, 516.5);
  EXPECT_EQ(K.cx_px, 318.6);
  EXPECT_EQ(K.cy_px, 255.3);

  struct Expected {
    std::size_t index;
    double timestamp_s;
    std::size_t pose;
    const char* name;
  };
  const std::vector<Expected> expected = {{0, 1305031102.004, 0, "a.png"},
                                          {1, 1305031102.017, 2, "b.png"},
                                          {3, 1305031102.041, 4, "d.png"},
                                          {4, 1305031102.0245, 2, "e.png"}};
  ASSERT_EQ(reader.size(), expected.size());
  EXPECT_EQ(reader.skippedFrameCount(), 1u);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const RgbdFrame frame = reader.frame(i);
    EXPECT_EQ(frame.index, expected[i].index);
    EXPECT_EQ(frame.timestamp_s, expected[i].timestamp_s);
    EXPECT_EQ(frame.depth_path, tmp.path() / "depth" / expected[i].name);
    expectDepth(frame.depth, expected[i].index, 5000.0);
    expectPoseNear(frame.T_world_camera, framePose(expected[i].pose), 1e-12);
  }
  EXPECT_THROW((void)reader.frame(4), std::out_of_range);

  // openRgbdDataset detects the layout.
  const auto sequence = openRgbdDataset(tmp.path());
  ASSERT_NE(sequence, nullptr);
  EXPECT_EQ(sequence->size(), expected.size());
  EXPECT_EQ(sequence->frame(2).index, 3u);
}

TEST(TumReader, MaxTimeDifferenceSkipsFramesFartherFromAnyPose) {
  TempDir tmp;
  writeTum(tmp.path());
  TumOptions options;
  options.max_time_difference_s = 0.0035;  // keeps .017 (0.003 s) and .041 (0.001 s) only
  const TumReader reader(tmp.path(), options);
  ASSERT_EQ(reader.size(), 2u);
  EXPECT_EQ(reader.skippedFrameCount(), 3u);
  EXPECT_EQ(reader.frame(0).index, 1u);
  EXPECT_EQ(reader.frame(1).index, 3u);

  options.max_time_difference_s = 0.0005;
  const std::string message = inputErrorOf([&] { (void)TumReader(tmp.path(), options); });
  EXPECT_NE(message.find("none of the 5 depth images"), std::string::npos) << message;
}

TEST(TumReader, UsesTheDefaultIntrinsicsWithoutAnIntrinsicsFile) {
  TempDir tmp;
  writeText(tmp.path() / "depth.txt", "1.0 depth/0.png\n2.0 depth/1.png\n");
  writeText(tmp.path() / "groundtruth.txt", "1.01 0 0 0 0 0 0 1\n2.0 1 2 3 0 0 0 1\n");
  cv::Mat image(480, 640, CV_16UC1, cv::Scalar(5000));
  image.at<std::uint16_t>(10, 20) = 12345;
  image.at<std::uint16_t>(11, 20) = 0;
  fs::create_directories(tmp.path() / "depth");
  ASSERT_TRUE(cv::imwrite((tmp.path() / "depth" / "0.png").string(), image));
  ASSERT_TRUE(cv::imwrite((tmp.path() / "depth" / "1.png").string(), image));

  const TumReader reader(tmp.path());
  const PinholeIntrinsics K = reader.intrinsics();
  EXPECT_EQ(K.width_px, 640);
  EXPECT_EQ(K.height_px, 480);
  EXPECT_EQ(K.fx_px, 525.0);
  EXPECT_EQ(K.fy_px, 525.0);
  EXPECT_EQ(K.cx_px, 319.5);
  EXPECT_EQ(K.cy_px, 239.5);
  ASSERT_EQ(reader.size(), 2u);
  const RgbdFrame frame = reader.frame(1);
  EXPECT_EQ(frame.depth.at(0, 0), 1.0f);
  EXPECT_EQ(frame.depth.at(20, 10), static_cast<float>(12345 / 5000.0));
  EXPECT_EQ(frame.depth.at(20, 11), 0.0f);
  EXPECT_EQ(frame.T_world_camera.translation(), Vec3d(1.0, 2.0, 3.0));
  EXPECT_EQ(Mat3d(frame.T_world_camera.linear()), Mat3d::Identity());
}

TEST(TumReader, RefusesImagesNotOfTheDefaultSize) {
  TempDir tmp;
  writeTum(tmp.path(), /*with_intrinsics=*/false);
  const std::string message = inputErrorOf([&] { (void)TumReader(tmp.path()); });
  EXPECT_NE(message.find((tmp.path() / "depth" / "a.png").string()), std::string::npos) << message;
  EXPECT_NE(message.find("expected 640x480"), std::string::npos) << message;
}

TEST(TumReader, RefusesMalformedDepthListLines) {
  TempDir tmp;
  writeTum(tmp.path());
  const fs::path file = tmp.path() / "depth.txt";

  writeText(file, "# comment\n1305031102.004 depth/a.png\n1305031102.017 depth/b.png extra\n");
  std::string message = inputErrorOf([&] { (void)TumReader(tmp.path()); });
  EXPECT_NE(message.find(file.string() + ":3"), std::string::npos) << message;
  EXPECT_NE(message.find("'1305031102.017 depth/b.png extra'"), std::string::npos) << message;

  writeText(file, "1305031102.004 depth/a.png\nsoon depth/b.png\n");
  message = inputErrorOf([&] { (void)TumReader(tmp.path()); });
  EXPECT_NE(message.find(file.string() + ":2"), std::string::npos) << message;
  EXPECT_NE(message.find("timestamp is not a number: 'soon'"), std::string::npos) << message;

  writeText(file, "1305031102.004 depth/missing.png\n");
  message = inputErrorOf([&] { (void)TumReader(tmp.path()); });
  EXPECT_NE(message.find(file.string() + ":1"), std::string::npos) << message;
  EXPECT_NE(message.find("missing.png does not exist"), std::string::npos) << message;

  writeText(file, "# only a comment\n");
  message = inputErrorOf([&] { (void)TumReader(tmp.path()); });
  EXPECT_NE(message.find("lists no depth image"), std::string::npos) << message;
}

TEST(TumReader, RefusesMalformedGroundTruthLines) {
  TempDir tmp;
  writeTum(tmp.path());
  const fs::path file = tmp.path() / "groundtruth.txt";

  writeText(file, "# header\n1305031102.0 1 2 3 0 0 0 1\n1305031102.01 1 2 3 0 0 1\n");
  std::string message = inputErrorOf([&] { (void)TumReader(tmp.path()); });
  EXPECT_NE(message.find(file.string() + ":3"), std::string::npos) << message;
  EXPECT_NE(message.find("found 7 fields: '1305031102.01 1 2 3 0 0 1'"), std::string::npos)
      << message;

  writeText(file, "1305031102.0 1 2 inf 0 0 0 1\n");
  message = inputErrorOf([&] { (void)TumReader(tmp.path()); });
  EXPECT_NE(message.find(file.string() + ":1"), std::string::npos) << message;
  EXPECT_NE(message.find("not finite"), std::string::npos) << message;

  writeText(file, "1305031102.0 1 2 3 0 0 0.5 1\n");
  message = inputErrorOf([&] { (void)TumReader(tmp.path()); });
  EXPECT_NE(message.find(file.string() + ":1"), std::string::npos) << message;
  EXPECT_NE(message.find("quaternion norm"), std::string::npos) << message;

  fs::remove(file);
  message = inputErrorOf([&] { (void)TumReader(tmp.path()); });
  EXPECT_NE(message.find(file.string() + " is missing"), std::string::npos) << message;
}

// ---------------------------------------------------------------- layout detection, helpers

TEST(OpenRgbdDataset, DetectsSevenScenes) {
  TempDir tmp;
  writeSevenScenes(tmp.path(), {0, 2}, {0, 1, 2});
  const auto sequence = openRgbdDataset(tmp.path());
  ASSERT_NE(sequence, nullptr);
  EXPECT_NE(dynamic_cast<const SevenScenesReader*>(sequence.get()), nullptr);
  ASSERT_EQ(sequence->size(), 2u);
  EXPECT_EQ(sequence->frame(1).index, 2u);
  EXPECT_EQ(sequence->intrinsics().fx_px, 585.0);
}

TEST(OpenRgbdDataset, RefusesAnUnknownLayoutNamingTheFolder) {
  TempDir tmp;
  writeText(tmp.path() / "notes.txt", "nothing here\n");
  writeDepthPng(tmp.path() / "TUM_depth.png", 0);
  std::string message = inputErrorOf([&] { (void)openRgbdDataset(tmp.path()); });
  EXPECT_NE(message.find(tmp.path().string()), std::string::npos) << message;
  EXPECT_NE(message.find("no known layout"), std::string::npos) << message;

  message = inputErrorOf([&] { (void)openRgbdDataset(tmp.path() / "absent"); });
  EXPECT_NE(message.find((tmp.path() / "absent").string()), std::string::npos) << message;
}

TEST(RgbdDatasetHelpers, ParseNumber) {
  const fs::path file = "f.txt";
  EXPECT_EQ(detail::parseNumber("1.5", file, 1, "x"), 1.5);
  EXPECT_EQ(detail::parseNumber("+1.5e2", file, 1, "x"), 150.0);
  EXPECT_EQ(detail::parseNumber("-0.25", file, 1, "x"), -0.25);
  EXPECT_TRUE(std::isnan(detail::parseNumber("nan", file, 1, "x")));
  for (const char* bad : {"", "+", "+-1", "1.5x", "x", "1,5"}) {
    const std::string message =
        inputErrorOf([&] { (void)detail::parseNumber(bad, file, 7, "entry"); });
    EXPECT_NE(message.find("f.txt:7: entry is not a number: '" + std::string(bad) + "'"),
              std::string::npos)
        << message;
  }
  const auto fields = detail::splitFields("  a\tbb  c\r");
  ASSERT_EQ(fields.size(), 3u);
  EXPECT_EQ(fields[0], "a");
  EXPECT_EQ(fields[1], "bb");
  EXPECT_EQ(fields[2], "c");
  EXPECT_TRUE(detail::isBlankOrComment("  # x"));
  EXPECT_TRUE(detail::isBlankOrComment(" \r"));
  EXPECT_FALSE(detail::isBlankOrComment("1 # x"));
}

}  // namespace
}  // namespace hobos::io
