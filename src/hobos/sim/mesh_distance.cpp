#include "hobos/sim/mesh_distance.h"

#include <limits>
#include <stdexcept>

#include "hobos/sim/embree_scene.h"

namespace hobos::sim {

Vec3d closestPointOnTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;  // vertex a
  const Vec3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;  // vertex b
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));  // edge ab
  const Vec3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;  // vertex c
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));  // edge ac
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)  // edge bc
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);  // inside the face
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct MeshDistance::Impl {
  explicit Impl(const WorldMesh& mesh) : embree(mesh) {}
  EmbreeScene embree;
};

namespace {

struct QueryState {
  const MeshDistance* owner;
  const std::vector<Vec3f>* vertices;
  const std::vector<std::array<std::uint32_t, 3>>* triangles;
  Vec3d p;
  std::optional<ClosestPoint> best;
};

// Called by Embree for each triangle whose bounds the query sphere reaches.
bool closestPointCallback(RTCPointQueryFunctionArguments* args) {
  auto& state = *static_cast<QueryState*>(args->userPtr);
  const auto& t = (*state.triangles)[args->primID];
  const auto& v = *state.vertices;
  const Vec3d q = closestPointOnTriangle(state.p, v[t[0]].cast<double>(), v[t[1]].cast<double>(),
                                         v[t[2]].cast<double>());
  const double d = (q - state.p).norm();
  if (d >= args->query->radius) return false;
  args->query->radius = float(d);
  state.best = ClosestPoint{q, d, args->primID};
  return true;  // the radius shrank
}

}  // namespace

MeshDistance::MeshDistance(const WorldMesh& mesh) : impl_(std::make_unique<Impl>(mesh)) {}

MeshDistance::~MeshDistance() = default;
MeshDistance::MeshDistance(MeshDistance&&) noexcept = default;
MeshDistance& MeshDistance::operator=(MeshDistance&&) noexcept = default;

std::optional<ClosestPoint> MeshDistance::closest(const Vec3d& p_world, double max_m) const {
  RTCPointQuery query;
  query.x = float(p_world.x());
  query.y = float(p_world.y());
  query.z = float(p_world.z());
  query.time = 0.0f;
  query.radius = float(std::min<double>(max_m, std::numeric_limits<float>::max()));
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  QueryState state{this, &impl_->embree.vertices(), &impl_->embree.triangles(), p_world,
                   std::nullopt};
  rtcPointQuery(impl_->embree.scene(), &query, &context, closestPointCallback, &state);
  return state.best;
}

}  // namespace hobos::sim
