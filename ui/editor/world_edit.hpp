// Edits of a world's initial state made in the editor (object poses, robots' initial
// configurations), their validation, and writing them back into the world YAML.
//
// Saving patches the file's text instead of re-emitting it: the YAML is parsed with yaml-cpp
// only to find where each edited `pose:` / `initial:` value sits (node marks), and just those
// values are replaced with flow-style text. Comments, anchors, aliases and the order of keys
// survive. An object or robot without the key gets one inserted after its `name:` line.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "collision/collision.hpp"
#include "trajectory/trajectory.hpp"
#include "world/world.hpp"

namespace asymov::ui {

struct WorldEdits {
  std::map<int, world::Pose> objects;   ///< object index -> new initial pose
  std::map<int, world::Config> robots;  ///< robot index -> new initial configuration
  int version = 0;                      ///< bumped on every change (scene caches key on it)
  bool empty() const { return objects.empty() && robots.empty(); }
  void clear() {
    objects.clear();
    robots.clear();
    ++version;
  }
};

/// The world's initial state with the edits applied.
trajectory::WorldState edited_initial_state(const world::World& w, const WorldEdits& e);

/// One line per edited body that is in collision (or out of bounds) at its edited place, with
/// every other body at its (edited) initial place.
std::vector<std::string> validate_edits(const collision::Checker& checker, const WorldEdits& e);

/// `text` (the world file `file`) with the edits written in; false and `error` when the file
/// does not have the shape the edits need.
bool patch_world_yaml(const std::string& text, const std::string& file, const world::World& w,
                      const WorldEdits& e, std::string& out, std::string& error);

/// x, y, z and yaw (rotation about z) of a pose.
void pose_xyz_yaw(const world::Pose& p, double xyz[3], double& yaw);
/// The pose with position xyz and yaw, keeping roll and pitch of `like`.
world::Pose with_xyz_yaw(const world::Pose& like, const double xyz[3], double yaw);

}  // namespace asymov::ui
