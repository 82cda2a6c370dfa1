#pragma once
// Common math aliases. Poses are T_a_b: they map points from frame b to frame a.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hobos {

using Vec3f = Eigen::Vector3f;
using Vec3d = Eigen::Vector3d;
using Vec3i = Eigen::Vector3i;
using Mat3d = Eigen::Matrix3d;
using Transform = Eigen::Isometry3d;  // rigid transform, SE(3)

}  // namespace hobos
