#include "hobos/align/icp.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <nanoflann.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hobos::align {
namespace {

using Vec6d = Eigen::Matrix<double, 6, 1>;
using Mat6d = Eigen::Matrix<double, 6, 6>;

constexpr double kPi = 3.14159265358979323846;
constexpr std::uint32_t kNoMatch = std::numeric_limits<std::uint32_t>::max();

// nanoflann's view of the target points.
struct CloudAdaptor {
  const std::vector<Vec3d>* points = nullptr;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return points->size(); }
  [[nodiscard]] double kdtree_get_pt(std::size_t index, std::size_t dim) const {
    return (*points)[index][static_cast<Eigen::Index>(dim)];
  }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox& /*box*/) const {
    return false;  // let nanoflann compute it
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>,
                                        CloudAdaptor, 3, std::uint32_t>;

// A nanoflann result set holding the single nearest point within a radius: the radius prunes
// the search from the start, as the worst distance of a full set would.
class NearestWithin {
 public:
  using DistanceType = double;
  using IndexType = std::uint32_t;
  explicit NearestWithin(double radius_squared) : best_squared_(radius_squared) {}
  bool addPoint(double distance_squared, std::uint32_t index) {
    if (distance_squared < best_squared_) {
      best_squared_ = distance_squared;
      index_ = index;
    }
    return true;
  }
  [[nodiscard]] double worstDist() const { return best_squared_; }
  [[nodiscard]] bool full() const { return index_ != kNoMatch; }
  [[nodiscard]] std::uint32_t index() const { return index_; }

 private:
  double best_squared_;
  std::uint32_t index_ = kNoMatch;
};

double kernelWeight(RobustKernel kernel, double scale_m, double residual_m) {
  const double r = std::abs(residual_m);
  switch (kernel) {
    case RobustKernel::kNone:
      return 1.0;
    case RobustKernel::kHuber:
      return r <= scale_m ? 1.0 : scale_m / r;
    case RobustKernel::kTukey: {
      if (r >= scale_m) return 0.0;
      const double u = 1.0 - (r / scale_m) * (r / scale_m);
      return u * u;
    }
  }
  return 1.0;
}

bool isRigid(const Transform& T) {
  if (!T.matrix().allFinite()) return false;
  const Mat3d R = T.linear();
  return (R.transpose() * R - Mat3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         std::abs(R.determinant() - 1.0) < 1e-6;
}

double rotationAngle(const Mat3d& R) {
  return std::acos(std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0));
}

// The source points used (finite; with a valid normal when normals are used).
struct Source {
  std::vector<Vec3d> points;
  std::vector<Vec3d> normals;  // empty: no normal test
  Vec3d centroid = Vec3d::Zero();
};

Source validSource(const PointCloud& cloud) {
  Source source;
  const bool use_normals = cloud.hasNormals();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.points[i].allFinite()) continue;
    if (use_normals) {
      const Vec3d& n = cloud.normals[i];
      if (!n.allFinite() || n.squaredNorm() < 0.25) continue;
      source.normals.push_back(n.normalized());
    }
    source.points.push_back(cloud.points[i]);
  }
  for (const Vec3d& p : source.points) source.centroid += p;
  if (!source.points.empty()) source.centroid /= double(source.points.size());
  return source;
}

// The pairs of one iteration: the target index of each source point (kNoMatch: none).
struct Matcher {
  const Source& source;
  const IcpTarget& target;
  double cos_max_normal_angle;
  int num_threads;

