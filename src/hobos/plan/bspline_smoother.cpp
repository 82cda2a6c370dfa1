#include "hobos/plan/bspline_smoother.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hobos::plan {

namespace {

// The polyline with consecutive duplicates removed.
std::vector<Vec3d> dedupe(const std::vector<Vec3d>& path) {
  std::vector<Vec3d> out;
  for (const Vec3d& p : path) {
    if (out.empty() || (p - out.back()).norm() > 1e-9) out.push_back(p);
  }
  return out;
}

// Control points from the path: the ends tripled (the curve is clamped), the corners with
// `pinned` tripled, and points inserted along each segment at most `spacing` apart (at least
// one per segment, so no span mixes points of three different segments). `corner_of[k]` is
// the index of the path vertex nearest to control point k.
void buildControl(const std::vector<Vec3d>& path, const std::vector<bool>& pinned, double spacing,
                  std::vector<Vec3d>* control, std::vector<int>* corner_of) {
  control->clear();
  corner_of->clear();
  const int n = static_cast<int>(path.size());
  for (int i = 0; i < n; ++i) {
    const int copies = (i == 0 || i == n - 1 || pinned[static_cast<std::size_t>(i)]) ? 3 : 1;
    for (int c = 0; c < copies; ++c) {
      control->push_back(path[static_cast<std::size_t>(i)]);
      corner_of->push_back(i);
    }
    if (i + 1 == n) break;
    const Vec3d& a = path[static_cast<std::size_t>(i)];
    const Vec3d& b = path[static_cast<std::size_t>(i + 1)];
    const int pieces = std::max(2, static_cast<int>(std::ceil((b - a).norm() / spacing)));
    for (int k = 1; k < pieces; ++k) {
      const double t = static_cast<double>(k) / pieces;
      control->push_back(a + t * (b - a));
      corner_of->push_back(t < 0.5 ? i : i + 1);
    }
  }
}

Vec3d evalSpan(const Vec3d& p0, const Vec3d& p1, const Vec3d& p2, const Vec3d& p3, double u) {
  const double u2 = u * u;
  const double u3 = u2 * u;
  const double b0 = (1.0 - u) * (1.0 - u) * (1.0 - u) / 6.0;
  const double b1 = (3.0 * u3 - 6.0 * u2 + 4.0) / 6.0;
  const double b2 = (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0) / 6.0;
  const double b3 = u3 / 6.0;
  return b0 * p0 + b1 * p1 + b2 * p2 + b3 * p3;
}

// Samples with, for each, the index of the first control point of its span.
std::vector<Vec3d> sampleWithSpans(const std::vector<Vec3d>& control, double spacing,
                                   std::vector<int>* span_of) {
  std::vector<Vec3d> out;
  if (span_of != nullptr) span_of->clear();
  if (control.empty()) return out;
  if (control.size() < 4) {  // too few for a cubic span: the control polygon itself
    for (std::size_t i = 0; i < control.size(); ++i) {
      out.push_back(control[i]);
      if (span_of != nullptr) span_of->push_back(0);
    }
    return out;
  }
  out.push_back(control.front());  // clamped: a triple end point is on the curve
  if (span_of != nullptr) span_of->push_back(0);
  for (std::size_t k = 0; k + 3 < control.size(); ++k) {
    const double polygon = (control[k + 1] - control[k]).norm() +
                           (control[k + 2] - control[k + 1]).norm() +
                           (control[k + 3] - control[k + 2]).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(polygon / (3.0 * spacing))));
    for (int s = 1; s <= steps; ++s) {
      const double u = static_cast<double>(s) / steps;
      out.push_back(evalSpan(control[k], control[k + 1], control[k + 2], control[k + 3], u));
      if (span_of != nullptr) span_of->push_back(static_cast<int>(k));
    }
  }
  out.back() = control.back();  // exact end
  return out;
}

// Samples along the polyline, about `spacing` apart, vertices included.
std::vector<Vec3d> densePolyline(const std::vector<Vec3d>& path, double spacing) {
  std::vector<Vec3d> out;
  if (path.empty()) return out;
  out.push_back(path.front());
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec3d d = path[i] - path[i - 1];
    const int steps = std::max(1, static_cast<int>(std::ceil(d.norm() / spacing)));
    for (int s = 1; s <= steps; ++s)
      out.push_back(path[i - 1] + (static_cast<double>(s) / steps) * d);
  }
  return out;
}

}  // namespace

bool BSplineSmootherConfig::isValid(std::string* error) const {
  auto fail = [error](const char* why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!(control_spacing_m > 0.0) || !std::isfinite(control_spacing_m)) {
    return fail("control_spacing_m must be positive");
  }
  if (!(sample_spacing_m > 0.0) || !std::isfinite(sample_spacing_m)) {
    return fail("sample_spacing_m must be positive");
  }
  if (max_repairs < 0) return fail("max_repairs must be non-negative");
  return true;
}

BSplineSmoother::BSplineSmoother(const BSplineSmootherConfig& config) : config_(config) {
  std::string error;
  if (!config.isValid(&error)) throw std::invalid_argument("BSplineSmootherConfig: " + error);
}

std::vector<Vec3d> sampleCubicBSpline(const std::vector<Vec3d>& control, double sample_spacing_m) {
  return sampleWithSpans(control, sample_spacing_m, nullptr);
}

SmoothingResult BSplineSmoother::smooth(const std::vector<Vec3d>& path_in,
                                        const std::function<bool(const Vec3d&)>& valid) const {
  SmoothingResult result;
  const std::vector<Vec3d> path = dedupe(path_in);
  auto all_valid = [&valid](const std::vector<Vec3d>& samples) {
    return std::all_of(samples.begin(), samples.end(),
                       [&valid](const Vec3d& p) { return p.allFinite() && valid(p); });
  };
  auto fallback = [&]() {
    result.samples = path_in;
    result.smoothed = false;
    result.all_samples_valid = valid && all_valid(densePolyline(path_in, config_.sample_spacing_m));
    return result;
  };
  if (!valid || path.size() < 3) return fallback();  // nothing to smooth on a line

  std::vector<bool> pinned(path.size(), false);
  std::vector<Vec3d> control;
  std::vector<int> corner_of;
  std::vector<int> span_of;
  for (int round = 0; round <= config_.max_repairs; ++round) {
    buildControl(path, pinned, config_.control_spacing_m, &control, &corner_of);
    std::vector<Vec3d> samples = sampleWithSpans(control, config_.sample_spacing_m, &span_of);
    bool changed = false;
    bool collided = false;
    for (std::size_t s = 0; s < samples.size(); ++s) {
      if (samples[s].allFinite() && valid(samples[s])) continue;
      collided = true;
      // Pin the corners whose control points shape this span.
      const int k = span_of[s];
      for (int j = k; j < k + 4 && j < static_cast<int>(control.size()); ++j) {
        const auto c = static_cast<std::size_t>(corner_of[static_cast<std::size_t>(j)]);
        if (!pinned[c]) {
          pinned[c] = true;
          changed = true;
          ++result.repairs;
        }
      }
    }
    if (!collided) {
      result.samples = std::move(samples);
      result.smoothed = true;
      result.all_samples_valid = true;
      return result;
    }
    if (!changed) break;  // every corner involved is pinned: the polyline itself collides
  }
  return fallback();
}

}  // namespace hobos::plan
