// Roadmaps (engine/roadmap): PRM roadmaps on OMPL's RNG and GNAT, checked against brute force.
//
// * A planar box robot in a room split by a wall, built in code: without an opening two
//   components remain, one per side; with one they merge. Component labels, component_count()
//   and connected() are compared with a BFS over edges(), every node and edge is re-checked
//   with the Checker at the roadmap's resolution.
// * Same seed, same calls: the same roadmap, bit for bit; another seed: another one. extend()'s
//   sample and work limits; moved roadmaps keep working.
// * shortest_path() against Dijkstra, on grown roadmaps (forests) and on a loaded one with
//   cycles, with and without movable bodies; accessible() against a BFS that checks every node
//   and edge against the movable bodies directly (cache hits, poses, extend() in between).
// * save()/load(): round trips (transit and transfer), and every way a file can be refused:
//   damaged, foreign, or broken behind a valid checksum.
// * shortcut() keeps its end points, never lengthens a path and keeps every motion valid.
// * Real problems within a node budget: OMPL.app's Easy and the forklift passage of the paper's
//   problem 1 (which the big-box blocks for accessible()); the memory a forklift roadmap takes
//   per node.
#include <gtest/gtest.h>

#include <stdlib.h>
#include "geometry_test_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <queue>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "collision/collision.hpp"
#include "common/budget.hpp"
#include "common/diagnostic.hpp"
#include "roadmap/roadmap.hpp"
#include "world/composition.hpp"
#include "world/kinematics.hpp"
#include "world/scenario.hpp"
#include "world/world.hpp"

#ifndef ASYMOV_SOURCE_DIR
#error "ASYMOV_SOURCE_DIR (the project root) must be defined by the build"
#endif

