#include "hybrid/planner.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>
#include <unordered_map>

#include "roadmap/grasp_placement.hpp"
#include "symbolic/relaxed.hpp"
#include "symbolic/search.hpp"
#include "world/kinematics.hpp"

namespace asymov::hybrid {

const char* to_string(Status s) {
  switch (s) {
    case Status::Running:
      return "running";
    case Status::Solved:
      return "solved";
    case Status::NoPlan:
      return "no-plan";
    case Status::StepLimit:
      return "step-limit";
    case Status::Stopped:
      return "stopped";
  }
  return "?";
}
const char* to_string(Heuristic h) {
  switch (h) {
    case Heuristic::Hybrid:
      return "hybrid";
    case Heuristic::Symbolic:
      return "symbolic";
    case Heuristic::Relaxed:
      return "relaxed";
    case Heuristic::None:
      return "none";
  }
  return "?";
}
const char* to_string(Strategy s) {
  return s == Strategy::PlanGuided ? "plan-guided" : "uniform";
}

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
using Packed = std::vector<std::uint64_t>;
using world::Config;
using world::Pose;

/// splitmix64: the planner's own deterministic generator (no global state).
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// The state after n more draws (each adds the same constant).
  void skip(std::uint64_t n) { s += n * 0x9E3779B97F4A7C15ull; }
  int below(int n) { return n <= 0 ? 0 : static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
};

struct RobotGeo {
  Config q;
  int comp = -1;  ///< composite carried (its roadmap holds the node), or -1: alone (transit)
  int node = -1;
};
struct ObjectGeo {
  Pose pose = Pose::Identity();
  int support = -1;
  int carrier = -1;  ///< world robot carrying it
  bool absent = false;
};
struct Geo {
  std::vector<RobotGeo> robots;
  std::vector<ObjectGeo> objects;
};

/// The geometric realisation of one applied action.
struct Step {
  int op = -1;
  OpGeom::Kind kind = OpGeom::Kind::Symbolic;
  int robot = -1;  ///< the world robot that moves or (de)composes
  int rm = -1;     ///< roadmap of the motion
  std::vector<int> path;
  int target = -1;
  std::vector<int> candidates;  ///< the accessibility list's targets (§4.3)
  Geo before;
  Packed sym_before;
};
/// A state's realised steps. A step does not change once realised, so a state shares its
/// parent's (and a revised history the unrevised prefix) instead of copying them: each step
/// holds a geometric and a symbolic state.
using Chain = std::vector<std::shared_ptr<const Step>>;

struct Watch {
  int rm;
  std::uint64_t version;
};
/// A roadmap to extend towards a position (a learning target, §5.3).
struct Need {
  int rm, position;
};
struct Pending {
  int op = -1;
  std::vector<Watch> watch;
  std::string why;
  /// Blocked actions: the roadmaps whose growth could let re-instantiation free the way (the
  /// accessibility of the motion that placed each blocking body, §6).
  std::vector<Need> needs;
};

struct State {
  int id = -1, parent = -1, op = -1, depth = 0;
  Packed sym;
  Geo geo;
  Chain chain;
  double h = 0, g = 0;
  bool goal = false, closed = false;
  int revision = 0;
  std::vector<int> tried;  ///< ops applied (child made), invalid, or duplicates
  std::vector<Pending> pending;
  std::map<int, int> retries;  ///< per op: times it was found blocked again after re-enabling
  int stale = 0;               ///< selections that added no state
};

struct GP {
  int comp = -1;
  Pose pose = Pose::Identity();
  int support = -1;
  Config q;
  int transit_node = -1, transfer_node = -1;
  /// The support its pose rests on for the last object poses it was asked with (every
  /// state evaluating its actions asks with the same poses): those poses' id (Impl::poses_id;
  /// 0: none yet).
  mutable std::uint64_t memo_poses = 0;
  mutable int memo_support = -1;
};

/// What an object position asks of the object: rest exactly at a pose, on some supports, or
/// anywhere stable.
struct ObjectWant {
  enum class Kind { AtPose, Supports, Any };
  Kind kind = Kind::Any;
  Pose pose = Pose::Identity();
  std::vector<int> supports;
};

struct Blocker {
  int kind = -1;  ///< 0 object, 1 robot
  int index = -1;
};

struct Outcome {
  enum class Kind { Ok, Pending, Blocked, Invalid };
  Kind kind = Kind::Invalid;
  Step step;
  Geo after;
  double cost = 0;
  std::vector<Watch> watch;
  Blocker blocker;
  std::vector<Blocker> blockers;  ///< together they cut the targets off
  std::string why;
};

struct SymInfo {
  double length = kInf;  ///< symbolic plan length (or relaxed estimate)
  std::vector<int> plan;
};

void put_bits(std::vector<std::uint64_t>& k, double d) {
  std::uint64_t u;
  d = std::round(d * 1e9) / 1e9;
  if (d == 0) d = 0;  // -0
  std::memcpy(&u, &d, sizeof u);
  k.push_back(u);
}

/// A pose's key bits: its translation, then its rotation (column-major). The translation is
/// the matrix's fourth column, so the first twelve entries of matrix().data() leave it out.
void put_pose(std::vector<std::uint64_t>& k, const Pose& p) {
  for (int i = 0; i < 3; ++i) put_bits(k, p.translation()[i]);
  for (int i = 0; i < 9; ++i) put_bits(k, p.linear().data()[i]);
}

bool same_pose(const Pose& a, const Pose& b, double tol = 1e-6) {
  return (a.translation() - b.translation()).norm() < tol &&
         (a.linear() - b.linear()).norm() < tol * 10;
}

std::string json_str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    o += c;
  }
  return o + "\"";
}
std::string num(double v) {
  if (!std::isfinite(v)) return v > 0 ? "1e308" : "-1e308";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

struct Planner::Impl {
  const task::GroundTask& task;
  const Model& m;
  const collision::Checker& checker;
  const world::World& w;
  PlannerOptions opt;
  symbolic::Transitions tr;
  symbolic::Searcher searcher;
  symbolic::RelaxedHeuristic relaxed;
  symbolic::Transitions::Scratch scratch;
  std::function<void(const std::string&)> sink;

  int R = 0;  // robots: transit roadmap r; transfer roadmap of composite c is R + c
  std::vector<roadmap::Roadmap> rms;
  std::vector<std::string> rm_names;
  std::vector<GP> gps;
  std::vector<std::vector<int>> gp_of;     // per roadmap: node -> gp id
  std::vector<std::vector<int>> comp_gps;  // per composite
  std::map<std::vector<std::uint64_t>, std::vector<int>> fixed_gps;
  /// Static roadmaps: (composite, support, the supporting object's pose) already sampled.
  std::set<std::vector<std::uint64_t>> sampled_supports;
  std::vector<int> init_node;
  std::map<int, int> config_node;          // position -> node
  std::vector<std::vector<int>> on_facts;  // per entity: its (on e p) ground facts
  std::vector<State> states;
  std::vector<int> touched;  ///< states changed after they were added (Planner::changed_states)
  std::map<std::vector<std::uint64_t>, int> seen;
  std::vector<std::uint64_t> key_buf;  ///< step()'s lookups in `seen`
  Packed next_buf;                     ///< step()'s successor symbolic states
  std::map<Packed, SymInfo> sym_cache;
  /// Conditions learned from validation (§5.4 feedback to the symbolic side): a motion found
  /// blocked by a body that a fact removes (a door absent while `(door-open)` holds) needs that
  /// fact. They go into a copy of the task that only the heuristic reads — applicability stays
  /// the domain's — so that the symbolic plan length counts opening the door instead of staying
  /// flat until a random choice opens it. (op, fact) pairs; a negative fact -(f + 1) means
  /// "f must not hold": a body that re-instantiation could not move off the way stands where
  /// its `on` fact f puts it (forklift-2 waiting at the stack forklift-1 wants to reach).
  std::set<std::pair<int, int>> learned;
  struct LearnedTask {
    task::GroundTask task;
    /// The facts "(not f)" appended to the task for negative conditions: (new fact, f).
    std::vector<std::pair<int, int>> negated;
    /// `task` is the domain's task with facts, complements and initial facts appended and
    /// these operators changed (their preconditions or effects extended): made the domain's
    /// again by those alone (`copied`: it was assigned the domain's task once).
    std::vector<int> changed;
    bool copied = false;
    /// sym in the learned task's layout: the complements appended, numeric values after them.
    const std::uint64_t* state(const Packed& sym, std::size_t fact_words, Packed& buf) const {
      if (negated.empty()) return sym.data();
      const std::size_t words = (task.facts.size() + 63) / 64;
      buf.assign(words + (sym.size() - fact_words), 0);
      std::copy(sym.begin(), sym.begin() + static_cast<std::ptrdiff_t>(fact_words), buf.begin());
      std::copy(sym.begin() + static_cast<std::ptrdiff_t>(fact_words), sym.end(),
                buf.begin() + static_cast<std::ptrdiff_t>(words));
      for (auto [nf, f] : negated)
        if (!symbolic::StateLayout::test(sym.data(), f)) symbolic::StateLayout::set(buf.data(), nf);
      return buf.data();
    }
    std::unique_ptr<symbolic::Transitions> tr;
    std::unique_ptr<symbolic::Searcher> searcher;
    /// h_FF of the learned task, made when first asked for (the searches' own fallback when
    /// cut short, and the relaxed heuristic's estimate).
    symbolic::RelaxedHeuristic& relaxed_h() {
      if (!relaxed)
        relaxed = std::make_unique<symbolic::RelaxedHeuristic>(
            *tr, symbolic::RelaxedHeuristic::Kind::FF, false, true);
      return *relaxed;
    }
    std::unique_ptr<symbolic::RelaxedHeuristic> relaxed;
  };
  std::unique_ptr<LearnedTask> learned_task;
  std::map<std::vector<std::uint64_t>, std::vector<int>> candidate_cache;
  /// Per (roadmap, zone position): the nodes scanned so far and those in the zone (nodes are
  /// only ever appended, and a node's configuration never changes).
  std::map<std::pair<int, int>, std::pair<int, std::vector<int>>> zone_nodes;
  /// Per roadmap: its nodes that are no grasp∩placement (the targets of a position that asks
  /// nothing of them), for the node count and grasp∩placement count they were listed at.
  struct FreeNodes {
    int nodes = -1;
    std::size_t gps = 0;
    std::vector<int> list;
  };
  std::vector<FreeNodes> free_nodes;
  /// The preview's nearest connected free node (a motion to a position whose targets are
  /// FreeNodes::list), per (roadmap, node), with the roadmap version and grasp∩placement count
  /// it holds for: a robot standing at a grasp∩placement node scans every free node.
  struct NearestFree {
    std::uint64_t version = 0;
    std::size_t gps = 0;
    double distance = 0;
  };
  std::map<std::pair<int, int>, NearestFree> nearest_free;
  /// The same for any other list of targets: the nearest one connected to a robot's node,
  /// per roadmap version, node and list (the sibling states evaluate the same motions from
  /// the same nodes). Keyed by a hash of all four, checked against them; emptied past 4096.
  struct NearestTargets {
    int rm = -1, node = -1;
    std::uint64_t version = 0;
    std::vector<int> targets;
    double distance = 0;
  };
  std::unordered_map<std::uint64_t, NearestTargets> nearest_targets;
  /// targets()' scans of a composite's grasp∩placements for one want (what satisfies() reads
  /// is the key); emptied past 4096.
  std::map<std::vector<std::uint64_t>, std::vector<int>> gp_scans;
  std::vector<std::uint64_t> gp_key;  ///< targets()' key buffer
  /// accessibility() answers per (state, chain step), with the roadmap version they hold for:
  /// the inspector asks for the selected state at every snapshot.
  std::map<std::pair<int, int>, std::pair<std::uint64_t, std::vector<int>>> access_cache;
  /// clears() answers: a pure function of the wanted path and where the body would stand (a
  /// grasp∩placement record's pose, or a roadmap node), asked again and again as the same
  /// blocked action is retried from the states that share the step.
  /// (Keyed by the wanted path's index in wanted_ids, not its nodes.)
  std::map<std::array<std::uint64_t, 5>, bool> clears_cache;
  /// Wanted paths met so far ({robot, roadmap, nodes...}) -> index.
  std::map<std::vector<int>, int> wanted_ids;
  Rng rng;
  Status status = Status::Running;
  int goal_state = -1;
  Counters counters;
  double success = 1;  // EWMA of the learning steps' sampling success rate
  bool prepared = false;
  double roadmap_s = 0, search_s = 0;
  std::string init_error;
  int loaded_roadmaps = 0;

  Impl(const task::GroundTask& t, const Model& model, const collision::Checker& c, PlannerOptions o)
      : task(t),
        m(model),
        checker(c),
        w(c.world()),
        opt(o),
        tr(t),
        searcher(tr),
        relaxed(tr, symbolic::RelaxedHeuristic::Kind::FF, false, true),
        rng{o.seed * 0x2545F4914F6CDD1Dull + 0x1234567ull} {
    setup();
  }

  void emit(const std::string& body) {
    if (!sink) return;
    sink("{\"schema\": \"asymov-trace/1\", \"step\": " + std::to_string(counters.steps) + ", " +
         body + "}");
  }

  // ------------------------------------------------------------------------------ set-up
  /// A roadmap's file in a roadmaps directory.
  static std::string roadmap_file(const std::string& dir, std::string name) {
    std::replace(name.begin(), name.end(), ' ', '.');
    return (std::filesystem::path(dir) / (name + ".roadmap")).string();
  }
  /// Roadmap `index` empty, or from its file in opt.roadmaps_in (reuse, §5.3).
  roadmap::Roadmap initial_roadmap(const std::string& name, world::Composition comp,
                                   roadmap::RoadType type, int index) {
    if (!opt.roadmaps_in.empty()) {
      const std::string f = roadmap_file(opt.roadmaps_in, name);
      if (std::filesystem::exists(f)) {
        auto r = roadmap::Roadmap::load(f, checker, comp, type, params(index));
        if (auto* rm = std::get_if<roadmap::Roadmap>(&r)) {
          ++loaded_roadmaps;
          return std::move(*rm);
        }
        if (init_error.empty()) init_error = std::get<Diagnostic>(r).str();
      }
    }
    return roadmap::Roadmap(checker, std::move(comp), type, params(index));
  }
  roadmap::Params params(int id) const {
    roadmap::Params p;
    p.seed = static_cast<std::uint32_t>(
                 (opt.seed * 1000003ull + static_cast<std::uint64_t>(id) * 7919ull) & 0x7fffffffu) +
             1u;
    p.resolution = opt.resolution;
    p.cycle_factor = opt.cycle_factor;
    return p;
  }

  void setup() {
    R = static_cast<int>(w.robots.size());
    for (int r = 0; r < R; ++r) {
      world::Composition alone;
      alone.robot = r;
      roadmap::Roadmap rm =
          initial_roadmap(w.robots[r].name + " transit", alone, roadmap::RoadType::Transit, r);
      std::vector<collision::ContactAllowance> contacts;
      for (const auto& g : w.grasps)
        if (g.robot == r) {
          collision::ContactAllowance ca;
          ca.a = {world::BodyRef::Kind::Link, r, g.link};
          ca.b = {world::BodyRef::Kind::Object, g.object, -1};
          contacts.push_back(ca);
        }
      rm.set_contacts(contacts);
      rms.push_back(std::move(rm));
      rm_names.push_back(w.robots[r].name + " transit");
    }
    for (int c = 0; c < static_cast<int>(m.composites.size()); ++c) {
      const Composite& comp = m.composites[c];
      roadmap::Roadmap rm = initial_roadmap(comp.name + " transfer", comp.composition,
                                            roadmap::RoadType::Transfer, R + c);
      std::vector<collision::ContactAllowance> contacts;
      std::set<std::pair<int, int>> seen_pairs;
      for (const auto& p : w.placements) {
        if (p.object != comp.object) continue;
        const world::Support& s = w.supports[p.support];
        collision::ContactAllowance ca;
        ca.a = {world::BodyRef::Kind::Object, comp.object, -1};
        if (s.body >= 0 && seen_pairs.insert({0, s.body}).second) {
          ca.b = {world::BodyRef::Kind::Static, s.body, -1};
          contacts.push_back(ca);
        }
        if (s.object >= 0 && seen_pairs.insert({1, s.object}).second) {
          ca.b = {world::BodyRef::Kind::Object, s.object, -1};
          contacts.push_back(ca);
        }
      }
      rm.set_contacts(contacts);
      rms.push_back(std::move(rm));
      rm_names.push_back(comp.name + " transfer");
    }
    gp_of.resize(rms.size());
    free_nodes.resize(rms.size());
    comp_gps.resize(m.composites.size());
    init_node.assign(R, -1);
    for (int r = 0; r < R; ++r) {
      init_node[r] = rms[r].add_node(w.robots[r].initial);
      if (init_node[r] < 0 && init_error.empty())
        init_error = "the initial configuration of robot '" + w.robots[r].name +
                     "' collides with the static world";
    }
    for (int p = 0; p < static_cast<int>(m.positions.size()); ++p) {
      const Position& pos = m.positions[p];
      if (pos.spec != Position::Spec::Config) continue;
      const Entity& e = m.entities[pos.entity];
      const int rm = e.kind == Entity::Kind::Composite ? R + e.composite : e.robot;
      config_node[p] = rms[rm].add_node(pos.config);
    }
    on_facts.resize(m.entities.size());
    for (int f = 0; f < static_cast<int>(m.on_of.size()); ++f)
      if (m.on_of[f].first >= 0) on_facts[m.on_of[f].first].push_back(f);

    State root;
    root.id = 0;
    tr.initial_state(root.sym);
    root.geo.robots.resize(R);
    for (int r = 0; r < R; ++r) root.geo.robots[r] = {w.robots[r].initial, -1, init_node[r]};
    root.geo.objects.resize(w.objects.size());
    for (int o = 0; o < static_cast<int>(w.objects.size()); ++o) {
      ObjectGeo& og = root.geo.objects[o];
      og.pose = w.objects[o].initial;
      og.support = support_of(o, og.pose, root.geo);
    }
    apply_fact_effects(root.sym, root.geo);
    states.push_back(std::move(root));
    seen[key(states[0])] = 0;
    counters.states = 1;
  }

  // ------------------------------------------------------------------------- helpers
  std::vector<Pose> object_poses(const Geo& g) const {
    std::vector<Pose> p;
    p.reserve(g.objects.size());
    for (const auto& o : g.objects) p.push_back(o.pose);
    return p;
  }
  int support_of(int object, const Pose& pose, const Geo& g) const {
    return support_in(object, pose, object_poses(g));
  }
  /// The same, `poses` being the objects' poses.
  int support_in(int object, const Pose& pose, const std::vector<Pose>& poses) const {
    const int pl = w.resting_placement(object, pose, poses, 1e-4);
    return pl >= 0 ? w.placements[pl].support : -1;
  }
  /// Objects whose pose follows the symbolic facts (links `facts`).
  void apply_fact_effects(const Packed& sym, Geo& g) const {
    std::set<int> moved;
    for (const auto& fe : m.fact_effects) {
      if (!symbolic::StateLayout::test(sym.data(), fe.fact)) continue;
      ObjectGeo& og = g.objects[fe.object];
      moved.insert(fe.object);
      if (fe.absent) {
        og.absent = true;
        continue;
      }
      og.absent = false;
      for (const auto& p : w.placements)
        if (p.object == fe.object && p.support == fe.support) {
          og.pose = w.placement_pose(p, 0, 0, 0, object_poses(g));
          og.support = fe.support;
        }
    }
    for (const auto& fe : m.fact_effects)
      if (!moved.count(fe.object)) {
        ObjectGeo& og = g.objects[fe.object];
        og.absent = false;
        og.pose = w.objects[fe.object].initial;
        og.support = support_of(fe.object, og.pose, g);
      }
  }
  int rm_of(const RobotGeo& rg, int robot) const { return rg.comp >= 0 ? R + rg.comp : robot; }
  world::Composition composition_of(const RobotGeo& rg, int robot) const {
    if (rg.comp >= 0) return m.composites[rg.comp].composition;
    world::Composition c;
    c.robot = robot;
    return c;
  }
  /// The standing bodies a motion of `robot` must avoid (its constraint list, §4.3).
  void constraints(const Geo& g, int robot, std::vector<collision::ObjectAt>& objects,
                   std::vector<collision::RobotAt>& robots) const {
    objects.clear();
    robots.clear();
    for (int o = 0; o < static_cast<int>(g.objects.size()); ++o) {
      const ObjectGeo& og = g.objects[o];
      if (og.carrier >= 0 || og.absent) continue;
      objects.push_back({o, og.pose, og.support});
    }
    for (int r = 0; r < R; ++r)
      if (r != robot) robots.push_back({composition_of(g.robots[r], r), g.robots[r].q});
  }
  /// States are the same when their symbolic states are and every body's geometric position
  /// is: the same connected component of the same roadmap for a robot, the same support for a
  /// resting object. Which node within is an instantiation (§4.3), re-instantiable later; so
  /// a hybrid state is not duplicated for every node the same accessibility offers.
  std::vector<std::uint64_t> key(const State& s) const {
    std::vector<std::uint64_t> k;
    key(s.sym, s.geo, k);
    return k;
  }
  /// The key of (sym, g) into k.
  void key(const Packed& sym, const Geo& g, std::vector<std::uint64_t>& k) const {
    k.clear();
    k.reserve(sym.size() + 2 * (g.robots.size() + g.objects.size()));
    k.insert(k.end(), sym.begin(), sym.end());
    for (int r = 0; r < R; ++r) {
      const RobotGeo& rg = g.robots[r];
      const int rm = rm_of(rg, r);
      k.push_back(static_cast<std::uint64_t>(rg.comp + 1));
      k.push_back(static_cast<std::uint64_t>(rms[rm].component(rg.node)));
    }
    for (const auto& o : g.objects) {
      k.push_back(static_cast<std::uint64_t>(o.carrier + 1) * 2 + (o.absent ? 1 : 0));
      k.push_back(static_cast<std::uint64_t>(o.support + 1));
    }
  }
  bool holds(const Packed& sym, int fact) const {
    return symbolic::StateLayout::test(sym.data(), fact);
  }
  int position_of(const Packed& sym, int entity) const {
    for (int f : on_facts[entity])
      if (holds(sym, f)) return m.on_of[f].second;
    return -1;
  }
  const GP* gp_at(int rm, int node) const {
    if (node < 0 || node >= static_cast<int>(gp_of[rm].size())) return nullptr;
    const int id = gp_of[rm][node];
    return id >= 0 ? &gps[id] : nullptr;
  }

  // ------------------------------------------------------------ grasp ∩ placement
  /// What object position `p` asks of its object (the object is not resting there now).
  ObjectWant want_of_object_position(int p) const {
    const Position& pos = m.positions[p];
    ObjectWant wnt;
    const Entity& e = m.entities[pos.entity];
    if (pos.spec == Position::Spec::Init) {
      wnt.kind = ObjectWant::Kind::AtPose;
      wnt.pose = w.objects[e.object].initial;
    } else if (pos.spec == Position::Spec::Supports) {
      wnt.kind = ObjectWant::Kind::Supports;
      wnt.supports = pos.supports;
    }
    return wnt;
  }
  /// What grasp∩placement position `pc` asks of its composite's object in state (sym, g):
  /// where the object rests now when it rests on one of pc's object positions (a pick), else
  /// what those positions ask (a place) — one alternative per connected object position.
  std::vector<ObjectWant> wants(int pc, const Packed& sym, const Geo& g) const {
    const Position& pos = m.positions[pc];
    const Composite& comp = m.composites[m.entities[pos.entity].composite];
    const ObjectGeo& og = g.objects[comp.object];
    std::vector<ObjectWant> out;
    if (og.carrier < 0 && !og.absent && comp.object_entity >= 0) {
      const int here = position_of(sym, comp.object_entity);
      if (here >= 0 && std::find(pos.grasp_links.begin(), pos.grasp_links.end(), here) !=
                           pos.grasp_links.end()) {
        ObjectWant wnt;
        wnt.kind = ObjectWant::Kind::AtPose;
        wnt.pose = og.pose;
        return {wnt};
      }
    }
    for (int po : pos.grasp_links) out.push_back(want_of_object_position(po));
    if (pos.grasp_links.empty()) out.push_back(ObjectWant{});
    return out;
  }
  /// An id of the objects' poses in g: the same as the last call's when they are the same
  /// poses, a new one otherwise (ids are never reused).
  mutable std::vector<Pose> id_poses;
  mutable std::uint64_t id_current = 0;
  std::uint64_t poses_id(const Geo& g) const {
    bool same = id_current > 0 && id_poses.size() == g.objects.size();
    for (std::size_t i = 0; same && i < g.objects.size(); ++i)
      same = id_poses[i].matrix() == g.objects[i].pose.matrix();
    if (!same) {
      id_poses = object_poses(g);
      ++id_current;
    }
    return id_current;
  }
  bool satisfies(const GP& gp, const ObjectWant& wnt, const Geo& g) const {
    return satisfies(gp, wnt, g, wnt.kind == ObjectWant::Kind::AtPose ? 0 : poses_id(g));
  }
  /// `id`: poses_id(g).
  bool satisfies(const GP& gp, const ObjectWant& wnt, const Geo& g, std::uint64_t id) const {
    const int object = m.composites[gp.comp].object;
    if (wnt.kind == ObjectWant::Kind::AtPose) return same_pose(gp.pose, wnt.pose, 1e-5);
    // It must rest on a support where that support is now (a disc on a disc that moved does
    // not rest any more).
    if (gp.memo_poses != id) {
      gp.memo_poses = id;
      // (id_poses holds g's poses when id is the current id.)
      gp.memo_support =
          id == id_current ? support_in(object, gp.pose, id_poses) : support_of(object, gp.pose, g);
    }
    const int s = gp.memo_support;
    if (s < 0) return false;
    const world::Support& sup = w.supports[s];
    if (sup.object >= 0 && (g.objects[sup.object].carrier >= 0 || g.objects[sup.object].absent))
      return false;
    if (wnt.kind == ObjectWant::Kind::Supports)
      return std::find(wnt.supports.begin(), wnt.supports.end(), s) != wnt.supports.end();
    return true;
  }

  /// Inserts the grasp∩placement configurations of composite c with its object at `pose`
  /// (and the poses its symmetry makes equal): IK for the grasp, its approach node in the
  /// transit roadmap and its lift node in the transfer roadmap. Returns the new gp ids.
  std::vector<int> generate_gp(int c, const Pose& pose, int support, roadmap::ExtendStats* stats) {
    const Composite& comp = m.composites[c];
    const world::Robot& robot = w.robots[comp.robot];
    const world::Grasp& grasp = w.grasps[comp.grasp];
    const int sym = std::max(1, w.objects[comp.object].symmetry);
    std::vector<int> out;
    for (int k = 0; k < sym; ++k) {
      Pose pk = pose;
      pk.rotate(Eigen::AngleAxisd(2 * kPi * k / sym, Eigen::Vector3d::UnitZ()));
      const Pose target = pk * grasp.at(comp.t).inverse();  // the grasping link's pose
      Config seed = robot.initial;
      if (robot.base == world::BaseType::Planar) {
        Config zero = seed;
        zero[0] = zero[1] = zero[2] = 0;
        const Pose link0 = world::forward_kinematics(robot, zero)[grasp.link];
        const Eigen::Vector3d x = target.linear().col(0);
        const double yaw = std::atan2(x.y(), x.x());
        const Eigen::Vector2d off = Eigen::Rotation2Dd(yaw) * link0.translation().head<2>();
        seed[0] = target.translation().x() - off.x();
        seed[1] = target.translation().y() - off.y();
        seed[2] = yaw;
      }
      const auto q = roadmap::solve_ik(robot, grasp.link, target, seed);
      if (!q) continue;
      int tn = -1, fn = -1;
      roadmap::Roadmap& transit = rms[comp.robot];
      roadmap::Roadmap& transfer = rms[R + c];
      if (grasp.approach.norm() > 0) {
        Pose app = target;
        app.translate(grasp.approach);
        const auto qa = roadmap::solve_ik(robot, grasp.link, app, *q);
        if (!qa) continue;
        const int a = transit.add_node(*qa, stats);
        if (a < 0) continue;
        tn = transit.add_leaf(*q, a, stats);
      } else {
        tn = transit.add_node(*q, stats);
      }
      if (tn < 0) continue;
      if (grasp.lift > 0) {
        // Out of a grasp∩placement with the object: lift it, then back out level (the approach
        // without its height change) — the only way off a stack; the roadmap joins there.
        Pose lift = target;
        lift.pretranslate(Eigen::Vector3d(0, 0, grasp.lift));
        const auto ql = roadmap::solve_ik(robot, grasp.link, lift, *q);
        if (!ql) continue;
        int l = -1;
        const Eigen::Vector3d back(grasp.approach.x(), grasp.approach.y(), 0);
        if (back.norm() > 0) {
          Pose out_pose = lift;
          out_pose.translate(back);
          const auto qo = roadmap::solve_ik(robot, grasp.link, out_pose, *ql);
          if (!qo) continue;
          const int o = transfer.add_node(*qo, stats);
          if (o < 0) continue;
          l = transfer.add_leaf(*ql, o, stats);
        } else {
          l = transfer.add_node(*ql, stats);
        }
        if (l < 0) continue;
        fn = transfer.add_leaf(*q, l, stats);
      } else {
        fn = transfer.add_node(*q, stats);
      }
      if (fn < 0) continue;
      const int id = static_cast<int>(gps.size());
      GP gp;
      gp.comp = c;
      gp.pose = pk;
      gp.support = support;
      gp.q = *q;
      gp.transit_node = tn;
      gp.transfer_node = fn;
      gps.push_back(std::move(gp));
      for (auto [rm, node] : {std::pair{comp.robot, tn}, std::pair{R + c, fn}}) {
        if (static_cast<int>(gp_of[rm].size()) <= node) gp_of[rm].resize(node + 1, -1);
        gp_of[rm][node] = id;
      }
      comp_gps[c].push_back(id);
      out.push_back(id);
    }
    return out;
  }
  /// The grasp∩placement nodes for the object resting exactly at `pose` (generated once).
  const std::vector<int>& fixed_gp(int c, const Pose& pose, const Geo& g) {
    std::vector<std::uint64_t> k{static_cast<std::uint64_t>(c)};
    put_pose(k, pose);
    auto it = fixed_gps.find(k);
    if (it != fixed_gps.end()) return it->second;
    roadmap::ExtendStats st;
    std::vector<int> ids = generate_gp(c, pose, support_of(m.composites[c].object, pose, g), &st);
    counters.nodes += static_cast<std::uint64_t>(st.nodes_added);
    return fixed_gps.emplace(k, std::move(ids)).first->second;
  }
  /// Learning: draws grasp∩placement samples for composite c satisfying `wnt`.
  int sample_gp(int c, const ObjectWant& wnt, const Geo& g, int attempts,
                roadmap::ExtendStats& st) {
    if (wnt.kind == ObjectWant::Kind::AtPose) {
      const std::size_t before = fixed_gps.size();
      fixed_gp(c, wnt.pose, g);
      return fixed_gps.size() > before ? 1 : 0;
    }
    const int object = m.composites[c].object;
    std::vector<int> pls;
    for (int p = 0; p < static_cast<int>(w.placements.size()); ++p) {
      const world::Placement& pl = w.placements[p];
      if (pl.object != object) continue;
      if (wnt.kind == ObjectWant::Kind::Supports &&
          std::find(wnt.supports.begin(), wnt.supports.end(), pl.support) == wnt.supports.end())
        continue;
      const world::Support& s = w.supports[pl.support];
      if (s.object == object) continue;
      if (s.object >= 0 && (g.objects[s.object].carrier >= 0 || g.objects[s.object].absent))
        continue;
      pls.push_back(p);
    }
    if (pls.empty()) return 0;
    const std::vector<Pose> poses = object_poses(g);
    int added = 0;
    for (int a = 0; a < attempts; ++a) {
      const world::Placement& pl = w.placements[pls[rng.below(static_cast<int>(pls.size()))]];
      const world::Support& s = w.supports[pl.support];
      double x, y;
      if (s.radius > 0) {
        const double rr = s.radius * std::sqrt(rng.uniform()), th = 2 * kPi * rng.uniform();
        x = rr * std::cos(th);
        y = rr * std::sin(th);
      } else {
        x = s.min.x() + (s.max.x() - s.min.x()) * rng.uniform();
        y = s.min.y() + (s.max.y() - s.min.y()) * rng.uniform();
      }
      const double theta = pl.free_rotation ? (2 * rng.uniform() - 1) * kPi : 0.0;
      ++st.samples;
      const Pose pose = w.placement_pose(pl, x, y, theta, poses);
      collision::CollisionReport rep;
      ++st.checks;
      if (!checker.object_valid({object, pose, pl.support}, {}, &rep)) continue;
      if (!generate_gp(c, pose, pl.support, &st).empty()) ++added;
    }
    return added;
  }

  /// Set while re-instantiation re-validates histories for its candidates: no placements are
  /// sampled on a moved support then (follow_support() keeps the history's own).
  bool revalidating = false;
  /// Re-validating a history (§4.3): a later motion to a placement on an object that the
  /// re-instantiation moved (a disc put on the disc now placed elsewhere) goes to the same place
  /// relative to it — the placement moves with its support — instead of to placements sampled
  /// there anew (60 for each new place of a support, all kept in the roadmaps: on Hanoi P0bis,
  /// with static roadmaps, the candidates tried grew the transit roadmaps 30-fold). The node of
  /// `old`'s roadmap to force: `old.target` where its support did not move; -1 where no
  /// grasp reaches the moved placement (the motion then takes any target it can reach).
  int follow_support(const Step& old, const Geo& g) {
    if (old.kind != OpGeom::Kind::Motion || old.rm < 0) return old.target;
    const GP* gp = gp_at(old.rm, old.target);
    if (!gp || gp->support < 0) return old.target;
    const int on = w.supports[gp->support].object;
    if (on < 0) return old.target;
    const ObjectGeo &was = old.before.objects[on], &now = g.objects[on];
    if (was.carrier >= 0 || was.absent || now.carrier >= 0 || now.absent ||
        same_pose(was.pose, now.pose))
      return old.target;
    const Pose pose = now.pose * was.pose.inverse() * gp->pose;
    const Config q = gp->q;  // fixed_gp() may move the GPs
    const int comp = gp->comp;
    const bool transfer = old.rm == R + comp;
    int best = -1;
    double bd = kInf;
    for (int id : fixed_gp(comp, pose, g)) {  // the same grasp: the configuration nearest
      const double d = rms[old.rm].distance(gps[id].q, q);
      if (d < bd) {
        bd = d;
        best = transfer ? gps[id].transfer_node : gps[id].transit_node;
      }
    }
    return best;
  }

  /// Static roadmaps, no learning: a support on top of an object moves with it (a disc's top
  /// in the Hanoi worlds), so the placements sampled before the search do not cover it where
  /// the object has been put since. Each new pose of a supporting object gets the same fixed
  /// share of samples (static_grasps) the first time a position asks for it.
  void sample_moved_supports(int c, const ObjectWant& wnt, const Geo& g) {
    for (int sp : wnt.supports) {
      const int on = w.supports[sp].object;
      if (on < 0 || on == m.composites[c].object) continue;
      const ObjectGeo& og = g.objects[on];
      if (og.carrier >= 0 || og.absent) continue;
      const world::Object& ob = w.objects[on];
      if (same_pose(og.pose, ob.initial)) continue;  // sampled before the search
      std::vector<std::uint64_t> k{static_cast<std::uint64_t>(c), static_cast<std::uint64_t>(sp)};
      put_pose(k, og.pose);
      if (!sampled_supports.insert(std::move(k)).second) continue;
      ObjectWant one;
      one.kind = ObjectWant::Kind::Supports;
      one.supports = {sp};
      roadmap::ExtendStats st;
      sample_gp(c, one, g, opt.static_grasps, st);
      counters.nodes += static_cast<std::uint64_t>(st.nodes_added);
    }
  }

  // ------------------------------------------------------------------ targets (§3 meaning)
  /// `to_zone`: the inverse of the zone's frame (computed once for a scan of many nodes).
  bool in_zone(int zone, const Pose& to_zone, const world::Robot& r, const Config& q) const {
    const world::Zone& z = w.zones[zone];
    const Eigen::Vector3d p = to_zone * world::base_position(r, q);
    return p.x() >= z.min.x() - 1e-9 && p.x() <= z.max.x() + 1e-9 && p.y() >= z.min.y() - 1e-9 &&
           p.y() <= z.max.y() + 1e-9;
  }
  /// Nodes of roadmap `rm` that satisfy position `p`'s meaning in state (sym, g). `generate`
  /// creates the grasp∩placement nodes of a resting object's exact pose when missing.
  std::vector<int> targets(int rm, int p, const Packed& sym, const Geo& g, bool generate) {
    const Position& pos = m.positions[p];
    const Entity& e = m.entities[pos.entity];
    const roadmap::Roadmap& road = rms[rm];
    std::vector<int> out;
    auto gp_targets = [&](int pc, bool transit_side) {
      const int c = m.entities[m.positions[pc].entity].composite;
      for (const ObjectWant& wnt : wants(pc, sym, g)) {
        if (wnt.kind == ObjectWant::Kind::AtPose && generate) fixed_gp(c, wnt.pose, g);
        if (wnt.kind == ObjectWant::Kind::Supports && generate && !opt.learning && !revalidating)
          sample_moved_supports(c, wnt, g);
        const std::uint64_t poses = wnt.kind == ObjectWant::Kind::AtPose ? 0 : poses_id(g);
        // What satisfies() reads: the want, the poses (by their id), which objects are carried
        // or absent, and the composite's grasp∩placements so far.
        // (Built in a buffer kept between calls: a key is copied only when it is new.)
        std::vector<std::uint64_t>& key = gp_key;
        key.assign({static_cast<std::uint64_t>(c), transit_side ? 1u : 0u,
                    static_cast<std::uint64_t>(wnt.kind), poses, comp_gps[c].size()});
        if (wnt.kind == ObjectWant::Kind::AtPose) put_pose(key, wnt.pose);
        for (int sp : wnt.supports) key.push_back(static_cast<std::uint64_t>(sp));
        key.push_back(~0ull);
        for (const ObjectGeo& o : g.objects) key.push_back(o.carrier >= 0 || o.absent);
        if (gp_scans.size() > 4096) gp_scans.clear();
        auto it = gp_scans.find(key);
        if (it == gp_scans.end()) {
          it = gp_scans.emplace(key, std::vector<int>{}).first;
          for (int id : comp_gps[c]) {
            const GP& gp = gps[id];
            if (satisfies(gp, wnt, g, poses))
              it->second.push_back(transit_side ? gp.transit_node : gp.transfer_node);
          }
        }
        out.insert(out.end(), it->second.begin(), it->second.end());
      }
    };
    switch (pos.spec) {
      case Position::Spec::Init:
        if (e.kind == Entity::Kind::Robot) out.push_back(init_node[e.robot]);
        break;
      case Position::Spec::Config:
        if (config_node.count(p) && config_node.at(p) >= 0) out.push_back(config_node.at(p));
        break;
      case Position::Spec::Zone: {
        auto& [scanned, in] = zone_nodes[{rm, p}];
        const Pose to_zone = w.zones[pos.zone].frame.inverse();
        for (; scanned < road.node_count(); ++scanned)
          if (in_zone(pos.zone, to_zone, w.robots[e.robot], road.node(scanned).q))
            in.push_back(scanned);
        out = in;
        break;
      }
      case Position::Spec::Supports:
      case Position::Spec::Any:
        if (pos.road == RoadType::GraspPlacement) {
          gp_targets(p, false);
        } else if (!pos.grasp_links.empty()) {
          for (int pc : pos.grasp_links) gp_targets(pc, true);
        } else {
          FreeNodes& fr = free_nodes[rm];
          if (fr.nodes != road.node_count() || fr.gps != gps.size()) {
            fr.list.clear();
            for (int n = 0; n < road.node_count(); ++n)
              if (!gp_at(rm, n)) fr.list.push_back(n);
            fr.nodes = road.node_count();
            fr.gps = gps.size();
          }
          return fr.list;  // sorted, unique
        }
        break;
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  // ------------------------------------------------------------------ realisation (§5.4)
  /// Applies `op` geometrically from (g, sym), validating it against every standing body.
  /// `forced` picks the target node (re-validation of a re-instantiated chain); -1 chooses.
  std::string body_name(const Blocker& b) const {
    return b.kind == 0 ? "object '" + w.objects[b.index].name + "'"
                       : "robot '" + w.robots[b.index].name + "'";
  }
  /// How a motion's target is chosen among the accessible ones (§4.3).
  enum class Access {
    /// Drawn (seeded) uniformly among the accessible targets, found lazily: the step's
    /// candidates are left empty (accessibility() lists them when asked).
    Draw,
    /// The same draw from the whole accessibility list ∩ targets, kept as the candidates
    /// (re-instantiation picks its alternatives there).
    Full,
    /// Only whether the action can be done: the first accessible target is taken
    /// (re-instantiation's feasibility tests).
    Probe,
  };
  Outcome realize(const Geo& g, const Packed& sym, int op, int forced,
                  const std::vector<Blocker>& ignore = {}, Access access = Access::Draw) {
    const bool probe = access == Access::Probe;
    Outcome out;
    const OpGeom& og = m.ops[op];
    out.step.op = op;
    out.step.kind = og.kind;
    out.step.before = g;
    out.step.sym_before = sym;
    out.after = g;
    switch (og.kind) {
      case OpGeom::Kind::Symbolic: {
        Packed next(sym.size());
        tr.apply(sym.data(), op, next.data(), scratch);
        apply_fact_effects(next, out.after);
        // A body that appears or moves by a symbolic fact must not land on a robot.
        for (int o = 0; o < static_cast<int>(w.objects.size()); ++o) {
          const ObjectGeo &a = g.objects[o], &b = out.after.objects[o];
          if (b.absent || (same_pose(a.pose, b.pose) && a.absent == b.absent)) continue;
          for (int r = 0; r < R; ++r) {
            collision::Query q = collision::query_for(r, g.robots[r].q);
            q.composition = composition_of(g.robots[r], r);
            q.objects = {{o, b.pose, b.support}};
            q.statics = false;
            q.check_bounds = false;
            q.self_collision = false;
            if (!checker.valid(q)) {
              out.kind = Outcome::Kind::Blocked;
              out.blocker = {1, r};
              out.why =
                  "object '" + w.objects[o].name + "' would hit robot '" + w.robots[r].name + "'";
              return out;
            }
          }
        }
        out.kind = Outcome::Kind::Ok;
        return out;
      }
      case OpGeom::Kind::Compose: {
        const Composite& comp = m.composites[og.composite];
        const RobotGeo& rg = g.robots[comp.robot];
        const ObjectGeo& ob = g.objects[comp.object];
        const GP* gp = rg.comp < 0 ? gp_at(comp.robot, rg.node) : nullptr;
        out.step.robot = comp.robot;
        if (!gp || gp->comp != og.composite || ob.carrier >= 0 ||
            !same_pose(gp->pose, ob.pose, 1e-5)) {
          out.why = "robot '" + w.robots[comp.robot].name + "' is not at a grasp of '" +
                    w.objects[comp.object].name + "' where it rests";
          return out;
        }
        RobotGeo& ra = out.after.robots[comp.robot];
        ra.comp = og.composite;
        ra.node = gp->transfer_node;
        out.after.objects[comp.object].carrier = comp.robot;
        out.after.objects[comp.object].support = -1;
        out.kind = Outcome::Kind::Ok;
        return out;
      }
      case OpGeom::Kind::Decompose: {
        const Composite& comp = m.composites[og.composite];
        const RobotGeo& rg = g.robots[comp.robot];
        out.step.robot = comp.robot;
        const GP* gp = rg.comp == og.composite ? gp_at(R + og.composite, rg.node) : nullptr;
        bool ok = gp != nullptr;
        if (ok) {
          const ObjectWant wnt = want_of_object_position(og.object_pos);
          Geo rest = g;
          rest.objects[comp.object].carrier = -1;
          ok = satisfies(*gp, wnt, rest);
        }
        if (!ok) {
          out.why = "'" + m.composites[og.composite].name +
                    "' is not at a placement the position '" + m.positions[og.object_pos].name +
                    "' accepts";
          return out;
        }
        RobotGeo& ra = out.after.robots[comp.robot];
        ra.comp = -1;
        ra.node = gp->transit_node;
        ObjectGeo& oa = out.after.objects[comp.object];
        oa.carrier = -1;
        oa.pose = gp->pose;
        oa.support = gp->support;
        out.kind = Outcome::Kind::Ok;
        return out;
      }
      case OpGeom::Kind::Impossible:
        out.why = "the action pairs a robot with another robot's position";
        return out;
      case OpGeom::Kind::Switch:
      case OpGeom::Kind::Motion:
        break;
    }
    // Motion / switch of one robot (or composed robot) in its roadmap.
    const Entity& e = m.entities[og.entity];
    if (e.kind == Entity::Kind::Object) {
      out.why = "an object does not move by itself";
      return out;
    }
    const int robot = e.robot;
    const RobotGeo& rg = g.robots[robot];
    const int want_comp = e.kind == Entity::Kind::Composite ? e.composite : -1;
    if (rg.comp != want_comp) {
      out.why = "robot '" + w.robots[robot].name + "' is not in the composition the action moves";
      return out;
    }
    const int rm = rm_of(rg, robot);
    out.step.robot = robot;
    out.step.rm = rm;
    roadmap::Roadmap& road = rms[rm];
    const int n = rg.node;
    std::vector<int> T = targets(rm, og.to, sym, g, true);
    out.watch = {{rm, road.version()}};
    if (og.kind == OpGeom::Kind::Switch) {
      if (std::binary_search(T.begin(), T.end(), n)) {
        out.kind = Outcome::Kind::Ok;
        out.step.path = {n};
        out.step.target = n;
      } else {
        out.why = "the configuration does not satisfy position '" + m.positions[og.to].name + "'";
      }
      return out;
    }
    std::vector<int> Tc;
    for (int t : T)
      if (road.connected(n, t)) Tc.push_back(t);
    if (Tc.empty()) {
      out.kind = Outcome::Kind::Pending;
      out.why = T.empty() ? "no node of " + rm_names[rm] + " satisfies '" +
                                m.positions[og.to].name + "' yet"
                          : "'" + m.positions[og.to].name +
                                "' is not connected to the current node in " + rm_names[rm];
      return out;
    }
    std::vector<collision::ObjectAt> objects;
    std::vector<collision::RobotAt> robots;
    constraints(g, robot, objects, robots);
    for (const Blocker& b : ignore) {
      if (b.kind == 0)
        objects.erase(
            std::remove_if(objects.begin(), objects.end(),
                           [&](const collision::ObjectAt& o) { return o.object == b.index; }),
            objects.end());
      else
        robots.erase(std::remove_if(robots.begin(), robots.end(),
                                    [&](const collision::RobotAt& r) {
                                      return r.composition.robot == b.index;
                                    }),
                     robots.end());
    }
    ++counters.validations;
    // Re-validating a revised history: the motion keeps its target when a path to it exists
    // under the constraints (a goal-directed lazy A*, cheaper than the whole accessibility).
    if (forced >= 0 && std::binary_search(Tc.begin(), Tc.end(), forced)) {
      std::vector<int> path = road.shortest_path(n, forced, objects, robots);
      if (!path.empty()) return arrive(std::move(out), road, robot, std::move(path), {forced});
    }
    std::vector<int> Ta;
    if (access == Access::Draw) {
      std::vector<int> path =
          road.reach_random(n, Tc, objects, robots, [&](int k) { return rng.below(k); });
      if (!path.empty()) return arrive(std::move(out), road, robot, std::move(path), {});
    } else if (probe) {
      const int t = road.reach_any(n, Tc, objects, robots);
      if (t >= 0) Ta.push_back(t);
    } else {
      Ta = road.reach_all(n, Tc, objects, robots);  // accessibility ∩ targets
    }
    if (probe && Ta.empty()) {
      ++counters.validation_failures;
      out.kind = Outcome::Kind::Blocked;
      out.why = "blocked";
      return out;
    }
    if (Ta.empty()) {
      ++counters.validation_failures;
      out.kind = Outcome::Kind::Blocked;
      // Which bodies: remove them one by one (objects, then robots) until a target becomes
      // accessible, then put back those not needed — a small set whose removal gives access.
      const int nb = static_cast<int>(objects.size() + robots.size());
      std::vector<char> removed(nb, 0);
      // Access only grows as bodies go: a set of removed bodies inside one found closed is
      // closed, and one holding a set found open is open (no search). With every body
      // standing, the targets were just found cut off.
      std::vector<std::vector<char>> closed{removed}, opened;
      auto within = [&](const std::vector<char>& a, const std::vector<char>& b) {
        for (int i = 0; i < nb; ++i)
          if (a[i] && !b[i]) return false;
        return true;
      };
      auto opens_search = [&]() {
        std::vector<collision::ObjectAt> o2;
        std::vector<collision::RobotAt> r2;
        for (int i = 0; i < nb; ++i) {
          if (removed[i]) continue;
          if (i < static_cast<int>(objects.size()))
            o2.push_back(objects[i]);
          else
            r2.push_back(robots[i - objects.size()]);
        }
        return road.reach_any(n, Tc, o2, r2) >= 0;
      };
      auto opens = [&]() {
        for (const auto& c : closed)
          if (within(removed, c)) return false;
        for (const auto& o : opened)
          if (within(o, removed)) return true;
        const bool open = opens_search();
        (open ? opened : closed).push_back(removed);
        return open;
      };
      bool open = false;
      for (int i = 0; i < nb && !open; ++i) {
        removed[i] = 1;
        open = opens();
      }
      if (open)
        for (int i = 0; i < nb; ++i) {
          if (!removed[i]) continue;
          removed[i] = 0;
          if (!opens()) removed[i] = 1;
        }
      std::string names;
      for (int i = 0; i < nb && open; ++i) {
        if (!removed[i]) continue;
        Blocker bl = i < static_cast<int>(objects.size())
                         ? Blocker{0, objects[i].object}
                         : Blocker{1, robots[i - objects.size()].composition.robot};
        out.blockers.push_back(bl);
        names += (names.empty() ? "" : ", ") + body_name(bl);
      }
      if (!out.blockers.empty()) out.blocker = out.blockers.front();
      out.why = open ? "blocked by " + names
                     : "every node of '" + m.positions[og.to].name + "' is cut off";
      return out;
    }
    int t = -1;
    if (forced >= 0 && std::binary_search(Ta.begin(), Ta.end(), forced))
      t = forced;
    else if (forced >= 0 && Ta.size() > 1)
      t = Ta[rng.below(static_cast<int>(Ta.size()))];
    else
      t = Ta[rng.below(static_cast<int>(Ta.size()))];
    std::vector<int> path = road.shortest_path(n, t, objects, robots);
    if (path.empty()) {
      out.why = "no path found";
      return out;
    }
    return arrive(std::move(out), road, robot, std::move(path), std::move(Ta));
  }

  /// A recorded motion's accessibility list ∩ its targets (§4.3): its candidates, or, where
  /// its target was drawn lazily, the list as the roadmaps stand now. Consumes no randomness.
  std::vector<int> accessibility(int state, int j) {
    const Step& st = *states[static_cast<std::size_t>(state)].chain[static_cast<std::size_t>(j)];
    if (!st.candidates.empty() || st.kind != OpGeom::Kind::Motion || st.path.empty() || st.rm < 0)
      return st.candidates;
    roadmap::Roadmap& road = rms[st.rm];
    const auto hit = access_cache.find({state, j});
    if (hit != access_cache.end() && hit->second.first == road.version()) return hit->second.second;
    const int n = st.path.front();
    std::vector<int> Tc;
    for (int t : targets(st.rm, m.ops[st.op].to, st.sym_before, st.before, false))
      if (road.connected(n, t)) Tc.push_back(t);
    std::vector<collision::ObjectAt> objects;
    std::vector<collision::RobotAt> robots;
    constraints(st.before, st.robot, objects, robots);
    std::vector<int> list = road.reach_all(n, Tc, objects, robots);
    access_cache[{state, j}] = {road.version(), list};
    return list;
  }

  /// A motion that succeeded: its path, length (the action's cost), target and
  /// accessibility list, and the robot at the target afterwards.
  static Outcome arrive(Outcome out, const roadmap::Roadmap& road, int robot, std::vector<int> path,
                        std::vector<int> candidates) {
    double len = 0;
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
      len += road.distance(road.node(path[i]).q, road.node(path[i + 1]).q);
    const int t = path.back();
    out.kind = Outcome::Kind::Ok;
    out.cost = len;
    out.step.path = std::move(path);
    out.step.target = t;
    out.step.candidates = std::move(candidates);
    RobotGeo& ra = out.after.robots[robot];
    ra.node = t;
    ra.q = road.node(t).q;
    return out;
  }

  // ------------------------------------------------------------------ heuristic (§5.2)
  const SymInfo& sym_info(const Packed& sym) {
    auto it = sym_cache.find(sym);
    if (it != sym_cache.end()) return it->second;
    const auto th = std::chrono::steady_clock::now();
    struct Timer {
      double& acc;
      std::chrono::steady_clock::time_point t0;
      ~Timer() {
        acc += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
    } timer{counters.heuristic_s, th};
    SymInfo info;
    if (learned_task) {
      Packed buf;
      info =
          estimate(learned_task->state(sym, tr.layout().fact_words(), buf), *learned_task->searcher,
                   [this]() -> symbolic::RelaxedHeuristic& { return learned_task->relaxed_h(); });
    }
    // The learned conditions are guesses from what blocked one motion: where they leave no
    // plan, the domain's own estimate stands.
    if (info.length == kInf)
      info = estimate(sym.data(), searcher,
                      [this]() -> symbolic::RelaxedHeuristic& { return relaxed; });
    return sym_cache.emplace(sym, std::move(info)).first->second;
  }
  /// `relaxed_of()`: the task's h_FF (made on demand: a search seldom falls back on it).
  SymInfo estimate(const std::uint64_t* sym, symbolic::Searcher& search,
                   const std::function<symbolic::RelaxedHeuristic&()>& relaxed_of) {
    SymInfo info;
    if (opt.heuristic == Heuristic::Relaxed) {
      symbolic::RelaxedHeuristic& rel = relaxed_of();
      const double h = rel.evaluate(sym);
      if (h < kInf) {
        info.length = h;
        info.plan = rel.relaxed_plan();
      }
      return info;
    }
    ++counters.symbolic_plans;
    symbolic::SearchOptions so;
    so.improve = false;
    so.landmarks = false;
    so.type_exploration = false;
    so.keep_evaluations = true;  // sibling states' searches meet the same states
    Budget b;
    b.set_work_limit(20000);
    const symbolic::SearchResult r = search.solve_from(sym, so, b);
    if (r.status == symbolic::SearchStatus::Solved) {
      info.length = static_cast<double>(r.plan.size());
      info.plan = r.plan;
    } else if (r.status != symbolic::SearchStatus::Unsolvable &&
               r.status != symbolic::SearchStatus::Exhausted) {
      symbolic::RelaxedHeuristic& rel = relaxed_of();
      info.length = rel.evaluate(sym);  // search cut short: fall back
      if (info.length < kInf) info.plan = rel.relaxed_plan();
    }
    return info;
  }
  /// A learned condition of `op` that does not hold in `sym` (as learned: -(f + 1) for "not
  /// f"), or kNoCondition.
  static constexpr int kNoCondition = std::numeric_limits<int>::min();
  int unmet_condition(int op, const Packed& sym) const {
    for (auto it = learned.lower_bound({op, kNoCondition + 1});
         it != learned.end() && it->first == op; ++it)
      if (it->second >= 0 ? !holds(sym, it->second) : holds(sym, -it->second - 1))
        return it->second;
    return kNoCondition;
  }
  std::string condition_text(int c) const {
    return c >= 0 ? task.facts[c] : "(not " + task.facts[-c - 1] + ")";
  }
  /// Motion `op`, validated in `sym`, was cut off by `blockers`: each blocking object that a
  /// fact (not holding now) would remove or move away makes that fact a learned condition of
  /// `op`. With `stuck` (adaptation found no instantiation that clears the way), each blocking
  /// robot or object that stands where its `on` fact puts it makes "not that fact" one: it has
  /// to go elsewhere first. When one is new, the heuristic's task is rebuilt and every open
  /// state re-estimated.
  void learn_conditions(int op, const Packed& sym, const std::vector<Blocker>& blockers,
                        bool stuck) {
    if (opt.heuristic == Heuristic::None || m.ops[op].kind != OpGeom::Kind::Motion) return;
    // Kept for this ground motion only. Extended to every motion of the robot to the same
    // position (wherever it starts), it cost more steps on problem 2 (63.9 against 33.5 mean,
    // static roadmaps, seeds 1-10): a start on the far side of the door needs no door.
    std::vector<int> conds;
    for (const Blocker& b : blockers) {
      if (!stuck) {
        if (b.kind != 0) continue;
        for (const FactGeom& fe : m.fact_effects)
          if (fe.object == b.index && !holds(sym, fe.fact) && learned.insert({op, fe.fact}).second)
            conds.push_back(fe.fact);
        continue;
      }
      for (int e = 0; e < static_cast<int>(m.entities.size()); ++e) {
        const Entity& en = m.entities[e];
        const bool is = b.kind == 0 ? en.kind == Entity::Kind::Object && en.object == b.index
                                    : en.kind != Entity::Kind::Object && en.robot == b.index;
        if (!is) continue;
        for (int f : on_facts[e])
          if (holds(sym, f) && learned.insert({op, -f - 1}).second) conds.push_back(-f - 1);
      }
    }
    if (conds.empty()) return;
    for (int c : conds)
      emit("\"event\": \"condition-learned\", \"action\": " + json_str(task.ops[op].name) +
           ", \"needs\": " + json_str(condition_text(c)));
    // The learned task is made again in place: the domain's task again by restoring what it
    // changed (LearnedTask::changed), then given this set of conditions. What was built on it
    // is set aside until the new searcher has taken over its kept evaluations (which read
    // only that searcher's own records, never the task).
    if (!learned_task) learned_task = std::make_unique<LearnedTask>();
    LearnedTask* lt = learned_task.get();
    lt->relaxed.reset();
    const std::unique_ptr<symbolic::Transitions> old_tr = std::move(lt->tr);
    std::unique_ptr<symbolic::Searcher> old_searcher = std::move(lt->searcher);
    lt->negated.clear();
    task::GroundTask& t = lt->task;
    if (lt->copied) {
      for (int o : lt->changed)
        t.ops[static_cast<std::size_t>(o)] = task.ops[static_cast<std::size_t>(o)];
      t.facts.resize(task.facts.size());
      t.complement = task.complement;
      t.init = task.init;
    } else {
      t = task;
      lt->copied = true;
    }
    lt->changed.clear();
    std::map<int, int> neg;  // f -> its "(not f)" in t
    for (const auto& [o, c] : learned) {
      int f = c;
      if (c < 0) {
        const int g = -c - 1;
        auto it = neg.find(g);
        if (it == neg.end()) {
          const int nf = static_cast<int>(t.facts.size());
          t.facts.push_back("(not " + task.facts[g] + ")");
          t.complement.push_back(g);
          if (t.complement[g] < 0) t.complement[g] = nf;
          it = neg.emplace(g, nf).first;
          lt->negated.emplace_back(nf, g);
          if (std::find(task.init.begin(), task.init.end(), g) == task.init.end())
            t.init.push_back(nf);
        }
        f = it->second;
      }
      std::vector<int>& pre = t.ops[o].pre;
      if (std::find(pre.begin(), pre.end(), f) == pre.end()) {
        pre.push_back(f);
        lt->changed.push_back(o);
      }
    }
    // Every change of f changes its complement the other way.
    // (Over the entries each list had before: what is appended is a complement.)
    const auto mirror = [&](std::vector<int>& add, std::vector<int>& del) {
      const std::size_t na = add.size(), nd = del.size();
      for (std::size_t i = 0; i < na; ++i)
        if (auto it = neg.find(add[i]); it != neg.end()) del.push_back(it->second);
      for (std::size_t i = 0; i < nd; ++i)
        if (auto it = neg.find(del[i]); it != neg.end()) add.push_back(it->second);
      return add.size() != na || del.size() != nd;
    };
    if (!neg.empty())
      for (std::size_t i = 0; i < t.ops.size(); ++i) {
        task::Operator& o = t.ops[i];
        bool changed = mirror(o.add, o.del);
        for (task::CondEffect& ce : o.cond) changed = mirror(ce.add, ce.del) || changed;
        if (changed) lt->changed.push_back(static_cast<int>(i));
      }
    // (Built again with every new condition: without the applicability walk, which costs more
    // than it saves on these small tasks.)
    lt->tr = std::make_unique<symbolic::Transitions>(lt->task, false);
    lt->searcher = std::make_unique<symbolic::Searcher>(*lt->tr);
    // The evaluations kept by the estimates so far (of the learned task before, else of the
    // domain's) still hold for the states whose relaxed plan runs no operator with a learned
    // condition: the new task only adds preconditions to those.
    {
      std::vector<char> conditioned(task.ops.size(), 0);
      for (const auto& [o, c] : learned) conditioned[static_cast<std::size_t>(o)] = 1;
      const symbolic::Searcher& old = old_searcher ? *old_searcher : searcher;
      const std::size_t dom_words = tr.layout().fact_words();
      const std::size_t old_words = old_tr ? old_tr->layout().fact_words() : dom_words;
      const std::size_t values = tr.layout().words() - dom_words;
      const std::size_t new_words = lt->tr->layout().words();
      const std::size_t F = task.facts.size();
      Packed dom(tr.layout().words()), buf;
      lt->searcher->adopt_kept(
          old, [&](const std::uint64_t* s, const std::vector<int>& plan, std::uint64_t* out) {
            for (int o : plan)
              if (conditioned[static_cast<std::size_t>(o)]) return false;
            // The domain's facts (the old task's negated ones come after them), then values.
            std::copy(s, s + dom_words, dom.begin());
            if (F % 64) dom[dom_words - 1] &= (std::uint64_t{1} << (F % 64)) - 1;
            std::copy(s + old_words, s + old_words + values, dom.begin() + dom_words);
            const std::uint64_t* st = lt->state(dom, dom_words, buf);
            std::copy(st, st + new_words, out);
            return true;
          });
    }
    old_searcher.reset();  // (before the transitions it was built on)
    // A new condition of `op` changes only the estimates whose plan runs `op`: every other
    // plan is still one of the new task. Those are estimated again.
    for (auto it = sym_cache.begin(); it != sym_cache.end();) {
      const std::vector<int>& plan = it->second.plan;
      if (it->second.length == kInf || std::find(plan.begin(), plan.end(), op) != plan.end())
        it = sym_cache.erase(it);
      else
        ++it;
    }
    for (State& st : states) {
      if (st.closed || st.goal || sym_cache.count(st.sym)) continue;
      const double h = heuristic(st.sym, st.geo);
      if (h == st.h) continue;
      st.h = h;
      touched.push_back(st.id);
    }
  }
  /// The geometric part: how many of the symbolic plan's motions beyond each robot's next one
  /// have no roadmap node satisfying their target yet — the roadmaps still to build before the
  /// plan can run, in §5.2's words. A robot's next motion (its first in the plan, before any
  /// change of composition) is left out: whether the roadmaps provide it from where the robot
  /// stands is what the search finds when it evaluates that motion at the state (pending until
  /// they do), and a state whose next motion the roadmaps lack is the one to learn from, not
  /// one to leave for an older state — counting it took problem 2 (learning) 120.5 mean steps
  /// against the symbolic heuristic's 107.0 over seeds 1-300.
  double geo_penalty(const std::vector<int>& plan, const Packed& sym, const Geo& g) {
    double pen = 0;
    std::vector<char> next(R, 1);
    for (int op : plan) {
      const OpGeom& og = m.ops[op];
      if (og.kind == OpGeom::Kind::Compose || og.kind == OpGeom::Kind::Decompose) {
        next[m.composites[og.composite].robot] = 0;
        continue;
      }
      if (og.kind != OpGeom::Kind::Motion) continue;
      const Entity& e = m.entities[og.entity];
      if (e.kind == Entity::Kind::Object) continue;
      if (next[e.robot]) {
        next[e.robot] = 0;
        continue;
      }
      const int rm = e.kind == Entity::Kind::Composite ? R + e.composite : e.robot;
      if (targets(rm, og.to, sym, g, false).empty()) pen += 1;
    }
    return pen;
  }
  double heuristic(const Packed& sym, const Geo& g) {
    if (opt.heuristic == Heuristic::None)
      return tr.is_goal(sym.data()) ? 0 : (sym_info(sym).length < kInf ? 0 : kInf);
    const SymInfo& info = sym_info(sym);
    if (info.length == kInf) return kInf;
    double h = info.length;
    if (opt.heuristic == Heuristic::Hybrid) h += opt.geo_weight * geo_penalty(info.plan, sym, g);
    return h;
  }

  // ------------------------------------------------------------------ learning (§5.3)
  std::vector<Need> needs(const State& s) {
    std::vector<Need> out;
    std::set<std::pair<int, int>> seen_needs;
    auto add = [&](int op) {
      const OpGeom& og = m.ops[op];
      if (og.kind != OpGeom::Kind::Motion) return;
      const Entity& e = m.entities[og.entity];
      if (e.kind == Entity::Kind::Object) return;
      const int rm = e.kind == Entity::Kind::Composite ? R + e.composite : e.robot;
      if (seen_needs.insert({rm, og.to}).second) out.push_back({rm, og.to});
    };
    if (opt.strategy == Strategy::PlanGuided) {
      const SymInfo& info = sym_info(s.sym);
      for (int op : info.plan) add(op);
    }
    if (opt.strategy == Strategy::Uniform || out.empty()) {
      std::vector<int> ops;
      tr.applicable_ops(s.sym.data(), ops);
      for (int op : ops) add(op);
    }
    for (const Pending& p : s.pending)
      for (const Need& n : p.needs)
        if (seen_needs.insert({n.rm, n.position}).second) out.push_back(n);
    return out;
  }
  double learning_cost(const State& s) {
    std::set<int> involved;
    for (const Need& n : needs(s)) involved.insert(n.rm);
    double nodes = 0;
    for (int rm : involved) nodes += rms[rm].node_count();
    return nodes / opt.learning_scale / std::max(success, 0.1);
  }
  /// Extends the roadmaps the state's (planned or applicable) actions need; returns a summary.
  std::string learn(const State& s, int per_roadmap, int grasps_per_position) {
    const std::vector<Need> ns = needs(s);
    std::set<int> grown;
    roadmap::ExtendStats total;
    std::string detail;
    for (const Need& nd : ns) {
      roadmap::ExtendStats st;
      if (grown.insert(nd.rm).second) {
        st = rms[nd.rm].extend(per_roadmap);
      }
      const Position& pos = m.positions[nd.position];
      int extra = 0;
      auto grasp_side = [&](int pc) {
        const int c = m.entities[m.positions[pc].entity].composite;
        for (const ObjectWant& wnt : wants(pc, s.sym, s.geo))
          extra += sample_gp(c, wnt, s.geo, grasps_per_position, st);
      };
      if (pos.road == RoadType::GraspPlacement)
        grasp_side(nd.position);
      else
        for (int pc : pos.grasp_links) grasp_side(pc);
      if (pos.spec == Position::Spec::Zone)
        extra += sample_zone(nd.rm, pos.zone, grasps_per_position, st);
      total.nodes_added += st.nodes_added;
      total.edges_added += st.edges_added;
      total.samples += st.samples;
      total.checks += st.checks;
      total.merges += st.merges;
      if (!detail.empty()) detail += ", ";
      detail += "{\"roadmap\": " + json_str(rm_names[nd.rm]) +
                ", \"position\": " + json_str(pos.name) +
                ", \"nodes\": " + std::to_string(st.nodes_added) +
                ", \"targets\": " + std::to_string(extra) + "}";
    }
    if (total.samples > 0) success = 0.7 * success + 0.3 * total.success_rate();
    counters.nodes += static_cast<std::uint64_t>(total.nodes_added);
    counters.edges += static_cast<std::uint64_t>(total.edges_added);
    counters.samples += total.samples;
    return "\"nodes\": " + std::to_string(total.nodes_added) +
           ", \"edges\": " + std::to_string(total.edges_added) +
           ", \"samples\": " + std::to_string(total.samples) +
           ", \"checks\": " + std::to_string(total.checks) +
           ", \"merges\": " + std::to_string(total.merges) +
           ", \"success\": " + num(total.success_rate()) + ", \"roadmaps\": [" + detail + "]";
  }
  int sample_zone(int rm, int zone, int count, roadmap::ExtendStats& st) {
    const world::Robot& r = w.robots[rms[rm].composition().robot];
    if (r.base != world::BaseType::Planar) return 0;
    const world::Zone& z = w.zones[zone];
    int added = 0;
    for (int i = 0; i < count * 4 && added < count; ++i) {
      Config q = world::home_config(r);
      const Eigen::Vector3d p =
          z.frame * Eigen::Vector3d(z.min.x() + (z.max.x() - z.min.x()) * rng.uniform(),
                                    z.min.y() + (z.max.y() - z.min.y()) * rng.uniform(), 0);
      q[0] = p.x();
      q[1] = p.y();
      q[2] = (2 * rng.uniform() - 1) * kPi;
      std::size_t k = 3;
      for (int ji : r.movable_joints())
        q[k++] = r.joints[ji].lower + (r.joints[ji].upper - r.joints[ji].lower) * rng.uniform();
      ++st.samples;
      if (!world::check_bounds(r, q).empty()) continue;
      if (rms[rm].add_node(q, &st) >= 0) ++added;
    }
    return added;
  }

  // ------------------------------------------------------------------ inspection
  StateDetail detail(int id) {
    const State& s = states[static_cast<std::size_t>(id)];
    StateDetail d;
    d.info.id = s.id;
    d.info.parent = s.parent;
    d.info.depth = s.depth;
    d.info.action = s.op >= 0 ? task.ops[s.op].name : "";
    d.info.h = s.h;
    d.info.g = s.g;
    d.info.goal = s.goal;
    d.info.closed = s.closed;
    d.info.pending = static_cast<int>(s.pending.size());
    d.info.revision = s.revision;
    const auto holds = [&](const Packed& p, int f) {
      return symbolic::StateLayout::test(p.data(), f);
    };
    const auto shown = [&](int f) { return task.facts[f].rfind("(not ", 0) != 0; };
    const State* parent = s.parent >= 0 ? &states[static_cast<std::size_t>(s.parent)] : nullptr;
    for (int f = 0; f < static_cast<int>(task.facts.size()); ++f) {
      if (!shown(f)) continue;
      const bool now = holds(s.sym, f);
      if (now) {
        d.facts.push_back(task.facts[f]);
        if (f < static_cast<int>(m.on_of.size()) && m.on_of[f].first >= 0)
          d.on_facts.push_back(task.facts[f]);
      }
      if (parent && now != holds(parent->sym, f))
        (now ? d.added : d.removed).push_back(task.facts[f]);
    }
    std::sort(d.facts.begin(), d.facts.end());
    std::sort(d.on_facts.begin(), d.on_facts.end());
    for (int r = 0; r < R; ++r) {
      const RobotGeo& g = s.geo.robots[r];
      RobotPosition p;
      p.robot = w.robots[r].name;
      p.carrying = g.comp >= 0 ? m.composites[g.comp].name : "";
      p.roadmap = rm_of(g, r);
      p.node = g.node;
      p.q = g.q;
      d.robots.push_back(std::move(p));
      d.world.robots.push_back(g.q);
    }
    for (std::size_t o = 0; o < w.objects.size(); ++o) {
      const ObjectGeo& g = s.geo.objects[o];
      ObjectPosition p;
      p.object = w.objects[o].name;
      p.support = g.support >= 0 && g.carrier < 0 && !g.absent
                      ? w.supports[static_cast<std::size_t>(g.support)].name
                      : "";
      p.carrier = g.carrier >= 0 ? w.robots[g.carrier].name : "";
      p.absent = g.absent;
      p.pose = g.pose;
      d.objects.push_back(std::move(p));
      d.world.objects.push_back(g.pose);
      d.absent.push_back(g.absent);
    }
    // The last motion of each robot along the chain, with its accessibility and constraint
    // lists: every other robot and every object not carried or absent stood in its way.
    std::vector<int> last(static_cast<std::size_t>(R), -1);
    for (std::size_t j = 0; j < s.chain.size(); ++j)
      if (s.chain[j]->kind == OpGeom::Kind::Motion && s.chain[j]->robot >= 0)
        last[static_cast<std::size_t>(s.chain[j]->robot)] = static_cast<int>(j);
    for (int r = 0; r < R; ++r) {
      if (last[r] < 0) continue;
      const Step& st = *s.chain[static_cast<std::size_t>(last[r])];
      MotionInfo mi;
      mi.action = task.ops[st.op].name;
      mi.robot = w.robots[r].name;
      mi.roadmap = st.rm;
      mi.from = st.path.empty() ? -1 : st.path.front();
      mi.target = st.target;
      mi.accessibility = accessibility(id, last[r]);
      mi.path_nodes = static_cast<int>(st.path.size());
      for (int o = 0; o < R; ++o)
        if (o != r) mi.constraints.push_back(w.robots[o].name);
      for (std::size_t o = 0; o < w.objects.size() && o < st.before.objects.size(); ++o) {
        const ObjectGeo& og = st.before.objects[o];
        if (og.absent || og.carrier == r) continue;
        mi.constraints.push_back(w.objects[o].name);
      }
      d.motions.push_back(std::move(mi));
    }
    for (const Pending& p : s.pending) {
      PendingInfo pi;
      pi.action = task.ops[p.op].name;
      pi.why = p.why;
      for (const Watch& wt : p.watch) {
        const std::string& n = rm_names[static_cast<std::size_t>(wt.rm)];
        if (std::find(pi.waits_on.begin(), pi.waits_on.end(), n) == pi.waits_on.end())
          pi.waits_on.push_back(n);
      }
      if (auto it = s.retries.find(p.op); it != s.retries.end()) pi.retries = it->second;
      d.pending.push_back(std::move(pi));
    }
    for (int op : s.tried) d.tried.push_back(task.ops[op].name);
    return d;
  }

  // ------------------------------------------------------------------ static roadmaps
  void prepare(Budget* budget) {
    if (prepared) return;
    prepared = true;
    if (!init_error.empty()) {
      status = Status::NoPlan;
      emit("\"event\": \"error\", \"message\": " + json_str(init_error));
      return;
    }
    states[0].h = heuristic(states[0].sym, states[0].geo);
    states[0].goal = tr.is_goal(states[0].sym.data());
    if (states[0].h == kInf) states[0].closed = true;  // proven unsolvable symbolically
    touched.push_back(0);
    if (opt.learning) return;
    const auto t0 = std::chrono::steady_clock::now();
    for (auto& rm : rms) {
      const roadmap::ExtendStats st = rm.extend(opt.static_nodes, budget);
      counters.nodes += static_cast<std::uint64_t>(st.nodes_added);
    }
    // Every grasp∩placement and zone position gets its fixed share of samples.
    for (int p = 0; p < static_cast<int>(m.positions.size()); ++p) {
      const Position& pos = m.positions[p];
      roadmap::ExtendStats st;
      if (pos.road == RoadType::GraspPlacement) {
        const int c = m.entities[pos.entity].composite;
        for (const ObjectWant& wnt : wants(p, states[0].sym, states[0].geo))
          sample_gp(c, wnt, states[0].geo, opt.static_grasps, st);
      }
      if (pos.spec == Position::Spec::Zone) {
        const Entity& e = m.entities[pos.entity];
        const int rm = e.kind == Entity::Kind::Composite ? R + e.composite : e.robot;
        sample_zone(rm, pos.zone, opt.static_zone_nodes, st);
      }
      counters.nodes += static_cast<std::uint64_t>(st.nodes_added);
    }
    // The roadmaps' index for constrained A* (landmark distances), part of building them.
    for (auto& rm : rms) rm.index_for_search();
    roadmap_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    states[0].h = heuristic(states[0].sym, states[0].geo);
    touched.push_back(0);
    std::string sizes;
    for (std::size_t i = 0; i < rms.size(); ++i)
      sizes += (i ? ", " : "") + std::string("{\"roadmap\": ") + json_str(rm_names[i]) +
               ", \"nodes\": " + std::to_string(rms[i].node_count()) +
               ", \"components\": " + std::to_string(rms[i].component_count()) + "}";
    emit("\"event\": \"static-roadmaps\", \"roadmaps\": [" + sizes + "]");
  }

  // ------------------------------------------------------------------ states
  int add_state(const State& parent, int op, Outcome&& oc, Chain&& chain, int revision) {
    State s;
    s.id = static_cast<int>(states.size());
    s.parent = parent.id;
    s.op = op;
    s.depth = parent.depth + 1;
    s.sym.resize(parent.sym.size());
    tr.apply(parent.sym.data(), op, s.sym.data(), scratch);
    s.geo = std::move(oc.after);
    s.chain = std::move(chain);
    s.revision = revision;
    s.g = parent.g + 1 + oc.cost / 10;
    const auto k = key(s);
    if (auto it = seen.find(k); it != seen.end()) return -it->second - 2;  // duplicate
    s.h = heuristic(s.sym, s.geo);
    s.goal = tr.is_goal(s.sym.data());
    if (s.h == kInf) s.closed = true;
    seen[k] = s.id;
    states.push_back(std::move(s));
    ++counters.states;
    const State& n = states.back();
    emit("\"event\": \"state-added\", \"state\": " + std::to_string(n.id) +
         ", \"parent\": " + std::to_string(n.parent) +
         ", \"action\": " + json_str(task.ops[op].name) + ", \"h\": " + num(n.h) +
         ", \"g\": " + num(n.g) + ", \"depth\": " + std::to_string(n.depth) +
         ", \"revision\": " + std::to_string(n.revision));
    return n.id;
  }

  /// A state's history as re-instantiation revises it: the chain of realised steps and the
  /// symbolic and geometric state after them.
  struct History {
    Chain chain;
    Geo geo;
    Packed sym;
  };

  /// §4.3 / §5.4: the blocker's position is re-instantiated — another node of the
  /// accessibility list of the motion that placed it (possibly several states back) — and
  /// every later step is re-validated; then `op` must become applicable with the bodies in
  /// `ignore` left out (the other blockers, handled next). On success `h` holds the revised
  /// history and `oc` the realisation of `op` after it.
  /// The step whose target placed body b: for an object, the composed robot's motion before
  /// the decomposition that left it; for a robot, its last motion. -1: it never moved.
  int placing_step(const Chain& chain, const Blocker& b) const {
    int j = -1;
    for (int i = static_cast<int>(chain.size()) - 1; i >= 0 && j < 0; --i) {
      const Step& st = *chain[i];
      if (b.kind == 1) {
        if (st.kind == OpGeom::Kind::Motion && st.robot == b.index) j = i;
        continue;
      }
      if (st.kind == OpGeom::Kind::Decompose &&
          m.composites[m.ops[st.op].composite].object == b.index) {
        for (int k = i - 1; k >= 0; --k)
          if (chain[k]->kind == OpGeom::Kind::Motion && chain[k]->robot == st.robot) return k;
        return -1;
      }
    }
    return j;
  }

  struct WantedPath {
    int robot = -1, rm = -1;
    std::vector<int> nodes;
    int id = -1;  ///< its index in wanted_ids (identify())
  };
  void identify(WantedPath& wp) {
    std::vector<int> key{wp.robot, wp.rm};
    key.insert(key.end(), wp.nodes.begin(), wp.nodes.end());
    wp.id = wanted_ids.emplace(std::move(key), static_cast<int>(wanted_ids.size())).first->second;
  }
  /// The roadmap path a motion would take with every other body away (to its nearest target).
  WantedPath wanted_path(const History& h, int op) {
    WantedPath wp;
    const OpGeom& og = m.ops[op];
    if (og.kind != OpGeom::Kind::Motion) return wp;
    const Entity& e = m.entities[og.entity];
    if (e.kind == Entity::Kind::Object) return wp;
    const RobotGeo& rg = h.geo.robots[e.robot];
    const int rm = rm_of(rg, e.robot);
    int best = -1;
    double bd = kInf;
    for (int t : targets(rm, og.to, h.sym, h.geo, false))
      if (rms[rm].connected(rg.node, t)) {
        const double d = rms[rm].distance(rms[rm].node(rg.node).q, rms[rm].node(t).q);
        if (d < bd) {
          bd = d;
          best = t;
        }
      }
    if (best < 0) return wp;
    wp.robot = e.robot;
    wp.rm = rm;
    wp.nodes = rms[rm].shortest_path(rg.node, best);
    return wp;
  }
  /// Whether body b, re-instantiated at node t of step sj's roadmap, stays off the path.
  bool clears(const WantedPath& wp, const Blocker& b, const Step& sj, int t) {
    const std::array<std::uint64_t, 5> key{
        static_cast<std::uint64_t>(wp.id), static_cast<std::uint64_t>(b.kind),
        static_cast<std::uint64_t>(b.index), static_cast<std::uint64_t>(sj.rm),
        static_cast<std::uint64_t>(t)};
    if (auto it = clears_cache.find(key); it != clears_cache.end()) return it->second;
    const bool ok = clears_uncached(wp, b, sj, t);
    clears_cache.emplace(key, ok);
    return ok;
  }
  bool clears_uncached(const WantedPath& wp, const Blocker& b, const Step& sj, int t) {
    // The path's nodes and edges under the body where it would stand, checked by the roadmap
    // (bodies out of the mover's reach culled, results cached per pose).
    std::vector<collision::ObjectAt> objects;
    std::vector<collision::RobotAt> robots;
    if (b.kind == 0) {
      const GP* gp = gp_at(sj.rm, t);
      if (!gp) return true;
      objects = {{b.index, gp->pose, gp->support}};
    } else {
      robots = {{rms[sj.rm].composition(), rms[sj.rm].node(t).q}};
    }
    return rms[wp.rm].path_clear(wp.nodes, objects, robots);
  }

  /// `off_the_way`: skip the candidates that leave b on the motion's wanted path (b blocks it);
  /// false when b's placement decides where the motion can go at all (placement adaptation).
  bool reinstantiate(History& h, int op, const Blocker& b, const std::vector<Blocker>& ignore,
                     Outcome& oc, bool off_the_way = true) {
    const int j = placing_step(h.chain, b);
    if (j < 0) return false;
    // The accessibility list of that motion as the roadmaps stand now (learning grows it);
    // many descendants share the step, so the list is cached per roadmap version.
    const Step& sj = *h.chain[j];
    std::vector<std::uint64_t> ck{static_cast<std::uint64_t>(sj.op), rms[sj.rm].version()};
    for (const auto& r : sj.before.robots)
      for (double v : r.q) put_bits(ck, v);
    for (const auto& o : sj.before.objects) put_pose(ck, o.pose);
    auto cit = candidate_cache.find(ck);
    if (cit == candidate_cache.end()) {
      const Outcome base = realize(sj.before, sj.sym_before, sj.op, -1, {}, Access::Full);
      cit = candidate_cache.emplace(ck, base.step.candidates).first;
    }
    std::vector<int> cands;
    for (int t : cit->second)
      if (t != sj.target) cands.push_back(t);
    for (std::size_t i = cands.size(); i > 1; --i)  // seeded shuffle
      std::swap(cands[i - 1], cands[static_cast<std::size_t>(rng.below(static_cast<int>(i)))]);
    int fail_chain = 0, fail_op = 0;
    // The way the action wants to go (its roadmap path as if alone): a candidate that leaves
    // the body on it cannot help, and is skipped before any history is re-validated.
    WantedPath wp = off_the_way ? wanted_path(h, op) : WantedPath{};
    if (!wp.nodes.empty()) identify(wp);
    // The trace events' body, what it is re-instantiated as, and the step.
    const std::string which =
        "\"body\": " + json_str(b.kind == 0 ? w.objects[b.index].name : w.robots[b.index].name) +
        ", \"as\": " + (off_the_way ? "\"blocker\"" : "\"placement\"") +
        ", \"at_step\": " + std::to_string(j);
    const Step& sj2 = *h.chain[j];
    int tried = 0, filtered = 0;
    struct Revalidating {
      bool& flag;
      ~Revalidating() { flag = false; }
    } revalidating_now{revalidating};
    revalidating = true;
    for (int t : cands) {
      if (tried >= opt.reinstantiation_candidates) break;
      if (!wp.nodes.empty() && !clears(wp, b, sj2, t)) {
        ++filtered;
        continue;
      }
      ++tried;
      History rev;
      rev.chain.assign(h.chain.begin(), h.chain.begin() + j);
      Geo g = h.chain[j]->before;
      Packed sym = h.chain[j]->sym_before;
      bool ok = true;
      for (std::size_t i = static_cast<std::size_t>(j); i < h.chain.size() && ok; ++i) {
        const Step& old = *h.chain[i];
        Outcome r = realize(g, sym, old.op, static_cast<int>(i) == j ? t : follow_support(old, g),
                            {}, static_cast<int>(i) != j ? Access::Probe : Access::Draw);
        if (r.kind != Outcome::Kind::Ok || (static_cast<int>(i) == j && r.step.target != t)) {
          ok = false;
          break;
        }
        Packed next(sym.size());
        tr.apply(sym.data(), old.op, next.data(), scratch);
        sym = std::move(next);
        g = r.after;
        rev.chain.push_back(std::make_shared<const Step>(std::move(r.step)));
      }
      if (!ok) {
        ++fail_chain;
        continue;
      }
      Outcome r = realize(g, sym, op, -1, ignore, Access::Probe);
      if (r.kind != Outcome::Kind::Ok) {
        ++fail_op;
        continue;
      }
      ++counters.reinstantiations;
      emit("\"event\": \"reinstantiated\", " + which +
           ", \"action\": " + json_str(task.ops[h.chain[j]->op].name) +
           ", \"revalidated\": " + std::to_string(h.chain.size() - static_cast<std::size_t>(j)));
      rev.geo = std::move(g);
      rev.sym = std::move(sym);
      h = std::move(rev);
      oc = std::move(r);
      return true;
    }
    emit("\"event\": \"reinstantiation-failed\", " + which +
         ", \"candidates\": " + std::to_string(cands.size()) +
         ", \"off_the_way\": " + std::to_string(cands.size() - static_cast<std::size_t>(filtered)) +
         ", \"history_invalid\": " + std::to_string(fail_chain) +
         ", \"still_blocked\": " + std::to_string(fail_op));
    return false;
  }

  /// Re-instantiates each body of a blocking set in turn (the others ignored while it is
  /// moved), then `op` must pass with every body standing.
  bool adapt(const State& s, int op, const std::vector<Blocker>& blockers, Chain& chain,
             Outcome& oc) {
    History h{s.chain, s.geo, s.sym};
    std::vector<Blocker> todo = blockers;
    // The object the motion goes to grasp, where an earlier step placed it, is no body to move
    // out of the way: its grasps, the motion's targets, move with it. Another placement of it
    // is adapt_placement's (hanoi-p0bis: a disc named among the bodies blocking the way to its
    // own grasp; moved as a blocker, each candidate re-validated the history for nothing).
    const int target_object = placed_object_target(s, op);
    for (int round = 0; round < 4 && !todo.empty(); ++round) {
      bool progress = false;
      for (std::size_t i = 0; i < todo.size() && !progress; ++i) {
        if (todo[i].kind == 0 && todo[i].index == target_object) continue;
        std::vector<Blocker> ignore = todo;
        ignore.erase(ignore.begin() + static_cast<long>(i));
        Outcome r;
        if (!reinstantiate(h, op, todo[i], ignore, r)) continue;
        todo.erase(todo.begin() + static_cast<long>(i));
        progress = true;
      }
      if (!progress) return false;
      if (todo.empty()) break;
      // The revision may have cleared (or brought) other blockers: ask again.
      Outcome again = realize(h.geo, h.sym, op, -1);
      if (again.kind == Outcome::Kind::Ok) {
        todo.clear();
        break;
      }
      if (again.kind != Outcome::Kind::Blocked || again.blockers.empty()) return false;
      todo = again.blockers;
    }
    Outcome fin = realize(h.geo, h.sym, op, -1);
    if (fin.kind != Outcome::Kind::Ok) return false;
    chain = std::move(h.chain);
    oc = std::move(fin);
    return true;
  }

  /// The object a motion goes to pick, when its target is a grasp of that object where an
  /// earlier step of the chain placed it: the motion's targets follow from that placement.
  int placed_object_target(const State& s, int op) const {
    const OpGeom& og = m.ops[op];
    if (og.kind != OpGeom::Kind::Motion) return -1;
    const Position& pos = m.positions[og.to];
    if (pos.road == RoadType::GraspPlacement) return -1;
    for (int pc : pos.grasp_links) {
      const Composite& comp = m.composites[m.entities[m.positions[pc].entity].composite];
      const ObjectGeo& ob = s.geo.objects[comp.object];
      if (ob.carrier >= 0 || ob.absent || comp.object_entity < 0) continue;
      const int here = position_of(s.sym, comp.object_entity);
      const Position& pp = m.positions[pc];
      if (here < 0 ||
          std::find(pp.grasp_links.begin(), pp.grasp_links.end(), here) == pp.grasp_links.end())
        continue;
      if (placing_step(s.chain, {0, comp.object}) >= 0) return comp.object;
    }
    return -1;
  }
  /// §4.3 applied to a placement: the robot cannot reach (or reach under the constraints) any
  /// grasp of an object where an earlier action put it — e.g. the flat-box left where the
  /// other forklift cannot take it from. That earlier action is re-instantiated to another
  /// placement of its accessibility list from which this motion can be done, and every motion
  /// after it is re-validated (the hand-over through the window, §6).
  bool adapt_placement(const State& s, int op, Chain& chain, Outcome& oc) {
    const int object = placed_object_target(s, op);
    if (object < 0) return false;
    History h{s.chain, s.geo, s.sym};
    Outcome probe;
    if (!reinstantiate(h, op, {0, object}, {}, probe, false)) return false;
    Outcome fin = realize(h.geo, h.sym, op, -1);
    if (fin.kind != Outcome::Kind::Ok) return false;
    chain = std::move(h.chain);
    oc = std::move(fin);
    return true;
  }

  // ------------------------------------------------------------------ the step (Fig. 2)
  int select_state() {
    std::vector<int> open;
    for (const State& s : states)
      if (!s.closed && !s.goal) open.push_back(s.id);
    if (open.empty()) return -1;
    if (rng.uniform() < opt.randomness) return open[rng.below(static_cast<int>(open.size()))];
    int best = -1;
    double best_score = kInf;
    for (int id : open) {
      const State& s = states[id];
      const double score = s.h + 0.5 * s.stale;
      if (best < 0 || score < best_score - 1e-12 || (std::abs(score - best_score) <= 1e-12)) {
        best = id;  // ties: the newest state (the last reached, §5.1)
        best_score = score;
      }
    }
    return best;
  }

  struct Option {
    int op = -1;  ///< -1: the learning action
    double cost = 0, h = 0;
    double value() const { return cost + h; }
  };

  Status step(Budget* budget) {
    if (status != Status::Running) return status;
    prepare(budget);
    if (status != Status::Running) return status;
    const auto t0 = std::chrono::steady_clock::now();
    ++counters.steps;
    const int sid = select_state();
    if (sid < 0) {
      status = Status::NoPlan;
      emit("\"event\": \"no-plan\", \"reason\": \"every state of the front is closed\"");
      return status;
    }
    emit("\"event\": \"state-selected\", \"state\": " + std::to_string(sid) +
         ", \"h\": " + num(states[sid].h));
    // Applicable actions: symbolically applicable, not yet tried, pending ones only when a
    // roadmap they wait on changed.
    std::vector<int> ops;
    tr.applicable_ops(states[sid].sym.data(), ops);
    std::vector<Option> options;
    std::string evaluated;
    for (int op : ops) {
      State& s = states[sid];
      if (std::find(s.tried.begin(), s.tried.end(), op) != s.tried.end()) continue;
      auto pit = std::find_if(s.pending.begin(), s.pending.end(),
                              [&](const Pending& p) { return p.op == op; });
      if (pit != s.pending.end()) {
        // Re-considered when the roadmaps it waits on changed (§5.1) — by more each time it was
        // found blocked again, so that blocked actions do not cost a validation per learning step.
        std::uint64_t grown = 0;
        for (const Watch& wt : pit->watch) grown += rms[wt.rm].version() - wt.version;
        const int tries = s.retries.count(op) ? s.retries.at(op) : 0;
        const std::uint64_t need = tries == 0 ? 1 : (20ull << std::min(tries, 12));
        if (grown < need) continue;
        s.pending.erase(pit);
        touched.push_back(sid);
        ++counters.pending_reenabled;
        emit("\"event\": \"pending-reenabled\", \"state\": " + std::to_string(sid) +
             ", \"action\": " + json_str(task.ops[op].name));
      }
      // Cheap preview: the roadmaps alone (each robot as if alone, §5.4).
      const OpGeom& og = m.ops[op];
      Option o;
      o.op = op;
      std::string st = "applicable";
      // The successor's positions, where they are known before validation: a motion stays in
      // its robot's connected component and moves nothing else; a symbolic action changes only
      // what its facts make absent. Null for pick / place.
      const Geo* after = nullptr;
      Geo fact_geo;
      if (og.kind == OpGeom::Kind::Motion) {
        const Entity& e = m.entities[og.entity];
        const RobotGeo& rg = s.geo.robots[std::max(e.robot, 0)];
        const int want_comp = e.kind == Entity::Kind::Composite ? e.composite : -1;
        if (e.kind == Entity::Kind::Object || rg.comp != want_comp) {
          s.tried.push_back(op);
          continue;
        }
        const int rm = rm_of(rg, e.robot);
        const std::vector<int> T = targets(rm, og.to, s.sym, s.geo, true);
        // The nearest target it is connected to (none nearer than where it stands).
        double best = std::binary_search(T.begin(), T.end(), rg.node) ? 0.0 : kInf;
        const Position& pos = m.positions[og.to];
        const bool free_list =
            (pos.spec == Position::Spec::Supports || pos.spec == Position::Spec::Any) &&
            pos.road != RoadType::GraspPlacement && pos.grasp_links.empty();
        NearestFree* nf = nullptr;
        bool scan = true;
        if (best > 0 && free_list) {  // T is free_nodes[rm].list (targets())
          nf = &nearest_free[{rm, rg.node}];
          if (nf->version == rms[rm].version() + 1 && nf->gps == gps.size()) {
            best = nf->distance;
            nf = nullptr;
            scan = false;
          }
        }
        NearestTargets* nt = nullptr;
        if (scan && best > 0 && !nf) {
          std::uint64_t h = 1469598103934665603ull;
          auto mix = [&h](std::uint64_t v) { h = (h ^ v) * 1099511628211ull; };
          mix(static_cast<std::uint64_t>(rm));
          mix(static_cast<std::uint64_t>(rg.node));
          mix(rms[rm].version());
          for (int t : T) mix(static_cast<std::uint64_t>(t));
          if (nearest_targets.size() > 4096) nearest_targets.clear();
          nt = &nearest_targets[h];
          if (nt->rm == rm && nt->node == rg.node && nt->version == rms[rm].version() &&
              nt->targets == T) {
            best = nt->distance;
            nt = nullptr;
            scan = false;
          }
        }
        for (std::size_t i = 0; scan && i < T.size() && best > 0; ++i)
          if (rms[rm].connected(rg.node, T[i]))
            best = std::min(best, rms[rm].distance(rms[rm].node(rg.node).q, rms[rm].node(T[i]).q));
        if (nf) *nf = {rms[rm].version() + 1, gps.size(), best};  // (version 0: never filled)
        if (nt) *nt = {rm, rg.node, rms[rm].version(), T, best};
        if (best == kInf && placed_object_target(s, op) >= 0) {
          // Unreachable where an earlier action put the object: worth an expansion, which
          // tries another placement for it (adapt_placement).
          best = 10;
        } else if (best == kInf) {
          State& s2 = states[sid];
          s2.pending.push_back({op,
                                {{rm, rms[rm].version()}},
                                T.empty() ? "no target node yet" : "target not connected",
                                {}});
          touched.push_back(sid);
          if (sink)
            evaluated += (evaluated.empty() ? "" : ", ") + std::string("{\"action\": ") +
                         json_str(task.ops[op].name) +
                         ", \"status\": \"pending\", \"targets\": " + std::to_string(T.size()) +
                         "}";
          continue;
        }
        o.cost = 1 + best / 10;
        after = &s.geo;
      } else if (og.kind == OpGeom::Kind::Symbolic) {
        o.cost = 1;
      } else {
        Outcome r = realize(s.geo, s.sym, op, -1);
        if (r.kind != Outcome::Kind::Ok) {
          states[sid].tried.push_back(op);
          continue;
        }
        // Not checked for duplicates here: a pick or place back into the tree is still
        // chosen and found at expansion, where it makes its state stale. Pruned here, it cost
        // problem 1 more steps with learning (226.7 against 180.0 mean, symbolic, 30 seeds).
        o.cost = 1;
      }
      Packed& next = next_buf;  // (its storage kept from one action to the next)
      next.resize(states[sid].sym.size());
      tr.apply(states[sid].sym.data(), op, next.data(), scratch);
      if (og.kind == OpGeom::Kind::Symbolic) {
        fact_geo = states[sid].geo;
        apply_fact_effects(next, fact_geo);
        after = &fact_geo;
      }
      // A state already in the tree (a symbolic action whose effects already hold, a motion
      // back to where the robot was) is not worth a step.
      if (after) key(next, *after, key_buf);
      if (auto it = after ? seen.find(key_buf) : seen.end(); it != seen.end()) {
        states[sid].tried.push_back(op);
        if (sink)
          evaluated += (evaluated.empty() ? "" : ", ") + std::string("{\"action\": ") +
                       json_str(task.ops[op].name) +
                       ", \"status\": \"duplicate\", \"same_as\": " + std::to_string(it->second) +
                       "}";
        continue;
      }
      if (const int f = unmet_condition(op, states[sid].sym); f != kNoCondition) {
        // Learned to be blocked until `f` holds: the successor's estimate would be as
        // optimistic as before the validation that taught it. It is ranked as a step that
        // gets nowhere — still a choice (the condition is a guess), never a favourite.
        o.h = states[sid].h + 1;
        st = "needs " + condition_text(f);
      } else {
        o.h = heuristic(next, states[sid].geo);
      }
      if (o.h == kInf) {
        states[sid].tried.push_back(op);
        continue;
      }
      options.push_back(o);
      if (sink)
        evaluated += (evaluated.empty() ? "" : ", ") + std::string("{\"action\": ") +
                     json_str(task.ops[op].name) + ", \"status\": " + json_str(st) +
                     ", \"cost\": " + num(o.cost) + ", \"h\": " + num(o.h) + "}";
    }
    State& s = states[sid];
    if (opt.learning) {
      Option learn_opt;
      learn_opt.cost = learning_cost(s);
      learn_opt.h = s.h;
      options.push_back(learn_opt);
      if (sink)
        evaluated += (evaluated.empty() ? "" : ", ") +
                     std::string("{\"action\": \"learn\", \"cost\": ") + num(learn_opt.cost) +
                     ", \"h\": " + num(learn_opt.h) + "}";
    }
    emit("\"event\": \"actions-evaluated\", \"state\": " + std::to_string(sid) +
         ", \"actions\": [" + evaluated + "]");
    if (options.empty()) {
      s.closed = true;
      touched.push_back(sid);
      emit("\"event\": \"state-closed\", \"state\": " + std::to_string(sid));
      search_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return status;
    }
    std::size_t pick = 0;
    if (rng.uniform() < opt.randomness) {
      pick = static_cast<std::size_t>(rng.below(static_cast<int>(options.size())));
    } else {
      for (std::size_t i = 1; i < options.size(); ++i)
        if (options[i].value() < options[pick].value() - 1e-12) pick = i;
    }
    const Option chosen = options[pick];
    emit("\"event\": \"action-chosen\", \"state\": " + std::to_string(sid) +
         ", \"action\": " + json_str(chosen.op < 0 ? "learn" : task.ops[chosen.op].name) +
         ", \"value\": " + num(chosen.value()));
    if (chosen.op < 0) {
      ++counters.learning_steps;
      ++s.stale;
      const auto tl = std::chrono::steady_clock::now();
      const std::string summary = learn(s, opt.learn_nodes, opt.learn_grasps);
      counters.learn_s +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - tl).count();
      emit("\"event\": \"learning\", \"state\": " + std::to_string(sid) + ", " + summary);
    } else {
      expand(sid, chosen.op);
    }
    int cut = 0;
    for (const roadmap::Roadmap& r : rms) cut += r.cut_count();
    counters.search_edges_cut = cut - counters.edges_cut;
    search_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (budget && budget->check_now() != Budget::Stop::None && status == Status::Running)
      status = Status::Stopped;
    return status;
  }

  void expand(int sid, int op) {
    const auto tv = std::chrono::steady_clock::now();
    Outcome oc = realize(states[sid].geo, states[sid].sym, op, -1);
    counters.validate_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - tv).count();
    Chain chain;
    int revision = 0;
    if (oc.kind == Outcome::Kind::Blocked) {
      std::string names;
      for (const Blocker& b : oc.blockers)
        names += (names.empty() ? "" : ", ") +
                 json_str(b.kind == 0 ? w.objects[b.index].name : w.robots[b.index].name);
      emit("\"event\": \"validation-failed\", \"state\": " + std::to_string(sid) +
           ", \"action\": " + json_str(task.ops[op].name) + ", \"reason\": " + json_str(oc.why) +
           ", \"blocking\": [" + names + "]");
      learn_conditions(op, states[sid].sym, oc.blockers, false);
      Outcome re;
      const auto ta = std::chrono::steady_clock::now();
      if (!oc.blockers.empty() && adapt(states[sid], op, oc.blockers, chain, re)) {
        oc = std::move(re);
        revision = 1;
      } else if (!opt.learning) {
        // With static roadmaps what blocks a motion stays in its way. While roadmaps learn,
        // a cut-off is as often a roadmap still too thin to go round (problem 1, learning,
        // hybrid: 696 mean steps with these conditions against 157 without, seeds 1-10).
        learn_conditions(op, states[sid].sym, oc.blockers, true);
      }
      counters.adapt_s +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - ta).count();
    }
    if (!revision && (oc.kind == Outcome::Kind::Blocked || oc.kind == Outcome::Kind::Pending)) {
      Outcome re;
      const auto ta = std::chrono::steady_clock::now();
      if (adapt_placement(states[sid], op, chain, re)) {
        oc = std::move(re);
        revision = 1;
      }
      counters.adapt_s +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - ta).count();
    }
    State& s = states[sid];
    if (oc.kind == Outcome::Kind::Ok) {
      if (!revision) {
        chain.reserve(s.chain.size() + 1);
        chain.assign(s.chain.begin(), s.chain.end());
      }
      chain.push_back(std::make_shared<const Step>(std::move(oc.step)));
      s.tried.push_back(op);
      const int id = add_state(states[sid], op, std::move(oc), std::move(chain), revision);
      State& s2 = states[sid];
      if (id < 0) {
        ++s2.stale;
        emit("\"event\": \"duplicate\", \"state\": " + std::to_string(sid) + ", \"action\": " +
             json_str(task.ops[op].name) + ", \"same_as\": " + std::to_string(-id - 2));
        return;
      }
      s2.stale = 0;
      if (states[id].goal) {
        goal_state = id;
        status = Status::Solved;
        emit("\"event\": \"goal-reached\", \"state\": " + std::to_string(id) +
             ", \"depth\": " + std::to_string(states[id].depth));
      }
      return;
    }
    ++s.stale;
    if (oc.kind == Outcome::Kind::Invalid) {
      s.tried.push_back(op);
      return;
    }
    // Pending (or blocked without a re-instantiation): watch the roadmaps it depends on.
    std::vector<Watch> watch = oc.watch;
    if (oc.blocker.index >= 0 && oc.blocker.kind == 1)
      watch.push_back({rm_of(s.geo.robots[oc.blocker.index], oc.blocker.index),
                       rms[rm_of(s.geo.robots[oc.blocker.index], oc.blocker.index)].version()});
    if (oc.blocker.index >= 0 && oc.blocker.kind == 0)
      for (int c = 0; c < static_cast<int>(m.composites.size()); ++c)
        if (m.composites[c].object == oc.blocker.index)
          watch.push_back({R + c, rms[R + c].version()});
    if (oc.kind == Outcome::Kind::Blocked) ++s.retries[op];
    Pending pend{op, watch, oc.why, {}};
    for (const Blocker& b : oc.blockers) {
      const int j = placing_step(s.chain, b);
      if (j < 0) continue;
      const OpGeom& g = m.ops[s.chain[j]->op];
      pend.needs.push_back({s.chain[j]->rm, g.to});
      pend.watch.push_back({s.chain[j]->rm, rms[s.chain[j]->rm].version()});
    }
    s.pending.push_back(std::move(pend));
    touched.push_back(sid);
    emit("\"event\": \"pending\", \"state\": " + std::to_string(sid) +
         ", \"action\": " + json_str(task.ops[op].name) + ", \"reason\": " + json_str(oc.why));
  }

  // ------------------------------------------------------------------ post-processing
  /// The query of a motion against the static world and the bodies standing during it.
  collision::Query motion_query(const Step& st, const Config& q0) const {
    const RobotGeo& rg = st.before.robots[st.robot];
    collision::Query q = collision::query_for(st.robot, q0);
    q.composition = composition_of(rg, st.robot);
    q.contacts = rms[st.rm].contacts();
    constraints(st.before, st.robot, q.objects, q.robots);
    return q;
  }
  /// A motion's roadmap path with every edge checked again continuously (conservative
  /// advancement: nothing slips between two configurations, however thin) against the static world
  /// and the bodies standing during it. The roadmap checked them at its resolution, where a corner
  /// can graze a table for a few millimetres between two checked configurations. An edge that fails
  /// is cut from the roadmap and the path searched again to the same node — through nodes added
  /// round the grazing configuration (seeded draws) where the roadmap has no other way; when
  /// that fails too the path stays as it is (and `asymov validate` reports the contact). Edges
  /// that the search's own continuous check passed (Roadmap::exact_between) are checked
  /// against the bodies only.
  std::vector<int> verified_path(const Step& st) {
    std::vector<int> path = st.path;
    if (path.size() < 2) return path;
    roadmap::Roadmap& road = rms[st.rm];
    const collision::Query q = motion_query(st, road.node(path.front()).q);
    // An edge the search already checked continuously against the static world needs it only
    // against the bodies.
    collision::Query bodies = q;
    bodies.statics = false;
    collision::MotionOptions grid, mo;
    grid.resolution = opt.resolution;
    mo.resolution = opt.resolution;
    mo.continuous = true;
    const world::Robot& robot = w.robots[st.robot];
    for (int round = 0; round < 32; ++round) {
      int bad = -1;
      double at = 0;
      // Edges the search found clear of every standing body with a margin (each body alone)
      // need nothing more where the static world's continuous check passed too.
      const std::vector<char> settled = road.bodies_settled(path, q.objects, q.robots);
      for (std::size_t k = 0; k + 1 < path.size() && bad < 0; ++k) {
        const bool exact = road.exact_between(path[k], path[k + 1]);
        if (exact && settled[k]) continue;
        const collision::Query& qk = exact ? bodies : q;
        const Config &a = road.node(path[k]).q, &b = road.node(path[k + 1]).q;
        // Where the resolution's boxes cover the whole edge, so would the continuous check.
        if (checker.motion_valid(qk, a, b, grid).clear_between) continue;
        const auto r = checker.motion_valid(qk, a, b, mo);
        if (!r.valid) {
          bad = static_cast<int>(k);
          at = r.first_invalid;
        }
      }
      if (bad < 0) break;
      const Config qa = road.node(path[bad]).q, qb = road.node(path[bad + 1]).q;
      road.cut_edge(road.edge_between(path[bad], path[bad + 1]));
      ++counters.edges_cut;
      std::vector<int> again = road.shortest_path(path.front(), path.back(), q.objects, q.robots);
      // No other way: nodes drawn round the grazing configuration (seeded) give one.
      for (int k = 0; k < 64 && again.size() < 2; ++k) {
        Config qn = world::interpolate(robot, qa, qb, at);
        for (std::size_t d = 0; d < qn.size(); ++d) qn[d] += 0.1 * (2 * rng.uniform() - 1);
        if (road.add_node(qn) >= 0)
          again = road.shortest_path(path.front(), path.back(), q.objects, q.robots);
      }
      if (again.size() < 2) break;
      path = std::move(again);
    }
    return path;
  }
  /// Shortcuts a motion against the bodies standing during it (the constrained shortcut):
  /// random pairs of waypoints, seeded, joined when the straight motion is valid (at the
  /// resolution, then continuously, as in verified_path()).
  std::vector<Config> shortcut(const Step& st, std::vector<Config> path) {
    if (path.size() < 3) return path;
    const collision::Query q = motion_query(st, path.front());
    collision::MotionOptions mo, exact;
    mo.resolution = opt.resolution;
    exact.resolution = opt.resolution;
    exact.continuous = true;
    // The waypoints' original indices: a pair found invalid once is not checked again (the
    // draws, and so the result, stay the same).
    std::vector<int> ids(path.size());
    std::iota(ids.begin(), ids.end(), 0);
    std::set<std::pair<int, int>> failed;
    // The resolution's check first (most candidates fail it early), then the exact one —
    // unless the first one's gaps already cover the whole motion.
    auto valid = [&](const Config& a, const Config& b) {
      const collision::MotionResult grid = checker.motion_valid(q, a, b, mo);
      return grid.valid && (grid.clear_between || checker.motion_valid(q, a, b, exact).valid);
    };
    // The whole middle in one straight motion first: where it is valid, no draw can do
    // better (the fewest waypoints, and the shortest way between the kept edges), so the
    // draws are skipped — each iteration below draws twice — and the motions after this one
    // draw what they drew before. Where it is not, the draws below run as before (the pair
    // is known invalid if drawn).
    const int last = static_cast<int>(path.size()) - 1;
    if (last >= 4) {
      if (valid(path[1], path[last - 1])) {
        path = {path[0], path[1], path[last - 1], path[last]};
        rng.skip(2 * static_cast<std::uint64_t>(std::max(0, opt.shortcut_iterations)));
        return path;
      }
      failed.insert({1, last - 1});
    }
    for (int it = 0; it < opt.shortcut_iterations && path.size() > 2; ++it) {
      const int n = static_cast<int>(path.size());
      int i = rng.below(n), j = rng.below(n);
      if (i > j) std::swap(i, j);
      if (j - i < 2) continue;
      // Keep the first and last edges (approach, lift): they enter grasps straight.
      if (i == 0 || j == n - 1) continue;
      if (failed.count({ids[i], ids[j]})) continue;
      if (!valid(path[i], path[j])) {
        failed.insert({ids[i], ids[j]});
        continue;
      }
      path.erase(path.begin() + i + 1, path.begin() + j);
      ids.erase(ids.begin() + i + 1, ids.begin() + j);
    }
    return path;
  }

  PlanResult post_process() {
    PlanResult res;
    res.status = status;
    res.search_s = search_s;
    res.roadmap_s = roadmap_s;
    if (status != Status::Solved) return res;
    const auto t0 = std::chrono::steady_clock::now();
    const State& goal = states[goal_state];
    std::vector<std::set<int>> bodies;  // per step: robots (index) and objects (~index)
    for (std::size_t i = 0; i < goal.chain.size(); ++i) {
      const Step& st = *goal.chain[i];
      res.ops.push_back(st.op);
      trajectory::PlanStep ps;
      ps.action = task.ops[st.op].name;
      std::set<int> b;
      switch (st.kind) {
        case OpGeom::Kind::Motion:
        case OpGeom::Kind::Switch: {
          std::vector<Config> path;
          for (int n : st.kind == OpGeom::Kind::Motion ? verified_path(st) : st.path)
            path.push_back(rms[st.rm].node(n).q);
          if (st.kind == OpGeom::Kind::Motion) path = shortcut(st, std::move(path));
          trajectory::StepMotion mo;
          mo.robot = st.robot;
          mo.composition = composition_of(st.before.robots[st.robot], st.robot);
          mo.path = std::move(path);
          ps.motions.push_back(std::move(mo));
          ps.duration = 0.2;
          b.insert(st.robot);
          const int c = st.before.robots[st.robot].comp;
          if (c >= 0) b.insert(~m.composites[c].object);
          break;
        }
        case OpGeom::Kind::Compose:
        case OpGeom::Kind::Decompose: {
          const Composite& comp = m.composites[m.ops[st.op].composite];
          trajectory::StepChange ch;
          ch.kind = st.kind == OpGeom::Kind::Compose ? trajectory::StepChange::Kind::Attach
                                                     : trajectory::StepChange::Kind::Detach;
          ch.object = comp.object;
          ch.robot = comp.robot;
          const Geo& g_after = i + 1 < goal.chain.size() ? goal.chain[i + 1]->before : goal.geo;
          ch.pose = g_after.objects[comp.object].pose;
          ps.changes.push_back(ch);
          ps.duration = 0.5;
          b.insert(comp.robot);
          b.insert(~comp.object);
          break;
        }
        case OpGeom::Kind::Impossible:
          break;
        case OpGeom::Kind::Symbolic: {
          const Geo& g_after = i + 1 < goal.chain.size() ? goal.chain[i + 1]->before : goal.geo;
          for (int o = 0; o < static_cast<int>(w.objects.size()); ++o) {
            const ObjectGeo &a = st.before.objects[o], &z = g_after.objects[o];
            if (same_pose(a.pose, z.pose) && a.absent == z.absent) continue;
            trajectory::StepChange ch;
            ch.kind = trajectory::StepChange::Kind::Move;
            ch.object = o;
            ch.pose = z.pose;
            if (z.absent) ch.pose.pretranslate(Eigen::Vector3d(0, 0, -100));
            ps.changes.push_back(ch);
            b.insert(~o);
          }
          ps.duration = 1;
          break;
        }
      }
      // Causal order: shared bodies, or one action's effects touch the other's conditions.
      const task::Operator& oi = task.ops[st.op];
      for (std::size_t j = 0; j < i; ++j) {
        const task::Operator& oj = task.ops[goal.chain[j]->op];
        bool dep = false;
        for (int x : bodies[j]) dep = dep || b.count(x);
        auto meets = [](const std::vector<int>& a, const std::vector<int>& c) {
          for (int x : a)
            if (std::find(c.begin(), c.end(), x) != c.end()) return true;
          return false;
        };
        dep = dep || meets(oj.add, oi.pre) || meets(oj.del, oi.pre) || meets(oi.del, oj.pre) ||
              meets(oi.add, oj.del) || meets(oi.del, oj.add);
        if (dep) ps.after.push_back(static_cast<int>(j));
      }
      bodies.push_back(b);
      res.steps.push_back(std::move(ps));
    }
    res.coordinated = trajectory::coordinate(checker, res.steps, opt.coordination);
    res.post_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  }
};

