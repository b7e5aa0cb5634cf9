// Edits of a world's initial state made in the editor (object poses, robots' initial
// configurations), their validation, and writing them back into the world YAML.
//
// Saving patches the file's text instead of re-emitting it: the YAML is parsed with yaml-cpp
// only to find where each edited `pose:` / `initial:` value sits (node marks), and just those
// values are replaced with flow-style text. Comments, anchors, aliases and the order of keys
// survive. An object or robot without the key gets one inserted after its `name:` line.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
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

// ------------------------------------------------------------------ crash recovery
// While the editor has unsaved work (world edits, modified text tabs) it keeps a recovery file
// up to date (written atomically, at most twice a second, only when something changed) and
// removes it when nothing is unsaved or the editor quits normally. If the editor dies — a
// crash, a kill, a power cut — the next session that loads the same world finds the file and
// restores the edits (by body name) and the text tabs, unsaved. Files live in the settings
// folder: recovery/<hash of the world file's absolute path>.json (schema asymov-recovery/1).

struct Recovery {
  std::string world_file;                      ///< absolute
  std::map<std::string, world::Pose> objects;  ///< object name -> edited initial pose
  std::map<std::string, world::Config> robots;
  std::vector<std::pair<std::string, std::string>> docs;  ///< path, unsaved text
  bool empty() const { return objects.empty() && robots.empty() && docs.empty(); }
};

/// The recovery file of `world_file` inside `dir` (the settings folder's recovery/).
std::string recovery_file(const std::string& dir, const std::string& world_file);
/// The edits of `w` (by name) and the unsaved docs as a recovery file's text.
std::string recovery_json(const world::World& w, const std::string& world_file, const WorldEdits& e,
                          const std::vector<std::pair<std::string, std::string>>& docs);
/// Reads a recovery file (at most 64 MiB; numbers finite and within +-1e6); nullopt and
/// `error` when it cannot be used.
std::optional<Recovery> read_recovery(const std::string& path, std::string& error);
/// Applies the recovered poses and configurations of bodies `w` still has (names match,
/// configurations of the robot's dof) to `e`; returns how many were applied.
int apply_recovery(const Recovery& r, const world::World& w, WorldEdits& e);

/// The editor's side of it: call update() every frame with what is unsaved; it writes or
/// removes the file of the loaded world. An empty folder disables it (headless scripts).
class RecoveryKeeper {
 public:
  explicit RecoveryKeeper(std::string dir = {}) : dir_(std::move(dir)) {}
  bool enabled() const { return !dir_.empty(); }
  /// Whether update() would look at what is unsaved now (at most every 0.5 s).
  bool due(double now) const { return enabled() && now - last_ >= 0.5; }
  /// `now` in seconds (any monotonic clock); writes at most every 0.5 s.
  void update(const world::World* w, const std::string& world_file, const WorldEdits& e,
              const std::vector<std::pair<std::string, std::string>>& docs, double now);
  /// The recovery of `world_file` left by a session that did not quit normally, once per
  /// world and session.
  std::optional<Recovery> take(const std::string& world_file, std::string& error);
  /// Removes the current file (a normal quit: unsaved work was saved or discarded).
  void remove();

 private:
  std::string dir_;
  std::string file_;     ///< the recovery file written last ("" none)
  std::string written_;  ///< its content
  double last_ = -1e9;
  std::vector<std::string> taken_;
};

/// x, y, z and yaw (rotation about z) of a pose.
void pose_xyz_yaw(const world::Pose& p, double xyz[3], double& yaw);
/// The pose with position xyz and yaw, keeping roll and pitch of `like`.
world::Pose with_xyz_yaw(const world::Pose& like, const double xyz[3], double yaw);

}  // namespace asymov::ui