namespace asymov::roadmap {
namespace {

namespace fs = std::filesystem;
using collision::Checker;
using collision::CollisionModel;
using collision::ObjectAt;
using collision::Query;
using collision::RobotAt;
using world::Pose;
using world::World;

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------------
// Worlds.

using testing_util::translation;

world::Geom box_geom(double sx, double sy, double sz, const Pose& origin) {
  world::Geom g;
  g.shape = world::Box{Eigen::Vector3d(sx, sy, sz)};
  g.origin = origin;
  return g;
}

/// A planar robot whose one link is a 0.4 x 0.2 x 0.2 box standing on the floor; its centre
/// stays in x [-2, 2], y [-1, 1].
world::Robot box_robot(const std::string& name) {
  world::Robot r;
  r.name = name;
  r.base = world::BaseType::Planar;
  r.position_min = {-2, -1, 0};
  r.position_max = {2, 1, 0};
  world::Link l;
  l.name = "body";
  l.collision.push_back(box_geom(0.4, 0.2, 0.2, translation(0, 0, 0.1)));
  r.links.push_back(l);
  r.initial = {-1, 0, 0};
  return r;
}

/// The room: a wall x in [-0.05, 0.05] running past the robots' y bounds (|y| <= 2, so no
/// robot reaches round it), with an opening y in [-0.3, 0.3] when `opening` (the robot's
/// diagonal, 0.45 m, passes it at any heading). Robots "box-bot" (the roadmaps' robot) and
/// "other-bot" (same shape); objects "box-a" and "box-b", 0.3 m cubes (one in the opening
/// leaves 0.15 m on each side: the 0.2 m wide robot cannot pass).
World room_world(bool opening) {
  World w;
  w.name = opening ? "room-with-opening" : "room-split";
  world::StaticBody wall;
  wall.name = "wall";
  if (opening) {
    wall.collision.push_back(box_geom(0.1, 1.7, 0.4, translation(0, -1.15, 0.2)));
    wall.collision.push_back(box_geom(0.1, 1.7, 0.4, translation(0, 1.15, 0.2)));
  } else {
    wall.collision.push_back(box_geom(0.1, 4.0, 0.4, translation(0, 0, 0.2)));
  }
  w.statics.push_back(wall);
  w.robots.push_back(box_robot("box-bot"));
  w.robots.push_back(box_robot("other-bot"));
  for (const char* name : {"box-a", "box-b"}) {
    world::Object o;
    o.name = name;
    o.collision.push_back(box_geom(0.3, 0.3, 0.3, translation(0, 0, 0.15)));
    o.initial = translation(-1.5, -0.7, 0);
    w.objects.push_back(o);
  }
  return w;
}

/// A world with its collision model and checker (the model keeps a reference to the world, the
/// roadmaps one to the checker: all three stay put).
struct Env {
  World w;
  std::unique_ptr<CollisionModel> model;
  std::unique_ptr<Checker> checker;
};

std::unique_ptr<Env> make_env(World w) {
  auto e = std::make_unique<Env>();
  e->w = std::move(w);
  e->model = std::make_unique<CollisionModel>(e->w);
  e->checker = std::make_unique<Checker>(*e->model);
  return e;
}

std::string all(const world::Diagnostics& ds) {
  std::string s;
  for (const Diagnostic& d : ds) s += "\n  " + d.str();
  return s;
}

/// Loads a scenario (or an OMPL.app .cfg); null, with a test failure, when it does not load.
std::unique_ptr<world::Scenario> load_scenario(const std::string& path) {
  world::MeshCache meshes;
  auto r = world::load_scenario(path, meshes);
  if (auto* d = std::get_if<world::Diagnostics>(&r)) {
    ADD_FAILURE() << path << " does not load:" << all(*d);
    return nullptr;
  }
  return std::make_unique<world::Scenario>(std::get<world::Scenario>(std::move(r)));
}

Params params_with(std::uint32_t seed, double resolution = 0.01) {
  Params p;
  p.seed = seed;
  p.resolution = resolution;
  return p;
}

Roadmap transit(const Env& e, std::uint32_t seed, int robot = 0) {
  return Roadmap(*e.checker, world::Composition{robot, {}}, RoadType::Transit, params_with(seed));
}

// ---------------------------------------------------------------------------------------------
// Brute force.

int segments_for(const Roadmap& rm, double length) {
  return std::max(1, static_cast<int>(std::ceil(length / rm.params().resolution)));
}

Query robot_query(const Roadmap& rm, const std::vector<ObjectAt>& objects = {},
                  const std::vector<RobotAt>& robots = {}) {
  Query q = collision::query_for(rm.composition().robot, {});
  q.composition = rm.composition();
  q.objects = objects;
  q.robots = robots;
  return q;
}

bool motion_ok(const Roadmap& rm, const Query& q, const world::Config& a, const world::Config& b) {
  collision::MotionOptions mo;
  mo.segments = segments_for(rm, rm.distance(a, b));
  return rm.checker().motion_valid(q, a, b, mo).valid;
}

/// Neighbour lists built from edges() alone: (neighbour, edge id).
std::vector<std::vector<std::pair<int, int>>> adjacency_from_edges(const Roadmap& rm) {
  std::vector<std::vector<std::pair<int, int>>> adj(static_cast<std::size_t>(rm.node_count()));
  for (int e = 0; e < rm.edge_count(); ++e) {
    const Edge& ed = rm.edges()[e];
    adj[ed.a].emplace_back(ed.b, e);
    adj[ed.b].emplace_back(ed.a, e);
  }
  return adj;
}

/// Connected components by BFS over edges(): each node's label is the smallest node id of its
/// component.
std::vector<int> bfs_components(const Roadmap& rm) {
  const auto adj = adjacency_from_edges(rm);
  std::vector<int> label(static_cast<std::size_t>(rm.node_count()), -1);
  for (int s = 0; s < rm.node_count(); ++s) {
    if (label[s] >= 0) continue;
    std::queue<int> todo;
    todo.push(s);
    label[s] = s;
    while (!todo.empty()) {
      const int u = todo.front();
      todo.pop();
      for (const auto& [v, e] : adj[u]) {
        if (label[v] >= 0) continue;
        label[v] = s;
        todo.push(v);
      }
    }
  }
  return label;
}

/// Which nodes and edges are valid against the bodies of `bodies` (nodes: Checker::valid;
/// edges: their motion, a to b, at the roadmap's resolution), every one checked.
struct Validity {
  std::vector<char> nodes, edges;
};

Validity validity(const Roadmap& rm, Query q) {
  Validity v;
  for (int n = 0; n < rm.node_count(); ++n) {
    q.q = rm.node(n).q;
    v.nodes.push_back(rm.checker().valid(q));
  }
  for (const Edge& e : rm.edges())
    v.edges.push_back(motion_ok(rm, q, rm.node(e.a).q, rm.node(e.b).q));
  return v;
}

/// Shortest path length from a to b over edges() (Dijkstra, no heuristic); infinity when b is
/// unreachable. With `valid`, only through the nodes and edges it marks valid.
double dijkstra(const Roadmap& rm, int a, int b, const Validity* valid = nullptr) {
  const auto adj = adjacency_from_edges(rm);
  std::vector<double> d(static_cast<std::size_t>(rm.node_count()),
                        std::numeric_limits<double>::infinity());
  if (valid && (!valid->nodes[a] || !valid->nodes[b])) return d[b];
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  d[a] = 0;
  open.emplace(0.0, a);
  while (!open.empty()) {
    const auto [du, u] = open.top();
    open.pop();
    if (du > d[u]) continue;
    for (const auto& [v, e] : adj[u]) {
      const double nd = du + rm.edges()[e].length;
      if (nd >= d[v] || (valid && (!valid->nodes[v] || !valid->edges[e]))) continue;
      d[v] = nd;
      open.emplace(nd, v);
    }
  }
  return d[b];
}

/// Nodes reachable from `from` through nodes valid against the bodies and edges whose motion
/// (a to b, at the roadmap's resolution) is valid against them; empty when `from` is not valid.
std::vector<int> brute_accessible(const Roadmap& rm, int from, const std::vector<ObjectAt>& objects,
                                  const std::vector<RobotAt>& robots = {}) {
  Query q = robot_query(rm, objects, robots);
  auto node_ok = [&](int n) {
    q.q = rm.node(n).q;
    return rm.checker().valid(q);
  };
  if (from < 0 || from >= rm.node_count() || !node_ok(from)) return {};
  const auto adj = adjacency_from_edges(rm);
  std::vector<char> seen(static_cast<std::size_t>(rm.node_count()), 0);
  std::vector<int> out;
  std::queue<int> todo;
  todo.push(from);
  seen[from] = 1;
  while (!todo.empty()) {
    const int u = todo.front();
    todo.pop();
    out.push_back(u);
    for (const auto& [v, e] : adj[u]) {
      if (seen[v] || !node_ok(v)) continue;
      const Edge& ed = rm.edges()[e];
      if (!motion_ok(rm, q, rm.node(ed.a).q, rm.node(ed.b).q)) continue;
      seen[v] = 1;
      todo.push(v);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

double path_length(const Roadmap& rm, const std::vector<world::Config>& path) {
  double len = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) len += rm.distance(path[i], path[i + 1]);
  return len;
}

bool same_bits(const world::Config& a, const world::Config& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

/// Adjacency agrees with edges(); component labels, component_count() and connected() agree
/// with a BFS; the graph is a forest when grown by extend() and add_node() (a new node links
/// to each component at most once, roadmap.hpp).
void expect_components_consistent(const Roadmap& rm, bool forest = true) {
  const int n = rm.node_count();
  // adjacency(n) lists exactly the edges touching n, each with its other end.
  std::size_t listed = 0;
  for (int u = 0; u < n; ++u) {
    for (const auto& [v, e] : rm.adjacency(u)) {
      ASSERT_GE(e, 0);
      ASSERT_LT(e, rm.edge_count());
      const Edge& ed = rm.edges()[e];
      EXPECT_TRUE((ed.a == u && ed.b == v) || (ed.b == u && ed.a == v))
          << "adjacency(" << u << ") lists (" << v << ", edge " << e << ") = " << ed.a << "-"
          << ed.b;
    }
    listed += rm.adjacency(u).size();
  }
  EXPECT_EQ(listed, 2 * rm.edges().size());
  const std::vector<int> bfs = bfs_components(rm);
  std::set<int> labels, bfs_labels;
  for (int u = 0; u < n; ++u) {
    EXPECT_EQ(rm.component(u), bfs[u]) << "node " << u;
    labels.insert(rm.component(u));
    bfs_labels.insert(bfs[u]);
  }
  EXPECT_EQ(static_cast<std::size_t>(rm.component_count()), labels.size());
  EXPECT_EQ(labels.size(), bfs_labels.size());
  if (forest) {
    EXPECT_EQ(rm.edge_count(), n - rm.component_count());
  }
  // connected() on every pair (or a regular sample of pairs on big roadmaps).
  const int step = n > 400 ? n / 200 : 1;
  for (int a = 0; a < n; a += step)
    for (int b = 0; b < n; b += step)
      ASSERT_EQ(rm.connected(a, b), bfs[a] == bfs[b]) << a << " " << b;
}

/// Every node valid against the static world, every edge's length its distance() and its motion
/// valid at the roadmap's resolution.
void expect_nodes_and_edges_valid(const Roadmap& rm) {
  Query q = robot_query(rm);
  for (int u = 0; u < rm.node_count(); ++u) {
    q.q = rm.node(u).q;
    collision::CollisionReport rep;
    EXPECT_TRUE(rm.checker().valid(q, &rep))
        << "node " << u << ": " << rep.describe(rm.checker().world());
  }
  for (const Edge& e : rm.edges()) {
    ASSERT_NE(e.a, e.b);
    // distance() is symmetric up to rounding (the edge was measured from its new end b).
    EXPECT_NEAR(e.length, rm.distance(rm.node(e.a).q, rm.node(e.b).q), 1e-12 * (1 + e.length));
    EXPECT_TRUE(motion_ok(rm, q, rm.node(e.a).q, rm.node(e.b).q)) << e.a << "-" << e.b;
  }
}

void expect_path_valid(const Roadmap& rm, const std::vector<world::Config>& path) {
  Query q = robot_query(rm);
  for (std::size_t i = 0; i < path.size(); ++i) {
    q.q = path[i];
    collision::CollisionReport rep;
    EXPECT_TRUE(rm.checker().valid(q, &rep))
        << "waypoint " << i << ": " << rep.describe(rm.checker().world());
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    EXPECT_TRUE(motion_ok(rm, q, path[i], path[i + 1])) << "motion " << i << " -> " << i + 1;
}

/// `sub` is `full` with some waypoints left out (same order, bitwise equal).
bool is_subsequence(const std::vector<world::Config>& sub, const std::vector<world::Config>& full) {
  std::size_t j = 0;
  for (const auto& q : sub) {
    while (j < full.size() && !same_bits(full[j], q)) ++j;
    if (j == full.size()) return false;
    ++j;
  }
  return true;
}

/// shortcut() keeps the end points, is no longer than its input, keeps only waypoints of it
/// and every motion valid.
void expect_shortcut_sound(Roadmap& rm, const std::vector<world::Config>& path, int iterations) {
  const std::vector<world::Config> s = rm.shortcut(path, iterations);
  ASSERT_GE(s.size(), std::min<std::size_t>(path.size(), 2));
  EXPECT_TRUE(same_bits(s.front(), path.front()));
  EXPECT_TRUE(same_bits(s.back(), path.back()));
  EXPECT_LE(path_length(rm, s), path_length(rm, path) + 1e-9);
  EXPECT_TRUE(is_subsequence(s, path));
  expect_path_valid(rm, s);
}

/// Grows `rm` in batches of `batch` nodes until `done()` or `max_nodes` nodes.
template <typename Done>
void grow_until(Roadmap& rm, int batch, int max_nodes, Done done) {
  while (!done() && rm.node_count() < max_nodes)
    rm.extend(std::min(batch, max_nodes - rm.node_count()));
}

// ---------------------------------------------------------------------------------------------
// Components.

TEST(RoadmapComponents, WallWithoutOpeningLeavesOneComponentPerSide) {
  const auto env = make_env(room_world(false));
  Roadmap rm = transit(*env, 3);
  for (int batch = 0; batch < 3; ++batch) {
    const ExtendStats st = rm.extend(100);
    EXPECT_EQ(st.nodes_added, 100);
    EXPECT_GE(st.samples, 100u);
    EXPECT_EQ(rm.node_count(), 100 * (batch + 1));
    expect_components_consistent(rm);
  }
  // Both half-rooms are open space: one component each, and no edge crosses the wall.
  EXPECT_EQ(rm.component_count(), 2);
  int left = -1, right = -1;
  for (int u = 0; u < rm.node_count(); ++u) {
    const double x = rm.node(u).q[0];
    ASSERT_GT(std::abs(x), 0.05) << "node " << u << " inside the wall";
    int& side = x < 0 ? left : right;
    if (side < 0) side = rm.component(u);
    EXPECT_EQ(rm.component(u), side) << "node " << u << " at x = " << x;
  }
  ASSERT_GE(left, 0);
  ASSERT_GE(right, 0);
  EXPECT_NE(left, right);
  for (const Edge& e : rm.edges())
    EXPECT_EQ(rm.node(e.a).q[0] < 0, rm.node(e.b).q[0] < 0) << e.a << "-" << e.b;
  expect_nodes_and_edges_valid(rm);
}

TEST(RoadmapComponents, WallWithOpeningMergesIntoOneComponent) {
  const auto env = make_env(room_world(true));
  Roadmap rm = transit(*env, 5);
  int last = 0;
  while (rm.component_count() != 1 || rm.node_count() < 100) {
    ASSERT_LT(rm.node_count(), 3000) << "still " << rm.component_count() << " components";
    const ExtendStats st = rm.extend(100);
    EXPECT_EQ(st.nodes_added, 100);
    EXPECT_EQ(st.edges_added, rm.edge_count() - last);
    last = rm.edge_count();
    expect_components_consistent(rm);
  }
  EXPECT_EQ(rm.component_count(), 1);
  // Nodes on both sides, all connected.
  bool left = false, right = false;
  for (int u = 0; u < rm.node_count(); ++u) (rm.node(u).q[0] < 0 ? left : right) = true;
  EXPECT_TRUE(left && right);
  for (int u = 0; u < rm.node_count(); ++u) EXPECT_EQ(rm.component(u), 0);
  expect_nodes_and_edges_valid(rm);
}

// An edge whose resolution check, when it was added, already covered the whole motion
// (MotionResult::clear_between) counts as checked exactly: the continuous check passes on it,
// and an edge near the wall is not taken as such without one.
TEST(RoadmapExact, EdgesFoundClearAllAlongWhenAddedPassTheContinuousCheck) {
  const auto env = make_env(room_world(true));
  Roadmap rm = transit(*env, 5);
  rm.extend(300);
  ASSERT_GT(rm.edge_count(), 200);
  const Query q = robot_query(rm);
  collision::MotionOptions grid, exact;
  grid.resolution = rm.params().resolution;
  exact.resolution = rm.params().resolution;
  exact.continuous = true;
  int settled = 0, open = 0;
  for (const Edge& e : rm.edges()) {
    const world::Config &a = rm.node(e.a).q, &b = rm.node(e.b).q;
    const bool clear = rm.checker().motion_valid(q, a, b, grid).clear_between;
    EXPECT_EQ(rm.exact_between(e.a, e.b), clear) << e.a << "-" << e.b;
    if (clear) {
      EXPECT_TRUE(rm.checker().motion_valid(q, a, b, exact).valid) << e.a << "-" << e.b;
      ++settled;
    } else {
      ++open;
    }
  }
  EXPECT_GT(settled, 0);
  EXPECT_GT(open, 0);  // the edges that pass near the wall or through its opening
}

TEST(RoadmapComponents, AddNodeLinksValidAndRefusesInvalidConfigurations) {
  const auto env = make_env(room_world(false));
  Roadmap rm = transit(*env, 7);
  rm.extend(100);
  const int before = rm.node_count();
  ExtendStats st;
  EXPECT_EQ(rm.add_node({0, 0.5, 0}, &st), -1);  // inside the wall
  EXPECT_EQ(rm.add_node({3, 0, 0}, &st), -1);    // out of bounds
  EXPECT_EQ(rm.node_count(), before);
  EXPECT_EQ(st.nodes_added, 0);
  const int a = rm.add_node({-1, 0.5, 0.3}, &st);
  const int b = rm.add_node({1, -0.5, -2.0}, &st);
  EXPECT_EQ(a, before);
  EXPECT_EQ(b, before + 1);
  EXPECT_EQ(st.nodes_added, 2);
  EXPECT_TRUE(same_bits(rm.node(a).q, {-1, 0.5, 0.3}));
  EXPECT_FALSE(rm.adjacency(a).empty());
  EXPECT_FALSE(rm.adjacency(b).empty());
  EXPECT_FALSE(rm.connected(a, b));
  expect_components_consistent(rm);
  expect_nodes_and_edges_valid(rm);
}

// ---------------------------------------------------------------------------------------------
// Determinism.

void expect_identical(const Roadmap& x, const Roadmap& y) {
  ASSERT_EQ(x.node_count(), y.node_count());
  ASSERT_EQ(x.edge_count(), y.edge_count());
  EXPECT_EQ(x.component_count(), y.component_count());
  for (int u = 0; u < x.node_count(); ++u) {
    EXPECT_TRUE(same_bits(x.node(u).q, y.node(u).q)) << "node " << u;
    EXPECT_EQ(x.component(u), y.component(u)) << "node " << u;
    EXPECT_EQ(x.adjacency(u), y.adjacency(u)) << "node " << u;
  }
  for (int e = 0; e < x.edge_count(); ++e) {
    EXPECT_EQ(x.edges()[e].a, y.edges()[e].a) << "edge " << e;
    EXPECT_EQ(x.edges()[e].b, y.edges()[e].b) << "edge " << e;
    EXPECT_TRUE(same_bits(x.edges()[e].length, y.edges()[e].length)) << "edge " << e;
  }
}

void expect_same_stats(const ExtendStats& a, const ExtendStats& b) {
  EXPECT_EQ(a.nodes_added, b.nodes_added);
  EXPECT_EQ(a.edges_added, b.edges_added);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.checks, b.checks);
  EXPECT_EQ(a.merges, b.merges);
}

TEST(RoadmapDeterminism, SameSeedSameCallsSameRoadmap) {
  const auto env = make_env(room_world(true));
  Roadmap x = transit(*env, 11), y = transit(*env, 11);
  const std::vector<ObjectAt> box{{0, translation(0, 0, 0), -1}};
  const ExtendStats x1 = x.extend(120), y1 = y.extend(120);
  expect_same_stats(x1, y1);
  ExtendStats xs, ys;
  EXPECT_EQ(x.add_node({-1.5, 0.2, 1.0}, &xs), y.add_node({-1.5, 0.2, 1.0}, &ys));
  expect_same_stats(xs, ys);
  EXPECT_EQ(x.accessible(0, box), y.accessible(0, box));  // queries leave the sampler alone
  const ExtendStats x2 = x.extend(80), y2 = y.extend(80);
  expect_same_stats(x2, y2);
  expect_identical(x, y);
  const std::vector<world::Config> path{x.node(0).q, x.node(1).q, x.node(2).q, x.node(3).q};
  const auto sx = x.shortcut(path), sy = y.shortcut(path);
  ASSERT_EQ(sx.size(), sy.size());
  for (std::size_t i = 0; i < sx.size(); ++i) EXPECT_TRUE(same_bits(sx[i], sy[i]));

  // A third roadmap grown in other batch sizes: extend() draws the same sample stream.
  Roadmap z = transit(*env, 11);
  z.extend(50);
  z.extend(70);
  z.add_node({-1.5, 0.2, 1.0});
  (void)z.accessible(0, box);
  z.extend(80);
  expect_identical(x, z);

  // Another seed: other nodes.
  Roadmap other = transit(*env, 12);
  other.extend(120);
  int same = 0;
  for (int u = 0; u < other.node_count(); ++u) same += same_bits(x.node(u).q, other.node(u).q);
  EXPECT_EQ(same, 0) << "seeds 11 and 12 drew " << same << " identical nodes";
}

TEST(RoadmapExtend, HonoursSampleLimitsAndBudgets) {
  const auto env = make_env(room_world(true));
  Roadmap rm = transit(*env, 53);
  // At most max_samples draws.
  const ExtendStats a = rm.extend(1000, nullptr, 40);
  EXPECT_EQ(a.samples, 40u);
  EXPECT_LE(a.nodes_added, 40);
  EXPECT_GT(a.nodes_added, 0);
  EXPECT_EQ(rm.node_count(), a.nodes_added);
  EXPECT_DOUBLE_EQ(a.success_rate(), a.nodes_added / 40.0);
  // A work budget counts one unit per sample and stops extend(); the stop is sticky.
  Budget budget;
  budget.set_work_limit(25);
  const ExtendStats b = rm.extend(1000, &budget);
  EXPECT_EQ(b.samples, 25u);
  EXPECT_EQ(budget.stopped(), Budget::Stop::Work);
  const ExtendStats c = rm.extend(1000, &budget);
  EXPECT_EQ(c.samples, 0u);
  EXPECT_EQ(c.nodes_added, 0);
  // Stats add up to the roadmap: every edge merged two components (a forest).
  const ExtendStats d = rm.extend(100);
  EXPECT_EQ(d.nodes_added, 100);
  EXPECT_EQ(d.merges, d.edges_added);
  EXPECT_GE(d.checks, d.samples);
  EXPECT_EQ(rm.node_count(), a.nodes_added + b.nodes_added + d.nodes_added);
  EXPECT_EQ(rm.edge_count(), a.edges_added + b.edges_added + d.edges_added);
  EXPECT_EQ(rm.component_count(), rm.node_count() - (a.merges + b.merges + d.merges));
  expect_components_consistent(rm);
}

TEST(RoadmapMove, MovedRoadmapsKeepWorking) {
  const auto env = make_env(room_world(true));
  const world::Config q{-1.5, 0.2, 1.0};
  const std::vector<ObjectAt> box{{0, translation(0, 0, 0), -1}};
  Roadmap ref = transit(*env, 59);
  ref.extend(100);
  ref.add_node(q);
  ref.extend(50);
  Roadmap a = transit(*env, 59);
  a.extend(100);
  const std::vector<int> before = a.accessible(0, box);
  Roadmap b(std::move(a));  // move-constructed
  b.add_node(q);            // nearest neighbours read b's nodes
  Roadmap c = transit(*env, 60);
  c.extend(10);
  c = std::move(b);  // move-assigned over another roadmap
  c.extend(50);      // the sampler moved along
  expect_identical(ref, c);
  EXPECT_EQ(c.accessible(0, box), ref.accessible(0, box));
  EXPECT_EQ(c.accessible(0, box), brute_accessible(c, 0, box));
  const std::vector<int> after = c.accessible(0, box);
  EXPECT_TRUE(std::includes(after.begin(), after.end(), before.begin(), before.end()));
}

// ---------------------------------------------------------------------------------------------
// shortest_path().

/// `p` runs from a to b through adjacent nodes, visits no node twice and is as long as
/// Dijkstra's shortest path (`best`, finite).
void expect_path_of_length(const Roadmap& rm, const std::vector<int>& p, int a, int b,
                           double best) {
  ASSERT_TRUE(std::isfinite(best));
  ASSERT_FALSE(p.empty()) << a << " -> " << b;
  EXPECT_EQ(p.front(), a);
  EXPECT_EQ(p.back(), b);
  double len = 0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    double step = std::numeric_limits<double>::infinity();
    for (const auto& [v, e] : rm.adjacency(p[i]))
      if (v == p[i + 1]) step = std::min(step, rm.edges()[e].length);
    ASSERT_TRUE(std::isfinite(step)) << p[i] << " and " << p[i + 1] << " are not adjacent";
    len += step;
  }
  EXPECT_NEAR(len, best, 1e-9) << a << " -> " << b;
  std::set<int> distinct(p.begin(), p.end());
  EXPECT_EQ(distinct.size(), p.size()) << "path visits a node twice";
}

/// Paths among bodies checked against Dijkstra over what is valid (`valid`): how many were
/// found, how many pairs were cut off, and how many paths went round the bodies.
struct PathTally {
  int found = 0, none = 0, detours = 0;
  /// shortest_path(a, b) under `objects` and `robots`: empty exactly when Dijkstra finds none,
  /// else as long as Dijkstra's. Returns the path.
  std::vector<int> check(Roadmap& rm, int a, int b, const std::vector<ObjectAt>& objects,
                         const std::vector<RobotAt>& robots, const Validity& valid,
                         const std::string& where) {
    const double best = dijkstra(rm, a, b, &valid);
    std::vector<int> p = rm.shortest_path(a, b, objects, robots);
    if (!std::isfinite(best)) {
      EXPECT_TRUE(p.empty()) << where << ": " << a << " -> " << b;
      ++none;
      return p;
    }
    expect_path_of_length(rm, p, a, b, best);
    ++found;
    if (best > dijkstra(rm, a, b) + 1e-9) ++detours;
    return p;
  }
};

void expect_shortest(const Roadmap& rm, int a, int b) {
  expect_path_of_length(rm, rm.shortest_path(a, b), a, b, dijkstra(rm, a, b));
}

TEST(RoadmapShortestPath, MatchesDijkstra) {
  const auto env = make_env(room_world(true));
  Roadmap rm = transit(*env, 13);
  grow_until(rm, 100, 3000, [&] { return rm.node_count() >= 300 && rm.component_count() == 1; });
  ASSERT_EQ(rm.component_count(), 1);
  const int n = rm.node_count();
  for (int i = 0; i < 60; ++i) expect_shortest(rm, (i * 7919) % n, (i * 104729 + 17) % n);
  // Across the wall, end to end: the path goes through the opening.
  int far_left = 0, far_right = 0;
  for (int u = 0; u < n; ++u) {
    if (rm.node(u).q[0] < rm.node(far_left).q[0]) far_left = u;
    if (rm.node(u).q[0] > rm.node(far_right).q[0]) far_right = u;
  }
  expect_shortest(rm, far_left, far_right);
  expect_shortest(rm, far_right, far_left);
  EXPECT_EQ(rm.shortest_path(5, 5), std::vector<int>{5});
}

TEST(RoadmapShortestPath, EmptyWhenNotConnectedOrIdsInvalid) {
  const auto env = make_env(room_world(false));
  Roadmap rm = transit(*env, 17);
  rm.extend(200);
  int left = -1, right = -1;
  for (int u = 0; u < rm.node_count(); ++u) (rm.node(u).q[0] < 0 ? left : right) = u;
  ASSERT_GE(left, 0);
  ASSERT_GE(right, 0);
  ASSERT_FALSE(rm.connected(left, right));
  EXPECT_TRUE(rm.shortest_path(left, right).empty());
  EXPECT_TRUE(rm.shortest_path(right, left).empty());
  EXPECT_TRUE(rm.shortest_path(-1, left).empty());
  EXPECT_TRUE(rm.shortest_path(left, -1).empty());
  EXPECT_TRUE(rm.shortest_path(left, rm.node_count()).empty());
  EXPECT_TRUE(rm.shortest_path(rm.node_count(), left).empty());
  // Within one side it is Dijkstra's answer.
  for (int u = 0; u < rm.node_count(); u += 9)
    if (rm.connected(u, left)) expect_shortest(rm, u, left);
}

// ---------------------------------------------------------------------------------------------
// accessible().

void expect_accessible(Roadmap& rm, int from, const std::vector<ObjectAt>& objects,
                       const std::vector<RobotAt>& robots = {}) {
  const std::vector<int> want = brute_accessible(rm, from, objects, robots);
  // reach_all (first, on cold caches): the accessible ones of a target set, the same walk
  // stopped once all are found.
  std::vector<int> targets, both;
  for (int u = 0; u < rm.node_count(); u += 3) targets.push_back(u);
  std::set_intersection(want.begin(), want.end(), targets.begin(), targets.end(),
                        std::back_inserter(both));
  EXPECT_EQ(rm.reach_all(from, targets, objects, robots), both) << "from " << from;
  if (!both.empty()) {
    EXPECT_EQ(rm.reach_all(from, {both.front()}, objects, robots), std::vector<int>{both.front()});
  }
  EXPECT_EQ(rm.accessible(from, objects, robots), want) << "from " << from;
  EXPECT_EQ(rm.accessible(from, objects, robots), want) << "from " << from << ", cached";
}

int count_right(const Roadmap& rm, const std::vector<int>& ids) {
  return static_cast<int>(
      std::count_if(ids.begin(), ids.end(), [&](int u) { return rm.node(u).q[0] > 0; }));
}

// What the constrained searches found about each body settles the continuous check against
// the bodies only where it passes: every motion bodies_settled() reports passes it.
TEST(RoadmapAccessible, MotionsSettledAgainstTheBodiesPassTheContinuousCheck) {
  const auto env = make_env(room_world(true));
  Roadmap rm = transit(*env, 19);
  grow_until(rm, 50, 200, [&] { return rm.node_count() >= 100 && rm.component_count() == 1; });
  const std::vector<ObjectAt> objects{{0, translation(-1.0, 0.6, 0), -1},
                                      {1, translation(1.0, -0.6, 0), -1}};
  const std::vector<RobotAt> robots{{world::Composition{1, {}}, {0.9, 0.7, kPi / 2}}};
  // The searches' checks against each body (every node and edge reachable from node 0).
  const std::vector<int> reached = rm.accessible(0, objects, robots);
  ASSERT_GT(reached.size(), 20u);
  Query q = robot_query(rm, objects, robots);
  q.statics = false;
  collision::MotionOptions exact;
  exact.resolution = rm.params().resolution;
  exact.continuous = true;
  int settled = 0, open = 0;
  for (const Edge& e : rm.edges()) {
    if (!std::binary_search(reached.begin(), reached.end(), e.a)) continue;
    const std::vector<char> s = rm.bodies_settled({e.a, e.b}, objects, robots);
    ASSERT_EQ(s.size(), 1u);
    if (!s[0]) {
      ++open;
      continue;
    }
    ++settled;
    EXPECT_TRUE(rm.checker().motion_valid(q, rm.node(e.a).q, rm.node(e.b).q, exact).valid)
        << e.a << "-" << e.b;
  }
  EXPECT_GT(settled, 0);
  EXPECT_GT(open, 0);  // beside the bodies, or never checked
  EXPECT_EQ(rm.bodies_settled({0}, objects, robots).size(), 0u);

  // At a coarse resolution a motion can pass through a box between two checked
  // configurations: valid at the resolution, not settled — the continuous check finds it.
  Roadmap coarse(*env->checker, world::Composition{0, {}}, RoadType::Transit, params_with(3, 0.9));
  ASSERT_EQ(coarse.add_node({-1.2, -0.9, 0}), 0);
  ASSERT_EQ(coarse.add_node({-1.2, 0.9, 0}), 1);
  ASSERT_EQ(coarse.edge_count(), 1);
  const std::vector<ObjectAt> in_the_way{{0, translation(-1.2, 0, 0), -1}};
  EXPECT_EQ(coarse.accessible(0, in_the_way), (std::vector<int>{0, 1}));
  const Query qc = robot_query(coarse, in_the_way);
  EXPECT_FALSE(coarse.checker().motion_valid(qc, coarse.node(0).q, coarse.node(1).q, exact).valid);
  EXPECT_EQ(coarse.bodies_settled({0, 1}, in_the_way), (std::vector<char>{0}));
  // Far from it, the same motion is settled by the bodies' bounds alone.
  const std::vector<ObjectAt> far{{0, translation(1.5, 0, 0), -1}};
  EXPECT_EQ(coarse.accessible(0, far), (std::vector<int>{0, 1}));
  EXPECT_EQ(coarse.bodies_settled({0, 1}, far), (std::vector<char>{1}));
}

TEST(RoadmapAccessible, MatchesBruteForceUnderMovableBodies) {
  const auto env = make_env(room_world(true));
  Roadmap rm = transit(*env, 19);
  grow_until(rm, 50, 200, [&] { return rm.node_count() >= 100 && rm.component_count() == 1; });
  ASSERT_LE(rm.node_count(), 200);
  int from = -1;  // the left-most node
  for (int u = 0; u < rm.node_count(); ++u)
    if (from < 0 || rm.node(u).q[0] < rm.node(from).q[0]) from = u;
  ASSERT_GE(from, 0);
  ASSERT_LT(rm.node(from).q[0], -0.5);

  const ObjectAt in_opening{0, translation(0, 0, 0), -1};
  const ObjectAt a_elsewhere{0, translation(-1.0, 0.6, 0), -1};
  const ObjectAt b_elsewhere{1, translation(1.0, -0.6, 0), -1};
  // Nothing in the way: the whole component, both sides.
  const std::vector<int> free = rm.accessible(from, {});
  EXPECT_EQ(free, brute_accessible(rm, from, {}));
  std::vector<int> comp;
  for (int u = 0; u < rm.node_count(); ++u)
    if (rm.connected(u, from)) comp.push_back(u);
  EXPECT_EQ(free, comp);
  EXPECT_GT(count_right(rm, free), 0) << "the roadmap does not cross the opening";

  // A box in the opening cuts the room in two.
  const std::vector<int> blocked = brute_accessible(rm, from, {in_opening});
  EXPECT_EQ(count_right(rm, blocked), 0);
  EXPECT_LT(blocked.size(), free.size());
  expect_accessible(rm, from, {in_opening});
  expect_accessible(rm, from, {a_elsewhere});
  expect_accessible(rm, from, {in_opening, b_elsewhere});
  expect_accessible(rm, from, {a_elsewhere, b_elsewhere});
  expect_accessible(rm, from, {b_elsewhere, a_elsewhere});
  // Another robot standing across the opening (0.4 m long in 0.6 m) blocks it too.
  const RobotAt other{world::Composition{1, {}}, {0, 0, kPi / 2}};
  EXPECT_EQ(count_right(rm, brute_accessible(rm, from, {}, {other})), 0);
  expect_accessible(rm, from, {}, {other});
  expect_accessible(rm, from, {a_elsewhere}, {other});
  // Back to poses seen before: the caches answer as the first time.
  expect_accessible(rm, from, {in_opening});
  EXPECT_EQ(rm.accessible(from, {}), free);
  // From the right side.
  int right = -1;
  for (int u = 0; u < rm.node_count(); ++u)
    if (right < 0 || rm.node(u).q[0] > rm.node(right).q[0]) right = u;
  expect_accessible(rm, right, {in_opening});
  expect_accessible(rm, right, {in_opening, b_elsewhere});

  // New nodes after the caches were filled.
  const int before = rm.node_count();
  rm.extend(60);
  ASSERT_EQ(rm.node_count(), before + 60);
  expect_accessible(rm, from, {in_opening});
  expect_accessible(rm, from, {in_opening, b_elsewhere});
  expect_accessible(rm, from, {}, {other});
  expect_accessible(rm, right, {a_elsewhere});
  EXPECT_EQ(rm.accessible(from, {}), brute_accessible(rm, from, {}));
  // A node added where the box stands (in the opening, turned along it: clear of the wall):
  // the box's cache, filled before, must not take it for valid.
  const int in_box = rm.add_node({0, 0, kPi / 2});
  ASSERT_GE(in_box, 0);
  EXPECT_TRUE(rm.accessible(in_box, {in_opening}).empty());
  EXPECT_TRUE(rm.accessible(in_box, {b_elsewhere, in_opening}).empty());
  EXPECT_TRUE(rm.accessible(in_box, {}, {{world::Composition{1, {}}, {0, 0, kPi / 2}}}).empty());
  EXPECT_FALSE(rm.accessible(in_box, {a_elsewhere}).empty());
  expect_accessible(rm, in_box, {a_elsewhere});
  expect_accessible(rm, from, {in_opening});

  // `from` itself collides with the object: nothing is accessible.
  const world::Config& q = rm.node(from).q;
  const ObjectAt on_from{0, translation(q[0], q[1], 0), -1};
  EXPECT_TRUE(brute_accessible(rm, from, {on_from}).empty());
  EXPECT_TRUE(rm.accessible(from, {on_from}).empty());
  EXPECT_TRUE(rm.accessible(from, {b_elsewhere, on_from}).empty());
  const RobotAt on_from_robot{world::Composition{1, {}}, q};
  EXPECT_TRUE(rm.accessible(from, {}, {on_from_robot}).empty());
  // Bad ids.
  EXPECT_TRUE(rm.accessible(-1, {}).empty());
  EXPECT_TRUE(rm.accessible(rm.node_count(), {in_opening}).empty());
}

/// A planar robot with a prismatic lift: a 0.4 x 0.3 x 0.3 body and forks (0.5 x 0.2 x 0.02)
/// that reach 0.8 m ahead of the base and rise from 0.05 to 0.87 m.
world::Robot lift_robot(const std::string& name) {
  world::Robot r = box_robot(name);
  r.links[0].collision = {box_geom(0.4, 0.3, 0.3, translation(0, 0, 0.15))};
  world::Link forks;
  forks.name = "forks";
  forks.collision.push_back(box_geom(0.5, 0.2, 0.02, translation(0.25, 0, 0.01)));
  r.links.push_back(forks);
  r.joints = {
      {"lift", world::JointType::Prismatic, 0, 1, translation(0.3, 0, 0.05), {0, 0, 1}, 0, 0.8}};
  r.initial = {-1, 0, 0, 0};
  return r;
}

TEST(RoadmapAccessible, PlanarLiftRobotAmongBodiesAtEveryHeight) {
  // The bodies a planar robot with prismatic joints may touch are culled by its vertical
  // cylinder (its horizontal reach round the base, its height range over every lift): the
  // accessibility is still the brute force's, bodies out of its height range cost no check,
  // and one beside the lifted forks is seen.
  World w;
  w.name = "lift-room";
  w.robots = {lift_robot("lifter"), lift_robot("other")};
  for (const char* name : {"low", "high"}) {
    world::Object o;
    o.name = name;
    o.collision.push_back(box_geom(0.3, 0.3, 0.2, translation(0, 0, 0.1)));
    w.objects.push_back(o);
  }
  const auto env = make_env(std::move(w));
  Roadmap rm = transit(*env, 23);
  grow_until(rm, 50, 400, [&] { return rm.node_count() >= 150 && rm.component_count() == 1; });
  ASSERT_EQ(rm.component_count(), 1);
  const ObjectAt middle{0, translation(0, 0, 0), -1};
  const ObjectAt shelf{1, translation(0.5, 0.3, 0.6), -1};  // only lifted forks reach it
  const ObjectAt above{1, translation(0, 0, 0.95), -1};     // over everything
  const ObjectAt far_left{0, translation(-3.2, 0, 0), -1};  // out of horizontal reach
  const RobotAt lifted{world::Composition{1, {}}, {1.0, -0.5, kPi, 0.8}};
  for (int from : {0, rm.node_count() / 2, rm.node_count() - 1}) {
    expect_accessible(rm, from, {middle});
    expect_accessible(rm, from, {shelf});
    expect_accessible(rm, from, {middle, shelf}, {lifted});
    expect_accessible(rm, from, {above}, {lifted});
  }
  env->checker->reset_counters();
  EXPECT_EQ(rm.accessible(0, {above}).size(), static_cast<std::size_t>(rm.node_count()));
  EXPECT_EQ(rm.accessible(0, {far_left}).size(), static_cast<std::size_t>(rm.node_count()));
  EXPECT_EQ(env->checker->counters().configurations, 0u) << "culled bodies were checked";
  // A body at the forks' height only, beside the robot, is checked.
  const ObjectAt other_shelf{1, translation(-0.5, -0.3, 0.6), -1};
  rm.accessible(0, {other_shelf});
  EXPECT_GT(env->checker->counters().configurations, 0u);
  expect_accessible(rm, 0, {other_shelf});
}

/// A world of one lift robot, "lifter", and one object of one box shape.
World lifter_and(const std::string& name, const std::string& object, world::Geom shape) {
  World w;
  w.name = name;
  w.robots = {lift_robot("lifter")};
  world::Object o;
  o.name = object;
  o.collision.push_back(std::move(shape));
  w.objects.push_back(o);
  return w;
}

TEST(RoadmapAccessible, PlanarRobotBesideThinBodies) {
  // Thin bodies (a door, a wall panel, turned) have bounding circles far wider than their
  // rectangles: the edges whose cylinder misses the rectangle skip the exact check, and the
  // accessibility stays the brute force's wherever the body stands.
  const auto env =
      make_env(lifter_and("thin-room", "panel", box_geom(0.05, 2.4, 1.5, translation(0, 0, 0.75))));
  Roadmap rm = transit(*env, 29);
  grow_until(rm, 50, 400, [&] { return rm.node_count() >= 150 && rm.component_count() == 1; });
  ASSERT_EQ(rm.component_count(), 1);
  Pose turned = translation(-0.8, 0.6, 0);
  turned.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  for (const ObjectAt& o : {ObjectAt{0, translation(0, 0, 0), -1},
                            ObjectAt{0, translation(1.2, -0.4, 0), -1}, ObjectAt{0, turned, -1}})
    for (int from : {0, rm.node_count() / 2, rm.node_count() - 1}) expect_accessible(rm, from, {o});
}

TEST(RoadmapAccessible, LongPlanarRobotCulledByItsFootprint) {
  // A long planar robot (body and forks: 1 m by 0.3 m, a 0.81 m cylinder round its base) beside
  // a post inside that cylinder: the discs covering its footprint, turning with the base,
  // settle the motion with no check at all; in its way, or swept by the forks as the robot
  // turns, the post is found as the brute force finds it.
  const auto env =
      make_env(lifter_and("post-room", "post", box_geom(0.2, 0.2, 0.5, translation(0, 0, 0.25))));

  Roadmap straight(*env->checker, world::Composition{0, {}}, RoadType::Transit, params_with(3));
  ASSERT_EQ(straight.add_node({-0.6, 0, 0, 0}), 0);
  ASSERT_EQ(straight.add_node({1, 0, 0, 0}), 1);
  ASSERT_EQ(straight.edge_count(), 1);
  const std::vector<ObjectAt> beside{{0, translation(0.5, 0.45, 0), -1}};
  env->checker->reset_counters();
  EXPECT_EQ(straight.accessible(0, beside), (std::vector<int>{0, 1}));
  EXPECT_EQ(env->checker->counters().configurations, 0u) << "the footprint did not cull";
  EXPECT_EQ(env->checker->counters().motions, 0u);
  EXPECT_EQ(straight.bodies_settled({0, 1}, beside), (std::vector<char>{1}));
  EXPECT_EQ(brute_accessible(straight, 0, beside), (std::vector<int>{0, 1}));
  // Nearer, where the forks and the body pass: the motion is cut, both ends free.
  const std::vector<ObjectAt> in_the_way{{0, translation(0.5, 0.2, 0), -1}};
  EXPECT_EQ(brute_accessible(straight, 0, in_the_way), (std::vector<int>{0}));
  EXPECT_EQ(brute_accessible(straight, 1, in_the_way), (std::vector<int>{1}));
  expect_accessible(straight, 0, in_the_way);
  expect_accessible(straight, 1, in_the_way);

  // Turning on the spot: the forks sweep an arc the discs' segments do not hold.
  Roadmap turn(*env->checker, world::Composition{0, {}}, RoadType::Transit, params_with(5));
  ASSERT_EQ(turn.add_node({0, 0, 0, 0}), 0);
  ASSERT_EQ(turn.add_node({0, 0, 1.4, 0}), 1);
  ASSERT_EQ(turn.edge_count(), 1);
  const std::vector<ObjectAt> swept{{0, translation(0.45, 0.45, 0), -1}};
  EXPECT_EQ(brute_accessible(turn, 1, swept), (std::vector<int>{1})) << "the arc misses the post";
  expect_accessible(turn, 0, swept);
  expect_accessible(turn, 1, swept);
  const std::vector<ObjectAt> outside{{0, translation(-0.6, -0.5, 0), -1}};
  EXPECT_EQ(brute_accessible(turn, 0, outside), (std::vector<int>{0, 1}));
  expect_accessible(turn, 0, outside);
  // And along random roadmaps, wherever the post stands.
  Roadmap rm = transit(*env, 31);
  grow_until(rm, 50, 400, [&] { return rm.node_count() >= 150 && rm.component_count() == 1; });
  ASSERT_EQ(rm.component_count(), 1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-1.5, 1.5);
  for (int k = 0; k < 6; ++k) {
    const std::vector<ObjectAt> at{{0, translation(xy(rng), xy(rng), 0), -1}};
    for (int from : {0, rm.node_count() / 2}) expect_accessible(rm, from, at);
  }
}

// ---------------------------------------------------------------------------------------------
// save() / load().

/// A fresh temporary directory, removed with everything in it at the end of the test.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "asymov-roadmap-XXXXXX").string();
    if (mkdtemp(tmpl.data())) path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
  std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
};

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

std::variant<Roadmap, Diagnostic> load_transit(const Env& e, const fs::path& p, int robot = 0,
                                               RoadType type = RoadType::Transit) {
  return Roadmap::load(p.string(), *e.checker, world::Composition{robot, {}}, type, params_with(1));
}

/// load() refused `p` with a diagnostic naming the file.
void expect_refused(const Env& e, const fs::path& p, const std::string& what, int robot = 0,
                    RoadType type = RoadType::Transit) {
  auto r = load_transit(e, p, robot, type);
  const Diagnostic* d = std::get_if<Diagnostic>(&r);
  ASSERT_NE(d, nullptr) << what << " was loaded";
  EXPECT_FALSE(d->message.empty()) << what;
  EXPECT_EQ(d->file, p.string()) << what;
}

TEST(RoadmapSaveLoad, RoundTripKeepsEverything) {
  const auto env = make_env(room_world(false));  // two components: labels are not all 0
  Roadmap rm = transit(*env, 23);
  rm.extend(150);
  ASSERT_GE(rm.component_count(), 2);
  TempDir dir;
  ASSERT_FALSE(dir.path.empty());
  const fs::path file = dir.path / "transit.roadmap";
  std::string err;
  ASSERT_TRUE(rm.save(file.string(), &err)) << err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"transit.roadmap"});  // no .tmp left

