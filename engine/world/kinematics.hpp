// Forward kinematics and configuration arithmetic for one robot.
//
// A configuration is a flat std::vector<double> laid out as world.hpp says (base coordinates,
// then movable joints). Every function here is pure and thread-safe.
#pragma once

#include <string>
#include <vector>

#include "world/world.hpp"

namespace asymov::world {

using Config = std::vector<double>;

/// Pose of the base link in the world for the base coordinates of q.
Pose base_pose(const Robot& r, const Config& q);
/// base_pose(r, q).translation(), bit for bit, without the rotation where it is not needed.
Eigen::Vector3d base_position(const Robot& r, const Config& q);

/// Pose of every link in the world (size r.links.size()), in link order.
void forward_kinematics(const Robot& r, const Config& q, std::vector<Pose>& link_poses);
std::vector<Pose> forward_kinematics(const Robot& r, const Config& q);

/// The zero configuration clamped into bounds (free base: identity orientation).
Config home_config(const Robot& r);

/// Empty when q is a valid configuration of r (right size, finite, within bounds, unit
/// quaternion within 1e-6); otherwise what is wrong.
std::string check_bounds(const Robot& r, const Config& q);

/// Wraps planar θ into (-π, π] and renormalises a free base's quaternion.
void normalize(const Robot& r, Config& q);

/// Shortest interpolation from a to b at s ∈ [0, 1] (θ the short way round, quaternions slerp).
Config interpolate(const Robot& r, const Config& a, const Config& b, double s);
/// The same into `out` (resized; no allocation once it has the size).
void interpolate(const Robot& r, const Config& a, const Config& b, double s, Config& out);

/// Upper bound, in metres, on how far any point of the robot's collision geometry moves
/// between a and b along interpolate(): translation + rotation × lever arm, summed over the
/// chain. `link_extra` (optional, one entry per link) widens each link's radius, for objects
/// carried by it. Motion checks sample at this metric, so their resolution is a distance.
double swept_bound(const Robot& r, const Config& a, const Config& b,
                   const std::vector<double>* link_extra = nullptr);

/// swept_bound with the robot's levers computed once: the metric roadmaps use for nearest
/// neighbours and edge lengths (a sum of norms, so a true metric).
class SweptMetric {
 public:
  SweptMetric() = default;
  SweptMetric(const Robot& r, const std::vector<double>* link_extra = nullptr);
  double operator()(const Config& a, const Config& b) const;

 private:
  BaseType base_ = BaseType::Fixed;
  double base_lever_ = 0;
  std::vector<double> levers_;  ///< per movable joint: lever (revolute) or 1 (prismatic)
};

/// Largest distance from a link frame's origin to any point of its collision geometry.
double link_radius(const Link& l);

/// Extends `box` to hold the collision shapes placed in frame `at`: boxes by their corners,
/// meshes by their vertices, cylinders, capsules and spheres by the corners of their own
/// bounding boxes, 2 % wider (what tessellates them circumscribes them).
void add_bounds(const std::vector<Geom>& shapes, const Pose& at, Eigen::AlignedBox3d& box);

}  // namespace asymov::world
