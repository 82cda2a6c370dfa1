#pragma once
// Point-to-plane ICP, the model-to-model alignment of Algorithm 1 (paper 000, Section IV-C:
// "Compute the correction transform T_W<-W' by ICP; if ICP converges then correct P_i").
//
// Each iteration (Chen & Medioni's point-to-plane ICP, solved by Gauss-Newton):
//  1. every source point p, moved by the current estimate to q = T p, is paired with the
//     nearest target point t (k-d tree) if it lies within the correspondence distance d_k
//     (and, when the source has normals, if the two normals are within max_normal_angle_rad);
//  2. the residual is r = n_t . (q - t); the robust kernel gives an IRLS weight w(r);
//  3. the increment xi = (omega, v) acts about the centroid c of the paired points,
//     q' = R(omega) (q - c) + c + v, so its Jacobian is J = [((q - c) x n_t)^T / L, n_t^T] with
//     the rotation scaled by L, the RMS distance of the paired points from c (a rotation of 1
//     in these units moves the points by about L metres: rotation and translation are
//     commensurate and independent of where the target frame's origin is);
//  4. the 6x6 normal equations H xi = -g, H = sum w J^T J, g = sum w J r, are solved by
//     Eigen's LDLT (Gauss-Newton); directions with an eigenvalue below 1e-6 of the largest
//     (no information at all: the in-plane motions of a plane) are left out of the step, so
//     the estimate does not slide along them on noise;
//  5. d_k shrinks geometrically, d_(k+1) = max(min_correspondence_m, shrink * d_k).
// It converges when the step is below both tolerances with d_k at min_correspondence_m.
//
// Degeneracy: at the solution, H0 = sum J^T J over the inliers (unweighted, same scaled
// Jacobian) is decomposed; if lambda_min / lambda_max < min_eigenvalue_ratio the alignment is
// under-constrained along the eigenvector of lambda_min (a single plane leaves 3 directions
// free, two parallel walls 3, a corridor with its floor 1) and is reported as a failure. In
// H0 each target normal is the mean of the normals of its degeneracy_neighbours nearest target
// points: the noise of TSDF normals (a few degrees, more at range) otherwise adds constraints
// that the geometry does not have, and a corridor of noisy stereo surfaces passes for a
// constrained scene (docs/benchmarks.md, "ICP (align layer)"). Averaging normals never adds a
// constraint: a motion orthogonal to every normal stays orthogonal to their means.
//
// Safety: a step that is not finite, or that would take the estimate farther than
// max_translation_m (displacement of the source centroid) or max_rotation_rad from the initial
// guess, stops the iteration (kDiverged; kDegenerate if H was under-constrained at that step).
// On any failure the result holds the initial guess.
//
// Measured eigenvalue ratios (tests/align/test_icp.cpp, 5 cm voxels): the furnished room
// 0.27; a corridor (two walls and a floor) with one 0.6 m box 0.029, with one 0.2 m ball 0.012;
// a plane, two parallel walls, a bare corridor: 0, and 1e-4 to 2e-4 with 5 degrees of normal
// noise (2e-3 to 4e-3 with the raw normals). Carpark patch pairs (bench/icp_bench.cpp) that
// align well: 0.024 to 0.13. The default threshold 0.01 sits between them.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "hobos/align/point_cloud.h"

namespace hobos::align {

// IRLS weight of a residual r with scale s = kernel_scale_m:
//   kNone:  w = 1 (least squares);
//   kHuber: w = 1 for |r| <= s, s / |r| beyond (quadratic near 0, linear in the tails);
//   kTukey: w = (1 - (r / s)^2)^2 for |r| < s, 0 beyond (residuals beyond s are ignored).
enum class RobustKernel { kNone, kHuber, kTukey };

struct IcpConfig {
  int max_iterations = 40;
  // Correspondence distance schedule: from max down to min by `shrink` per iteration (a
  // fixed distance: shrink 1 with min == max). Fitness and inliers use the final (min) one.
  double max_correspondence_m = 0.5;
  double min_correspondence_m = 0.1;
  double correspondence_shrink = 0.8;  // in (0, 1]
  // Pairs whose normals differ by more than this are rejected (when the source has normals;
  // pi: never). 60 degrees: well above the initial rotations ICP recovers.
  double max_normal_angle_rad = 1.0471975511965976;
  RobustKernel kernel = RobustKernel::kHuber;
  double kernel_scale_m = 0.02;  // s above: about the noise of a 5 cm TSDF surface
  // Convergence: the last step moved the points by less than this (translation, and rotation
  // in radians).
  double translation_tolerance_m = 1e-4;
  double rotation_tolerance_rad = 1e-4;
  // Failure tests at the solution.
  std::size_t min_correspondences = 50;
  double min_fitness = 0.2;            // inlier fraction of the source points
  double min_eigenvalue_ratio = 0.01;  // lambda_min / lambda_max of H0 (see above)
  int degeneracy_neighbours = 16;      // normals averaged in H0 (1: the raw normals)
  double max_translation_m = 1.0;      // trust region around the initial guess
  double max_rotation_rad = 0.5;
  int num_threads = 1;  // correspondence search: 0 all cores (oneTBB), 1 single thread