  auto r = load_transit(*env, file);
  if (auto* d = std::get_if<Diagnostic>(&r)) FAIL() << d->str();
  Roadmap loaded = std::get<Roadmap>(std::move(r));
  expect_identical(rm, loaded);
  EXPECT_EQ(loaded.type(), RoadType::Transit);
  expect_components_consistent(loaded);
  for (int i = 0; i < 40; ++i) {
    const int a = (i * 31) % rm.node_count(), b = (i * 57 + 3) % rm.node_count();
    EXPECT_EQ(loaded.shortest_path(a, b), rm.shortest_path(a, b)) << a << " -> " << b;
  }
  // The loaded roadmap's neighbour structure holds every node: a new node links the same way.
  for (const world::Config& q : {world::Config{-1.2, 0.4, 0.5}, world::Config{1.3, -0.2, 2.5}}) {
    ExtendStats s1, s2;
    EXPECT_EQ(rm.add_node(q, &s1), loaded.add_node(q, &s2));
    expect_same_stats(s1, s2);
  }
  expect_identical(rm, loaded);
  EXPECT_EQ(rm.accessible(0, {{0, translation(-1, 0, 0), -1}}),
            loaded.accessible(0, {{0, translation(-1, 0, 0), -1}}));

  // Saved again (over the old file, atomically): the same bytes as the original would give.
  const std::string first = read_bytes(file);
  ASSERT_TRUE(loaded.save(file.string(), &err)) << err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"transit.roadmap"});
  const fs::path other = dir.path / "original.roadmap";
  ASSERT_TRUE(rm.save(other.string(), &err)) << err;
  EXPECT_EQ(read_bytes(file), read_bytes(other));
  EXPECT_NE(read_bytes(file), first);  // two more nodes than the first save
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"original.roadmap", "transit.roadmap"}));

  // An empty roadmap round-trips too.
  Roadmap empty = transit(*env, 1);
  const fs::path empty_file = dir.path / "empty.roadmap";
  ASSERT_TRUE(empty.save(empty_file.string(), &err)) << err;
  auto e = load_transit(*env, empty_file);
  ASSERT_TRUE(std::holds_alternative<Roadmap>(e));
  EXPECT_EQ(std::get<Roadmap>(e).node_count(), 0);
  EXPECT_EQ(std::get<Roadmap>(e).component_count(), 0);

  // A save that cannot be written says so and leaves nothing behind.
  err.clear();
  EXPECT_FALSE(rm.save((dir.path / "no-such-dir" / "x.roadmap").string(), &err));
  EXPECT_FALSE(err.empty());
  EXPECT_FALSE(fs::exists(dir.path / "no-such-dir"));
}

