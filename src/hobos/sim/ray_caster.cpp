#include "hobos/sim/ray_caster.h"

#include <embree3/rtcore.h>

#include <limits>
#include <stdexcept>
#include <string>

namespace hobos::sim {

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<Vec3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayCaster::RayCaster(const WorldMesh& mesh) : impl_(std::make_unique<Impl>()) {
  impl_->vertices = mesh.vertices;
  impl_->triangles = mesh.triangles;
  // Embree reads vertex buffers 16 bytes at a time: pad so the last vertex is safe.
  impl_->vertices.reserve(impl_->vertices.size() + 1);
  impl_->device = rtcNewDevice("threads=1");
  if (!impl_->device) throw std::runtime_error("Embree: cannot create a device");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  if (!impl_->triangles.empty()) {
    RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                               impl_->vertices.data(), 0, sizeof(Vec3f), impl_->vertices.size());
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               impl_->triangles.data(), 0, sizeof(std::array<std::uint32_t, 3>),
                               impl_->triangles.size());
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(impl_->scene, geometry);
    rtcReleaseGeometry(geometry);
  }
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE)
    throw std::runtime_error("Embree: cannot build the scene");
}

RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;

std::optional<RayHit> RayCaster::castRay(const Vec3d& origin, const Vec3d& direction,
                                         double max_m, double min_m) const {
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
  rtcIntersect1(impl_->scene, &context, &query);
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
  rtcOccluded1(impl_->scene, &context, &ray);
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

}  // namespace hobos::sim
