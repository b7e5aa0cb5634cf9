// Geometric replay of a timed trajectory: is every body apart from every other at every
// instant? `asymov validate SCENARIO PLAN.json` and the planner's own final check call it.
//
// The trajectory is sampled (sample()) at every multiple of dt and at every sample time of
// every track, in time order. At each instant where anything changed since the one before:
// * every robot, with the objects it carries then (the tracks' "carried" intervals; each held
//   object rides on the robot's base link at its recorded pose), is checked against the static
//   world, itself, the objects no robot holds and the robots after it in world order (with what
//   they carry);
// * every object no robot holds whose pose or holder changed is checked against the static
//   world and the other objects no robot holds.
// Contacts that are part of handling objects are not collisions (collision.hpp's rule: a pair
// counts as colliding only when no translation of `contact_tolerance` separates it): a robot's
// links with the objects it carries at some time (the grasp, the approach, the retreat), a
// grasping link with an object it has a grasp of (a motion to where it could take it), two
// objects one robot carries, a carried object with the supports it is taken from and put on
// (found from its pose at the interval's ends), and — as in every check — a resting object with
// its support. Anything deeper is a collision.
//
// Deterministic; the first collision in time is reported.
#pragma once

#include <string>

#include "collision/collision.hpp"
#include "trajectory/trajectory.hpp"

namespace asymov::trajectory {

struct ReplayResult {
  bool valid = true;
  double time = 0;                    ///< when the first collision (or bound violation) happens
  collision::CollisionReport report;  ///< the two bodies
  std::string message;                ///< report.describe(world)
  int instants = 0;                   ///< instants sampled
  int checks = 0;                     ///< robot and object checks made
};

/// Replays `tr` on the checker's world at time step dt (> 0) plus every track sample time.
ReplayResult replay(const collision::Checker& checker, const Trajectory& tr, double dt,
                    double contact_tolerance = 0.005);

/// The time step at which no point of any body moves more than `resolution` metres between
/// two instants: resolution / the fastest swept speed found in the tracks (robots by their
/// swept_bound, with the reach of the objects they hold on a link while they do; objects by
/// translation + rotation × radius between their samples). Never below duration / 1e6; the
/// whole duration (or 1 s) when nothing moves.
double replay_step(const world::World& w, const Trajectory& tr, double resolution);

}  // namespace asymov::trajectory
