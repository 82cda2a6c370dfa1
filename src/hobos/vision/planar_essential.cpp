#include "hobos/vision/planar_essential.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>

#include "hobos/core/error.h"

namespace hobos::vision {
namespace {

Vec3d homogeneous(const Eigen::Vector2d& x) { return Vec3d(x.x(), x.y(), 1.0); }

Mat3d rotationAboutY(double theta_rad) {
  const double c = std::cos(theta_rad), s = std::sin(theta_rad);
  Mat3d R;
  R << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return R;
}

// The four entries (e12, e21, e23, e32) of Eq. (6) minimizing sum (x_2^T E x_1)^2 with unit
// norm: Eq. (5) with x = (u, v, 1) reads e12 u2 v1 + e21 v2 u1 + e23 v2 + e32 v1 = 0.
Eigen::Vector4d leastSquaresPlanarEntries(std::span<const NormalizedCorrespondence> points) {
  Eigen::Matrix<double, Eigen::Dynamic, 4> M(Eigen::Index(points.size()), 4);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector2d& x1 = points[k].first;
    const Eigen::Vector2d& x2 = points[k].second;
    M.row(Eigen::Index(k)) << x2.x() * x1.y(), x2.y() * x1.x(), x2.y(), x1.y();
  }
  // The right singular vector of the smallest singular value; 4 x 4 normal matrix, so the SVD
  // is cheap however many points there are.
  const Eigen::Matrix4d normal = M.transpose() * M;
  Eigen::JacobiSVD<Eigen::Matrix4d> svd(normal, Eigen::ComputeFullV);
  return svd.matrixV().col(3);
}

Mat3d planarEssential(const Eigen::Vector4d& e) {
  Mat3d E = Mat3d::Zero();
  E(0, 1) = e(0);
  E(1, 0) = e(1);
  E(1, 2) = e(2);
  E(2, 1) = e(3);
  return E;
}

// Depths (lambda_1, lambda_2) with lambda_2 x_2 = lambda_1 R x_1 + t, by least squares.
Eigen::Vector2d triangulateDepths(const Mat3d& R, const Vec3d& t,
                                  const NormalizedCorrespondence& c) {
  Eigen::Matrix<double, 3, 2> A;
  A.col(0) = R * homogeneous(c.first);
  A.col(1) = -homogeneous(c.second);
  return A.colPivHouseholderQr().solve(-t);
}

int countPointsInFront(const Mat3d& R, const Vec3d& t,
                       std::span<const NormalizedCorrespondence> points) {
  int count = 0;
  for (const NormalizedCorrespondence& c : points) {
    const Eigen::Vector2d depth = triangulateDepths(R, t, c);
    if (depth(0) > 0.0 && depth(1) > 0.0) ++count;
  }
  return count;
}

// Rotation-only fit about y: maximizes sum_k (R_y(theta) b1_k) . b2_k over unit bearings,
// theta = atan2(sum (z1 x2 - x1 z2), sum (x1 x2 + z1 z2)).
double rotationOnlyTheta(std::span<const NormalizedCorrespondence> points) {
  double a = 0.0, b = 0.0;
  for (const NormalizedCorrespondence& c : points) {
    const Vec3d b1 = homogeneous(c.first).normalized(), b2 = homogeneous(c.second).normalized();
    a += b1.x() * b2.x() + b1.z() * b2.z();
    b += b1.z() * b2.x() - b1.x() * b2.z();
  }
  return std::atan2(b, a);
}

double medianParallax(double theta_rad, std::span<const NormalizedCorrespondence> points) {
  const Mat3d R = rotationAboutY(theta_rad);
  std::vector<double> angles;
  angles.reserve(points.size());
  for (const NormalizedCorrespondence& c : points) {
    const Vec3d r1 = (R * homogeneous(c.first)).normalized();
    const Vec3d b2 = homogeneous(c.second).normalized();
    angles.push_back(std::atan2(r1.cross(b2).norm(), r1.dot(b2)));
  }
  std::nth_element(angles.begin(), angles.begin() + std::ptrdiff_t(angles.size() / 2),
                   angles.end());
  return angles[angles.size() / 2];
}

Mat3d essentialOf(double theta_rad, double direction_rad) {
  const Vec3d t(std::sin(direction_rad), 0.0, std::cos(direction_rad));
  Mat3d t_hat;
  t_hat << 0.0, -t.z(), t.y(), t.z(), 0.0, -t.x(), -t.y(), t.x(), 0.0;
  return t_hat * rotationAboutY(theta_rad);
}

// Signed Sampson residuals of Eq. (5) for E(theta, direction).
Eigen::VectorXd sampsonResiduals(double theta_rad, double direction_rad,
                                 std::span<const NormalizedCorrespondence> points) {
  const Mat3d E = essentialOf(theta_rad, direction_rad);
  Eigen::VectorXd r(Eigen::Index(points.size()));
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Vec3d x1 = homogeneous(points[k].first), x2 = homogeneous(points[k].second);
    const Vec3d Ex1 = E * x1, Etx2 = E.transpose() * x2;
    const double g = std::sqrt(Ex1.x() * Ex1.x() + Ex1.y() * Ex1.y() + Etx2.x() * Etx2.x() +
                               Etx2.y() * Etx2.y());
    r(Eigen::Index(k)) = g > 0.0 ? x2.dot(Ex1) / g : 0.0;
  }
  return r;
}