  // False (and a reason in *error if given) when a field is out of range.
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

enum class IcpStatus {
  kConverged,              // success
  kTooFewCorrespondences,  // fewer than min_correspondences pairs (too few points, no overlap)
  kNotConverged,           // max_iterations reached
  kDiverged,               // a non-finite step, or one leaving the trust region
  kDegenerate,             // under-constrained: eigenvalue ratio below min_eigenvalue_ratio
  kLowFitness,             // fewer than min_fitness of the source points are inliers
};
[[nodiscard]] const char* toString(IcpStatus status);

// The summary of one alignment (like a Ceres Summary).
struct IcpResult {
  // The estimate when ok(); the initial guess otherwise.
  Transform T_target_source = Transform::Identity();
  IcpStatus status = IcpStatus::kTooFewCorrespondences;
  std::string failure;     // why it failed, empty when ok()
  bool converged = false;  // the iteration met the tolerances (also true when the solution
                           // then failed a test at the solution: degenerate, low fitness)
  int iterations = 0;
  // At the last iterate (whether accepted or not), with the final correspondence distance:
  std::size_t num_source_points = 0;    // finite source points
  std::size_t num_correspondences = 0;  // inliers
  double fitness = 0.0;                 // num_correspondences / num_source_points
  double inlier_rmse_m = 0.0;           // RMS point-to-plane residual of the inliers
  // Eigenvalues of the scaled H0 with averaged normals (ascending), their ratio, and the
  // eigenvector of the smallest: (rotation * L, translation), the least constrained motion.
  Eigen::Matrix<double, 6, 1> hessian_eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();
  double eigenvalue_ratio = 0.0;
  Eigen::Matrix<double, 6, 1> weakest_direction = Eigen::Matrix<double, 6, 1>::Zero();

  [[nodiscard]] bool ok() const { return status == IcpStatus::kConverged; }
};

// The target of ICP: points with unit normals and the k-d tree over them, built once so that
// one target serves many alignments. Move-only; thread-safe for concurrent const use.
class IcpTarget {
 public:
  // Points that are not finite, or whose normal is not finite or has a norm below 0.5, are
  // dropped; normals are normalised. Throws std::invalid_argument if the cloud has points
  // but not one normal per point.
  explicit IcpTarget(PointCloud target_with_normals);
  ~IcpTarget();
  IcpTarget(IcpTarget&&) noexcept;
  IcpTarget& operator=(IcpTarget&&) noexcept;
  IcpTarget(const IcpTarget&) = delete;
  IcpTarget& operator=(const IcpTarget&) = delete;

  [[nodiscard]] const PointCloud& cloud() const;
  [[nodiscard]] std::size_t size() const { return cloud().size(); }

  // The mean of the normals of the `neighbours` target points nearest point `index` (itself
  // included), each flipped to agree with the point's own normal, normalised; the point's
  // own normal for neighbours <= 1. Throws std::out_of_range for an index beyond size().
  [[nodiscard]] Vec3d smoothedNormal(std::size_t index, int neighbours) const;

  struct Neighbour {
    std::size_t index = 0;  // into cloud()
    double distance_m = 0.0;
  };
  // The target point nearest p_target within max_distance_m (ties: any of them).
  [[nodiscard]] std::optional<Neighbour> nearest(const Vec3d& p_target,
                                                 double max_distance_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Aligns `source` to the target: T_target_source maps source points onto the target surface,
// starting from T_target_source_initial. Non-finite source points are ignored (source normals
// are used only if there is one per point). Throws std::invalid_argument on an invalid config
// or a non-finite (or non-rigid) initial transform.
[[nodiscard]] IcpResult alignPointToPlane(const PointCloud& source, const IcpTarget& target,
                                          const Transform& T_target_source_initial,
                                          const IcpConfig& config = {});

// The same, building the target's k-d tree for this call.
[[nodiscard]] IcpResult alignPointToPlane(const PointCloud& source,
                                          const PointCloud& target_with_normals,
                                          const Transform& T_target_source_initial,
                                          const IcpConfig& config = {});

}  // namespace hobos::align
