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
  const float* scale;    // per pixel: depth difference -> signed distance (0: rejected)
};

// Depth statistics of one pixel tile: the slab of the tile's frustum between
// z_min - band and z_max + band holds every voxel the tile can update.
struct Tile {
  float z_min = std::numeric_limits<float>::infinity();
  float z_max = 0.0f;               // 0: no valid pixel
  float band = 0.0f;                // d_max / (smallest distance scale in the tile)
  BlockIndex blocks_lo, blocks_hi;  // the block box of the slab
};

// Updates one block by Eq. (1); returns the number of voxels updated. kScaled: the
// depth difference is multiplied by the pixel's scale (point-to-plane, incidence test).
template <bool kScaled>
int integrateBlock(const FrameView& frame, const IntegratorConfig& config, float voxel_size_m,
                   float epsilon_m, const BlockIndex& index, Block& block) {
  const Eigen::Vector3f origin_layer =
      (index.cast<float>() * float(kBlockVoxels) * voxel_size_m).array() + 0.5f * voxel_size_m;
  const Eigen::Vector3f p0 = frame.R_sensor_layer * origin_layer + frame.t_sensor_layer;
  const Eigen::Vector3f dx = frame.R_sensor_layer.col(0) * voxel_size_m;
  const Eigen::Vector3f dy = frame.R_sensor_layer.col(1) * voxel_size_m;
  const Eigen::Vector3f dz = frame.R_sensor_layer.col(2) * voxel_size_m;
  const float truncation = config.truncation_m;
  const bool carve = config.carve_free_space;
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
        const int pixel = v * frame.width + u;
        const float depth = frame.depth_m[pixel];
        if (depth <= 0.0f) continue;
        // Signed distance, positive in front of the surface.
        float d = depth - p.z();
        if constexpr (kScaled) {
          const float s = frame.scale[pixel];
          if (s <= 0.0f) continue;
          d *= s;
        }
        if (d < -truncation) continue;
        if (d > truncation) {
          if (!carve) continue;  // paper: |d| > d_max is not integrated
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

// Per pixel of one row, the factor s = |n . r| that turns the depth difference along the
// optical axis into the distance to the surface's tangent plane (n: unit normal from
// central differences of the back-projected neighbours, r = (rx, ry, 1)); exact for planes.
// s = 0 marks a pixel seen at more than the incidence limit from its normal; where no
// normal can be estimated, s = 1.
void distanceScaleRow(const float* depth, int width, int v, const float* rx, const float* ry,
                      bool to_plane, float cos2_min, float* scale) {
  const float* up = depth - width;
  const float* down = depth + width;
  scale[0] = scale[width - 1] = 1.0f;
  for (int u = 1; u + 1 < width; ++u) {
    const float zl = depth[u - 1], zr = depth[u + 1], zu = up[u], zd = down[u];
    scale[u] = 1.0f;
    if (depth[u] <= 0.0f || zl <= 0.0f || zr <= 0.0f || zu <= 0.0f || zd <= 0.0f) continue;
    const Eigen::Vector3f du(rx[u + 1] * zr - rx[u - 1] * zl, ry[v] * (zr - zl), zr - zl);
    const Eigen::Vector3f dv(rx[u] * (zd - zu), ry[v + 1] * zd - ry[v - 1] * zu, zd - zu);
    const Eigen::Vector3f n = du.cross(dv);
    const float n2 = n.squaredNorm();
    if (!(n2 > 0.0f)) continue;
    const float dot = n.x() * rx[u] + n.y() * ry[v] + n.z();
    const float r2 = rx[u] * rx[u] + ry[v] * ry[v] + 1.0f;
    if (dot * dot < cos2_min * n2 * r2) {
      scale[u] = 0.0f;  // grazing incidence
    } else if (to_plane) {
      scale[u] = std::abs(dot) / std::sqrt(n2);
    }
  }
}

// Block keys as bits of a dense box in block coordinates: deduplicates a frame's candidate
// blocks and lists them in a fixed order, far faster than sorting the duplicates.
class BlockSet {
 public:
  BlockSet(const BlockIndex& lo, const BlockIndex& hi)
      : lo_(lo), size_(hi - lo + BlockIndex::Ones()), bits_(std::size_t(size_.prod()), 0) {}
  void insertBox(const BlockIndex& a, const BlockIndex& b) {
    for (int z = a.z(); z <= b.z(); ++z)
      for (int y = a.y(); y <= b.y(); ++y) {
        std::uint8_t* row = &bits_[offset({a.x(), y, z})];
        std::fill(row, row + (b.x() - a.x() + 1), std::uint8_t{1});
      }
  }
  void insert(const BlockIndex& b) {
    if ((b.array() >= lo_.array()).all() && (b.array() < (lo_ + size_).array()).all())
      bits_[offset(b)] = 1;
    else
      extra_.push_back(b);
  }
  [[nodiscard]] std::vector<BlockIndex> list() const {
    std::vector<BlockIndex> out;
    for (int z = 0; z < size_.z(); ++z)
      for (int y = 0; y < size_.y(); ++y)
        for (int x = 0; x < size_.x(); ++x)
          if (bits_[offset(lo_ + BlockIndex(x, y, z))]) out.push_back(lo_ + BlockIndex(x, y, z));
    out.insert(out.end(), extra_.begin(), extra_.end());
    return out;
  }

 private:
  [[nodiscard]] std::size_t offset(const BlockIndex& b) const {
    const BlockIndex r = b - lo_;
    return (std::size_t(r.z()) * size_.y() + r.y()) * size_.x() + r.x();
  }
  BlockIndex lo_, size_;
  std::vector<std::uint8_t> bits_;
  std::vector<BlockIndex> extra_;  // outside the box (carving); never duplicated
};

}  // namespace

// The arena that runs the parallel loops, made once per integrator.
struct TsdfIntegrator::Threads {
  explicit Threads(int n) {
    if (n > 0) arena.initialize(n);  // else as many threads as cores
  }
  tbb::task_arena arena;
};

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
  if (!(max_incidence_rad < 1.5707963f))
    return fail("the incidence limit must be under 90 degrees");
  if (distance_mode == DistanceMode::kPointToPlane && !(max_incidence_rad > 0.0f))
    return fail("point-to-plane distances need an incidence limit (max_incidence_rad > 0)");
  return true;
}