TEST(RoadmapSaveLoad, RefusesDamagedAndForeignFiles) {
  const auto env = make_env(room_world(true));
  Roadmap rm = transit(*env, 29);
  rm.extend(30);
  TempDir dir;
  ASSERT_FALSE(dir.path.empty());
  const fs::path good = dir.path / "good.roadmap";
  std::string err;
  ASSERT_TRUE(rm.save(good.string(), &err)) << err;
  const std::string bytes = read_bytes(good);
  ASSERT_GT(bytes.size(), 30u * 3 * 8);
  ASSERT_TRUE(std::holds_alternative<Roadmap>(load_transit(*env, good)));

  // Missing: an I/O diagnostic.
  {
    const fs::path missing = dir.path / "missing.roadmap";
    auto r = load_transit(*env, missing);
    const Diagnostic* d = std::get_if<Diagnostic>(&r);
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(d->kind, Diagnostic::Kind::Io) << d->str();
    EXPECT_EQ(d->exit_code(), ExitCode::MissingFile);
  }
  const fs::path bad = dir.path / "bad.roadmap";
  // Truncated anywhere.
  for (std::size_t len : {std::size_t{0}, std::size_t{7}, std::size_t{19}, std::size_t{20},
                          std::size_t{40}, bytes.size() / 2, bytes.size() - 8, bytes.size() - 1}) {
    write_bytes(bad, bytes.substr(0, len));
    expect_refused(*env, bad, "truncated to " + std::to_string(len) + " bytes");
  }
  // Trailing bytes.
  write_bytes(bad, bytes + std::string(4, '\0'));
  expect_refused(*env, bad, "file with 4 trailing bytes");
  // One flipped byte, wherever it is: every byte of the magic, version and checksum, then
  // every 7th byte of the payload (robot, nodes, edges, component labels) and the last one.
  std::vector<std::size_t> positions;
  for (std::size_t i = 0; i < bytes.size(); i += i < 20 ? 1 : 7) positions.push_back(i);
  positions.push_back(bytes.size() - 1);
  for (std::size_t i : positions) {
    std::string flipped = bytes;
    flipped[i] = static_cast<char>(flipped[i] ^ 0x5a);
    write_bytes(bad, flipped);
    expect_refused(*env, bad, "byte " + std::to_string(i) + " flipped");
    if (HasFatalFailure()) return;
  }
  // Wrong magic, the checksum otherwise right.
  {
    std::string magic = bytes;
    std::memcpy(magic.data(), "NOTAROAD", 8);
    write_bytes(bad, magic);
    expect_refused(*env, bad, "wrong magic");
    write_bytes(bad, "this is a text file, not a roadmap, and it is long enough\n");
    expect_refused(*env, bad, "text file");
  }
  // Another robot (same dofs, another name), another road type, another composition.
  expect_refused(*env, good, "box-bot's roadmap loaded for other-bot", 1);
  expect_refused(*env, good, "transit roadmap loaded as transfer", 0, RoadType::Transfer);
  expect_refused(*env, good, "transit roadmap loaded as grasp-placement", 0,
                 RoadType::GraspPlacement);
  {
    world::Composition carrying{0, {}};
    carrying.attachments.push_back({0, 0, -1, translation(0.3, 0, 0.2)});
    auto r =
        Roadmap::load(good.string(), *env->checker, carrying, RoadType::Transit, params_with(1));
    EXPECT_TRUE(std::holds_alternative<Diagnostic>(r)) << "robot's roadmap loaded for robot+box";
  }
  // A roadmap of another robot's saved file is refused the other way round as well.
  Roadmap others = transit(*env, 29, 1);
  others.extend(10);
  const fs::path other_file = dir.path / "other.roadmap";
  ASSERT_TRUE(others.save(other_file.string(), &err)) << err;
  expect_refused(*env, other_file, "other-bot's roadmap loaded for box-bot", 0);
  EXPECT_TRUE(std::holds_alternative<Roadmap>(load_transit(*env, other_file, 1)));
  // Nothing but the files written here.
  EXPECT_EQ(dir.entries(),
            (std::vector<std::string>{"bad.roadmap", "good.roadmap", "other.roadmap"}));
}