  void match(const Transform& T_target_source, double max_distance_m,
             std::vector<std::uint32_t>& matches) const {
    matches.assign(source.points.size(), kNoMatch);
    const bool check_normals = !source.normals.empty();
    const PointCloud& cloud = target.cloud();
    auto run = [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        const auto neighbour = target.nearest(T_target_source * source.points[i], max_distance_m);
        if (!neighbour) continue;
        if (check_normals &&
            std::abs((T_target_source.linear() * source.normals[i])
                         .dot(cloud.normals[neighbour->index])) < cos_max_normal_angle)
          continue;
        matches[i] = static_cast<std::uint32_t>(neighbour->index);
      }
    };
    const tbb::blocked_range<std::size_t> all(0, source.points.size(), 256);
    if (num_threads == 1) {
      run(all);
    } else if (num_threads == 0) {
      tbb::parallel_for(all, run);
    } else {
      tbb::task_arena arena(num_threads);
      arena.execute([&] { tbb::parallel_for(all, run); });
    }
  }
};

// The linear system of one iteration about the centroid c of the paired points, rotation
// scaled by L (see icp.h).
struct NormalEquations {
  Mat6d H = Mat6d::Zero();  // sum w J^T J
  Vec6d g = Vec6d::Zero();  // sum w J r
  Vec3d center = Vec3d::Zero();
  double length_m = 1.0;  // L
  std::size_t pairs = 0;
  double sum_squared_residual = 0.0;
};

NormalEquations buildNormalEquations(const Source& source, const PointCloud& target,
                                     const std::vector<std::uint32_t>& matches,
                                     const Transform& T_target_source, const IcpConfig& config) {
  NormalEquations eq;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    if (matches[i] == kNoMatch) continue;
    eq.center += T_target_source * source.points[i];
    ++eq.pairs;
  }
  if (eq.pairs == 0) return eq;
  eq.center /= double(eq.pairs);
  double spread = 0.0;
  for (std::size_t i = 0; i < matches.size(); ++i)
    if (matches[i] != kNoMatch)
      spread += (T_target_source * source.points[i] - eq.center).squaredNorm();
  // A floor for L keeps the scaling finite when every point sits at the centroid.
  eq.length_m = std::max(std::sqrt(spread / double(eq.pairs)), 1e-3);
  for (std::size_t i = 0; i < matches.size(); ++i) {
    if (matches[i] == kNoMatch) continue;
    const Vec3d q = T_target_source * source.points[i];
    const Vec3d& t = target.points[matches[i]];
    const Vec3d& n = target.normals[matches[i]];
    const double r = n.dot(q - t);  // point-to-plane residual
    Vec6d J;
    J.head<3>() = (q - eq.center).cross(n) / eq.length_m;
    J.tail<3>() = n;
    const double w = kernelWeight(config.kernel, config.kernel_scale_m, r);
    eq.H.selfadjointView<Eigen::Lower>().rankUpdate(J, w);
    eq.g += w * r * J;
    eq.sum_squared_residual += r * r;
  }
  const Mat6d H_full = eq.H.selfadjointView<Eigen::Lower>();  // copies the lower half up
  eq.H = H_full;
  return eq;
}

// At most this many inliers (evenly strided) enter the degeneracy analysis: H0 is a sum, so a
// uniform subset gives the same eigenvalue ratio, and the neighbour searches stay cheap.
constexpr std::size_t kDegeneracySamples = 4000;

// H0 = sum J^T J over the inliers at the solution, unweighted, with the scaled Jacobian of
// buildNormalEquations but each target normal replaced by the mean of its neighbours' (see
// icp.h): noise in the normals would otherwise add constraints the geometry does not have.
Mat6d degeneracyHessian(const Source& source, const IcpTarget& target,
                        const std::vector<std::uint32_t>& matches, const NormalEquations& eq,
                        const Transform& T_target_source, int neighbours) {
  const std::size_t stride =
      std::max<std::size_t>(1, (eq.pairs + kDegeneracySamples - 1) / kDegeneracySamples);
  Mat6d H0 = Mat6d::Zero();
  std::size_t inlier = 0;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    if (matches[i] == kNoMatch || inlier++ % stride != 0) continue;
    const Vec3d n = target.smoothedNormal(matches[i], neighbours);
    Vec6d J;
    J.head<3>() = (T_target_source * source.points[i] - eq.center).cross(n) / eq.length_m;
    J.tail<3>() = n;
    H0.selfadjointView<Eigen::Lower>().rankUpdate(J);
  }
  return H0.selfadjointView<Eigen::Lower>();
}

