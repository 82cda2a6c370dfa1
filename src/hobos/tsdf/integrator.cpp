#include "hobos/tsdf/integrator.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hobos::tsdf {
namespace {

constexpr float kMinVoxelDepthM = 1e-3f;

// Everything the per-voxel loop needs, in single precision, sensor <- layer.
struct FrameView {
  Eigen::Matrix3f R_sensor_layer;
  Eigen::Vector3f t_sensor_layer;
  float fx, fy, cx, cy;
  int width, height;
  const float* depth_m;  // cleaned: 0 where there is no valid measurement
  const float* scale;    // per pixel: depth difference -> signed distance
};

// Block keys packed into 64 bits so that a frame's candidates can be sorted and deduplicated.
constexpr int kKeyBits = 21;
constexpr std::int64_t kKeyOffset = std::int64_t{1} << (kKeyBits - 1);
constexpr std::uint64_t kKeyMask = (std::uint64_t{1} << kKeyBits) - 1;

std::uint64_t packBlockIndex(const BlockIndex& b) {
  return (std::uint64_t(b.x() + kKeyOffset) << (2 * kKeyBits)) |
         (std::uint64_t(b.y() + kKeyOffset) << kKeyBits) | std::uint64_t(b.z() + kKeyOffset);
}

BlockIndex unpackBlockIndex(std::uint64_t key) {
  return {int(std::int64_t((key >> (2 * kKeyBits)) & kKeyMask) - kKeyOffset),
          int(std::int64_t((key >> kKeyBits) & kKeyMask) - kKeyOffset),
          int(std::int64_t(key & kKeyMask) - kKeyOffset)};
}

// Appends the blocks of the box spanned by the given layer-frame points.
void appendBlocksOfBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double block_size_m,
                       std::vector<std::uint64_t>& keys) {
  const Eigen::Vector3i b0 = (lo / block_size_m).array().floor().cast<int>();
  const Eigen::Vector3i b1 = (hi / block_size_m).array().floor().cast<int>();
  for (int z = b0.z(); z <= b1.z(); ++z)
    for (int y = b0.y(); y <= b1.y(); ++y)
      for (int x = b0.x(); x <= b1.x(); ++x) keys.push_back(packBlockIndex({x, y, z}));
}

// Updates one block by Eq. (1); returns the number of voxels updated.
int integrateBlock(const FrameView& frame, const IntegratorConfig& config, float voxel_size_m,
                   float epsilon_m, const BlockIndex& index, Block& block) {
  const Eigen::Vector3f origin_layer =
      (index.cast<float>() * float(kBlockVoxels) * voxel_size_m).array() + 0.5f * voxel_size_m;
  const Eigen::Vector3f p0 = frame.R_sensor_layer * origin_layer + frame.t_sensor_layer;
  const Eigen::Vector3f dx = frame.R_sensor_layer.col(0) * voxel_size_m;
  const Eigen::Vector3f dy = frame.R_sensor_layer.col(1) * voxel_size_m;
  const Eigen::Vector3f dz = frame.R_sensor_layer.col(2) * voxel_size_m;
  const float truncation = config.truncation_m;
  int updated = 0;
  for (int z = 0; z < kBlockVoxels; ++z) {
    for (int y = 0; y < kBlockVoxels; ++y) {
      Eigen::Vector3f p = p0 + float(z) * dz + float(y) * dy;
      Voxel* row = &block.voxels[linearVoxelIndex(0, y, z)];
      for (int x = 0; x < kBlockVoxels; ++x, p += dx) {
        if (p.z() < kMinVoxelDepthM) continue;
        const float inv_z = 1.0f / p.z();
        const float u_px = frame.fx * p.x() * inv_z + frame.cx;
        const float v_px = frame.fy * p.y() * inv_z + frame.cy;
        if (u_px < -0.5f || v_px < -0.5f) continue;
        const int u = int(u_px + 0.5f);
        const int v = int(v_px + 0.5f);
        if (u >= frame.width || v >= frame.height) continue;
        const float depth = frame.depth_m[v * frame.width + u];
        if (depth <= 0.0f) continue;
        // Signed distance, positive in front of the surface.
        float d = (depth - p.z()) * frame.scale[v * frame.width + u];
        if (d < -truncation) continue;
        if (d > truncation) {
          if (!config.carve_free_space) continue;  // paper: |d| > d_max is not integrated
          d = truncation;
        }
        const float w = measurementWeight(config.weight_mode, truncation, epsilon_m, depth, d);
        if (w <= 0.0f) continue;
        fuseMeasurement(row[x], d, w, config.max_weight);
        ++updated;
      }
    }
  }
  return updated;
}

