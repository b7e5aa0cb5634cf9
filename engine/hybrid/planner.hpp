// The aSyMov search (seed §5, Fig. 1–2) as step(): one step selects a hybrid state of the
// front, evaluates its applicable actions (costs from the roadmaps, the heuristic of §5.2) and
// the learning action, chooses one with a seeded random part, and either extends roadmaps
// (§5.3) or applies the action and validates it (§5.4), adding a state to the front.
//
// Hybrid state (§4): the symbolic state (with its `on` facts) + for every robot and object a
// geometric position: the chosen node, and, for the motion that produced it, the accessibility
// list it was chosen from (the targets reachable from the previous state with every other
// body standing where it is) — the constraint list is the set of those standing bodies.
//
// Semantics of the special predicates, decided lazily by the roadmaps (never precomputed):
// * a motion (path p1 p2) of robot X is applicable geometrically when a node of X's roadmap
//   that satisfies p2's meaning is in the connected component of X's node; otherwise it is a
//   pending action of its state, watched until a learning step changes that roadmap;
// * validation: the motion is planned in the roadmap as if X were alone, then against every
//   other body where it stands (the accessibility list under constraints, lazily checked and
//   cached per pose); when no target is accessible, the body that blocks it is found and its
//   position re-instantiated — another node of its own accessibility list, also in an earlier
//   state (§6: the big-box's placement changes when forklift-2 wants to pass), after which
//   every later motion is re-validated; if none works the action stays pending;
// * pick / place (compose, connection): the robot's node must be a grasp∩placement node of
//   the composition with the object where it rests (pick) or where the position wants it
//   (place); the same configuration then becomes a node of the other roadmap.
//
// Determinism: the planner's own RNG (splitmix64, seeded), roadmaps seeded from it, decisions
// on counted work (samples, checks), never on time. Time is only reported.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "collision/collision.hpp"
#include "common/budget.hpp"
#include "hybrid/model.hpp"
#include "roadmap/roadmap.hpp"
#include "symbolic/state.hpp"
#include "task/ground_task.hpp"
#include "trajectory/coordinate.hpp"
#include "world/world.hpp"