struct Spectrum {
  Vec6d values = Vec6d::Zero();   // ascending
  Mat6d vectors = Mat6d::Zero();  // columns
  double ratio = 0.0;             // smallest / largest (0 if the largest is not positive)
};

Spectrum spectrum(const Mat6d& H) {
  Eigen::SelfAdjointEigenSolver<Mat6d> solver(H);
  Spectrum s;
  if (solver.info() != Eigen::Success) return s;
  s.values = solver.eigenvalues();
  s.vectors = solver.eigenvectors();
  if (s.values[5] > 0.0 && std::isfinite(s.values[5]))
    s.ratio = std::max(s.values[0], 0.0) / s.values[5];
  return s;
}

// Directions whose eigenvalue is below this fraction of the largest carry no information
// (the in-plane motions of a plane): the step leaves them alone.
constexpr double kNullEigenvalueRatio = 1e-6;

// Gauss-Newton step: H xi = -g by LDLT. Where H is numerically singular, only the directions
// it constrains are updated (eigenvalues of at least kNullEigenvalueRatio of the largest), so
// the estimate does not slide along the free ones on noise (Zhang, Kaess and Singh 2016,
// "solution remapping"); the degeneracy is then reported at the solution. Weakly constrained
// directions (a corridor with one box) are solved in full, so they still converge.
Vec6d solveStep(const NormalEquations& eq, const Spectrum& s) {
  if (s.ratio >= kNullEigenvalueRatio) return eq.H.ldlt().solve(-eq.g);
  Vec6d xi = Vec6d::Zero();
  for (int k = 0; k < 6; ++k) {
    if (!(s.values[k] > 0.0) || s.values[k] < kNullEigenvalueRatio * s.values[5]) continue;
    const Vec6d v = s.vectors.col(k);
    xi -= (v.dot(eq.g) / s.values[k]) * v;
  }
  return xi;
}

// The increment as a transform of the target frame: q -> R(omega) (q - c) + c + v.
Transform incrementTransform(const Vec6d& xi, const NormalEquations& eq) {
  const Vec3d omega = xi.head<3>() / eq.length_m;
  const double angle = omega.norm();
  Transform delta = Transform::Identity();
  if (angle > 0.0) delta.linear() = Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
  delta.translation() = eq.center + xi.tail<3>() - delta.linear() * eq.center;
  return delta;
}

std::string fmt(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3g", value);
  return buffer;
}

}  // namespace

const char* toString(IcpStatus status) {
  switch (status) {
    case IcpStatus::kConverged:
      return "converged";
    case IcpStatus::kTooFewCorrespondences:
      return "too few correspondences";
    case IcpStatus::kNotConverged:
      return "not converged";
    case IcpStatus::kDiverged:
      return "diverged";
    case IcpStatus::kDegenerate:
      return "degenerate";
    case IcpStatus::kLowFitness:
      return "low fitness";
  }
  return "unknown";
}

