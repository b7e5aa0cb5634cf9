// Collision checking on FCL 0.7: is a configuration valid, is a motion valid, how far apart.
//
// Two objects, split by what may be shared:
// * CollisionModel — the FCL geometry of a World, built once, immutable: primitives as FCL
//   shapes, meshes as BVH models (OBBRSS by default; bench/collision_bench measures the
//   others), a bounding-volume tree over the static bodies' world AABBs, each robot's list of
//   self-collision link pairs. It only ever reads, so any number of threads may share it.
// * Checker — answers queries against a model. Its methods are const and keep their scratch
//   on the stack; it holds no FCL collision manager (those are not thread-safe, PITFALLS.md)
//   and no fcl::CollisionObject: every narrow-phase test calls fcl::collide on the shared
//   geometry with the transforms of this query. So one Checker may serve the editor and the
//   planner threads at once. Counters are relaxed atomics.
//
// Broad phase: every moving part's world AABB (its body-frame AABB under the link pose) is
// tested against the static tree and the movable bodies' AABBs before any FCL call. Culling
// is exact for AABBs, so the answer is the one a mesh-vs-mesh FCL query over all pairs gives.
//
// Contacts (seed §6: a box on its support, a box on the forks) are not collisions: a pair
// named in a ContactAllowance counts as colliding only when no translation of `tolerance`
// along ±x, ±y, ±z (the preferred direction first) separates them — so resting and grasp
// contacts pass and anything deeper than the tolerance is caught. Objects placed on a support
// get such an allowance with the support's body automatically. A carried object touches its
// parent link (or object) the same way at every configuration, so that contact is checked
// once, by attachment_valid(), with the same tolerance rule, and skipped by every query.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "world/composition.hpp"
#include "world/kinematics.hpp"
#include "world/world.hpp"

namespace asymov::collision {

using world::BodyRef;
using world::Config;
using world::Pose;

enum class MeshBV { OBBRSS, RSS, OBB, AABB, kIOS };
const char* to_string(MeshBV bv);

struct ModelOptions {
  MeshBV mesh_bv = MeshBV::OBBRSS;
  /// Tessellate cylinders and capsules into convex meshes instead of FCL shapes (libccd's
  /// GJK misjudges some tilted cylinders, fcl #122; tests compare both).
  bool cylinders_as_meshes = false;
};

/// A movable object present in a query at a pose; `support` (a support index, or -1) names
/// what it rests on, which grants a resting-contact allowance with that support's body.
struct ObjectAt {
  int object = -1;
  Pose pose = Pose::Identity();
  int support = -1;
};

/// Another robot (possibly carrying objects) present in a query.
struct RobotAt {
  world::Composition composition;
  Config q;
};

struct ContactAllowance {
  BodyRef a, b;
  double tolerance = 0.005;  ///< metres; < 0 exempts the pair entirely
  Eigen::Vector3d preferred{0, 0, 1};
};

/// One validity question: the robot of `composition` at `q`, against the static world plus
/// the given objects and robots.
struct Query {
  world::Composition composition;  ///< robot (with what it carries)
  Config q;
  std::vector<ObjectAt> objects;
  std::vector<RobotAt> robots;
  std::vector<ContactAllowance> contacts;
  bool self_collision = true;
  bool check_bounds = true;
  /// Test against the static world (roadmaps checking movable constraints on nodes already
  /// valid against it turn this off).
  bool statics = true;
  /// With `statics`: only these static bodies (indices into World::statics); empty = all.
  std::vector<int> statics_only;
  double contact_tolerance = 0.005;  ///< for the automatic grasp and resting allowances
};

struct CollisionReport {
  bool collision = false;
  bool out_of_bounds = false;
  std::string bounds_message;
  BodyRef a, b;         ///< the first colliding pair found (a on the queried robot's side)
  std::string message;  ///< set when the failure is neither a collision nor out of bounds
  std::string describe(const world::World& w) const;
};

struct MotionOptions {
  double resolution = 0.01;  ///< metres of swept distance between checked configurations
  /// Exact sample count instead (segments); 0 = from resolution. OMPL's convention for
  /// path files: segments = max(1, round(distance / (1 % of the space's extent))).
  int segments = 0;
  /// Check samples from a to b in order (the first collision along the motion is reported)
  /// instead of in bisection order (collisions found sooner on average).
  bool in_order = false;
  /// Continuous check by conservative advancement: from s, the robot may move by the
  /// clearance d(s) (distance()) before it can touch anything, and it moves at most
  /// swept_bound(a, b) per unit of s, so s advances by d(s) / swept_bound — no obstacle can be
  /// tunnelled through, however thin. Invalid where the clearance drops under `clearance`.
  /// Self-collision, which distance() leaves out, is still checked at the resolution's samples
  /// (of the joints' swept distance, as in the grid mode).
  bool continuous = false;
  double clearance = 1e-4;  ///< metres (continuous mode)
};

struct MotionResult {
  bool valid = true;
  int checked = 0;           ///< configurations checked
  double first_invalid = 1;  ///< interpolation parameter of the first invalid sample found
  CollisionReport report;
  /// Box advancement (the grid mode): every configuration of the motion, not only the
  /// samples, is at least `clearance` away from everything the query checks but the robot's
  /// own parts — the boxes' gaps at the samples cover the whole motion without an exact check.
  /// The continuous check of the same motion (with that clearance or less) is then valid.
  bool clear_between = false;
};

struct Counters {
  std::uint64_t configurations = 0, motions = 0, narrow_phase = 0, culled = 0, distances = 0;
};

class CollisionModel {
 public:
  /// Builds FCL geometry for everything in w (kept by reference: w must outlive the model).
  explicit CollisionModel(const world::World& w, ModelOptions opts = {});
  ~CollisionModel();
  CollisionModel(const CollisionModel&) = delete;
  CollisionModel& operator=(const CollisionModel&) = delete;

