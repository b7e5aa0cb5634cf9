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
//
// Precisely (coordinate.cpp):
// * a step's motions run one after the other, in order; a motion's composition says what its
//   robot carries during it (an object attached and not yet detached must be in its carrier's
//   compositions). A step's robots are those of its motions and of its Attach / Detach changes;
//   its objects are those its motions carry and its changes name;
// * each step is laid out from the plan-order state (every earlier step applied): the state
//   the planner validated it in. Steps start in plan order (a step never starts before the one
//   before it), so while a step runs the world differs from that state only by the steps that
//   run beside it — and those pairs are checked. Two steps that share a robot or an object
//   never run at the same time;
// * Attach: the object is held from the start of the step's first motion that carries it, or
//   from the step's end when none does (a pick that ends with the forks under the box). Detach:
//   the object rests at `pose` from the end of the step's last motion that carries it, or from
//   the step's start when none does. The Trajectory's "carried" intervals record this;
// * the synchronised checks leave out the static world and each step's own bodies (the planner
//   validated those): only bodies of two different steps are tested against each other;
// * a robot's track holds its motions' waypoints (between two samples a robot moves as
//   interpolate() makes it), and a sample half-way through a segment whose base turns by more
//   than a quarter turn (so that no turn between two samples nears the half turn, whose way
//   round a plan file's rounding could change); an object's track holds where it rests or
//   slides and where each motion that carries it begins and ends: its "carried" interval
//   names the carrier's link it hangs on and its offset from that link, and sample() puts it
//   there in between (trajectory.hpp).
// Deterministic: a pure function of its inputs. Throws std::invalid_argument on malformed
// steps (a motion without a path or of no robot, `after` naming a later step).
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
  double speed = 0.5;         ///< metres of swept distance per second
  double min_motion_s = 0.5;  ///< shortest motion
  double resolution = 0.02;   ///< metres of swept distance between checks
  bool parallel = true;       ///< false: every step waits for the one before it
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