bool IcpConfig::isValid(std::string* error) const {
  std::string reason;
  auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (max_iterations < 1)
    reason = "max_iterations must be >= 1, got " + std::to_string(max_iterations);
  else if (!positive(min_correspondence_m) || !positive(max_correspondence_m) ||
           min_correspondence_m > max_correspondence_m)
    reason = "need 0 < min_correspondence_m <= max_correspondence_m (finite), got " +
             fmt(min_correspondence_m) + " and " + fmt(max_correspondence_m);
  else if (!(correspondence_shrink > 0.0 && correspondence_shrink <= 1.0))
    reason = "correspondence_shrink must be in (0, 1], got " + fmt(correspondence_shrink);
  else if (correspondence_shrink == 1.0 && min_correspondence_m != max_correspondence_m)
    reason =
        "correspondence_shrink 1 (a fixed distance) needs min_correspondence_m == "
        "max_correspondence_m";
  else if (!(max_normal_angle_rad >= 0.0 && max_normal_angle_rad <= kPi))
    reason = "max_normal_angle_rad must be in [0, pi], got " + fmt(max_normal_angle_rad);
  else if (!positive(kernel_scale_m))
    reason = "kernel_scale_m must be finite and > 0, got " + fmt(kernel_scale_m);
  else if (!(translation_tolerance_m >= 0.0) || !std::isfinite(translation_tolerance_m) ||
           !(rotation_tolerance_rad >= 0.0) || !std::isfinite(rotation_tolerance_rad))
    reason = "translation_tolerance_m and rotation_tolerance_rad must be finite and >= 0";
  else if (min_correspondences < 6)
    reason = "min_correspondences must be >= 6 (six unknowns), got " +
             std::to_string(min_correspondences);
  else if (!(min_fitness >= 0.0 && min_fitness <= 1.0))
    reason = "min_fitness must be in [0, 1], got " + fmt(min_fitness);
  else if (!(min_eigenvalue_ratio >= 0.0 && min_eigenvalue_ratio < 1.0))
    reason = "min_eigenvalue_ratio must be in [0, 1), got " + fmt(min_eigenvalue_ratio);
  else if (degeneracy_neighbours < 1 || degeneracy_neighbours > 1000)
    reason =
        "degeneracy_neighbours must be in [1, 1000], got " + std::to_string(degeneracy_neighbours);
  else if (!positive(max_translation_m) || !positive(max_rotation_rad))
    reason = "max_translation_m and max_rotation_rad must be finite and > 0, got " +
             fmt(max_translation_m) + " and " + fmt(max_rotation_rad);
  else if (num_threads < 0)
    reason = "num_threads must be 0 (all cores) or positive, got " + std::to_string(num_threads);
  if (reason.empty()) return true;
  if (error) *error = "IcpConfig: " + reason;
  return false;
}

// ---------------------------------------------------------------------------------------------
// IcpTarget

struct IcpTarget::Impl {
  explicit Impl(PointCloud cloud_in)
      : cloud(std::move(cloud_in)),
        adaptor{&cloud.points},
        tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {}
  PointCloud cloud;
  CloudAdaptor adaptor;
  KdTree tree;  // refers to adaptor, which refers to cloud: Impl never moves
};

namespace {

PointCloud validTarget(PointCloud cloud) {
  if (!cloud.empty() && cloud.normals.size() != cloud.points.size())
    throw std::invalid_argument("IcpTarget: the target needs one normal per point (" +
                                std::to_string(cloud.points.size()) + " points, " +
                                std::to_string(cloud.normals.size()) + " normals)");
  if (cloud.points.size() >= std::size_t(kNoMatch))
    throw std::invalid_argument("IcpTarget: too many points (" +
                                std::to_string(cloud.points.size()) + ")");
  PointCloud out;
  out.points.reserve(cloud.size());
  out.normals.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Vec3d& n = cloud.normals[i];
    if (!cloud.points[i].allFinite() || !n.allFinite() || n.squaredNorm() < 0.25) continue;
    out.points.push_back(cloud.points[i]);
    out.normals.push_back(n.normalized());
  }
  return out;
}

}  // namespace

IcpTarget::IcpTarget(PointCloud target_with_normals)
    : impl_(std::make_unique<Impl>(validTarget(std::move(target_with_normals)))) {}
IcpTarget::~IcpTarget() = default;
IcpTarget::IcpTarget(IcpTarget&&) noexcept = default;
IcpTarget& IcpTarget::operator=(IcpTarget&&) noexcept = default;

const PointCloud& IcpTarget::cloud() const { return impl_->cloud; }

