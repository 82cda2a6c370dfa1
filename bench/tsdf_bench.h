#pragma once
// Shared pieces of the TSDF integration benchmark tsdf_vs_open3d: a setting, what one run of
// one library reports, the peak-RSS probe, and the library runners. The Open3D runner lives
// in its own file (open3d_tsdf_runner.cpp) so that only that file sees Open3D's headers; it
// is built only when Open3D is found (HOBOS_WITH_OPEN3D).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hobos/core/camera.h"
#include "hobos/io/rgbd_dataset.h"

namespace hobos::bench {

struct TsdfSetting {
  float voxel_size_m = 0.05f;
  float truncation_m = 0.5f;
};

// One run: one library integrating every frame into a fresh map with a thread count.
struct RunRequest {
  TsdfSetting setting;
  int threads = 1;
  float min_range_m = 0.5f;  // depth outside [min, max] is not a measurement
  float max_range_m = 5.0f;
  int mesh_repeats = 3;
  bool keep_vertices = false;  // return the mesh vertices (for the agreement check)
};

struct RunResult {
  std::string library;
  int threads_requested = 0;
  int threads_observed = 0;           // threads the library's runtime reported (0: not known)
  std::vector<double> frame_ms;       // one integration call per frame
  std::vector<double> mesh_ms;        // one mesh extraction each
  std::vector<double> mesh_plain_ms;  // HOBOS only: extraction without vertex normals
  std::size_t mesh_triangles = 0;
  std::size_t mesh_vertices = 0;
  std::size_t blocks = 0;  // allocated blocks (HOBOS 8^3) or volume units (Open3D 16^3)
  std::size_t voxels_per_block = 0;
  std::size_t voxel_bytes = 0;       // sizeof one voxel
  std::size_t observed_voxels = 0;   // weight > 0
  std::size_t in_band_voxels = 0;    // observed with |d| < truncation
  std::size_t structure_bytes = 0;   // the library's own count (HOBOS) or an estimate (Open3D)
  std::size_t candidate_blocks = 0;  // HOBOS: sum over frames of the blocks tested
  std::size_t updated_blocks = 0;    // HOBOS: sum over frames of the blocks updated
  std::size_t updated_voxels = 0;    // HOBOS: sum over frames of the voxel updates
  std::int64_t rss_integration_bytes = -1;  // peak RSS growth while integrating (-1: unknown)
  std::int64_t rss_total_bytes = -1;        // ... until the meshes were extracted too
  std::vector<float> vertices;              // x y z of every mesh vertex, if asked
};

// Peak resident set size growth from start(), read from /proc/self/status (VmHWM). start()
// resets the kernel's high-water mark to the current RSS (writing 5 to /proc/self/clear_refs);
// if that fails, growth is reported as unknown.
class PeakRssProbe {
 public:
  void start();
  // Peak RSS minus the RSS at start(), in bytes; -1 if unknown.
  [[nodiscard]] std::int64_t growthBytes() const;

 private:
  bool valid_ = false;
  std::int64_t baseline_bytes_ = 0;
};

// Touches every depth value so that the frames are resident before the peak is reset.
double touchFrames(const std::vector<io::RgbdFrame>& frames);

RunResult runHobosTsdf(const std::vector<io::RgbdFrame>& frames,
                       const PinholeIntrinsics& intrinsics, const RunRequest& request);

#ifdef HOBOS_WITH_OPEN3D
// Open3D's legacy ScalableTSDFVolume with its defaults (16^3 voxels per unit, depth sampling
// stride 4), no colour, run with request.threads OpenMP threads.
RunResult runOpen3dTsdf(const std::vector<io::RgbdFrame>& frames,
                        const PinholeIntrinsics& intrinsics, const RunRequest& request);
// "0.16.1": the Open3D the benchmark was built against.
const char* open3dVersion();
#endif

}  // namespace hobos::bench