// Levenberg-Marquardt over the two parameters of planar motion (theta and the direction of t
// in the x-z plane), minimizing the summed squared Sampson distances; numeric derivatives.
void refineBySampson(std::span<const NormalizedCorrespondence> points, double* theta_rad,
                     double* direction_rad) {
  double lambda = 1e-3;
  Eigen::VectorXd r = sampsonResiduals(*theta_rad, *direction_rad, points);
  double cost = r.squaredNorm();
  constexpr double kStep = 1e-7;
  for (int iteration = 0; iteration < 30; ++iteration) {
    Eigen::MatrixXd J(r.size(), 2);
    J.col(0) = (sampsonResiduals(*theta_rad + kStep, *direction_rad, points) -
                sampsonResiduals(*theta_rad - kStep, *direction_rad, points)) /
               (2.0 * kStep);
    J.col(1) = (sampsonResiduals(*theta_rad, *direction_rad + kStep, points) -
                sampsonResiduals(*theta_rad, *direction_rad - kStep, points)) /
               (2.0 * kStep);
    const Eigen::Matrix2d JtJ = J.transpose() * J;
    const Eigen::Vector2d Jtr = J.transpose() * r;
    bool improved = false;
    while (lambda < 1e8) {
      Eigen::Matrix2d damped = JtJ;
      damped.diagonal() *= 1.0 + lambda;
      const Eigen::Vector2d step = -damped.ldlt().solve(Jtr);
      const Eigen::VectorXd r_new =
          sampsonResiduals(*theta_rad + step(0), *direction_rad + step(1), points);
      if (step.allFinite() && r_new.squaredNorm() < cost) {
        *theta_rad += step(0);
        *direction_rad += step(1);
        r = r_new;
        const double old_cost = cost;
        cost = r.squaredNorm();
        lambda = std::max(lambda * 0.3, 1e-9);
        improved = old_cost - cost > 1e-12 * old_cost;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) break;
  }
}

void checkInput(std::span<const NormalizedCorrespondence> points) {
  if (points.size() < 4)
    throw InputError("estimatePlanarMotion: " + std::to_string(points.size()) +
                     " correspondences; the planar essential matrix needs at least 4");
  for (std::size_t k = 0; k < points.size(); ++k)
    if (!points[k].first.allFinite() || !points[k].second.allFinite())
      throw InputError("estimatePlanarMotion: correspondence " + std::to_string(k) +
                       " is not finite");
}

}  // namespace

