#pragma once
// Trajectories in the TUM RGB-D format: "timestamp tx ty tz qx qy qz qw" per line.

#include <filesystem>
#include <utility>
#include <vector>

#include "hobos/core/types.h"

namespace hobos::io {

void writeTumTrajectory(const std::filesystem::path& path,
                        const std::vector<std::pair<double, Transform>>& poses);

}  // namespace hobos::io
