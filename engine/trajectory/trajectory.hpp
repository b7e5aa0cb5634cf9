// Timed trajectories of a hybrid plan (seed §5.1's post-processing output) and the plan file.
//
// A Trajectory holds one track per robot (times and configurations) and one per object (times
// and world poses). Between two samples a robot moves along kinematics' interpolate() and an
// object along a straight line with slerped rotation; before the first sample and after the
// last a body stands still. While a robot holds an object (a `Carried` interval that knows the
// link it hangs on), the object goes where that link takes it: its track records its poses
// where the interval begins and ends, not along the carrier's motion. So `sample(t)` gives the
// whole world at any time t — the renderer, the video export, the editor's scrubbing and
// `asymov validate` all read it.
//
// The plan file (`asymov plan --json`) is JSON with a versioned schema, "asymov-plan/2":
//   { "schema": "asymov-plan/2", "scenario": NAME, "status": "solved" | "no-plan" | ...,
//     "steps": N, "time_s": S, "load_s": S, "duration_s": D,
//     "plan": [ { "action": "(goto forklift-1 p1 p2)", "start": T0, "end": T1 }, ... ],
//     "trajectories": {
//       "robots":  [ { "name": ROBOT,  "t": [T, ...], "q":    [[q0, q1, ...], ...] }, ... ],
//       "objects": [ { "name": OBJECT, "t": [T, ...], "pose": [[x, y, z, qw, qx, qy, qz], ...],
//                      "carried": [ { "robot": ROBOT, "from": T0, "to": T1,
//                                     "link": LINK, "offset": [x, y, z, qw, qx, qy, qz] },
//                                   ... ] } ]
//     },
//     ... further fields (statistics) are ignored by readers }
// Times are seconds, non-decreasing per track; names are the world's. "carried" (optional)
// lists when a robot holds the object: during [from, to] the object is part of that robot's
// composition; intervals are sorted and do not overlap. "link" (a link of that robot) and
// "offset" (the object's pose in that link's frame) come together or not at all: with them,
// strictly between from and to the object is at link * offset and the track's poses there
// are not used; without them — as in files of schema "asymov-plan/1", which recorded a held
// object's poses all along its carrier's motion — the recorded poses are followed.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "common/diagnostic.hpp"
#include "world/kinematics.hpp"
#include "world/world.hpp"

namespace asymov::trajectory {

using world::Config;
using world::Pose;

struct RobotTrack {
  int robot = -1;
  std::vector<double> t;
  std::vector<Config> q;
};

/// A time interval during which `robot` holds an object.
struct Carried {
  int robot = -1;
  double from = 0, to = 0;
  /// Where the robot holds it, when known: on link `link`, at `offset` in that link's frame
  /// (then sample() puts it there strictly between from and to). -1: the track's poses say.
  int link = -1;
  Pose offset = Pose::Identity();
};

struct ObjectTrack {
  int object = -1;
  std::vector<double> t;
  std::vector<Pose> pose;
  /// Sorted by time, disjoint (closed intervals may touch). `{}`: {object, t, pose}
  /// initialisers stay free of missing-initialiser warnings.
  std::vector<Carried> carried{};
};

struct Trajectory {
  std::vector<RobotTrack> robots;    ///< one per world robot, in world order
  std::vector<ObjectTrack> objects;  ///< one per world object, in world order
  double duration() const;
};

/// Every body of the world at one instant.
struct WorldState {
  std::vector<Config> robots;
  std::vector<Pose> objects;
};

/// The world's initial state: robots at their initial configurations, objects at their poses.
WorldState initial_state(const world::World& w);

/// A trajectory in which nothing moves (every body at its initial state, one sample at t = 0).
Trajectory standing(const world::World& w);

/// The world at time t (clamped into [0, duration]). Bodies without a track stand at their
/// initial state.
WorldState sample(const world::World& w, const Trajectory& tr, double t);

/// How an object moves between two samples: straight line, slerped rotation (s in [0, 1]).
Pose interpolate_pose(const Pose& a, const Pose& b, double s);

/// The robot that holds object track `o` at time t (closed intervals), or -1.
int carrier(const ObjectTrack& o, double t);

/// The interval of `o` strictly inside which t lies and that knows its link, or null: where
/// sample() puts the object on its carrier's link rather than on its track.
const Carried* held_on_link(const ObjectTrack& o, double t);

struct PlannedAction {
  std::string action;  ///< the ground PDDL action, "(name arg ...)"
  double start = 0, end = 0;
  int line = 0, col = 0;  ///< where parse_plan read it (1-based; 0 when not read from a file)
};

/// What a plan file holds (the fields readers use).
struct PlanFile {
  std::string schema = "asymov-plan/2";
  std::string scenario;
  std::string status;
  std::vector<PlannedAction> plan;
  Trajectory trajectory;
  double duration_s = 0;
};

/// Reads a plan file for world `w`: every track must name a body of `w`, have as many times as
/// samples, non-decreasing finite times and configurations of the robot's size within its
/// bounds; "carried" intervals must name a robot, have from <= to and be sorted without
/// overlap, and name a link of that robot with a unit-quaternion offset where they give one.
/// Schemas "asymov-plan/1" and "asymov-plan/2" are read. Errors are located
/// (`file:line:col: what; expected`).
std::variant<PlanFile, Diagnostic> read_plan(const std::string& path, const world::World& w);
/// Parses plan-file text (`file` names it in messages).
std::variant<PlanFile, Diagnostic> parse_plan(const std::string& text, const std::string& file,
                                              const world::World& w);

/// The "trajectories" member of a plan file, as JSON text (an object).
std::string trajectories_json(const world::World& w, const Trajectory& tr);

}  // namespace asymov::trajectory
