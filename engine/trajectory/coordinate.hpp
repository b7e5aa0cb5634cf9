// Post-processing of a hybrid plan (seed §5.1): timing and coordination of the robots' motions.
//
// The planner hands over the plan as steps in plan order, each with the motions its action
// makes (roadmap paths, already extracted and shortcut), the objects it takes, leaves or moves,
// and the earlier steps it causally depends on. coordinate() gives every step a start and an
// end and returns one timed track per robot and object:
// * a motion lasts its swept distance divided by `speed` (at least `min_motion_s`); a step
//   without motion lasts its `duration`;
// * a step starts when every step in its `after` list has ended; it may start earlier than the
//   steps before it in plan order that it does not depend on — two steps run in parallel only
//   where the causal order leaves them unordered and their motions, sampled at the same instants
//   every `resolution` metres of swept distance, keep every pair of bodies apart (carried objects
//   included, and objects a step moves without a robot, such as a sliding door); otherwise the
//   later one waits for the earlier one to end;
// * a carried object's pose follows its carrier's link along the motion (forward kinematics ×
//   the attachment transform); an object moved by a `Move` change slides from its old pose to
//   the new one over its step.
#pragma once

#include <string>
#include <vector>

#include "collision/collision.hpp"
#include "trajectory/trajectory.hpp"
#include "world/composition.hpp"

namespace asymov::trajectory {

struct StepMotion {
  int robot = -1;                  ///< the world robot that moves
  world::Composition composition;  ///< the robot with what it carries during the motion
  std::vector<Config> path;        ///< configurations, start to end (at least one)
};

struct StepChange {
  enum class Kind { Attach, Detach, Move };
  Kind kind = Kind::Move;
  int object = -1;
  int robot = -1;                ///< Attach / Detach: the robot that takes or leaves the object
  Pose pose = Pose::Identity();  ///< Detach / Move: where the object rests afterwards
};

struct PlanStep {
  std::string action;  ///< the ground PDDL action, "(name arg ...)"
  std::vector<StepMotion> motions;
  std::vector<StepChange> changes;
  std::vector<int> after;  ///< earlier steps (indices) that must end before this one starts
  double duration = 1;     ///< seconds, for a step without motions
};

struct CoordinationOptions {
  double speed = 0.5;          ///< metres of swept distance per second
  double min_motion_s = 0.5;   ///< shortest motion
  double resolution = 0.02;    ///< metres of swept distance between synchronised checks
  bool parallel = true;        ///< false: every step waits for the one before it
  double contact_tolerance = 0.005;
};

struct Coordinated {
  Trajectory trajectory;
  std::vector<PlannedAction> schedule;  ///< one per step, in plan order
  int parallel_steps = 0;  ///< steps that start before an earlier step (in plan order) ended
  int checks = 0;          ///< synchronised configuration checks made
};

/// Times and coordinates `steps` from the world's initial state (robots at their initial
/// configurations, objects at their initial poses).
Coordinated coordinate(const collision::Checker& checker, const std::vector<PlanStep>& steps,
                       const CoordinationOptions& options = {});

}  // namespace asymov::trajectory