namespace asymov::hybrid {

enum class Heuristic {
  Hybrid,    ///< symbolic plan length + roadmap connectivity (§5.2)
  Symbolic,  ///< length of a plan the symbolic planner finds (the paper's "with heuristic")
  Relaxed,   ///< relaxed-plan length (h_FF), the cheaper symbolic estimate
  None       ///< h = 0 (the paper's "without heuristic")
};
enum class Strategy { PlanGuided, Uniform };

struct PlannerOptions {
  std::uint64_t seed = 1;
  Heuristic heuristic = Heuristic::Hybrid;
  Strategy strategy = Strategy::PlanGuided;
  bool learning = true;     ///< false: static roadmaps built before the search, no learning action
  double randomness = 0.1;  ///< probability of a uniform random choice (probabilistic completeness)
  double resolution = 0.02;  ///< motion-check resolution, metres of swept distance
  /// Learning: nodes one learning step adds to each roadmap it extends, and grasp∩placement
  /// samples it draws for each position it targets.
  int learn_nodes = 20;
  int learn_grasps = 3;
  /// Static roadmaps (learning = false): the fixed budget built before the search.
  int static_nodes = 800;     ///< per transit and transfer roadmap
  int static_grasps = 60;     ///< per grasp∩placement position
  int static_zone_nodes = 8;  ///< per zone position and robot
  /// Hybrid heuristic: weight of its geometric part (the plan's motions the roadmaps cannot
  /// provide yet) beside the symbolic plan length. Small, it breaks the ties among states of
  /// equal symbolic length: measured over seeds 1-20 with learning, 356 mean steps on problem 1
  /// (symbolic alone: 424) and 302 on problem 2 (305); at weight 1 the geometric part
  /// outweighed the symbolic one while the roadmaps were young (506 and 329 on seeds 1-10).
  double geo_weight = 0.001;
  /// Roadmaps' useful-cycle factor (roadmap::Params::cycle_factor): alternative routes round
  /// movable bodies. 0: a forest, one edge per component.
  double cycle_factor = 2.5;
  double learning_scale = 300;  ///< nodes at which learning costs as much as one action
  int reinstantiation_candidates = 12;
  int shortcut_iterations = 60;
  trajectory::CoordinationOptions coordination;
  /// A directory of roadmaps saved by Planner::save_roadmaps (another problem in the same
  /// world, §5.3): each transit / transfer roadmap starts from its file there when there is one
  /// (`<roadmap name>.roadmap`, spaces as '.'), else empty. A file of another world or robot is
  /// refused (Planner::error()).
  std::string roadmaps_in;
};

enum class Status { Running, Solved, NoPlan, StepLimit, Stopped };
const char* to_string(Status s);
const char* to_string(Heuristic h);
const char* to_string(Strategy s);
/// "hybrid" | "symbolic" | "relaxed" | "none"; nullopt otherwise.
std::optional<Heuristic> parse_heuristic(const std::string& s);
/// "plan-guided" | "uniform"; nullopt otherwise.
std::optional<Strategy> parse_strategy(const std::string& s);

struct Counters {
  int steps = 0;
  int learning_steps = 0;
  int states = 0;
  int validations = 0;
  int validation_failures = 0;
  int reinstantiations = 0;
  int pending_reenabled = 0;
  /// Post-processing: roadmap edges of the plan's motions that the continuous check found
  /// grazing a body between two configurations the resolution checked (cut, path searched again).
  int edges_cut = 0;
  /// The search: edges of the paths it found that the continuous check against the static
  /// world failed (cut; the path was searched again without them).
  int search_edges_cut = 0;
  std::uint64_t symbolic_plans = 0;
  std::uint64_t nodes = 0, edges = 0, samples = 0;
  /// Where the time went (reported only; never used for decisions).
  double learn_s = 0, validate_s = 0, heuristic_s = 0, adapt_s = 0;
};

/// One state of the search tree, for the editor and the trace.
struct StateInfo {
  int id = -1, parent = -1, depth = 0;
  std::string action;  ///< the action that produced it ("" for the root)
  double h = 0, g = 0;
  bool goal = false, closed = false;
  int pending = 0;   ///< pending (not yet geometrically applicable) actions
  int revision = 0;  ///< > 0 when reaching it re-instantiated earlier positions
};

/// A robot's geometric position in a state (§4.3): the node chosen in its current roadmap.
struct RobotPosition {
  std::string robot;
  std::string carrying;  ///< the composition it forms ("" when alone: transit)
  int roadmap = -1;      ///< index into Planner::roadmaps()
  int node = -1;
  world::Config q;
};
struct ObjectPosition {
  std::string object;
  std::string support;  ///< the body it rests on ("" when carried or absent)
  std::string carrier;  ///< the robot carrying it, or ""
  bool absent = false;  ///< removed by a fact effect (a door while it is open)
  world::Pose pose = world::Pose::Identity();
};
/// The last motion of a robot on the way to a state: the target node was chosen from the
/// accessibility list (the nodes reachable with every other body standing where it stood),
/// and the constraint list names those bodies.
struct MotionInfo {
  std::string action;
  std::string robot;
  int roadmap = -1;
  int from = -1, target = -1;
  std::vector<int> accessibility;  ///< candidate target nodes, the chosen one among them
  std::vector<std::string> constraints;
  int path_nodes = 0;
};
/// An action that holds symbolically but that the roadmaps cannot provide yet (§5.1).
struct PendingInfo {
  std::string action;
  std::string why;
  std::vector<std::string> waits_on;  ///< roadmaps whose growth re-enables it
  int retries = 0;
};
/// Everything the editor's inspector shows of one hybrid state.
struct StateDetail {
  StateInfo info;
  std::vector<std::string> facts;           ///< true facts, sorted, complements left out
  std::vector<std::string> added, removed;  ///< against the parent
  std::vector<std::string> on_facts;        ///< the `on` facts among them
  std::vector<RobotPosition> robots;
  std::vector<ObjectPosition> objects;
  std::vector<MotionInfo> motions;  ///< per robot that moved on the way, its last motion
  std::vector<PendingInfo> pending;
  std::vector<std::string> tried;  ///< actions applied from it, found invalid or duplicate
  trajectory::WorldState world;    ///< every robot and object where the state has it
  std::vector<bool> absent;        ///< per object: absent in this state
};

struct PlanResult {
  Status status = Status::Running;
  std::vector<int> ops;  ///< ground operators, in plan order
  std::vector<trajectory::PlanStep> steps;
  trajectory::Coordinated coordinated;
  double search_s = 0, post_s = 0, roadmap_s = 0;
};

class Planner {
 public:
  /// `task`, `model`, `checker` (and its world) must outlive the planner.
  Planner(const task::GroundTask& task, const Model& model, const collision::Checker& checker,
          PlannerOptions options);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// Events as JSON lines (schema asymov-trace/1, docs in assets/README.md "Trace files").
  void set_event_sink(std::function<void(const std::string&)> sink);

  /// Builds the static roadmaps (learning = false); a no-op otherwise. Called by the first step.
  void prepare(Budget* budget = nullptr);
  /// One step of the search. Returns the status after it.
  Status step(Budget* budget = nullptr);
  /// Steps until solved, no plan, `max_steps` or the budget stops it.
  Status run(int max_steps, Budget* budget = nullptr);
  /// After Solved: extraction, shortcuts, coordination with timing.
  PlanResult post_process();

  Status status() const;
  const Counters& counters() const;
  std::vector<StateInfo> states() const;
  int state_count() const;
  StateInfo state_info(int id) const;
  /// Ids of states changed since they were added (closed, pending actions, re-instantiated),
  /// in the order of the changes, repeats included; append-only, so a reader keeps a cursor.
  const std::vector<int>& changed_states() const;
  /// The inspector's view of a state; `id` must be in [0, state_count()).
  /// Not const: a motion whose target was drawn lazily gets its accessibility list computed
  /// (collision checks, cached in the roadmaps); the search's randomness is not touched.
  StateDetail state_detail(int id);
  /// Size of the front (states neither closed nor goal) — for plots.
  int front_size() const;
  const std::vector<roadmap::Roadmap>& roadmaps() const;
  /// Roadmap labels ("forklift-1 transit", "forklift-1-carry-flat-box transfer").
  std::vector<std::string> roadmap_names() const;
  /// The plan's actions once solved.
  std::vector<std::string> plan_actions() const;
  /// Why the planner cannot start ("" when it can): a roadmap file refused, an initial
  /// configuration in collision. A planner with an error ends its first step with NoPlan.
  const std::string& error() const;
  /// Saves every transit and transfer roadmap into `dir` (created), one file each, atomically;
  /// roadmaps_in reads them back. Returns false and says why in `error`.
  bool save_roadmaps(const std::string& dir, std::string& error) const;
  /// How many roadmaps came from roadmaps_in, and their nodes.
  int roadmaps_loaded() const;
  double roadmap_seconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace asymov::hybrid
