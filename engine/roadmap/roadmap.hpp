// Probabilistic roadmaps (seed §2.2, §5.3): one per robot (or composed robot) and road type,
// grown incrementally by learning steps, queried for paths and for accessibility under
// constraints, saved and reused.
//
// Built on OMPL's pieces, not its planners: OMPL's RNG (seeded locally, setLocalSeed — its
// global seed cannot be reset, PITFALLS.md) for sampling, OMPL's GNAT nearest-neighbour
// structure (free bases: our k-d tree, kd_nearest.hpp — the same neighbours for a fraction of
// GNAT's metric evaluations in SE(3)), our collision Checker for node and motion validity. No
// threads (OMPL's PRM starts one), no decision depends on time: a roadmap is a pure function of its
// world, parameters, seed and the calls made on it.
//
// * Nodes are valid configurations against the static world (and the robot itself); edges
//   are motions valid against the same, checked at `resolution` of swept distance (metres:
//   kinematics.hpp's swept_bound). Movable bodies are constraints checked lazily at query time
//   (accessible()), cached per body pose — roadmaps stay valid across states (§5.4).
// * Connected components are kept by union-find, merged as edges are added.
// * extend() adds nodes by PRM sampling: each valid sample is linked to its k nearest
//   neighbours (k from PRM*'s rule), nearest first, skipping neighbours already in its
//   component once it has one link (so components merge and the graph stays sparse).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "collision/collision.hpp"
#include "common/budget.hpp"
#include "common/diagnostic.hpp"
#include "world/composition.hpp"
#include "world/world.hpp"

namespace asymov::roadmap {

using world::Config;

enum class RoadType { Transit, Transfer, GraspPlacement };
const char* to_string(RoadType t);
/// The farthest any collision shape of robot `r` gets from its base frame origin, with `extra`
/// (per link: the reach of what hangs on it, world::attachment_reach) added.
double composition_reach(const world::Robot& r, const std::vector<double>& extra);

struct Params {
  std::uint32_t seed = 1;
  double resolution = 0.01;  ///< motion-check resolution, metres of swept distance
  int max_neighbours = 0;    ///< 0: PRM*'s k = e (1 + 1/d) log n, at least 5
  /// Largest edge length (swept distance); 0 = no limit. Long edges cost many checks.
  double max_edge = 0;
  /// Fraction of samples drawn by the bridge test (Hsu et al. 2003) instead of uniformly: q1
  /// in collision, q2 near it (Gaussian, `bridge_sigma` metres on the base position, a tenth
  /// of each joint's range) in collision too, and their midpoint free — it lands in narrow
  /// passages, which uniform sampling almost never hits. 0 = uniform only.
  double bridge = 0;
  double bridge_sigma = 0;  ///< 0: 8 % of the position bounds' diagonal
  /// Useful cycles (Nieuwenhuisen & Overmars, ICRA 2004): a new node also gets an edge to a
  /// neighbour it is already connected to when the roadmap's path between them is longer than
  /// `cycle_factor` times their distance. Without it (0) a node links to one neighbour per
  /// component and the roadmap is a forest, where one movable body on an edge cuts off the whole
  /// subtree behind it — constrained accessibility (§4.3) then finds no way round.
  double cycle_factor = 0;
  /// Free bases, once the roadmap holds 4096 nodes: neighbours found by a (1 + nn_epsilon)-
  /// approximate search — each of the k at most that factor farther than the true one of its
  /// rank (kd_nearest.hpp). In SE(3) the exact search (0) visits a large part of the roadmap
  /// per sample; 0.5 halves a 40,000-node Twistycool run's time for 0.5 % more collision
  /// checks (asymov plan X.cfg and bench roadmap use it). Below 4096 nodes, and on other bases
  /// (OMPL's GNAT), the search is exact whatever this says.
  double nn_epsilon = 0;
};

/// What one extend() call did: the inputs of the learning action's cost (seed §5.1).
struct ExtendStats {
  int nodes_added = 0;
  int edges_added = 0;
  std::uint64_t samples = 0;  ///< configurations drawn
  std::uint64_t checks = 0;   ///< collision checks (configurations) done
  int merges = 0;             ///< components merged
  double success_rate() const { return samples ? double(nodes_added) / double(samples) : 0; }
  double seconds = 0;  ///< reported only
};

struct Node {
  Config q;
};
struct Edge {
  int a, b;
  double length;
};

class Roadmap {
 public:
  /// `checker` (and its world) must outlive the roadmap. `composition` is the robot with what it
  /// carries (transfer roads), or the robot alone (attachments empty).
  Roadmap(const collision::Checker& checker, world::Composition composition, RoadType type,
          Params params);
  ~Roadmap();
  Roadmap(Roadmap&&) noexcept;
  Roadmap& operator=(Roadmap&&) noexcept;