Planner::Planner(const task::GroundTask& task, const Model& model,
                 const collision::Checker& checker, PlannerOptions options)
    : impl_(std::make_unique<Impl>(task, model, checker, options)) {}
Planner::~Planner() = default;

void Planner::set_event_sink(std::function<void(const std::string&)> sink) {
  impl_->sink = std::move(sink);
}
void Planner::prepare(Budget* budget) {
  impl_->prepare(budget);
}
Status Planner::step(Budget* budget) {
  return impl_->step(budget);
}
Status Planner::run(int max_steps, Budget* budget) {
  while (impl_->status == Status::Running) {
    if (impl_->counters.steps >= max_steps) {
      impl_->status = Status::StepLimit;
      break;
    }
    impl_->step(budget);
  }
  return impl_->status;
}
PlanResult Planner::post_process() {
  return impl_->post_process();
}
Status Planner::status() const {
  return impl_->status;
}
const Counters& Planner::counters() const {
  return impl_->counters;
}
std::optional<Heuristic> parse_heuristic(const std::string& s) {
  for (Heuristic h : {Heuristic::Hybrid, Heuristic::Symbolic, Heuristic::Relaxed, Heuristic::None})
    if (s == to_string(h)) return h;
  return std::nullopt;
}
std::optional<Strategy> parse_strategy(const std::string& s) {
  for (Strategy x : {Strategy::PlanGuided, Strategy::Uniform})
    if (s == to_string(x)) return x;
  return std::nullopt;
}
std::vector<StateInfo> Planner::states() const {
  std::vector<StateInfo> out;
  out.reserve(impl_->states.size());
  for (int i = 0; i < state_count(); ++i) out.push_back(state_info(i));
  return out;
}
int Planner::state_count() const {
  return static_cast<int>(impl_->states.size());
}
StateInfo Planner::state_info(int id) const {
  const State& s = impl_->states[static_cast<std::size_t>(id)];
  StateInfo i;
  i.id = s.id;
  i.parent = s.parent;
  i.depth = s.depth;
  i.action = s.op >= 0 ? impl_->task.ops[s.op].name : "";
  i.h = s.h;
  i.g = s.g;
  i.goal = s.goal;
  i.closed = s.closed;
  i.pending = static_cast<int>(s.pending.size());
  i.revision = s.revision;
  return i;
}
const std::vector<int>& Planner::changed_states() const {
  return impl_->touched;
}
int Planner::front_size() const {
  int n = 0;
  for (const State& s : impl_->states) n += !s.closed && !s.goal;
  return n;
}
StateDetail Planner::state_detail(int id) {
  return impl_->detail(id);
}
const std::vector<roadmap::Roadmap>& Planner::roadmaps() const {
  return impl_->rms;
}
std::vector<std::string> Planner::roadmap_names() const {
  return impl_->rm_names;
}
std::vector<std::string> Planner::plan_actions() const {
  std::vector<std::string> out;
  if (impl_->goal_state < 0) return out;
  for (const auto& st : impl_->states[impl_->goal_state].chain)
    out.push_back(impl_->task.ops[st->op].name);
  return out;
}
const std::string& Planner::error() const {
  return impl_->init_error;
}
int Planner::roadmaps_loaded() const {
  return impl_->loaded_roadmaps;
}
bool Planner::save_roadmaps(const std::string& dir, std::string& error) const {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    error = dir + ": cannot create the roadmap directory: " + ec.message();
    return false;
  }
  for (std::size_t i = 0; i < impl_->rms.size(); ++i) {
    std::string why;
    const std::string f = Impl::roadmap_file(dir, impl_->rm_names[i]);
    if (!impl_->rms[i].save(f, &why)) {
      error = f + ": " + why;
      return false;
    }
  }
  return true;
}
double Planner::roadmap_seconds() const {
  return impl_->roadmap_s;
}

}  // namespace asymov::hybrid
