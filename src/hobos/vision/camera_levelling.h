#pragma once
// Levelling a tilted camera before the planar essential matrix (planar_essential.h): Eq. (6)
// needs the rotation about the camera's own y axis, which holds for a level camera on a robot
// driving on a floor. A camera pitched or rolled by a known amount (a fixed mount looking
// down, or gravity from an IMU) is turned into a level virtual camera by rotating its bearings;
// then the relative rotation between two levelled cameras is about gravity alone.
//
// Frames: R_level_camera maps bearings from the camera frame (OpenCV: x right, y down,
// z forward) to the level frame, whose y axis points along gravity (down), turning the
// camera's y axis onto gravity by the smallest rotation (the heading is kept).

#include "hobos/core/types.h"
#include "hobos/vision/planar_essential.h"

namespace hobos::vision {

// gravity_camera: the direction of gravity (down) in the camera frame, any length > 0.
[[nodiscard]] Mat3d levellingRotation(const Vec3d& gravity_camera);

// The correspondence seen by the two levelled cameras. Both bearings must stay in front of
// their levelled camera (asserted in debug builds): true unless the tilt approaches 90 deg
// minus the half field of view.
[[nodiscard]] NormalizedCorrespondence levelled(const NormalizedCorrespondence& correspondence,
                                                const Mat3d& R_level_first,
                                                const Mat3d& R_level_second);

}  // namespace hobos::vision