TsdfIntegrator::TsdfIntegrator(IntegratorConfig config) : config_(config) {
  if (config_.num_threads != 1) threads_ = std::make_shared<Threads>(config_.num_threads);
}
TsdfIntegrator::~TsdfIntegrator() = default;
TsdfIntegrator::TsdfIntegrator(const TsdfIntegrator&) = default;
TsdfIntegrator& TsdfIntegrator::operator=(const TsdfIntegrator&) = default;

IntegrationStats TsdfIntegrator::integrateDepth(TsdfLayer& layer, const DepthImage& depth,
                                                const PinholeIntrinsics& K,
                                                const Transform& T_layer_sensor) const {
  IntegrationStats stats;
  const int width = depth.width_px;
  const int height = depth.height_px;
  if (width <= 0 || height <= 0) return stats;
  const float voxel_size = layer.voxelSize();
  const double block_size = layer.blockSize();
  const float truncation = config_.truncation_m;
  const float epsilon = config_.dropoff_epsilon_m > 0.0f ? config_.dropoff_epsilon_m : voxel_size;
  const bool scaled =
      config_.distance_mode == DistanceMode::kPointToPlane || config_.max_incidence_rad > 0.0f;

  // Runs body(begin, end) over [0, n), on this integrator's threads unless single-threaded.
  auto forRange = [&](std::size_t n, std::size_t grain, auto&& body) {
    if (!threads_ || n <= grain) return body(std::size_t{0}, n);
    threads_->arena.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, n, grain),
          [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
    });
  };

  // Valid measurements only: finite and inside the range limits.
  std::vector<float> clean(depth.depth_m.size());
  const float min_range = config_.min_range_m, max_range = config_.max_range_m;
  forRange(clean.size(), 1 << 15, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const float z = depth.depth_m[i];
      clean[i] = (z >= min_range && z <= max_range) ? z : 0.0f;
    }
  });

  // Rays of the pixel columns and rows: r = (rx[u], ry[v], 1).
  std::vector<float> rx(width), ry(height);
  for (int u = 0; u < width; ++u) rx[u] = float((u - K.cx_px) / K.fx_px);
  for (int v = 0; v < height; ++v) ry[v] = float((v - K.cy_px) / K.fy_px);
  std::vector<float> scale;
  if (scaled) {
    scale.assign(clean.size(), 1.0f);
    const float cos_min =
        config_.max_incidence_rad > 0.0f ? std::cos(config_.max_incidence_rad) : 0.0f;
    const bool to_plane = config_.distance_mode == DistanceMode::kPointToPlane;
    forRange(std::size_t(std::max(height - 2, 0)), 16, [&](std::size_t begin, std::size_t end) {
      for (std::size_t row = begin; row < end; ++row) {
        const int v = int(row) + 1;
        distanceScaleRow(&clean[std::size_t(v) * width], width, v, rx.data(), ry.data(), to_plane,
                         cos_min * cos_min, &scale[std::size_t(v) * width]);
      }
    });
    for (std::size_t i = 0; i < clean.size(); ++i)
      if (scale[i] <= 0.0f) clean[i] = 0.0f;  // rejected: no measurement from here on
  }

  const Eigen::Matrix3d R = T_layer_sensor.linear();
  const Eigen::Vector3d t_ls = T_layer_sensor.translation();
  // Tiles of pixels and the slab of space each can update: |d| <= d_max holds where
  // |depth - z| <= d_max / s.
  const int tile = config_.tile_px;
  const int tiles_x = (width + tile - 1) / tile, tiles_y = (height + tile - 1) / tile;
  std::vector<Tile> tiles(std::size_t(tiles_x) * tiles_y);
  forRange(std::size_t(tiles_y), 4, [&](std::size_t begin, std::size_t end) {
    for (std::size_t ty = begin; ty < end; ++ty)
      for (int tx = 0; tx < tiles_x; ++tx) {
        Tile& t = tiles[ty * tiles_x + tx];
        float z_lo = std::numeric_limits<float>::infinity(), z_hi = 0.0f, s_min = 1.0f;
        const int v_end = std::min(int(ty + 1) * tile, height);
        const int u_begin = tx * tile, u_end = std::min((tx + 1) * tile, width);
        for (int v = int(ty) * tile; v < v_end; ++v) {
          const float* row = &clean[std::size_t(v) * width];
          for (int u = u_begin; u < u_end; ++u) {  // branch-free, so that it vectorizes
            z_lo = std::min(z_lo, row[u] > 0.0f ? row[u] : std::numeric_limits<float>::infinity());
            z_hi = std::max(z_hi, row[u]);
          }
          if (scaled) {
            const float* s = &scale[std::size_t(v) * width];
            for (int u = u_begin; u < u_end; ++u)
              s_min = std::min(s_min, row[u] > 0.0f ? s[u] : 1.0f);
          }
        }
        t.z_min = z_lo;
        t.z_max = z_hi;
        t.band = truncation / std::max(s_min, 1e-3f);
        if (t.z_max <= 0.0f) continue;
        // The block box of the tile's slab: the slab is convex, so the box of its eight
        // corners holds it.
        const double z_near = std::max(double(t.z_min) - t.band, double(kMinVoxelDepthM));
        const double z_far = double(t.z_max) + t.band;
        const double u_edge[2] = {tx * tile - 0.5, std::min((tx + 1) * tile, width) - 0.5};
        const double v_edge[2] = {double(ty) * tile - 0.5,
                                  std::min(int(ty + 1) * tile, height) - 0.5};
        Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
        Eigen::Vector3d hi = -lo;
        for (int corner = 0; corner < 8; ++corner) {
          const double z = (corner & 4) ? z_far : z_near;
          const Eigen::Vector3d p_sensor((u_edge[corner & 1] - K.cx_px) / K.fx_px * z,
                                         (v_edge[(corner >> 1) & 1] - K.cy_px) / K.fy_px * z, z);
          const Eigen::Vector3d p_layer = R * p_sensor + t_ls;
          lo = lo.cwiseMin(p_layer);
          hi = hi.cwiseMax(p_layer);
        }
        t.blocks_lo = (lo / block_size).array().floor().cast<int>();
        t.blocks_hi = (hi / block_size).array().floor().cast<int>();
      }
  });

  // Candidate blocks: the union of the tiles' block boxes.
  BlockIndex all_lo = BlockIndex::Constant(std::numeric_limits<int>::max());
  BlockIndex all_hi = BlockIndex::Constant(std::numeric_limits<int>::min());
  bool any = false;
  for (const Tile& t : tiles) {
    if (t.z_max <= 0.0f) continue;
    any = true;
    all_lo = all_lo.cwiseMin(t.blocks_lo);
    all_hi = all_hi.cwiseMax(t.blocks_hi);
  }
  if (!any && !config_.carve_free_space) return stats;
  if (!any) all_lo = all_hi = BlockIndex::Zero();
  BlockSet block_set(all_lo, all_hi);
  for (const Tile& t : tiles)
    if (t.z_max > 0.0f) block_set.insertBox(t.blocks_lo, t.blocks_hi);

  const Transform T_sensor_layer = T_layer_sensor.inverse();
  // With carving, existing blocks anywhere in the frustum may be cleared as well.
  if (config_.carve_free_space) {
    const double a_left = (-0.5 - K.cx_px) / K.fx_px;
    const double a_right = (width - 0.5 - K.cx_px) / K.fx_px;
    const double b_top = (-0.5 - K.cy_px) / K.fy_px;
    const double b_bottom = (height - 0.5 - K.cy_px) / K.fy_px;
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
        block_set.insert(index);
    }
  }
  const std::vector<BlockIndex> candidates = block_set.list();
  stats.candidate_blocks = candidates.size();

  FrameView frame{T_sensor_layer.linear().cast<float>(),
                  T_sensor_layer.translation().cast<float>(),
                  float(K.fx_px),
                  float(K.fy_px),
                  float(K.cx_px),
                  float(K.cy_px),
                  width,
                  height,
                  clean.data(),
                  scaled ? scale.data() : nullptr};

  // A block whose depth range misses every slab of the tiles it projects onto gets nothing
  // (not used with carving, where blocks in front of the band are updated too).
  auto missesTheBand = [&](const BlockIndex& index) {
    if (config_.carve_free_space) return false;
    float z_lo = std::numeric_limits<float>::infinity(), z_hi = -z_lo;
    float u_lo = z_lo, u_hi = -z_lo, v_lo = z_lo, v_hi = -z_lo;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3f p =
          frame.R_sensor_layer *
              (index + BlockIndex(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1)).cast<float>() *
              float(block_size) +
          frame.t_sensor_layer;
      if (p.z() < kMinVoxelDepthM) return false;  // straddles the camera plane: no test
      z_lo = std::min(z_lo, p.z());
      z_hi = std::max(z_hi, p.z());
      const float u = frame.fx * p.x() / p.z() + frame.cx, v = frame.fy * p.y() / p.z() + frame.cy;
      u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u);
      v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
    }
    if (u_hi < -0.5f || v_hi < -0.5f || u_lo > width - 0.5f || v_lo > height - 0.5f) return true;
    const int tx0 = std::max(int(std::floor((u_lo + 0.5f) / tile)), 0);
    const int tx1 = std::min(int(std::floor((u_hi + 0.5f) / tile)), tiles_x - 1);
    const int ty0 = std::max(int(std::floor((v_lo + 0.5f) / tile)), 0);
    const int ty1 = std::min(int(std::floor((v_hi + 0.5f) / tile)), tiles_y - 1);
    if ((tx1 - tx0 + 1) * (ty1 - ty0 + 1) > 256) return false;  // not worth the scan
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx) {
        const Tile& t = tiles[std::size_t(ty) * tiles_x + tx];
        if (t.z_max > 0.0f && z_hi >= t.z_min - t.band && z_lo <= t.z_max + t.band) return false;
      }
    return true;
  };

  layer.beginChange();
  std::vector<Block*> existing(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i) existing[i] = layer.findBlock(candidates[i]);

  // Per-thread results: updated counts and the new blocks that received data.
  struct Local {
    std::size_t updated_blocks = 0, updated_voxels = 0;
    std::vector<std::pair<BlockIndex, std::unique_ptr<Block>>> new_blocks;
    std::vector<Block*> changed;
  };
  tbb::enumerable_thread_specific<Local> per_thread;
  forRange(candidates.size(), 16, [&](std::size_t begin, std::size_t end) {
    Local& local = per_thread.local();
    std::unique_ptr<Block> scratch;
    for (std::size_t i = begin; i < end; ++i) {
      if (missesTheBand(candidates[i])) continue;
      Block* target = existing[i];
      if (!target) {
        if (!scratch) scratch = std::make_unique<Block>();
        target = scratch.get();
      }
      const int n =
          scaled
              ? integrateBlock<true>(frame, config_, voxel_size, epsilon, candidates[i], *target)
              : integrateBlock<false>(frame, config_, voxel_size, epsilon, candidates[i], *target);
      if (n == 0) continue;
      ++local.updated_blocks;
      local.updated_voxels += std::size_t(n);
      if (existing[i])
        local.changed.push_back(existing[i]);
      else
        local.new_blocks.emplace_back(candidates[i], std::move(scratch));
    }
  });

  for (Local& local : per_thread) {
    stats.updated_blocks += local.updated_blocks;
    stats.updated_voxels += local.updated_voxels;
    stats.new_blocks += local.new_blocks.size();
    for (Block* block : local.changed) layer.markChanged(*block);
    for (auto& [index, block] : local.new_blocks) layer.insertBlock(index, std::move(block));
  }
  return stats;
}

}  // namespace hobos::tsdf