  /// Samples until `nodes` nodes were added or `max_samples` drawn (0: 100 × nodes), or the
  /// budget stops it.
  ExtendStats extend(int nodes, Budget* budget = nullptr, std::uint64_t max_samples = 0);

  /// Adds q (if valid) and links it like a sample; returns its id or -1 when invalid.
  int add_node(const Config& q, ExtendStats* stats = nullptr);

  /// Adds q linked only to node `to`, when q and the straight motion to it are valid. A leaf is
  /// never a neighbour of later samples: a grasp∩placement node is entered only through its
  /// approach (or lift) node. Returns its id or -1.
  int add_leaf(const Config& q, int to, ExtendStats* stats = nullptr);

  /// Contact allowances granted to every validity check of this roadmap — a carried object
  /// resting on a support at a grasp∩placement node, a grasping link touching the object it is
  /// about to take. Set them before adding nodes.
  void set_contacts(std::vector<collision::ContactAllowance> contacts);
  const std::vector<collision::ContactAllowance>& contacts() const { return contacts_; }

  /// Grows whenever a node is added or two components merge: what a pending action that
  /// waits on this roadmap's connectivity watches (seed §5.1).
  std::uint64_t version() const { return version_; }

  int node_count() const { return static_cast<int>(nodes_.size()); }
  int edge_count() const { return static_cast<int>(edges_.size()); }
  const Node& node(int i) const { return nodes_[i]; }
  const std::vector<Edge>& edges() const { return edges_; }
  const std::vector<std::pair<int, int>>& adjacency(int n) const { return adj_[n]; }
  int component(int n) const;
  int component_count() const { return components_; }
  bool connected(int a, int b) const { return component(a) == component(b); }

  /// Takes edge `e` out of every later search (paths, accessibility): a finer check than the
  /// resolution's found it invalid (a grazing contact between two checked configurations).
  /// Components are not split — connected() stays a necessary condition — and the edge is
  /// still saved; version() grows.
  void cut_edge(int e);
  /// Edges cut so far (cut_edge, or a continuous check of a path's edge that failed).
  int cut_count() const { return cut_count_; }
  /// The edge joining nodes a and b that is not cut, or -1.
  int edge_between(int a, int b) const;
  /// Nodes a and b are joined by an edge that passed the continuous check against what the
  /// roadmap avoids (the static world; the paths the constrained searches return).
  bool exact_between(int a, int b) const;

  /// Shortest path (A* on edge lengths, swept-distance heuristic), node ids a..b; empty when
  /// not connected.
  std::vector<int> shortest_path(int a, int b) const;
  /// Computes what the searches among bodies (shortest_path with objects or robots,
  /// reach_random) use to expand fewer nodes — the landmark distances behind their A*'s bounds
  /// — now rather than on first use (a static roadmap, before the search). The same paths
  /// either way; growth after it is caught up when they next search.
  void index_for_search() { landmarks(); }

  /// The accessibility list (§4.3): nodes reachable from `from` when the given objects (and
  /// robots) stand where they are, node and edge validity against them checked lazily and
  /// cached per pose. `from` itself must be valid against them, else the list is empty.
  std::vector<int> accessible(int from, const std::vector<collision::ObjectAt>& objects,
                              const std::vector<collision::RobotAt>& robots = {});

  /// One of `targets` (sorted ids) reachable from `from` under the given bodies, one with the
  /// fewest edges on the way, or -1: a feasibility test that stops early instead of listing
  /// the whole accessibility. Lazy: a path with the fewest edges to a target through the
  /// nodes and edges not known to be invalid, only its own nodes and edges then checked (and
  /// cached, as for accessible()), repeated without whatever failed; after a few failed
  /// candidates, the breadth-first walk. Where a target is reachable it checks a path's worth
  /// instead of a region's.
  int reach_any(int from, const std::vector<int>& targets,
                const std::vector<collision::ObjectAt>& objects,
                const std::vector<collision::RobotAt>& robots = {});
  /// Every node and edge of `path` (node ids, consecutive ones joined by an edge) is valid
  /// under the given bodies (lazily checked and cached as for accessible()): whether the
  /// bodies stand in its way, cut edges included.
  bool path_clear(const std::vector<int>& path, const std::vector<collision::ObjectAt>& objects,
                  const std::vector<collision::RobotAt>& robots = {});
  /// Per motion path[k] -> path[k + 1]: whether the checks made so far against the given
  /// bodies (each body alone, at the resolution or by its bound) show every configuration of
  /// it clear of each of them by more than the continuous check's clearance — that check
  /// against them would pass. False where anything is unknown.
  std::vector<char> bodies_settled(const std::vector<int>& path,
                                   const std::vector<collision::ObjectAt>& objects,
                                   const std::vector<collision::RobotAt>& robots = {});
  /// The `targets` (sorted ids) reachable from `from` under the given bodies: accessible(from)
  /// ∩ targets, found by the same breadth-first walk, which stops once every target is found
  /// (the same answer with fewer edge checks when the targets are near).
  std::vector<int> reach_all(int from, const std::vector<int>& targets,
                             const std::vector<collision::ObjectAt>& objects,
                             const std::vector<collision::RobotAt>& robots = {});

