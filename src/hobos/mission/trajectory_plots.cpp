#include "hobos/mission/trajectory_plots.h"

#include <cmath>

namespace hobos::mission {
namespace {

// Keeps samples 0, stride, 2 stride, ... and the last.
ReportSeries thinned(ReportSeries s, std::size_t max_points) {
  if (max_points < 2 || s.time_s.size() <= max_points) return s;
  const std::size_t stride = (s.time_s.size() + max_points - 2) / (max_points - 1);
  ReportSeries out = s;
  out.time_s.clear();
  out.values.clear();
  for (std::size_t k = 0; k < s.time_s.size(); k += stride) {
    out.time_s.push_back(s.time_s[k]);
    out.values.push_back(s.values[k]);
  }
  if (out.time_s.back() != s.time_s.back()) {
    out.time_s.push_back(s.time_s.back());
    out.values.push_back(s.values.back());
  }
  return out;
}

}  // namespace

ReportSeries distanceOverTime(const std::vector<StampedPose>& reference,
                              const std::vector<StampedPose>& trajectory, std::size_t max_points) {
  ReportSeries s;
  const std::vector<std::size_t> nearest = nearestInTime(reference, trajectory);
  for (std::size_t k = 0; k < nearest.size(); ++k) {
    s.time_s.push_back(trajectory[k].time_s);
    s.values.push_back((reference[nearest[k]].T_world_robot.translation() -
                        trajectory[k].T_world_robot.translation()).norm());
  }
  return thinned(std::move(s), max_points);
}

}  // namespace hobos::mission
