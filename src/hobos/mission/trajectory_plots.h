#pragma once
// Plot series drawn from trajectories, for the report pages (report_page.h): how far an
// estimate is from the truth over time, and how far alignment moved the estimate (the
// alignment corrections). At most max_points samples each, evenly spaced in index, the last
// always kept, so that a long run stays a small page.

#include <cstddef>
#include <string>
#include <vector>

#include "hobos/mission/report_page.h"
#include "hobos/mission/sim_mission.h"

namespace hobos::mission {

// |p - p_reference| at each pose of `trajectory`, against the pose of `reference` nearest in
// time (nearestInTime, as trajectoryError matches them: against the truth, the last value is
// its final_error_m). The position error is (truth, estimate); the alignment corrections are
// (estimated, corrected).
[[nodiscard]] ReportSeries distanceOverTime(const std::vector<StampedPose>& reference,
                                            const std::vector<StampedPose>& trajectory,
                                            std::size_t max_points = 1000);

}  // namespace hobos::mission
