// Grasp ∩ placement configurations (seed §2.2, "Manipulation for multi-robots"): a robot
// holding an object with one of its grasps while the object lies in one of its stable
// placements. They are where transit roads (robot alone, object resting) meet transfer roads
// (robot carrying the object): the same configuration is a node of both.
//
// Sampling draws a placement (x, y, θ in the support's region) and a grasp parameter t, which
// fix the pose the grasping link must reach; inverse kinematics then solves the robot's
// coordinates for it (Levenberg–Marquardt on the 6-D pose error, numeric Jacobian, restarts
// from seeded random starts near the object), keeping only exact solutions within bounds.
#pragma once

#include <cstdint>
#include <optional>

#include "collision/collision.hpp"
#include "world/kinematics.hpp"
#include "world/world.hpp"

namespace asymov::roadmap {

struct GraspPlacement {
  int grasp = -1;
  int placement = -1;
  double t = 0;                    ///< grasp family parameter
  double x = 0, y = 0, theta = 0;  ///< placement coordinates
  world::Pose object_pose = world::Pose::Identity();
  world::Config q;  ///< robot configuration
};

/// Solves q with link_pose(q) · grasp(t) = target (within 1e-6 m / rad), starting from `seed`;
/// nullopt when no solution within bounds is found from there.
std::optional<world::Config> solve_ik(const world::Robot& r, int link, const world::Pose& target,
                                      world::Config seed, int iterations = 100);

/// Draws grasp ∩ placement configurations for `robot` and `object` (any of its grasps by that
/// robot, any of its placements), seeded; returns one valid configuration (collision-free
/// against the static world, the object resting on its support and held by the grasp within
/// the contact tolerance, the other objects at `others`) or nullopt after `attempts` draws.
class GraspPlacementSampler {
 public:
  GraspPlacementSampler(const collision::Checker& checker, int robot, int object,
                        std::uint32_t seed);
  std::optional<GraspPlacement> sample(const std::vector<collision::ObjectAt>& others = {},
                                       int attempts = 100);
  std::uint64_t draws() const { return draws_; }

 private:
  const collision::Checker& checker_;
  int robot_, object_;
  std::vector<int> grasps_, placements_;
  std::uint64_t state_;
  std::uint64_t draws_ = 0;
  double uniform();  // [0, 1), splitmix64: deterministic, no global state
};

}  // namespace asymov::roadmap