// Per pixel, the factor s = |n . r| that turns the depth difference along the optical axis
// into the distance to the surface's tangent plane (n: unit normal from central
// differences of the back-projected neighbours, r = ((u-cx)/fx, (v-cy)/fy, 1)); exact for
// planes. Pixels seen at more than max_incidence_rad from their normal are cleared. Where
// no normal can be estimated, s = 1.
std::vector<float> distanceScale(std::vector<float>& depth_m, int width, int height,
                                 const PinholeIntrinsics& K, const IntegratorConfig& config) {
  std::vector<float> scale(depth_m.size(), 1.0f);
  const bool to_plane = config.distance_mode == DistanceMode::kPointToPlane;
  const float cos_min = config.max_incidence_rad > 0.0f ? std::cos(config.max_incidence_rad) : 0.0f;
  const std::vector<float> source = depth_m;
  auto ray = [&](int u, int v) {
    return Eigen::Vector3f(float((u - K.cx_px) / K.fx_px), float((v - K.cy_px) / K.fy_px), 1.0f);
  };
  for (int v = 1; v + 1 < height; ++v)
    for (int u = 1; u + 1 < width; ++u) {
      const std::size_t i = std::size_t(v) * width + u;
      if (source[i] <= 0.0f) continue;
      const float left = source[i - 1], right = source[i + 1];
      const float up = source[i - width], down = source[i + width];
      if (left <= 0.0f || right <= 0.0f || up <= 0.0f || down <= 0.0f) continue;
      const Eigen::Vector3f normal = (ray(u + 1, v) * right - ray(u - 1, v) * left)
                                         .cross(ray(u, v + 1) * down - ray(u, v - 1) * up);
      const float length = normal.norm();
      if (!(length > 0.0f)) continue;
      const Eigen::Vector3f r = ray(u, v);
      const float s = std::abs(normal.dot(r)) / length;
      if (s < cos_min * r.norm()) {
        depth_m[i] = 0.0f;  // grazing incidence
        continue;
      }
      if (to_plane) scale[i] = s;
    }
  return scale;
}

}  // namespace

bool IntegratorConfig::isValid(std::string* error) const {
  auto fail = [&](const char* message) {
    if (error) *error = message;
    return false;
  };
  if (!(truncation_m > 0.0f)) return fail("truncation distance must be positive");
  if (!(min_range_m >= 0.0f) || !(max_range_m > min_range_m))
    return fail("range must satisfy 0 <= min_range < max_range");
  if (tile_px < 1) return fail("tile_px must be at least 1");
  if (num_threads < 0) return fail("num_threads must be 0 (all cores) or positive");
  if (dropoff_epsilon_m >= truncation_m) return fail("drop-off epsilon must be below truncation");
  return true;
}

TsdfIntegrator::TsdfIntegrator(IntegratorConfig config) : config_(config) {}

