#include "hobos/query/obstacle_query.h"

#include <cmath>
#include <limits>

namespace hobos::query {

namespace {

constexpr double kMaxCoordinate_m = 1e6;
constexpr double kMaxSamples = 1e6;

bool finitePositive(double value) { return std::isfinite(value) && value > 0.0; }

}  // namespace

bool isQueryablePoint(const Vec3d& p_world) {
  return p_world.allFinite() && p_world.cwiseAbs().maxCoeff() <= kMaxCoordinate_m;
}

ObstacleQuery::ObstacleQuery(const manifold::ManifoldMap& map, ObstacleQueryConfig config)
    : map_(map), config_(config) {
  if (!config_.index_occupied) return;
  if (!finitePositive(config_.index_cell_m)) config_.index_cell_m = 0.4;
  index_.emplace(config_.index_cell_m,
                 [this](const tsdf::Voxel& voxel) { return isOccupied(voxel); });
  index_->update(map_);
}

OccupiedIndexStats ObstacleQuery::refresh() {
  return index_ ? index_->update(map_) : OccupiedIndexStats{};
}

template <typename Visit>
bool ObstacleQuery::forEachOccupied(const Aabb& box_world, Visit&& visit) const {
  if (index_) return index_->forEachInBox(box_world, visit);
  const auto occupied = [this](const tsdf::Voxel& voxel) { return isOccupied(voxel); };
  return forEachVoxelInBox(map_, box_world, occupied,
                           [&](const tsdf::Voxel&, const Vec3d& c) { return visit(c); });
}

float ObstacleQuery::truncation() const {
  return config_.truncation_m > 0.0f ? config_.truncation_m
                                     : map_.privateMap().config().integrator.truncation_m;
}

std::optional<ObstacleInfo> ObstacleQuery::closestObstacle(const Vec3d& p_world) const {
  if (!isQueryablePoint(p_world)) return std::nullopt;
  ObstacleInfo info;
  const double s = map_.privateMap().config().voxel_size_m;
  const std::optional<tsdf::TsdfSample> here = map_.sample(p_world);
  info.known = here && here->weight >= config_.min_weight;
  if (info.known) {
    const double d = here->distance_m;
    info.inside_obstacle = d < 0.0;
    // Inside the band (a voxel of margin below d_max, where values are not clamped).
    if (std::abs(d) < double(truncation()) - s) {
      Vec3d gradient;
      bool complete = true;
      for (int axis = 0; axis < 3 && complete; ++axis) {
        const Vec3d h = Vec3d::Unit(axis) * s;
        const auto plus = map_.sample(p_world + h), minus = map_.sample(p_world - h);
        complete = plus && minus;
        if (complete) gradient[axis] = (plus->distance_m - minus->distance_m) / (2.0 * s);
      }
      if (complete && gradient.norm() > 1e-9) {
        info.distance_m = std::abs(d);
        // Free space: down the gradient to the surface; inside: up the gradient.
        info.direction_world = (d >= 0.0 ? -gradient : gradient).normalized();
        return info;
      }
    }
  }
  // Outside the band (or no gradient): the closest occupied voxel centre in the box.
  const double r = config_.search_half_extent_m;
  double best_sq = std::numeric_limits<double>::infinity();
  Vec3d best = Vec3d::Zero();
  if (finitePositive(r)) {
    Aabb box;
    box.min = p_world - Vec3d::Constant(r);
    box.max = p_world + Vec3d::Constant(r);
    forEachOccupied(box, [&](const Vec3d& c_world) {
      const double sq = (c_world - p_world).squaredNorm();
      if (sq < best_sq) {
        best_sq = sq;
        best = c_world;
      }
      return false;
    });
  }
  if (!std::isfinite(best_sq)) {
    info.distance_m = std::numeric_limits<double>::infinity();
    info.direction_world = Vec3d::Zero();
    return info;
  }
  info.distance_m = std::sqrt(best_sq);
  info.direction_world =
      info.distance_m > 0.0 ? Vec3d((best - p_world) / info.distance_m) : Vec3d::Zero();
  return info;
}

bool ObstacleQuery::inCollision(const Vec3d& p_world, double d_des_m, double alpha_z) const {
  if (!isQueryablePoint(p_world) || !finitePositive(d_des_m) || !finitePositive(alpha_z))
    return true;
  const double c = alpha_z * d_des_m;
  if (!finitePositive(c)) return true;
  const Vec3d semi(d_des_m, d_des_m, c);
  const Vec3d inv_sq = semi.cwiseProduct(semi).cwiseInverse();
  Aabb box;
  box.min = p_world - semi;
  box.max = p_world + semi;
  return forEachOccupied(box, [&](const Vec3d& c_world) {
    // Eq. (4) multiplied by d_obs^2: offset^T diag(...) offset <= 1 (also for d_obs = 0).
    const Vec3d offset = c_world - p_world;
    return offset.cwiseProduct(offset).dot(inv_sq) <= 1.0;
  });
}

bool ObstacleQuery::segmentInCollision(const Vec3d& a_world, const Vec3d& b_world, double d_des_m,
                                       double alpha_z, double step_m) const {
  if (!isQueryablePoint(a_world) || !isQueryablePoint(b_world) || !finitePositive(step_m))
    return true;
  const double length = (b_world - a_world).norm();
  const double intervals = std::ceil(length / step_m);
  if (!(intervals <= kMaxSamples)) return true;
  const int n = std::max(1, int(intervals));
  for (int i = 0; i <= n; ++i) {
    const Vec3d p = a_world + (b_world - a_world) * (double(i) / n);
    if (inCollision(p, d_des_m, alpha_z)) return true;
  }
  return false;
}

bool ObstacleQuery::pathInCollision(std::span<const Vec3d> points_world, double d_des_m,
                                    double alpha_z, double step_m) const {
  if (points_world.empty()) return false;
  if (points_world.size() == 1) return inCollision(points_world.front(), d_des_m, alpha_z);
  for (std::size_t i = 1; i < points_world.size(); ++i)
    if (segmentInCollision(points_world[i - 1], points_world[i], d_des_m, alpha_z, step_m))
      return true;
  return false;
}

}  // namespace hobos::query