/// FNV-1a, as roadmap.cpp checksums a file's payload.
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

/// The file with its checksum recomputed over the (altered) payload: what the structural checks
/// behind the checksum see. Layout of format version 1 (roadmap.cpp): magic[8], version u32,
/// checksum u64, then the payload: type u32, dof u32, name length u32, name, attachment count
/// u32 (+ one u32 each), node count u64, nodes (dof doubles each), edge count u64, edges (a u32,
/// b u32, length double), one component label u32 per node.
std::string resigned(std::string file) {
  const std::uint64_t sum = fnv1a(file.substr(20));
  std::memcpy(file.data() + 12, &sum, 8);
  return file;
}

template <typename T>
void poke(std::string& file, std::size_t at, T v) {
  ASSERT_LE(at + sizeof v, file.size());
  std::memcpy(file.data() + at, &v, sizeof v);
}

TEST(RoadmapSaveLoad, RefusesARoadmapOfAnotherWorld) {
  // Saved in the split room; the room with an opening has other static bodies: its nodes and
  // edges would not hold there, so the load is refused, naming both fingerprints.
  const auto split = make_env(room_world(false));
  const auto open = make_env(room_world(true));
  Roadmap rm = transit(*split, 44);
  rm.extend(30);
  TempDir dir;
  ASSERT_FALSE(dir.path.empty());
  const fs::path f = dir.path / "split.roadmap";
  std::string err;
  ASSERT_TRUE(rm.save(f.string(), &err)) << err;
  EXPECT_TRUE(std::holds_alternative<Roadmap>(load_transit(*split, f)));
  auto r = load_transit(*open, f);
  const Diagnostic* d = std::get_if<Diagnostic>(&r);
  ASSERT_NE(d, nullptr) << "a roadmap of another world was loaded";
  EXPECT_NE(d->message.find("built in another world"), std::string::npos) << d->str();
  EXPECT_NE(d->message.find("fingerprint"), std::string::npos) << d->str();
  // The same world rebuilt from scratch (a second load of the same file) has the same
  // fingerprint; a different road type or robot does not.
  EXPECT_EQ(transit(*split, 1).world_fingerprint(), rm.world_fingerprint());
  EXPECT_NE(transit(*open, 1).world_fingerprint(), rm.world_fingerprint());
}

