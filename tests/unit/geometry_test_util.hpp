// Small helpers shared by the geometry tests.
#pragma once

#include "world/world.hpp"

namespace asymov::testing_util {

/// A pure translation.
inline world::Pose translation(double x, double y, double z) {
  world::Pose p = world::Pose::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

}  // namespace asymov::testing_util