Vec3d IcpTarget::smoothedNormal(std::size_t index, int neighbours) const {
  const PointCloud& cloud = impl_->cloud;
  if (index >= cloud.size())
    throw std::out_of_range("IcpTarget::smoothedNormal: index " + std::to_string(index) + " of " +
                            std::to_string(cloud.size()));
  const Vec3d& own = cloud.normals[index];
  if (neighbours <= 1) return own;
  std::vector<std::uint32_t> indices(static_cast<std::size_t>(neighbours));
  std::vector<double> distances_squared(indices.size());
  const double query[3] = {cloud.points[index].x(), cloud.points[index].y(),
                           cloud.points[index].z()};
  const std::size_t found =
      impl_->tree.knnSearch(query, indices.size(), indices.data(), distances_squared.data());
  Vec3d sum = Vec3d::Zero();
  for (std::size_t k = 0; k < found; ++k) {
    const Vec3d& n = cloud.normals[indices[k]];
    sum += n.dot(own) >= 0.0 ? n : Vec3d(-n);
  }
  const double norm = sum.norm();
  return norm > 1e-12 ? Vec3d(sum / norm) : own;
}

std::optional<IcpTarget::Neighbour> IcpTarget::nearest(const Vec3d& p_target,
                                                       double max_distance_m) const {
  if (impl_->cloud.empty() || !p_target.allFinite() || !(max_distance_m >= 0.0))
    return std::nullopt;
  // Strictly within: nanoflann keeps points closer than the worst distance.
  NearestWithin result(
      std::nextafter(max_distance_m * max_distance_m, std::numeric_limits<double>::infinity()));
  const double query[3] = {p_target.x(), p_target.y(), p_target.z()};
  impl_->tree.findNeighbors(result, query, nanoflann::SearchParams());
  if (!result.full()) return std::nullopt;
  return Neighbour{result.index(), std::sqrt(result.worstDist())};
}

// ---------------------------------------------------------------------------------------------
// Point-to-plane ICP