  /// One of `targets` (sorted ids) drawn uniformly among those reachable from `from` under the
  /// given bodies, and the shortest valid path to it (node ids from..target); empty when none
  /// is reachable. `pick(k)` draws an index in [0, k) (the caller's seeded generator): a
  /// target is drawn among those left, and kept when a lazy search reaches it — the shortest
  /// path through the nodes and edges not known to be invalid, only its own nodes and edges
  /// then checked (and cached, as for accessible()), repeated without whatever failed. When a
  /// target is cut off, so is every target that no way through what is not known invalid
  /// reaches, and the draw goes on among the others; when its lazy search gives up after a few
  /// candidate paths, the draw is made again from reach_all()'s list. So the distribution is that
  /// of drawing from reach_all()'s list (but for targets whose lazy search gives up), with far
  /// fewer checks: invalid edges are rare. The path's edges are also checked continuously against
  /// what the roadmap itself avoids (the static world; once per edge, which is cut when it fails).
  std::vector<int> reach_random(int from, const std::vector<int>& targets,
                                const std::vector<collision::ObjectAt>& objects,
                                const std::vector<collision::RobotAt>& robots,
                                const std::function<int(int)>& pick);

  /// shortest_path through nodes and edges valid against the given bodies (lazily checked,
  /// cached as for accessible()), its edges checked continuously as for reach_random().
  std::vector<int> shortest_path(int a, int b, const std::vector<collision::ObjectAt>& objects,
                                 const std::vector<collision::RobotAt>& robots = {});

  /// Path of configurations through nodes, shortcut (random pairs, seeded) then returned;
  /// `iterations` shortcut attempts.
  std::vector<Config> shortcut(const std::vector<Config>& path, int iterations = 100);

  /// The path resampled so that consecutive configurations are at most `step` apart (swept
  /// distance); every original waypoint is kept. For playback and trajectory timing.
  std::vector<Config> densify(const std::vector<Config>& path, double step) const;

  const world::Composition& composition() const { return comp_; }
  /// The farthest any collision shape of the composition gets from the robot's base frame
  /// origin: a body farther than this plus its own radius from the base cannot touch it.
  double reach() const { return reach_; }
  RoadType type() const { return type_; }
  const Params& params() const { return params_; }
  double distance(const Config& a, const Config& b) const;
  const collision::Checker& checker() const { return *checker_; }

  /// Bytes held by nodes (with their base points), edges, adjacency and the neighbour structure
  /// (reported).
  std::size_t memory_bytes() const;

  /// Binary, versioned; atomic (temporary file renamed into place). Components survive. The
  /// file records world_fingerprint(), so it loads only where its nodes and edges still hold.
  bool save(const std::string& path, std::string* error) const;
  /// What decides which of this roadmap's nodes and edges are valid: every static body (pose,
  /// collision shapes, mesh data), the robot (base, bounds, links' collision shapes, joints),
  /// what it carries (the objects' shapes and grasp transforms), the allowed collision pairs,
  /// and the road type (FNV-1a over their exact values; names and colours do not count).
  std::uint64_t world_fingerprint() const;
  /// Loads a roadmap saved for the same robot (name, dof) and road type in the same world (the
  /// same world_fingerprint(): a roadmap learned on one problem is reused on another in the
  /// same world, §5.3; in another world it is refused, with both fingerprints named); every
  /// node and edge is taken as saved. An edge must join two different nodes with a finite,
  /// non-negative length.
  static std::variant<Roadmap, Diagnostic> load(const std::string& path,
                                                const collision::Checker& checker,
                                                world::Composition composition, RoadType type,
                                                Params params);

