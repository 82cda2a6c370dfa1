#include "hobos/sim/analytic_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hobos::sim {
namespace {

double boxDistance(const Vec3d& p, const Vec3d& lo, const Vec3d& hi) {
  const Vec3d center = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  const Vec3d q = (p - center).cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// Entry and exit distances of a ray through a box (slab method).
bool rayBox(const Vec3d& o, const Vec3d& d, const Vec3d& lo, const Vec3d& hi, double& t_in,
            double& t_out) {
  t_in = -std::numeric_limits<double>::infinity();
  t_out = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    if (std::abs(d[axis]) < 1e-15) {
      if (o[axis] < lo[axis] || o[axis] > hi[axis]) return false;
      continue;
    }
    double t0 = (lo[axis] - o[axis]) / d[axis], t1 = (hi[axis] - o[axis]) / d[axis];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
  }
  return t_in <= t_out;
}

struct DistanceTo {
  const Vec3d& p;
  double operator()(const Sphere& s) const { return (p - s.center_m).norm() - s.radius_m; }
  double operator()(const Box& b) const { return boxDistance(p, b.min_m, b.max_m); }
  double operator()(const Room& r) const { return -boxDistance(p, r.min_m, r.max_m); }
  double operator()(const Plane& pl) const { return pl.normal.dot(p) - pl.offset_m; }
};

struct RayHit {
  const Vec3d& o;
  const Vec3d& d;
  std::optional<double> operator()(const Sphere& s) const {
    const Vec3d oc = o - s.center_m;
    const double b = oc.dot(d), c = oc.squaredNorm() - s.radius_m * s.radius_m;
    const double disc = b * b - c;
    if (disc < 0.0) return std::nullopt;
    const double root = std::sqrt(disc);
    if (-b - root > 0.0) return -b - root;
    if (-b + root > 0.0) return -b + root;
    return std::nullopt;
  }
  std::optional<double> operator()(const Box& b) const {
    double t_in, t_out;
    if (!rayBox(o, d, b.min_m, b.max_m, t_in, t_out)) return std::nullopt;
    if (t_in > 0.0) return t_in;
    return std::nullopt;  // inside a solid box: no visible surface
  }
  std::optional<double> operator()(const Room& r) const {
    double t_in, t_out;
    if (!rayBox(o, d, r.min_m, r.max_m, t_in, t_out) || t_out <= 0.0) return std::nullopt;
    return t_in > 0.0 ? std::nullopt : std::optional<double>(t_out);  // walls seen from inside
  }
  std::optional<double> operator()(const Plane& pl) const {
    const double denom = pl.normal.dot(d);
    if (std::abs(denom) < 1e-15) return std::nullopt;
    const double t = (pl.offset_m - pl.normal.dot(o)) / denom;
    return t > 0.0 ? std::optional<double>(t) : std::nullopt;
  }
};

}  // namespace

double AnalyticScene::signedDistance(const Vec3d& p_world) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Shape& shape : shapes_) best = std::min(best, std::visit(DistanceTo{p_world}, shape));
  return best;
}

std::optional<double> AnalyticScene::castRay(const Vec3d& origin_world,
                                             const Vec3d& direction_world) const {
  std::optional<double> best;
  for (const Shape& shape : shapes_) {
    const auto t = std::visit(RayHit{origin_world, direction_world}, shape);
    if (t && (!best || *t < *best)) best = t;
  }
  return best;
}

DepthImage AnalyticScene::renderDepth(const PinholeIntrinsics& K,
                                      const Transform& T_world_camera) const {
  DepthImage image(K.width_px, K.height_px);
  const Vec3d origin = T_world_camera.translation();
  for (int v = 0; v < K.height_px; ++v)
    for (int u = 0; u < K.width_px; ++u) {
      const Vec3d ray_camera((u - K.cx_px) / K.fx_px, (v - K.cy_px) / K.fy_px, 1.0);
      const double length = ray_camera.norm();
      const Vec3d direction = T_world_camera.linear() * (ray_camera / length);
      if (const auto t = castRay(origin, direction)) image.at(u, v) = float(*t / length);
    }
  return image;
}

Transform lookAt(const Vec3d& eye_world, const Vec3d& target_world) {
  const Vec3d forward = (target_world - eye_world).normalized();
  Vec3d up_hint = Vec3d::UnitZ();
  if (std::abs(forward.dot(up_hint)) > 0.99) up_hint = Vec3d::UnitY();
  const Vec3d right = forward.cross(up_hint).normalized();  // camera x
  const Vec3d down = forward.cross(right);                  // camera y
  Transform T = Transform::Identity();
  T.linear().col(0) = right;
  T.linear().col(1) = down;
  T.linear().col(2) = forward;
  T.translation() = eye_world;
  return T;
}

}  // namespace hobos::sim
