#pragma once
// Collision-free smoothing of a polyline path with a clamped uniform cubic B-spline
// (paper 000 Section V-C). The control polygon is the path itself, with points inserted along
// long segments so the curve stays close to it. The curve is sampled densely and every
// sample is checked; where one collides, the nearest corner of the path is made a triple
// control point, which pins the curve to the path's two segments around it, and the curve is
// rebuilt. With every corner tripled the curve is the polyline itself, so the repair ends;
// if even the polyline has a colliding sample the original path is returned unchanged.

#include <functional>
#include <string>
#include <vector>

#include "hobos/core/types.h"

namespace hobos::plan {

struct BSplineSmootherConfig {
  double control_spacing_m = 0.3;  // at most this far between control points along the path
  double sample_spacing_m = 0.02;  // samples of the curve, each checked for validity
  int max_repairs = 1000;          // repair rounds at most (each triples at least one corner)
  [[nodiscard]] bool isValid(std::string* error = nullptr) const;
};

struct SmoothingResult {
  std::vector<Vec3d> samples;      // the smoothed path, dense, first and last equal the input's
  bool smoothed = false;           // false: `samples` is the original path (nothing better found)
  int repairs = 0;                 // corners pinned to the original path
  bool all_samples_valid = false;  // every returned sample passed the validity function
};

class BSplineSmoother {
 public:
  explicit BSplineSmoother(const BSplineSmootherConfig& config = BSplineSmootherConfig{});

  [[nodiscard]] SmoothingResult smooth(const std::vector<Vec3d>& path,
                                       const std::function<bool(const Vec3d&)>& valid) const;

 private:
  BSplineSmootherConfig config_;
};

// Samples of the clamped uniform cubic B-spline with these control points (at least one);
// about `sample_spacing_m` apart along the control polygon, the first and last control
// points included.
[[nodiscard]] std::vector<Vec3d> sampleCubicBSpline(const std::vector<Vec3d>& control,
                                                    double sample_spacing_m);

}  // namespace hobos::plan
