#pragma once
// The built-in demo: a furnished room of analytic shapes and a camera loop through it, used
// by `hobos map` when no dataset is given (it needs nothing outside the project).

#include <vector>

#include "hobos/core/camera.h"
#include "hobos/sim/analytic_scene.h"

namespace hobos::sim {

// An 8 m x 6 m x 2.8 m room with tables, cabinets, pillars and balls.
[[nodiscard]] AnalyticScene demoRoom();

// A Kinect-like camera: 640x480, 585 px focal length.
[[nodiscard]] PinholeIntrinsics demoCamera();

// Camera poses (T_world_camera) on a loop around the room's centre, looking outwards and
// slightly down, bobbing gently; `frames` poses over one lap.
[[nodiscard]] std::vector<Transform> demoTrajectory(int frames);

}  // namespace hobos::sim
