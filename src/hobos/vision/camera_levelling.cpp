#include "hobos/vision/camera_levelling.h"

#include <cassert>

namespace hobos::vision {
namespace {

Eigen::Vector2d levelledPoint(const Eigen::Vector2d& x, const Mat3d& R_level_camera) {
  const Vec3d bearing = R_level_camera * Vec3d(x.x(), x.y(), 1.0);
  assert(bearing.z() > 0.0);
  return bearing.head<2>() / bearing.z();
}

}  // namespace

Mat3d levellingRotation(const Vec3d& gravity_camera) {
  return Eigen::Quaterniond::FromTwoVectors(gravity_camera.normalized(), Vec3d::UnitY())
      .toRotationMatrix();
}

NormalizedCorrespondence levelled(const NormalizedCorrespondence& correspondence,
                                  const Mat3d& R_level_first, const Mat3d& R_level_second) {
  return {levelledPoint(correspondence.first, R_level_first),
          levelledPoint(correspondence.second, R_level_second)};
}

}  // namespace hobos::vision
