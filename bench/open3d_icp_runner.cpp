// The Open3D side of icp_bench: point-to-plane RegistrationICP on the same clouds as HOBOS.
// Only this file includes Open3D.

#include <omp.h>
#include <open3d/Open3DConfig.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#include <open3d/utility/Parallel.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "icp_bench.h"

namespace hobos::bench {

namespace registration = open3d::pipelines::registration;

const char* open3dVersion() { return OPEN3D_VERSION; }

// Open3D 0.16 sizes its parallel regions with utility::EstimateMaxThreads(), which reads
// OMP_NUM_THREADS on every call (the core count when unset): set both it and OpenMP's count.
void setOpen3dThreads(int threads) {
  ::setenv("OMP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  omp_set_dynamic(0);
  omp_set_num_threads(threads);
  const int open3d_threads = open3d::utility::EstimateMaxThreads();
  if (open3d_threads != threads)
    throw std::runtime_error("Open3D would use " + std::to_string(open3d_threads) +
                             " OpenMP threads, not the " + std::to_string(threads) + " asked for");
}

Open3dIcpRun runOpen3dPointToPlane(const std::vector<Vec3d>& source_points,
                                   const std::vector<Vec3d>& target_points,
                                   const std::vector<Vec3d>& target_normals,
                                   const Transform& T_target_source_initial,
                                   const std::vector<double>& correspondence_distances_m,
                                   int max_iterations) {
  open3d::geometry::PointCloud source, target;
  source.points_ = source_points;
  target.points_ = target_points;
  target.normals_ = target_normals;
  const registration::TransformationEstimationPointToPlane point_to_plane;
  const registration::ICPConvergenceCriteria criteria(1e-6, 1e-6, max_iterations);
  Eigen::Matrix4d T = T_target_source_initial.matrix();
  Open3dIcpRun run;
  const auto start = std::chrono::steady_clock::now();
  registration::RegistrationResult result;
  for (double distance_m : correspondence_distances_m) {
    result = registration::RegistrationICP(source, target, distance_m, T, point_to_plane, criteria);
    T = result.transformation_;
  }
  run.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  run.T_target_source.matrix() = T;
  run.fitness = result.fitness_;
  run.inlier_rmse_m = result.inlier_rmse_;
  return run;
}

}  // namespace hobos::bench
