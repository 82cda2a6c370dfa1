#pragma once
// The robot's offset from a matched view by the essential matrix of planar motion (HOBOS
// paper, "Structure From Motion", Eqs. 5-6, after Ma et al. 2003):
//   (5) x_2^T T^ R x_1 = x_2^T E x_1 = 0,
//   (6) E = [0, -t_z, 0; t_z cos(theta) + t_x sin(theta), 0, t_z sin(theta) - t_x cos(theta);
//            0, t_x, 0]   for planar motion (t_y = 0).
// (The paper's Eq. 6 prints e21 as t_z cos(theta); T^ R_y(theta) gives the t_x sin(theta)
// term too, as written here.)
//
// Frames: OpenCV camera frames, x right, y down, z forward. The first camera is the matched
// view, the second the current one; a point X_first in the first camera's frame is
//   X_second = R_second_first X_first + t_second_first,   R_second_first = R_y(theta),
// R_y(theta) = [cos, 0, sin; 0, 1, 0; -sin, 0, cos]: planar motion is a rotation about the
// camera's y axis (vertical when the camera is level, as on a ground robot) and t_y = 0.
// Because y points down, theta > 0 is a turn to the LEFT (counter-clockwise seen from above):
// the second camera's optical axis is (-sin(theta), 0, cos(theta)) in the first camera's
// frame. x_1 and x_2 are normalized image coordinates of a calibrated camera,
// ((u - c_x) / f_x, (v - c_y) / f_y).
//
// The four-entry matrix is the least-squares solution of Eq. (5) over all correspondences
// (at least four), optionally refined by the Sampson distance (PlanarMotionConfig). Its four
// decompositions (R_y(theta), +-t) and the "twisted pair" (R_t(pi) R_y(theta), +-t) are ranked by
// the positive depth constraint: the one that puts the most points in front of both cameras is
// chosen. The twisted pair flips the y axis, so it is never a ground robot's motion; it is kept as
// the paper's fourth candidate.
//
// Degenerate data: when the rotation alone explains the image motion (no translation, or all
// points far away), translation is not observable: the result is flagged, theta comes from a
// rotation-only fit and t is zero.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hobos/core/camera.h"
#include "hobos/core/types.h"

namespace hobos::vision {

// One point seen in both views, in normalized image coordinates.
struct NormalizedCorrespondence {
  Eigen::Vector2d first = Eigen::Vector2d::Zero();
  Eigen::Vector2d second = Eigen::Vector2d::Zero();
};

// ((u - c_x) / f_x, (v - c_y) / f_y).
[[nodiscard]] Eigen::Vector2d normalizedImagePoint(const PinholeIntrinsics& intrinsics, double u_px,
                                                   double v_px);

struct PlanarMotionCandidate {
  Mat3d R_second_first = Mat3d::Identity();
  Vec3d t_second_first_unit = Vec3d::Zero();
  bool twisted = false;     // the twisted pair R_t(pi) R_y(theta): not a planar rotation
  int points_in_front = 0;  // positive depth in both cameras
};

struct PlanarMotion {
  Mat3d E = Mat3d::Zero();  // Eq. (6), unit Frobenius norm, sign of the chosen candidate
  double theta_rad = 0.0;   // R_second_first = R_y(theta_rad); > 0: turned left
  Mat3d R_second_first = Mat3d::Identity();
  Vec3d t_second_first_unit = Vec3d::Zero();  // (t_x, 0, t_z), unit; zero if not observable
  bool translation_observable = true;
  std::array<PlanarMotionCandidate, 4> candidates{};  // filled if translation_observable
  int chosen_candidate = -1;
  int points_in_front = 0;  // of the chosen candidate
  int point_count = 0;
  double median_parallax_rad = 0.0;  // image motion left after removing the rotation
  // Normalized image units, over all points. A motion that is not planar shows here (and in
  // few points in front), far above the image noise.
  double rms_sampson_distance = 0.0;

  // The second camera's centre in the first camera's frame, up to scale (unit; zero if the
  // translation is not observable): -R^T t. Its x (right) and z (forward) are the robot's
  // offset on the floor from the matched view.
  [[nodiscard]] Vec3d secondCentreDirectionInFirst() const {
    return -(R_second_first.transpose() * t_second_first_unit);
  }
};

struct PlanarMotionConfig {
  // Translation counts as not observable when the median image motion left after the best
  // rotation-only fit is below this (radians of bearing; 0.002 is 1.2 px at f = 585 px).
  double min_parallax_rad = 0.002;
  // Refine theta and the direction of t by minimizing the Sampson distance from the least
  // squares solution (not in the paper; false gives the paper's least squares alone).
  bool refine_by_sampson = true;

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

// Eqs. (5)-(6) over all correspondences. Throws InputError for fewer than 4 correspondences,
// non-finite coordinates or an invalid config.
[[nodiscard]] PlanarMotion estimatePlanarMotion(
    std::span<const NormalizedCorrespondence> correspondences,
    const PlanarMotionConfig& config = {});

// Sampson distance of a correspondence to the epipolar constraint x_2^T E x_1 = 0 (normalized
// image units).
[[nodiscard]] double sampsonDistance(const Mat3d& E, const NormalizedCorrespondence& c);

// Robust version (not in the paper): RANSAC over 4-point samples of Eq. (5), inliers by
// Sampson distance, then estimatePlanarMotion on the inliers of the best sample.
struct PlanarRansacConfig {
  int iterations = 500;
  double inlier_threshold = 0.003;  // Sampson distance, normalized units (~1.8 px at 585 px)
  int min_inliers = 8;
  std::uint64_t seed = 0;
  PlanarMotionConfig motion;

  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

struct PlanarRansacResult {
  bool found = false;  // at least min_inliers inliers
  PlanarMotion motion;
  std::vector<std::uint8_t> inliers;  // one per correspondence
  int inlier_count = 0;
};

// Throws InputError as estimatePlanarMotion does.
[[nodiscard]] PlanarRansacResult estimatePlanarMotionRansac(
    std::span<const NormalizedCorrespondence> correspondences,
    const PlanarRansacConfig& config = {});

}  // namespace hobos::vision