 private:
  struct Impl;
  /// Appends node q with its (empty) adjacency list and its base point.
  void add_node_record(Config q);
  const collision::Checker* checker_;
  world::Composition comp_;
  RoadType type_;
  Params params_;
  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
  /// Per edge: 1 found invalid after it was added (cut_edge), 2 passed the continuous check
  /// (or its check when added already settled it: edge_valid).
  std::vector<std::uint8_t> cut_;
  int cut_count_ = 0;
  std::vector<std::vector<std::pair<int, int>>> adj_;  // (neighbour, edge id)
  mutable std::vector<int> parent_;                    // union-find
  int components_ = 0;
  std::vector<collision::ContactAllowance> contacts_;
  std::vector<std::uint8_t> leaf_;
  std::uint64_t version_ = 0;
  double reach_ = 0;  ///< radius around the base origin that holds the whole composition
  std::unique_ptr<Impl> impl_;

  collision::Query base_query(const Config& q) const;

  struct Constraint;
  Constraint constraint(const std::vector<collision::ObjectAt>& objects,
                        const std::vector<collision::RobotAt>& robots);
  struct Landmarks;
  /// A* from a to b; `h_cache` (optional): the heuristic toward b per node, kept between calls;
  /// `lm` (optional): landmark distances that tighten it (same paths, fewer expansions).
  template <class NodeOk, class EdgeOk>
  std::vector<int> astar(int a, int b, NodeOk&& node_ok, EdgeOk&& edge_ok,
                         std::vector<double>* h_cache = nullptr,
                         const Landmarks* lm = nullptr) const;
  /// The landmarks brought up to date with the edges added since they were last used (built
  /// on first use, rebuilt when the roadmap has doubled); nullptr on a small roadmap.
  const Landmarks* landmarks();
  /// Breadth-first over the nodes and edges valid under `c` from `from` (valid): `visit(u)` on
  /// each node as it is reached, in breadth-first order; true stops the search there (before
  /// the nodes queued ahead of it are expanded).
  template <class Visit>
  void bfs(int from, Constraint& c, Visit&& visit) const;
  /// The shortest path a..b valid under `c`, checking only the candidates' own nodes and
  /// edges (lazy PRM); empty when there is none, or after `max_rounds` failed candidates.
  std::vector<int> lazy_path(int a, int b, Constraint& c, int max_rounds, bool* gave_up);
  /// Edge e checked continuously against what the roadmap avoids (once; cut when it fails):
  /// between two configurations the resolution checked, a corner can graze a wall.
  bool edge_exact(int e);
  /// The edge a search under `c` took from a to b: the shortest between them not known to be
  /// invalid, or -1.
  int taken_edge(int a, int b, const Constraint& c) const;
  /// Every edge of `path` (the ones a search under `c` took) passes edge_exact().
  bool path_exact(const std::vector<int>& path, Constraint& c);
  /// A* under `c` whose path passes path_exact(), searched again without what was cut.
  std::vector<int> exact_astar(int a, int b, Constraint& c);
  int find(int x) const;
  bool unite(int a, int b);
  /// The resolution's check of the motion a -> b against the static world; `exact` (optional):
  /// whether it also settles the continuous check (MotionResult::clear_between).
  bool edge_valid(const Config& a, const Config& b, ExtendStats* s, bool* exact = nullptr) const;
  int insert(const Config& q, ExtendStats* s);
  /// Roadmap distance from `from` to `to`, or +inf when it exceeds `bound` (bounded Dijkstra).
  double graph_distance(int from, int to, double bound) const;
};

/// One query answered with a roadmap: start and goal added as nodes, the roadmap grown in
/// batches until they are connected (or the budget or node limit stops it), the shortest path
/// extracted and shortcut.
struct Solution {
  enum class Status { Solved, InvalidStart, InvalidGoal, NodeLimit, Stopped };
  Status status = Status::Stopped;
  std::vector<Config> path;  ///< shortcut path, start to goal
  double length = 0;         ///< swept distance along it
  int start_node = -1, goal_node = -1;
  ExtendStats growth;  ///< summed over the batches
};
/// With `objects` / `robots`, the path avoids them too: the roadmap is grown until the goal is
/// in the start's accessibility list under them.
Solution solve(Roadmap& rm, const Config& start, const Config& goal, Budget* budget, int max_nodes,
               int shortcut_iterations = 200, const std::vector<collision::ObjectAt>& objects = {},
               const std::vector<collision::RobotAt>& robots = {});

}  // namespace asymov::roadmap
