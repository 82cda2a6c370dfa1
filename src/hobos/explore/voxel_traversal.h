#pragma once
// The cells a segment passes through, by the 3-D DDA of Amanatides and Woo ("A fast voxel
// traversal algorithm for ray tracing", Eurographics 1987): from the start cell, step each
// time to the face neighbour across the nearest cell boundary along the segment. Coordinates
// are in grid units: cell (i, j, k) covers [i, i+1) x [j, j+1) x [k, k+1).

#include <algorithm>
#include <cmath>
#include <limits>

#include "hobos/core/types.h"

namespace hobos::explore {

// Clips the segment a + t (b - a), t in [0, 1], to the closed box [lo, hi] (slab method).
// Returns false if it misses the box (or a coordinate is not finite); else [*t_enter, *t_exit]
// is the part inside.
[[nodiscard]] inline bool clipSegment(const Vec3d& a, const Vec3d& b, const Vec3d& lo,
                                      const Vec3d& hi, double* t_enter, double* t_exit) {
  if (!a.allFinite() || !b.allFinite()) return false;
  double t0 = 0.0, t1 = 1.0;
  for (int axis = 0; axis < 3; ++axis) {
    const double d = b[axis] - a[axis];
    if (d == 0.0) {
      if (a[axis] < lo[axis] || a[axis] > hi[axis]) return false;
      continue;
    }
    double ta = (lo[axis] - a[axis]) / d, tb = (hi[axis] - a[axis]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  *t_enter = t0;
  *t_exit = t1;
  return true;
}

// Calls visit(const Vec3i& cell) for the cells the segment from a to b passes through, in
// order: floor(a) first, floor(b) last, each cell a face neighbour of the one before, so
// |floor(b) - floor(a)|_1 + 1 cells in all. visit returns false to stop the walk; the
// function returns false if it was stopped. a and b must be finite; clip them to the grid
// first (clipSegment) so the walk stays short.
template <typename Visit>
bool walkSegment(const Vec3d& a, const Vec3d& b, Visit&& visit) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Vec3i cell = a.array().floor().cast<int>().matrix();
  const Vec3i end = b.array().floor().cast<int>().matrix();
  const Vec3d d = b - a;
  Vec3i step;
  Vec3d t_max, t_delta;  // t of the next boundary crossing per axis, t between crossings
  for (int axis = 0; axis < 3; ++axis) {
    step[axis] = end[axis] > cell[axis] ? 1 : (end[axis] < cell[axis] ? -1 : 0);
    if (step[axis] == 0) {
      t_max[axis] = t_delta[axis] = kInf;
      continue;
    }
    t_delta[axis] = 1.0 / std::abs(d[axis]);
    const double boundary = step[axis] > 0 ? cell[axis] + 1.0 : double(cell[axis]);
    t_max[axis] = (boundary - a[axis]) / d[axis];
  }
  if (!visit(static_cast<const Vec3i&>(cell))) return false;
  const int steps = (end - cell).cwiseAbs().sum();
  for (int i = 0; i < steps; ++i) {
    // The nearest crossing among the axes that have not reached the end cell yet (stepping
    // only those keeps the walk on floor(b) despite rounding).
    int axis = -1;
    for (int k = 0; k < 3; ++k)
      if (cell[k] != end[k] && (axis < 0 || t_max[k] < t_max[axis])) axis = k;
    cell[axis] += step[axis];
    t_max[axis] += t_delta[axis];
    if (!visit(static_cast<const Vec3i&>(cell))) return false;
  }
  return true;
}

}  // namespace hobos::explore