IntegrationStats TsdfIntegrator::integrateDepth(TsdfLayer& layer, const DepthImage& depth,
                                                const PinholeIntrinsics& intrinsics,
                                                const Transform& T_layer_sensor) const {
  IntegrationStats stats;
  const int width = depth.width_px;
  const int height = depth.height_px;
  if (width <= 0 || height <= 0) return stats;
  const float voxel_size = layer.voxelSize();
  const double block_size = layer.blockSize();
  const float truncation = config_.truncation_m;
  const float epsilon = config_.dropoff_epsilon_m > 0.0f ? config_.dropoff_epsilon_m : voxel_size;

  // Valid measurements only: finite and inside the range limits.
  std::vector<float> clean(depth.depth_m.size());
  for (std::size_t i = 0; i < clean.size(); ++i) {
    const float z = depth.depth_m[i];
    clean[i] = (z >= config_.min_range_m && z <= config_.max_range_m) ? z : 0.0f;
  }

  const std::vector<float> scale = distanceScale(clean, width, height, intrinsics, config_);

  const Transform T_sensor_layer = T_layer_sensor.inverse();
  FrameView frame{T_sensor_layer.linear().cast<float>(),
                  T_sensor_layer.translation().cast<float>(),
                  float(intrinsics.fx_px),
                  float(intrinsics.fy_px),
                  float(intrinsics.cx_px),
                  float(intrinsics.cy_px),
                  width,
                  height,
                  clean.data(),
                  scale.data()};

  // Candidate blocks: for each pixel tile, the slab of its frustum between the nearest
  // depth - d_max and the farthest depth + d_max holds every voxel the tile can update.
  std::vector<std::uint64_t> keys;
  const int tile = config_.tile_px;
  for (int v0 = 0; v0 < height; v0 += tile) {
    const int v1 = std::min(v0 + tile, height) - 1;
    for (int u0 = 0; u0 < width; u0 += tile) {
      const int u1 = std::min(u0 + tile, width) - 1;
      float z_min = std::numeric_limits<float>::infinity(), z_max = 0.0f, s_min = 1.0f;
      for (int v = v0; v <= v1; ++v)
        for (int u = u0; u <= u1; ++u) {
          const std::size_t i = std::size_t(v) * width + u;
          if (clean[i] > 0.0f) {
            z_min = std::min(z_min, clean[i]);
            z_max = std::max(z_max, clean[i]);
            s_min = std::min(s_min, scale[i]);
          }
        }
      if (z_max <= 0.0f) continue;
      // |d| <= d_max  <=>  |depth - z| <= d_max / s.
      const double band = truncation / std::max(s_min, 1e-3f);
      const double z_near = std::max(double(z_min) - band, double(kMinVoxelDepthM));
      const double z_far = double(z_max) + band;
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
      Eigen::Vector3d hi = -lo;
      for (int corner = 0; corner < 8; ++corner) {
        const double u_edge = (corner & 1) ? u1 + 0.5 : u0 - 0.5;
        const double v_edge = (corner & 2) ? v1 + 0.5 : v0 - 0.5;
        const double z = (corner & 4) ? z_far : z_near;
        const Eigen::Vector3d p_sensor((u_edge - intrinsics.cx_px) / intrinsics.fx_px * z,
                                       (v_edge - intrinsics.cy_px) / intrinsics.fy_px * z, z);
        const Eigen::Vector3d p_layer = T_layer_sensor * p_sensor;
        lo = lo.cwiseMin(p_layer);
        hi = hi.cwiseMax(p_layer);
      }
      appendBlocksOfBox(lo, hi, block_size, keys);
    }
  }

  // With carving, existing blocks anywhere in the frustum may be cleared as well.
  if (config_.carve_free_space) {
    const double a_left = (-0.5 - intrinsics.cx_px) / intrinsics.fx_px;
    const double a_right = (width - 0.5 - intrinsics.cx_px) / intrinsics.fx_px;
    const double b_top = (-0.5 - intrinsics.cy_px) / intrinsics.fy_px;
    const double b_bottom = (height - 0.5 - intrinsics.cy_px) / intrinsics.fy_px;
    const double z_far = double(config_.max_range_m) + truncation;
    for (const auto& [index, block] : layer.blocks()) {
      int outside[6] = {0, 0, 0, 0, 0, 0};
      for (int corner = 0; corner < 8; ++corner) {
        const BlockIndex c = index + BlockIndex(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
        const Eigen::Vector3d p = T_sensor_layer * layer.blockOrigin(c);
        outside[0] += p.z() < kMinVoxelDepthM;
        outside[1] += p.z() > z_far;
        outside[2] += p.x() < a_left * p.z();
        outside[3] += p.x() > a_right * p.z();
        outside[4] += p.y() < b_top * p.z();
        outside[5] += p.y() > b_bottom * p.z();
      }
      if (std::none_of(std::begin(outside), std::end(outside), [](int n) { return n == 8; }))
        keys.push_back(packBlockIndex(index));
    }
  }

  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  stats.candidate_blocks = keys.size();

  layer.beginChange();
  struct Candidate {
    BlockIndex index;
    Block* existing;  // nullptr: not allocated yet
  };
  std::vector<Candidate> candidates;
  candidates.reserve(keys.size());
  for (const std::uint64_t key : keys) {
    const BlockIndex index = unpackBlockIndex(key);
    candidates.push_back({index, layer.findBlock(index)});
  }

  // Per-thread results: updated counts and the new blocks that received data.
  struct Local {
    std::size_t updated_blocks = 0, updated_voxels = 0;
    std::vector<std::pair<BlockIndex, std::unique_ptr<Block>>> new_blocks;
    std::vector<Block*> changed;
  };
  auto process = [&](std::size_t begin, std::size_t end, Local& local) {
    std::unique_ptr<Block> scratch;
    for (std::size_t i = begin; i < end; ++i) {
      const Candidate& c = candidates[i];
      Block* target = c.existing;
      if (!target) {
        if (!scratch) scratch = std::make_unique<Block>();
        target = scratch.get();
      }
      const int n = integrateBlock(frame, config_, voxel_size, epsilon, c.index, *target);
      if (n == 0) continue;
      ++local.updated_blocks;
      local.updated_voxels += std::size_t(n);
      if (c.existing)
        local.changed.push_back(c.existing);
      else
        local.new_blocks.emplace_back(c.index, std::move(scratch));
    }
  };

  std::vector<Local> locals;
  if (config_.num_threads == 1) {
    locals.resize(1);
    process(0, candidates.size(), locals[0]);
  } else {
    tbb::enumerable_thread_specific<Local> per_thread;
    auto run = [&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, candidates.size(), 16),
                        [&](const tbb::blocked_range<std::size_t>& range) {
                          process(range.begin(), range.end(), per_thread.local());
                        });
    };
    if (config_.num_threads > 1) {
      tbb::task_arena arena(config_.num_threads);
      arena.execute(run);
    } else {
      run();
    }
    for (Local& local : per_thread) locals.push_back(std::move(local));
  }

  for (Local& local : locals) {
    stats.updated_blocks += local.updated_blocks;
    stats.updated_voxels += local.updated_voxels;
    stats.new_blocks += local.new_blocks.size();
    for (Block* block : local.changed) layer.markChanged(*block);
    for (auto& [index, block] : local.new_blocks) layer.insertBlock(index, std::move(block));
  }
  return stats;
}

}  // namespace hobos::tsdf