TEST(RoadmapSaveLoad, RefusesStructurallyBrokenFilesBehindAValidChecksum) {
  const auto env = make_env(room_world(false));
  Roadmap rm = transit(*env, 43);
  rm.extend(20);
  ASSERT_GT(rm.edge_count(), 0);
  TempDir dir;
  ASSERT_FALSE(dir.path.empty());
  const fs::path good = dir.path / "good.roadmap", bad = dir.path / "bad.roadmap";
  std::string err;
  ASSERT_TRUE(rm.save(good.string(), &err)) << err;
  const std::string bytes = read_bytes(good);
  const std::size_t n = 20, dof = 3, name = 7;  // "box-bot"
  // v2: magic, version, checksum (20 bytes), the world fingerprint (8), then v1's body.
  const std::size_t head = 20 + 8;
  const std::size_t at_dof = head + 4, at_n = head + 12 + name + 4, at_nodes = at_n + 8;
  const std::size_t at_m = at_nodes + n * dof * 8, at_edges = at_m + 8;
  const std::size_t at_labels = at_edges + static_cast<std::size_t>(rm.edge_count()) * 16;
  ASSERT_EQ(bytes.size(), at_labels + n * 4) << "the v2 layout described above changed";
  {
    std::uint64_t saved_n = 0;
    std::memcpy(&saved_n, bytes.data() + at_n, 8);
    ASSERT_EQ(saved_n, n);
  }
  // Re-signing alone changes nothing: the file still loads.
  write_bytes(bad, resigned(bytes));
  ASSERT_TRUE(std::holds_alternative<Roadmap>(load_transit(*env, bad)));

  auto refused = [&](std::string f, const std::string& what) {
    write_bytes(bad, resigned(std::move(f)));
    auto r = load_transit(*env, bad);
    const Diagnostic* d = std::get_if<Diagnostic>(&r);
    ASSERT_NE(d, nullptr) << what << " was loaded";
    EXPECT_NE(d->kind, Diagnostic::Kind::Io) << what << ": " << d->str();
  };
  std::string f = bytes;
  poke<std::uint32_t>(f, at_edges, static_cast<std::uint32_t>(n));  // edge 0: a = n
  refused(f, "edge to a node that does not exist");
  f = bytes;
  poke<std::uint32_t>(f, at_edges + 4, 0xffffffffu);
  refused(f, "edge to node -1");
  f = bytes;
  poke<double>(f, at_edges + 8, std::numeric_limits<double>::quiet_NaN());
  refused(f, "edge of length NaN");
  // Refused as edge 0 itself, not found out later by the component labels.
  auto refused_edge0 = [&](const std::string& file, const std::string& what) {
    refused(file, what);
    write_bytes(bad, resigned(file));
    auto r = load_transit(*env, bad);
    const Diagnostic* d = std::get_if<Diagnostic>(&r);
    ASSERT_NE(d, nullptr) << what;
    EXPECT_NE(d->message.find("roadmap edge 0 is malformed"), std::string::npos) << d->str();
  };
  f = bytes;
  poke<double>(f, at_edges + 8, -0.5);
  refused_edge0(f, "edge of negative length");  // (the searches' costs must not fall along a path)
  f = bytes;
  {
    std::uint32_t a = 0;
    std::memcpy(&a, f.data() + at_edges, 4);
    poke<std::uint32_t>(f, at_edges + 4, a);
  }
  refused_edge0(f, "edge from a node to itself");
  f = bytes;
  {
    std::uint32_t label = 0;
    std::memcpy(&label, f.data() + at_labels + 4 * (n - 1), 4);
    poke<std::uint32_t>(f, at_labels + 4 * (n - 1), label == 0 ? 1u : 0u);
  }
  refused(f, "a component label the edges do not give");
  f = bytes;
  poke<std::uint64_t>(f, at_n, std::uint64_t{1} << 40);
  refused(f, "2^40 nodes");
  f = bytes;
  poke<std::uint64_t>(f, at_m, std::uint64_t{1} << 40);
  refused(f, "2^40 edges");
  f = bytes;
  poke<std::uint32_t>(f, at_dof, 4u);
  refused(f, "4 dofs for a 3-dof robot");
  refused(bytes + std::string(8, '\0'), "trailing data");
  refused(bytes.substr(0, at_labels), "no component labels");
  // Another format version (1: before the world fingerprint): refused as unsupported, whatever
  // the checksum.
  f = bytes;
  poke<std::uint32_t>(f, 8, 1u);
  write_bytes(bad, f);
  auto r = load_transit(*env, bad);
  const Diagnostic* d = std::get_if<Diagnostic>(&r);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->kind, Diagnostic::Kind::Unsupported) << d->str();
}

/// A roadmap file (format version 2, layout above) for robot `robot` of `w` holding the given
/// nodes and edges, each edge as long as the roadmap's distance() makes it, component labels
/// the smallest node id of each component (the labels union-find gives them).
std::string roadmap_file(const Roadmap& metric, const world::Robot& robot,
                         const std::vector<world::Config>& nodes,
                         const std::vector<std::pair<int, int>>& edges) {
  std::string body;
  auto put = [&](const void* p, std::size_t n) { body.append(static_cast<const char*>(p), n); };
  auto u32 = [&](std::uint32_t v) { put(&v, 4); };
  auto u64 = [&](std::uint64_t v) { put(&v, 8); };
  u64(metric.world_fingerprint());  // `metric` is a roadmap of the same robot in the same world
  u32(static_cast<std::uint32_t>(RoadType::Transit));
  u32(static_cast<std::uint32_t>(robot.dof()));
  u32(static_cast<std::uint32_t>(robot.name.size()));
  put(robot.name.data(), robot.name.size());
  u32(0);  // no attachments
  u64(nodes.size());
  for (const auto& q : nodes) put(q.data(), q.size() * sizeof(double));
  u64(edges.size());
  std::vector<int> root(nodes.size());
  for (std::size_t i = 0; i < root.size(); ++i) root[i] = static_cast<int>(i);
  auto find = [&](int x) {
    while (root[x] != x) x = root[x];
    return x;
  };
  for (const auto& [a, b] : edges) {
    u32(static_cast<std::uint32_t>(a));
    u32(static_cast<std::uint32_t>(b));
    const double len = metric.distance(nodes[b], nodes[a]);
    put(&len, 8);
    const int ra = find(a), rb = find(b);
    if (ra != rb) root[std::max(ra, rb)] = std::min(ra, rb);
  }
  for (std::size_t i = 0; i < nodes.size(); ++i)
    u32(static_cast<std::uint32_t>(find(static_cast<int>(i))));
  std::string file("ASYROAD1", 8);
  const std::uint32_t version = 2;
  file.append(reinterpret_cast<const char*>(&version), 4);
  const std::uint64_t sum = fnv1a(body);
  file.append(reinterpret_cast<const char*>(&sum), 8);
  return file + body;
}