IcpResult alignPointToPlane(const PointCloud& source, const IcpTarget& target,
                            const Transform& T_target_source_initial, const IcpConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw std::invalid_argument(error);
  if (!isRigid(T_target_source_initial))
    throw std::invalid_argument(
        "alignPointToPlane: the initial transform is not a finite rigid transform");

  IcpResult result;
  result.T_target_source = T_target_source_initial;
  const Source valid = validSource(source);
  result.num_source_points = valid.points.size();
  auto fail = [&](IcpStatus status, std::string why) {
    result.status = status;
    result.failure = std::move(why);
    result.T_target_source = T_target_source_initial;
    return result;
  };
  if (valid.points.size() < config.min_correspondences ||
      target.size() < config.min_correspondences)
    return fail(IcpStatus::kTooFewCorrespondences,
                "too few points: " + std::to_string(valid.points.size()) + " source, " +
                    std::to_string(target.size()) + " target (at least " +
                    std::to_string(config.min_correspondences) + " needed)");

  const Matcher matcher{valid, target, std::cos(config.max_normal_angle_rad), config.num_threads};
  const PointCloud& target_cloud = target.cloud();
  std::vector<std::uint32_t> matches;
  Transform T = T_target_source_initial;
  double distance_m = config.max_correspondence_m;
  std::optional<std::pair<IcpStatus, std::string>> stopped;

  for (int iteration = 0; iteration < config.max_iterations; ++iteration) {
    matcher.match(T, distance_m, matches);
    const NormalEquations eq = buildNormalEquations(valid, target_cloud, matches, T, config);
    if (eq.pairs < config.min_correspondences) {
      stopped = {IcpStatus::kTooFewCorrespondences,
                 std::to_string(eq.pairs) + " correspondences within " + fmt(distance_m) +
                     " m at iteration " + std::to_string(iteration) + " (at least " +
                     std::to_string(config.min_correspondences) + " needed)"};
      break;
    }
    const Spectrum step_spectrum = spectrum(eq.H);
    const Vec6d xi = solveStep(eq, step_spectrum);
    if (!xi.allFinite()) {
      stopped = {IcpStatus::kDiverged, "non-finite step at iteration " + std::to_string(iteration)};
      break;
    }
    const Transform T_next = incrementTransform(xi, eq) * T;
    const double moved_m =
        (T_next * valid.centroid - T_target_source_initial * valid.centroid).norm();
    const double turned_rad =
        rotationAngle(T_next.linear() * T_target_source_initial.linear().transpose());
    if (!T_next.matrix().allFinite() || moved_m > config.max_translation_m ||
        turned_rad > config.max_rotation_rad) {
      // Sliding along a weakly constrained direction is a degeneracy, not a divergence.
      const bool weak = step_spectrum.ratio < config.min_eigenvalue_ratio;
      stopped = {weak ? IcpStatus::kDegenerate : IcpStatus::kDiverged,
                 std::string(weak ? "under-constrained (Hessian eigenvalue ratio " +
                                        fmt(step_spectrum.ratio) + "): "
                                  : "") +
                     "the step at iteration " + std::to_string(iteration) +
                     " would move the source " + fmt(moved_m) + " m and " + fmt(turned_rad) +
                     " rad from the initial guess (limits " + fmt(config.max_translation_m) +
                     " m, " + fmt(config.max_rotation_rad) + " rad)"};
      break;
    }
    T = T_next;
    result.iterations = iteration + 1;
    const bool small_step = xi.tail<3>().norm() <= config.translation_tolerance_m &&
                            xi.head<3>().norm() / eq.length_m <= config.rotation_tolerance_rad;
    if (small_step && distance_m <= config.min_correspondence_m) {
      result.converged = true;
      break;
    }
    distance_m = std::max(config.min_correspondence_m, config.correspondence_shrink * distance_m);
  }

  // The summary at the last iterate, with the final correspondence distance.
  matcher.match(T, config.min_correspondence_m, matches);
  const NormalEquations final_eq = buildNormalEquations(valid, target_cloud, matches, T, config);
  result.num_correspondences = final_eq.pairs;
  result.fitness =
      valid.points.empty() ? 0.0 : double(final_eq.pairs) / double(valid.points.size());
  result.inlier_rmse_m =
      final_eq.pairs > 0 ? std::sqrt(final_eq.sum_squared_residual / double(final_eq.pairs)) : 0.0;
  const Spectrum s = spectrum(
      degeneracyHessian(valid, target, matches, final_eq, T, config.degeneracy_neighbours));
  result.hessian_eigenvalues = s.values;
  result.eigenvalue_ratio = s.ratio;
  result.weakest_direction = s.vectors.col(0);

  if (stopped) return fail(stopped->first, stopped->second);
  if (final_eq.pairs < config.min_correspondences)
    return fail(IcpStatus::kTooFewCorrespondences,
                std::to_string(final_eq.pairs) + " correspondences within " +
                    fmt(config.min_correspondence_m) + " m at the solution (at least " +
                    std::to_string(config.min_correspondences) + " needed)");
  if (s.ratio < config.min_eigenvalue_ratio)
    return fail(IcpStatus::kDegenerate, "under-constrained: Hessian eigenvalue ratio " +
                                            fmt(s.ratio) + " < " +
                                            fmt(config.min_eigenvalue_ratio));
  if (!result.converged)
    return fail(IcpStatus::kNotConverged,
                "not converged in " + std::to_string(config.max_iterations) + " iterations");
  if (result.fitness < config.min_fitness)
    return fail(IcpStatus::kLowFitness,
                "fitness " + fmt(result.fitness) + " < " + fmt(config.min_fitness));
  result.status = IcpStatus::kConverged;
  result.T_target_source = T;
  return result;
}

IcpResult alignPointToPlane(const PointCloud& source, const PointCloud& target_with_normals,
                            const Transform& T_target_source_initial, const IcpConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw std::invalid_argument(error);
  return alignPointToPlane(source, IcpTarget(target_with_normals), T_target_source_initial, config);
}

}  // namespace hobos::align
