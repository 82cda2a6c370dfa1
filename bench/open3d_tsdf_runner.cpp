// The Open3D side of tsdf_vs_open3d: the legacy ScalableTSDFVolume fed the same depth and
// poses as HOBOS. Only this file includes Open3D.

#include <omp.h>
#include <open3d/Open3DConfig.h>
#include <open3d/camera/PinholeCameraIntrinsic.h>
#include <open3d/geometry/Image.h>
#include <open3d/geometry/RGBDImage.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/pipelines/integration/ScalableTSDFVolume.h>
#include <open3d/pipelines/integration/UniformTSDFVolume.h>
#include <open3d/utility/Parallel.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include "tsdf_bench.h"

namespace hobos::bench {
namespace {

namespace o3d_integration = open3d::pipelines::integration;
using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Makes Open3D use the given number of OpenMP threads and returns the number it will use.
// omp_set_num_threads alone is not enough: Open3D 0.16 opens its parallel regions with
// num_threads(utility::EstimateMaxThreads()), which is the number of cores unless the
// OMP_NUM_THREADS environment variable is set (it reads the variable on every call).
int setOpen3dThreads(int threads) {
  ::setenv("OMP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  omp_set_dynamic(0);
  omp_set_num_threads(threads);
  const int open3d_threads = open3d::utility::EstimateMaxThreads();
  int region_threads = 0;
#pragma omp parallel num_threads(open3d_threads)
  {
#pragma omp single
    region_threads = omp_get_num_threads();
  }
  if (open3d_threads != threads || region_threads != threads)
    throw std::runtime_error("Open3D would use " + std::to_string(open3d_threads) +
                             " OpenMP threads (a region got " + std::to_string(region_threads) +
                             "), not the " + std::to_string(threads) + " asked for");
  return region_threads;
}

// Depth as Open3D's Integrate wants it: one float channel in metres, 0 where there is no
// measurement. Depth outside [min, max] range is set to 0: that is what
// RGBDImage::CreateFromColorAndDepth does beyond depth_trunc (= max range), plus HOBOS's
// minimum range, which Open3D has no parameter for. The colour image stays empty: with
// TSDFVolumeColorType::NoColor, Integrate neither checks nor reads it.
void fillOpen3dImage(const DepthImage& depth, float min_range_m, float max_range_m,
                     open3d::geometry::RGBDImage& image) {
  image.depth_.Prepare(depth.width_px, depth.height_px, 1, 4);
  float* out = image.depth_.PointerAs<float>();
  for (std::size_t i = 0; i < depth.depth_m.size(); ++i) {
    const float z = depth.depth_m[i];
    out[i] = (z >= min_range_m && z <= max_range_m) ? z : 0.0f;
  }
}

}  // namespace

const char* open3dVersion() { return OPEN3D_VERSION; }

RunResult runOpen3dTsdf(const std::vector<io::RgbdFrame>& frames, const PinholeIntrinsics& K,
                        const RunRequest& request) {
  RunResult result;
  result.library = "open3d";
  result.threads_requested = request.threads;
  result.threads_observed = setOpen3dThreads(request.threads);

  const open3d::camera::PinholeCameraIntrinsic intrinsic(K.width_px, K.height_px, K.fx_px, K.fy_px,
                                                         K.cx_px, K.cy_px);
  std::vector<open3d::geometry::RGBDImage> images(frames.size());
  std::vector<Eigen::Matrix4d> extrinsics;  // world -> camera
  extrinsics.reserve(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    fillOpen3dImage(frames[i].depth, request.min_range_m, request.max_range_m, images[i]);
    extrinsics.push_back(frames[i].T_world_camera.inverse().matrix());
  }

  PeakRssProbe probe;
  probe.start();
  // Default unit resolution (16) and depth sampling stride (4), spelled out.
  o3d_integration::ScalableTSDFVolume volume(request.setting.voxel_size_m,
                                             request.setting.truncation_m,
                                             o3d_integration::TSDFVolumeColorType::NoColor,
                                             /*volume_unit_resolution=*/16,
                                             /*depth_sampling_stride=*/4);
  result.frame_ms.reserve(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Clock::time_point start = Clock::now();
    volume.Integrate(images[i], intrinsic, extrinsics[i]);
    result.frame_ms.push_back(millisecondsSince(start));
  }
  result.rss_integration_bytes = probe.growthBytes();

  // The map: units of resolution^3 voxels (TSDFVoxel carries a grid index and a colour even
  // without colour, hence its size).
  const std::size_t unit_voxels = std::size_t(volume.volume_unit_resolution_) *
                                  volume.volume_unit_resolution_ * volume.volume_unit_resolution_;
  result.blocks = volume.volume_units_.size();
  result.voxels_per_block = unit_voxels;
  result.voxel_bytes = sizeof(open3d::geometry::TSDFVoxel);
  std::size_t unit_bytes = 0;
  for (const auto& [index, unit] : volume.volume_units_) {
    if (!unit.volume_) continue;
    unit_bytes += unit.volume_->voxels_.capacity() * sizeof(open3d::geometry::TSDFVoxel) +
                  sizeof(o3d_integration::UniformTSDFVolume);
    for (const open3d::geometry::TSDFVoxel& voxel : unit.volume_->voxels_) {
      if (voxel.weight_ <= 0.0f) continue;
      ++result.observed_voxels;
      if (std::abs(voxel.tsdf_) < 1.0f) ++result.in_band_voxels;
    }
  }
  // Hash nodes (key, unit, link, cached hash), shared_ptr control blocks, bucket array.
  const std::size_t node_bytes = sizeof(Eigen::Vector3i) +
                                 sizeof(o3d_integration::ScalableTSDFVolume::VolumeUnit) +
                                 2 * sizeof(void*) + sizeof(std::size_t);
  result.structure_bytes =
      unit_bytes + result.blocks * node_bytes + volume.volume_units_.bucket_count() * sizeof(void*);

  std::shared_ptr<open3d::geometry::TriangleMesh> mesh;
  for (int i = 0; i < request.mesh_repeats; ++i) {
    mesh.reset();
    const Clock::time_point start = Clock::now();
    mesh = volume.ExtractTriangleMesh();
    result.mesh_ms.push_back(millisecondsSince(start));
  }
  result.rss_total_bytes = probe.growthBytes();
  if (mesh) {
    result.mesh_triangles = mesh->triangles_.size();
    result.mesh_vertices = mesh->vertices_.size();
    if (request.keep_vertices) {
      result.vertices.reserve(3 * mesh->vertices_.size());
      for (const Eigen::Vector3d& v : mesh->vertices_)
        for (int k = 0; k < 3; ++k) result.vertices.push_back(float(v[k]));
    }
  }
  return result;
}

}  // namespace hobos::bench