/// A roadmap with cycles, as only load() can make one (extend() grows forests): `count` nodes
/// valid in the room with the opening, each linked to those of its 4 nearest (by distance()) it
/// has a valid motion to, then two more nodes linked only to each other. Written to `dir`,
/// loaded.
Roadmap cyclic_roadmap(const Env& env, const fs::path& dir, int count = 150) {
  const Roadmap metric = transit(env, 1);
  std::mt19937 gen(61);
  std::uniform_real_distribution<double> ux(-2, 2), uy(-1, 1), ut(-kPi, kPi);
  Query q = robot_query(metric);
  std::vector<world::Config> nodes;
  while (nodes.size() < static_cast<std::size_t>(count)) {
    q.q = {ux(gen), uy(gen), ut(gen)};
    if (env.checker->valid(q)) nodes.push_back(q.q);
  }
  std::set<std::pair<int, int>> edge_set;
  for (int i = 0; i < count; ++i) {
    std::vector<std::pair<double, int>> by;
    for (int j = 0; j < count; ++j)
      if (j != i) by.emplace_back(metric.distance(nodes[i], nodes[j]), j);
    std::sort(by.begin(), by.end());
    for (int k = 0; k < 4; ++k) {
      const int a = std::min(i, by[k].second), b = std::max(i, by[k].second);
      if (motion_ok(metric, q, nodes[a], nodes[b])) edge_set.insert({a, b});
    }
  }
  nodes.push_back({1.5, 0.5, 0});
  nodes.push_back({1.6, 0.6, 0.1});
  edge_set.insert({count, count + 1});
  const std::vector<std::pair<int, int>> edges(edge_set.begin(), edge_set.end());
  const fs::path file = dir / "cycles.roadmap";
  write_bytes(file, roadmap_file(metric, env.w.robots[0], nodes, edges));
  auto r = load_transit(env, file);
  if (auto* d = std::get_if<Diagnostic>(&r)) {
    ADD_FAILURE() << d->str();
    return transit(env, 1);
  }
  return std::get<Roadmap>(std::move(r));
}

// On a roadmap with cycles A* has to choose between paths: they are Dijkstra's length.
TEST(RoadmapShortestPath, OnAGraphWithCyclesMatchesDijkstra) {
  const auto env = make_env(room_world(true));
  TempDir dir;
  ASSERT_FALSE(dir.path.empty());
  const Roadmap rm = cyclic_roadmap(*env, dir.path);
  ASSERT_EQ(rm.node_count(), 152);
  EXPECT_GE(rm.component_count(), 2);
  EXPECT_GT(rm.edge_count(), rm.node_count() - rm.component_count() + 100) << "hardly a cycle";
  expect_components_consistent(rm, false);
  expect_nodes_and_edges_valid(rm);
  int checked = 0, disconnected = 0;
  for (int a = 0; a < 152; a += 7) {
    for (int b = 7; b < 152; b += 11) {  // b = 150 is in the second component
      if (rm.connected(a, b)) {
        expect_shortest(rm, a, b);
        ++checked;
      } else {
        EXPECT_TRUE(rm.shortest_path(a, b).empty()) << a << " -> " << b;
        EXPECT_FALSE(std::isfinite(dijkstra(rm, a, b)));
        ++disconnected;
      }
    }
  }
  EXPECT_GT(checked, 100);
  EXPECT_GT(disconnected, 0);
  expect_shortest(rm, 151, 150);
  EXPECT_TRUE(rm.shortest_path(150, 0).empty());
  std::printf("cycles: %d edges on %d nodes, %d components; %d paths checked, %d pairs apart\n",
              rm.edge_count(), rm.node_count(), rm.component_count(), checked, disconnected);
}

// The searches among bodies bound A* by landmark distances too (index_for_search(), or on
// first use), caught up as edges are added and picked again once the roadmap has doubled. On a
// roadmap with cycles (many ways between two nodes), their paths stay as short as Dijkstra's
// over the same valid nodes and edges (or are empty exactly where it finds none) through growth
// that adds a few nodes, then doubles the roadmap.
TEST(RoadmapShortestPath, AmongBodiesStaysShortestAsTheRoadmapGrows) {
  const auto env = make_env(room_world(true));
  TempDir dir;
  ASSERT_FALSE(dir.path.empty());
  Roadmap rm = cyclic_roadmap(*env, dir.path, 400);
  ASSERT_EQ(rm.node_count(), 402);
  const ObjectAt box{0, translation(-1.0, 0.2, 0), -1};
  rm.index_for_search();
  PathTally tally;
  for (int round = 0; round < 4; ++round) {
    const Validity valid = validity(rm, robot_query(rm, {box}));
    const int n = rm.node_count();
    for (int i = 0; i < 50; ++i) {
      const int a = (i * 7919 + round) % n, b = (i * 104729 + 17 * round + 5) % n;
      tally.check(rm, a, b, {box}, {}, valid, "round " + std::to_string(round));
    }
    rm.extend(round < 2 ? 5 : 420);  // a few edges to catch up with, then a doubling
  }
  std::printf("grown to %d nodes: %d paths checked (%d round the box), %d pairs cut off\n",
              rm.node_count(), tally.found, tally.detours, tally.none);
  EXPECT_GT(tally.found, 150);
  EXPECT_GT(tally.detours, 0);
  EXPECT_GT(rm.node_count(), 2 * 402);
}

// shortest_path() under movable bodies: Dijkstra over the nodes and edges valid against them;
// accessible() on the same roadmap with cycles is the brute-force BFS.
TEST(RoadmapShortestPath, UnderMovableBodiesMatchesDijkstraOverValidNodesAndEdges) {
  const auto env = make_env(room_world(true));
  TempDir dir;
  ASSERT_FALSE(dir.path.empty());
  Roadmap rm = cyclic_roadmap(*env, dir.path);
  ASSERT_EQ(rm.node_count(), 152);
  const ObjectAt in_opening{0, translation(0, 0, 0), -1};
  const ObjectAt a_elsewhere{0, translation(-1.0, 0.2, 0), -1};
  const ObjectAt b_elsewhere{1, translation(1.0, -0.3, 0), -1};
  const RobotAt other{world::Composition{1, {}}, {-1.2, -0.5, 0.7}};
  struct Case {
    std::vector<ObjectAt> objects;
    std::vector<RobotAt> robots;
  };
  const std::vector<Case> cases{{{in_opening}, {}},
                                {{a_elsewhere}, {}},
                                {{a_elsewhere, b_elsewhere}, {}},
                                {{}, {other}},
                                {{b_elsewhere}, {other}}};
  PathTally tally;
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    const Case& c = cases[ci];
    const Validity valid = validity(rm, robot_query(rm, c.objects, c.robots));
    for (int a = 0; a < 150; a += 13) {
      EXPECT_EQ(rm.accessible(a, c.objects, c.robots), brute_accessible(rm, a, c.objects, c.robots))
          << "case " << ci << " from " << a;
      for (int b = 5; b < 152; b += 17) {
        const std::vector<int> p =
            tally.check(rm, a, b, c.objects, c.robots, valid, "case " + std::to_string(ci));
        EXPECT_EQ(rm.shortest_path(a, b, c.objects, c.robots), p) << "cached, case " << ci;
      }
      // reach_random: a target drawn among the reachable ones, with its shortest valid path;
      // empty exactly when none is reachable; over draws, more than one target comes.
      std::vector<int> targets, reachable;
      for (int b = 3; b < 152; b += 11) {
        targets.push_back(b);
        if (std::isfinite(dijkstra(rm, a, b, &valid))) reachable.push_back(b);
      }
      std::set<int> drawn;
      for (int draw = 0; draw < 12; ++draw) {
        std::uint64_t x = 1234567u + static_cast<std::uint64_t>(draw) * 7919u;
        auto pick = [&](int k) {
          x = x * 6364136223846793005ull + 1442695040888963407ull;
          return static_cast<int>((x >> 33) % static_cast<std::uint64_t>(k));
        };
        const std::vector<int> p = rm.reach_random(a, targets, c.objects, c.robots, pick);
        if (reachable.empty()) {
          EXPECT_TRUE(p.empty()) << "case " << ci << " from " << a;
          break;
        }
        ASSERT_FALSE(p.empty()) << "case " << ci << " from " << a;
        ASSERT_TRUE(std::binary_search(reachable.begin(), reachable.end(), p.back()))
            << "case " << ci << " from " << a << " drew " << p.back();
        expect_path_of_length(rm, p, a, p.back(), dijkstra(rm, a, p.back(), &valid));
        drawn.insert(p.back());
      }
      if (reachable.size() >= 4) {
        EXPECT_GE(drawn.size(), 2u) << "case " << ci << " from " << a;
      }
    }
  }
  std::printf("constrained: %d paths, %d longer than free, %d pairs cut off\n", tally.found,
              tally.detours, tally.none);
  EXPECT_GT(tally.found, 50);
  EXPECT_GT(tally.detours, 0) << "no body ever made a path longer";
  EXPECT_GT(tally.none, 0) << "no body ever cut a pair off";
  // Through the opening with a box in it: no path from one side to the other.
  int left = -1, right = -1;
  for (int u = 0; u < 150; ++u) (rm.node(u).q[0] < 0 ? left : right) = u;
  ASSERT_TRUE(left >= 0 && right >= 0 && rm.connected(left, right));
  EXPECT_FALSE(rm.shortest_path(left, right).empty());
  EXPECT_TRUE(rm.shortest_path(left, right, {in_opening}).empty());
  // An end point colliding with a body: no path.
  const world::Config& q = rm.node(left).q;
  EXPECT_TRUE(rm.shortest_path(left, right, {{0, translation(q[0], q[1], 0), -1}}).empty());
  EXPECT_TRUE(rm.shortest_path(right, left, {{0, translation(q[0], q[1], 0), -1}}).empty());
  EXPECT_TRUE(rm.shortest_path(-1, left, {a_elsewhere}).empty());
}

// Transfer roads: the robot carrying box-a in front of it. Nodes and edges are valid for the
// composition (the carried box included), and the file is the composition's alone.
TEST(RoadmapSaveLoad, TransferRoadmapOfACompositionRoundTrips) {
  const auto env = make_env(room_world(true));
  world::Composition carrying{0, {}};
  carrying.attachments.push_back({0, 0, -1, translation(0.36, 0, 0.02)});
  ASSERT_TRUE(carrying.check(env->w).empty()) << carrying.check(env->w);
  Roadmap rm(*env->checker, carrying, RoadType::Transfer, params_with(47));
  rm.extend(150);
  EXPECT_EQ(rm.node_count(), 150);
  expect_components_consistent(rm);
  expect_nodes_and_edges_valid(rm);
  // Some configurations are free for the robot alone but not with the box: the roadmap is the
  // composition's.
  Query alone = collision::query_for(0, {-0.35, 0.8, 0});  // facing the wall, 0.1 m from it
  EXPECT_TRUE(env->checker->valid(alone));
  EXPECT_EQ(rm.add_node({-0.35, 0.8, 0}), -1);
  TempDir dir;
  ASSERT_FALSE(dir.path.empty());
  const fs::path file = dir.path / "transfer.roadmap";
  std::string err;
  ASSERT_TRUE(rm.save(file.string(), &err)) << err;
  auto r =
      Roadmap::load(file.string(), *env->checker, carrying, RoadType::Transfer, params_with(47));
  if (auto* d = std::get_if<Diagnostic>(&r)) FAIL() << d->str();
  expect_identical(rm, std::get<Roadmap>(r));
  expect_refused(*env, file, "transfer roadmap loaded as the robot's transit roadmap", 0,
                 RoadType::Transit);
  expect_refused(*env, file, "transfer roadmap loaded without its box", 0, RoadType::Transfer);
  world::Composition other_box{0, {}};
  other_box.attachments.push_back({1, 0, -1, translation(0.36, 0, 0.02)});
  EXPECT_TRUE(std::holds_alternative<Diagnostic>(
      Roadmap::load(file.string(), *env->checker, other_box, RoadType::Transfer, params_with(47))))
      << "loaded for a composition carrying box-b";
}