Eigen::Vector2d normalizedImagePoint(const PinholeIntrinsics& intrinsics, double u_px,
                                     double v_px) {
  return {(u_px - intrinsics.cx_px) / intrinsics.fx_px,
          (v_px - intrinsics.cy_px) / intrinsics.fy_px};
}

bool PlanarMotionConfig::isValid(std::string* error) const {
  if (!(min_parallax_rad >= 0.0)) {
    if (error) *error = "PlanarMotionConfig: min_parallax_rad must be >= 0";
    return false;
  }
  return true;
}

bool PlanarRansacConfig::isValid(std::string* error) const {
  auto fail = [&](const char* message) {
    if (error) *error = message;
    return false;
  };
  if (iterations < 1) return fail("PlanarRansacConfig: iterations must be >= 1");
  if (!(inlier_threshold > 0.0)) return fail("PlanarRansacConfig: inlier_threshold must be > 0");
  if (min_inliers < 4) return fail("PlanarRansacConfig: min_inliers must be >= 4");
  return motion.isValid(error);
}

double sampsonDistance(const Mat3d& E, const NormalizedCorrespondence& c) {
  const Vec3d x1 = homogeneous(c.first), x2 = homogeneous(c.second);
  const Vec3d Ex1 = E * x1, Etx2 = E.transpose() * x2;
  const double residual = x2.dot(Ex1);
  const double gradient_sq =
      Ex1.x() * Ex1.x() + Ex1.y() * Ex1.y() + Etx2.x() * Etx2.x() + Etx2.y() * Etx2.y();
  if (!(gradient_sq > 0.0)) return std::abs(residual) > 0.0 ? INFINITY : 0.0;
  return std::abs(residual) / std::sqrt(gradient_sq);
}

PlanarMotion estimatePlanarMotion(std::span<const NormalizedCorrespondence> points,
                                  const PlanarMotionConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw InputError(error);
  checkInput(points);
  PlanarMotion motion;
  motion.point_count = int(points.size());

  // Degeneracy first: if the best rotation about y leaves no image motion, Eq. (5) holds for
  // every translation and t cannot be recovered.
  const double theta_rotation_only = rotationOnlyTheta(points);
  motion.median_parallax_rad = medianParallax(theta_rotation_only, points);
  if (motion.median_parallax_rad < config.min_parallax_rad) {
    motion.translation_observable = false;
    motion.theta_rad = theta_rotation_only;
    motion.R_second_first = rotationAboutY(theta_rotation_only);
    return motion;
  }

  // Eq. (5) by least squares over the four entries of Eq. (6).
  const Eigen::Vector4d e = leastSquaresPlanarEntries(points);
  const double e12 = e(0), e21 = e(1), e23 = e(2), e32 = e(3);
  // Eq. (6): e12 = -t_z, e32 = t_x (up to one common scale and sign).
  const double t_x = e32, t_z = -e12;
  const double t_norm_sq = t_x * t_x + t_z * t_z;
  if (!(t_norm_sq > 1e-12)) {
    // The least-squares E has no translation part (e.g. the motion was vertical, not planar):
    // no planar translation explains the data. Flagged like the no-parallax case.
    motion.translation_observable = false;
    motion.theta_rad = theta_rotation_only;
    motion.R_second_first = rotationAboutY(theta_rotation_only);
    return motion;
  }
  // Eq. (6): [e21; e23] = [t_z, t_x; -t_x, t_z] [cos; sin] for the same scale, so
  // [cos; sin] = [t_z, -t_x; t_x, t_z] [e21; e23] / (t_x^2 + t_z^2), then made unit (noise).
  const double c = (t_z * e21 - t_x * e23) / t_norm_sq;
  const double s = (t_x * e21 + t_z * e23) / t_norm_sq;
  double theta = std::atan2(s, c);
  double direction = std::atan2(t_x, t_z);
  // Not in the paper (config.refine_by_sampson): the two motion parameters refined by the
  // Sampson distance, the first-order geometric error, instead of Eq. (5)'s algebraic one.
  if (config.refine_by_sampson) refineBySampson(points, &theta, &direction);
  theta = std::remainder(theta, 2.0 * M_PI);
  const Mat3d R = rotationAboutY(theta);
  const Vec3d t_unit(std::sin(direction), 0.0, std::cos(direction));
  // The twisted pair: a rotation by pi about t gives the same E up to sign.
  const Mat3d R_twisted = (2.0 * t_unit * t_unit.transpose() - Mat3d::Identity()) * R;

  // The four solutions, ranked by the positive depth constraint.
  const std::array<std::pair<Mat3d, bool>, 2> rotations{{{R, false}, {R_twisted, true}}};
  int k = 0;
  for (const auto& [rotation, twisted] : rotations)
    for (const double sign : {1.0, -1.0}) {
      PlanarMotionCandidate& candidate = motion.candidates[std::size_t(k++)];
      candidate.R_second_first = rotation;
      candidate.t_second_first_unit = sign * t_unit;
      candidate.twisted = twisted;
      candidate.points_in_front = countPointsInFront(rotation, sign * t_unit, points);
    }
  motion.chosen_candidate = 0;
  for (int i = 1; i < 4; ++i)
    if (motion.candidates[std::size_t(i)].points_in_front >
        motion.candidates[std::size_t(motion.chosen_candidate)].points_in_front)
      motion.chosen_candidate = i;
  const PlanarMotionCandidate& chosen = motion.candidates[std::size_t(motion.chosen_candidate)];
  motion.R_second_first = chosen.R_second_first;
  motion.t_second_first_unit = chosen.t_second_first_unit;
  motion.points_in_front = chosen.points_in_front;
  motion.theta_rad = theta;  // the planar rotation; a twisted winner is not a planar motion
  // E = T^ R of the chosen solution, unit norm.
  Mat3d t_hat;
  const Vec3d& t = motion.t_second_first_unit;
  t_hat << 0.0, -t.z(), t.y(), t.z(), 0.0, -t.x(), -t.y(), t.x(), 0.0;
  motion.E = (t_hat * motion.R_second_first).normalized();

  double sum_sq = 0.0;
  for (const NormalizedCorrespondence& p : points) {
    const double d = sampsonDistance(motion.E, p);
    sum_sq += d * d;
  }
  motion.rms_sampson_distance = std::sqrt(sum_sq / double(points.size()));
  return motion;
}