  const world::World& world() const { return world_; }
  const ModelOptions& options() const { return opts_; }

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  const world::World& world_;
  ModelOptions opts_;
  std::unique_ptr<Impl> impl_;
};

class Checker {
 public:
  explicit Checker(const CollisionModel& m) : model_(m) {}
  const CollisionModel& model() const { return model_; }
  const world::World& world() const { return model_.world(); }

  /// True when the query's robot is within bounds and touches nothing (contacts excepted).
  bool valid(const Query& q, CollisionReport* report = nullptr) const;

  /// True when object `o` at its pose touches no static body and none of `others` (its
  /// support's body, and objects resting on it, are contacts within `tolerance`).
  bool object_valid(const ObjectAt& o, const std::vector<ObjectAt>& others,
                    CollisionReport* report = nullptr, double tolerance = 0.005) const;

  /// The grasp contacts of a composition: each attached object against its parent link or
  /// object, allowed within `tolerance` (as above). Independent of the configuration.
  bool attachment_valid(const world::Composition& c, CollisionReport* report = nullptr,
                        double tolerance = 0.005) const;

  /// Checks interpolate(a, b, s) for s on a grid of the motion's swept distance
  /// (MotionOptions): the middle first, then in order, skipping the samples whose parts' boxes
  /// are too far from anything to touch it (box advancement; the answer is the grid's). The
  /// robot's parts against each other (self-collision, what it carries) are checked on every
  /// k-th sample of that grid (and the last), k such that the joints move at most one
  /// sample's swept distance between two of them: the base moves the parts rigidly. The same
  /// grids in order (`in_order`).
  /// `q.q` is ignored; both end points are checked.
  MotionResult motion_valid(const Query& q, const Config& a, const Config& b,
                            const MotionOptions& opts = {}) const;

  /// Smallest distance between the query's robot (and what it carries) and everything else
  /// (0 when they touch; the static world only when `q.statics`). Self-distances, allowed
  /// pairs and the query's contact pairs are not included. Uses FCL's own GJK (libccd's
  /// throws on some inputs, fcl #319/#390) and falls back to libccd, then to 0 with a
  /// collision check, should one throw.
  double distance(const Query& q) const;

  Counters counters() const;
  void reset_counters();

 private:
  /// valid() at configuration `at` instead of q.q.
  bool valid_at(const Query& q, const Config& at, CollisionReport* report) const;
  const CollisionModel& model_;
  mutable std::atomic<std::uint64_t> configurations_{0}, motions_{0}, narrow_{0}, culled_{0},
      distances_{0};
};

/// A query for robot `r` alone, at configuration q, with default options.
Query query_for(int robot, Config q);

/// The world's initial state: objects at their initial poses (each with the support its pose
/// rests on, if any) and robots at their initial configurations.
std::vector<ObjectAt> initial_objects(const world::World& w);
/// A query for robot `r` at q among the initial objects and the other robots' initial
/// configurations.
Query initial_query(const world::World& w, int robot, Config q);

}  // namespace asymov::collision