// ---------------------------------------------------------------------------------------------
// shortcut().

TEST(RoadmapShortcut, KeepsEndsNeverLengthensKeepsMotionsValid) {
  const auto env = make_env(room_world(true));
  Roadmap rm = transit(*env, 31);
  grow_until(rm, 100, 3000, [&] { return rm.node_count() >= 300 && rm.component_count() == 1; });
  ASSERT_EQ(rm.component_count(), 1);
  const int n = rm.node_count();
  int paths = 0, shortened = 0;
  for (int i = 0; i < 30; ++i) {
    const int a = (i * 7877) % n, b = (i * 3571 + 11) % n;
    std::vector<world::Config> path;
    for (int u : rm.shortest_path(a, b)) path.push_back(rm.node(u).q);
    ASSERT_FALSE(path.empty());
    expect_shortcut_sound(rm, path, 100);
    ++paths;
    if (rm.shortcut(path, 100).size() < path.size()) ++shortened;
  }
  EXPECT_GT(shortened, 0) << "no path of " << paths << " was shortened";
  // In open space a zig-zag comes down to its two end points: the straight motion.
  const std::vector<world::Config> zigzag{
      {-1.8, -0.8, 0}, {-1.5, 0.8, 0.5}, {-1.2, -0.8, 1.0}, {-0.9, 0.8, 1.5}, {-0.6, -0.8, 2.0}};
  expect_path_valid(rm, zigzag);
  const auto straight = rm.shortcut(zigzag, 200);
  ASSERT_EQ(straight.size(), 2u);
  EXPECT_TRUE(same_bits(straight[0], zigzag.front()));
  EXPECT_TRUE(same_bits(straight[1], zigzag.back()));
  // Across the wall the straight motion is blocked: the opening's waypoint stays.
  const std::vector<world::Config> through{{-1.5, 0.7, 0}, {0, 0, 0}, {1.5, 0.7, 0}};
  expect_path_valid(rm, through);
  const auto kept = rm.shortcut(through, 200);
  ASSERT_EQ(kept.size(), 3u);
  // Too short to shortcut: returned as is.
  const std::vector<world::Config> two{{-1.5, 0.7, 0}, {-1.0, 0.7, 0}};
  const auto same = rm.shortcut(two, 100);
  ASSERT_EQ(same.size(), 2u);
  EXPECT_TRUE(same_bits(same[0], two[0]) && same_bits(same[1], two[1]));
  EXPECT_TRUE(rm.shortcut({}, 100).empty());
}

// ---------------------------------------------------------------------------------------------
// Real problems within a node budget.

const std::string& omplapp_dir() {
  static const std::string d = std::string(ASYMOV_SOURCE_DIR) + "/../shared/benchmarks/omplapp";
  return d;
}

struct Solve {
  bool solved = false;
  int start = -1, goal = -1;
  std::vector<world::Config> path;  ///< shortest_path then shortcut
};

/// As `asymov plan` does: start and goal added, extend in batches of 50 until they are
/// connected or the roadmap holds `max_nodes` nodes.
Solve solve(Roadmap& rm, const world::Config& start, const world::Config& goal, int max_nodes) {
  Solve s;
  s.start = rm.add_node(start);
  s.goal = rm.add_node(goal);
  EXPECT_GE(s.start, 0) << "start is invalid";
  EXPECT_GE(s.goal, 0) << "goal is invalid";
  if (s.start < 0 || s.goal < 0) return s;
  while (!rm.connected(s.start, s.goal) && rm.node_count() < max_nodes)
    rm.extend(std::min(50, max_nodes - rm.node_count()));
  if (!rm.connected(s.start, s.goal)) return s;
  s.solved = true;
  for (int u : rm.shortest_path(s.start, s.goal)) s.path.push_back(rm.node(u).q);
  EXPECT_GE(s.path.size(), 2u);
  const std::vector<world::Config> raw = s.path;
  s.path = rm.shortcut(raw, 200);
  EXPECT_TRUE(same_bits(s.path.front(), start));
  EXPECT_TRUE(same_bits(s.path.back(), goal));
  EXPECT_LE(path_length(rm, s.path), path_length(rm, raw) + 1e-9);
  expect_path_valid(rm, raw);
  expect_path_valid(rm, s.path);
  return s;
}

TEST(RoadmapProblems, OmplAppEasyNineteenOfTwentySeeds) {
  const std::string cfg = omplapp_dir() + "/Easy.cfg";
  if (!fs::is_regular_file(cfg))
    GTEST_SKIP() << "SKIPPED: ../shared is missing (looked for " << cfg
                 << "); the OMPL.app Easy success-rate test did NOT run";
  const auto sc = load_scenario(cfg);
  ASSERT_NE(sc, nullptr);
  ASSERT_FALSE(sc->start.empty());
  const auto env = make_env(sc->world);
  const world::Robot& r = env->w.robots[0];
  const double resolution = 0.01 * (r.position_max - r.position_min).norm();
  int solved = 0, nodes = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    Roadmap rm(*env->checker, world::Composition{0, {}}, RoadType::Transit,
               params_with(seed, resolution));
    const Solve s = solve(rm, sc->start, sc->goal, 20000);
    solved += s.solved;
    nodes += rm.node_count();
    std::printf("Easy seed %2u: %s, %d nodes, %zu waypoints\n", seed,
                s.solved ? "solved" : "NOT SOLVED", rm.node_count(), s.path.size());
  }
  std::printf("Easy: %d / 20 solved, %.1f nodes on average\n", solved, nodes / 20.0);
  EXPECT_GE(solved, 19);
}

/// forklift-1 alone from `start` to `goal` in forklifts-blocked, seeds 1..`seeds` (at least
/// `min_solved` solved), at most 20000 nodes each;
/// the roadmap ignores the big-box (static bodies only), accessible() with the objects at their
/// initial poses does not: it never reaches the goal on the other side of the wall.
void forklift_passage(const world::Config& start, const world::Config& goal, const char* label,
                      std::uint32_t seeds, int min_solved) {
  const auto sc = load_scenario(std::string(ASYMOV_SOURCE_DIR) +
                                "/assets/scenarios/forklifts-blocked/scenario.yaml");
  ASSERT_NE(sc, nullptr);
  const auto env = make_env(sc->world);
  ASSERT_EQ(env->w.robots[0].name, "forklift-1");
  ASSERT_LT(start[0], -0.1);
  ASSERT_GT(goal[0], 0.1);
  const std::vector<ObjectAt> initial = collision::initial_objects(env->w);
  const int big_box = env->w.object_index("big-box");
  ASSERT_GE(big_box, 0);
  int solved = 0, nodes = 0;
  for (std::uint32_t seed = 1; seed <= seeds; ++seed) {
    Roadmap rm = transit(*env, seed);
    const Solve s = solve(rm, start, goal, 20000);
    solved += s.solved;
    nodes += rm.node_count();
    std::printf("%s seed %2u: %s, %d nodes, %zu waypoints\n", label, seed,
                s.solved ? "solved" : "NOT SOLVED", rm.node_count(), s.path.size());
    if (!s.solved) continue;
    const std::vector<int> free = rm.accessible(s.start, {});
    EXPECT_TRUE(std::binary_search(free.begin(), free.end(), s.goal)) << "seed " << seed;
    const std::vector<int> blocked = rm.accessible(s.start, initial);
    EXPECT_TRUE(std::binary_search(blocked.begin(), blocked.end(), s.start)) << "seed " << seed;
    EXPECT_FALSE(std::binary_search(blocked.begin(), blocked.end(), s.goal)) << "seed " << seed;
    const std::vector<int> box_only = rm.accessible(s.start, {initial[big_box]});
    EXPECT_FALSE(std::binary_search(box_only.begin(), box_only.end(), s.goal)) << "seed " << seed;
    // What stays accessible is on the start's side of the wall (x in [-0.1, 0.1]).
    for (int u : blocked) EXPECT_LT(rm.node(u).q[0], 0.0) << "seed " << seed << " node " << u;
  }
  std::printf("%s: %d / %u solved, %.1f nodes on average\n", label, solved, seeds,
              static_cast<double>(nodes) / seeds);
  EXPECT_GE(solved, min_solved);
}

// Straight through the passage on its centre line: the direct motion is valid, so start and
// goal link at once.
TEST(RoadmapProblems, ForkliftPassageNineteenOfTwentySeedsAndTheBigBoxBlocksIt) {
  forklift_passage({-3.0, -2.35, 0, 0}, {3.0, -2.35, 0, 0}, "forklift passage", 20, 19);
}

// Harder: from forklift-1's initial place to forklift-2's (turned round), so the roadmap has
// to find the passage itself. 10 seeds (about 1 s in release; unoptimised builds are ~200 times
// slower on this world, and the asan preset runs the unit label).
TEST(RoadmapProblems, ForkliftAcrossTheRoomsNineOfTenSeeds) {
  forklift_passage({-3.0, 0.0, 0, 0}, {3.0, 0.5, kPi, 0}, "forklift across", 10, 9);
}

// ---------------------------------------------------------------------------------------------
// memory_bytes().

TEST(RoadmapMemory, ForkliftRoadmapUnderAThousandBytesPerNode) {
  const auto sc = load_scenario(std::string(ASYMOV_SOURCE_DIR) +
                                "/assets/scenarios/forklifts-blocked/scenario.yaml");
  ASSERT_NE(sc, nullptr);
  const auto env = make_env(sc->world);
  Roadmap rm = transit(*env, 37);
  std::size_t last = rm.memory_bytes();
  EXPECT_GT(last, 0u);
  for (int batch = 0; batch < 4; ++batch) {
    rm.extend(500);
    ASSERT_EQ(rm.node_count(), 500 * (batch + 1));
    const std::size_t b = rm.memory_bytes();
    EXPECT_GT(b, last) << rm.node_count() << " nodes";
    last = b;
  }
  const double per_node = static_cast<double>(last) / rm.node_count();
  std::printf("forklift roadmap: %d nodes, %d edges, %zu bytes, %.1f bytes/node\n", rm.node_count(),
              rm.edge_count(), last, per_node);
  RecordProperty("bytes_per_node", std::to_string(per_node));
  EXPECT_LT(per_node, 1000.0);
}

}  // namespace
}  // namespace asymov::roadmap
