#include "hobos/sim/moving_people.h"

#include <cmath>

#include "hobos/sim/mesh_shapes.h"

namespace hobos::sim {

Eigen::Vector2d walkerPosition(const Walker& walker, double time_s) {
  const auto& w = walker.waypoints_world;
  if (w.size() < 2 || !(walker.speed_mps > 0.0)) return w.empty() ? Eigen::Vector2d::Zero() : w[0];
  // The walk as one cycle of legs: the route and, unless closed, the way back.
  std::vector<Eigen::Vector2d> cycle(w.begin(), w.end());
  if (walker.closed) {
    cycle.push_back(w.front());
  } else {
    for (auto it = w.rbegin() + 1; it != w.rend(); ++it) cycle.push_back(*it);
  }
  double length = 0.0;
  for (std::size_t i = 1; i < cycle.size(); ++i) length += (cycle[i] - cycle[i - 1]).norm();
  if (!(length > 0.0)) return w[0];
  double s = std::fmod(std::max(0.0, time_s) * walker.speed_mps, length);
  for (std::size_t i = 1; i < cycle.size(); ++i) {
    const double leg = (cycle[i] - cycle[i - 1]).norm();
    if (s <= leg && leg > 0.0) return cycle[i - 1] + (s / leg) * (cycle[i] - cycle[i - 1]);
    s -= leg;
  }
  return cycle.back();
}

WorldMesh peopleMesh(const std::vector<Walker>& walkers, double time_s, int sides) {
  WorldMesh mesh;
  for (const Walker& walker : walkers) {
    const Eigen::Vector2d p = walkerPosition(walker, time_s);
    mesh.append(cylinderMesh(Vec3d(p.x(), p.y(), walker.floor_z_m), walker.radius_m,
                             walker.height_m, "person:" + walker.name, sides));
  }
  return mesh;
}

}  // namespace hobos::sim
