#include "hobos/sim/ray_caster.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "hobos/sim/embree_scene.h"

namespace hobos::sim {

struct RayCaster::Impl {
  explicit Impl(const WorldMesh& mesh) : embree(mesh), surface_ids(mesh.surface_ids) {
    surface_ids.resize(mesh.triangles.size(), 0);
  }
  EmbreeScene embree;
  std::vector<std::uint32_t> surface_ids;  // one per triangle
};

RayCaster::RayCaster(const WorldMesh& mesh) : impl_(std::make_unique<Impl>(mesh)) {}

RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;

std::optional<RayHit> RayCaster::castRay(const Vec3d& origin, const Vec3d& direction, double max_m,
                                         double min_m) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit query{};
  query.ray.org_x = float(origin.x());
  query.ray.org_y = float(origin.y());
  query.ray.org_z = float(origin.z());
  query.ray.dir_x = float(direction.x());
  query.ray.dir_y = float(direction.y());
  query.ray.dir_z = float(direction.z());
  query.ray.tnear = float(min_m);
  query.ray.tfar = float(std::min<double>(max_m, std::numeric_limits<float>::max()));
  query.ray.mask = 0xFFFFFFFFu;
  query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->embree.scene(), &context, &query);
  if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  RayHit hit;
  hit.distance_m = query.ray.tfar;
  hit.triangle = query.hit.primID;
  Vec3d normal(query.hit.Ng_x, query.hit.Ng_y, query.hit.Ng_z);
  normal.normalize();
  hit.normal_world = normal.dot(direction) > 0.0 ? -normal : normal;
  return hit;
}

bool RayCaster::occluded(const Vec3d& a, const Vec3d& b) const {
  const Vec3d delta = b - a;
  const double length = delta.norm();
  if (length <= 0.0) return false;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray{};
  ray.org_x = float(a.x());
  ray.org_y = float(a.y());
  ray.org_z = float(a.z());
  ray.dir_x = float(delta.x() / length);
  ray.dir_y = float(delta.y() / length);
  ray.dir_z = float(delta.z() / length);
  ray.tnear = 0.0f;
  ray.tfar = float(length);
  ray.mask = 0xFFFFFFFFu;
  rtcOccluded1(impl_->embree.scene(), &context, &ray);
  return ray.tfar < 0.0f;  // Embree sets tfar to -inf when the ray is blocked
}

int RayCaster::countCrossings(const Vec3d& a, const Vec3d& b, int max_count) const {
  const Vec3d delta = b - a;
  const double length = delta.norm();
  if (length <= 0.0) return 0;
  const Vec3d direction = delta / length;
  int count = 0;
  double start = 0.0;
  while (count < max_count) {
    const auto hit = castRay(a, direction, length, start);
    if (!hit) break;
    ++count;
    start = hit->distance_m + 1e-4;  // step past the surface just crossed
  }
  return count;
}

std::uint32_t RayCaster::surfaceOf(std::uint32_t triangle) const {
  assert(triangle < impl_->surface_ids.size());
  return impl_->surface_ids[triangle];
}

void RayCaster::castRays(std::span<const BatchRay> rays, std::span<BatchHit> hits) const {
  assert(rays.size() == hits.size());
  constexpr std::size_t kPacket = 16;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 packet{};  // lanes past the end of a short packet stay defined
  alignas(64) int valid[kPacket];
  for (std::size_t i = 0; i < kPacket; ++i) packet.ray.mask[i] = 0xFFFFFFFFu;  // Embree keeps it
  for (std::size_t first = 0; first < rays.size(); first += kPacket) {
    const std::size_t count = std::min(kPacket, rays.size() - first);
    for (std::size_t i = 0; i < count; ++i) {
      const BatchRay& ray = rays[first + i];
      packet.ray.org_x[i] = ray.origin_world.x();
      packet.ray.org_y[i] = ray.origin_world.y();
      packet.ray.org_z[i] = ray.origin_world.z();
      packet.ray.dir_x[i] = ray.direction_world.x();
      packet.ray.dir_y[i] = ray.direction_world.y();
      packet.ray.dir_z[i] = ray.direction_world.z();
      packet.ray.tnear[i] = ray.min_m;
      packet.ray.tfar[i] = std::min(ray.max_m, std::numeric_limits<float>::max());
    }
    for (std::size_t i = 0; i < kPacket; ++i) {
      valid[i] = i < count ? -1 : 0;  // lanes past the end are masked out
      packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, impl_->embree.scene(), &context, &packet);
    for (std::size_t i = 0; i < count; ++i) {
      BatchHit& hit = hits[first + i];
      if (packet.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
        hit = BatchHit{};
        continue;
      }
      hit.distance_m = packet.ray.tfar[i];
      hit.triangle = packet.hit.primID[i];
      hit.surface_id = impl_->surface_ids[hit.triangle];
      Vec3f normal(packet.hit.Ng_x[i], packet.hit.Ng_y[i], packet.hit.Ng_z[i]);
      normal.normalize();
      const BatchRay& ray = rays[first + i];
      hit.normal_world = normal.dot(ray.direction_world) > 0.0f ? -normal : normal;
    }
  }
}

}  // namespace hobos::sim
