#pragma once
// The interface between icp_bench and its Open3D side (open3d_icp_runner.cpp, built only when
// Open3D is found): plain Eigen data, so that only the runner sees Open3D's headers.

#include <vector>

#include "hobos/core/types.h"

namespace hobos::bench {

struct Open3dIcpRun {
  Transform T_target_source = Transform::Identity();
  double milliseconds = 0.0;  // RegistrationICP calls only (they build the target's k-d tree)
  double fitness = 0.0;       // Open3D's: inlier correspondences / source points
  double inlier_rmse_m = 0.0;
};

[[nodiscard]] const char* open3dVersion();

// Makes Open3D use this many OpenMP threads; throws std::runtime_error if it would not.
void setOpen3dThreads(int threads);

// Open3D's point-to-plane ICP (RegistrationICP with TransformationEstimationPointToPlane and
// the default convergence criteria, relative fitness and RMSE 1e-6, at most max_iterations),
// run once per distance in `correspondence_distances_m`, each stage starting from the last.
[[nodiscard]] Open3dIcpRun runOpen3dPointToPlane(
    const std::vector<Vec3d>& source_points, const std::vector<Vec3d>& target_points,
    const std::vector<Vec3d>& target_normals, const Transform& T_target_source_initial,
    const std::vector<double>& correspondence_distances_m, int max_iterations);

}  // namespace hobos::bench