PlanarRansacResult estimatePlanarMotionRansac(std::span<const NormalizedCorrespondence> points,
                                              const PlanarRansacConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw InputError(error);
  checkInput(points);
  PlanarRansacResult result;
  result.inliers.assign(points.size(), 0);

  std::mt19937_64 rng(config.seed);
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  std::vector<NormalizedCorrespondence> sample(4);
  std::vector<std::uint8_t> inliers(points.size());
  int best_count = -1;
  for (int iteration = 0; iteration < config.iterations; ++iteration) {
    std::array<std::size_t, 4> index{};
    for (int i = 0; i < 4; ++i) {
      bool repeated = true;
      while (repeated) {
        index[std::size_t(i)] = pick(rng);
        repeated =
            std::find(index.begin(), index.begin() + i, index[std::size_t(i)]) != index.begin() + i;
      }
      sample[std::size_t(i)] = points[index[std::size_t(i)]];
    }
    const Mat3d E = planarEssential(leastSquaresPlanarEntries(sample));
    int count = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      inliers[k] = sampsonDistance(E, points[k]) < config.inlier_threshold ? 1 : 0;
      count += inliers[k];
    }
    if (count > best_count) {
      best_count = count;
      result.inliers = inliers;
    }
  }
  result.inlier_count = best_count;
  if (best_count < config.min_inliers) return result;

  std::vector<NormalizedCorrespondence> inlier_points;
  for (std::size_t k = 0; k < points.size(); ++k)
    if (result.inliers[k]) inlier_points.push_back(points[k]);
  result.motion = estimatePlanarMotion(inlier_points, config.motion);
  result.found = true;
  return result;
}

}  // namespace hobos::vision
