// One CollisionModel and one Checker shared by two threads (collision.hpp: "one Checker may
// serve the editor and the planner threads at once"). Thousands of random valid(),
// motion_valid() and distance() queries on a world of meshes and primitives give, from two
// threads at once, exactly the answers of a single-threaded run over the same list, and the
// counters add up exactly. The tsan preset runs this binary (label "threads").
#include <gtest/gtest.h>

#include "geometry_test_util.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "collision/collision.hpp"
#include "symbolic/search.hpp"
#include "test_util.hpp"
#include "world/mesh_loader.hpp"

#ifndef ASYMOV_TEST_DATA
#error "ASYMOV_TEST_DATA (tests/data) must be defined by the build"
#endif

namespace asymov::collision {
namespace {

using world::Geom;
using world::Robot;
using world::World;

constexpr double kPi = 3.14159265358979323846;

using testing_util::translation;

Geom geom(world::Shape s, const Pose& origin = Pose::Identity()) {
  Geom g;
  g.shape = std::move(s);
  g.origin = origin;
  return g;
}

std::shared_ptr<const world::TriMesh> mesh(const std::string& name) {
  auto r = world::load_mesh(std::string(ASYMOV_TEST_DATA) + "/meshes/" + name);
  if (auto* d = std::get_if<Diagnostic>(&r)) {
    ADD_FAILURE() << d->str();
    return nullptr;
  }
  return std::get<std::shared_ptr<const world::TriMesh>>(r);
}

// Statics: boxes, cylinders, spheres and meshes (cube.stl, block.obj) scattered over
// 8 x 8 m; robot 0: a planar base with an arm (box, capsule, a mesh hand) on a revolute
// joint; robot 1: a free-flying block.obj scaled 2; one object, a crate.
World make_world() {
  World w;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> pos(-4, 4), size(0.2, 0.8), ang(-kPi, kPi);
  const auto cube = mesh("cube.stl"), block = mesh("block.obj");
  for (int i = 0; i < 40; ++i) {
    world::StaticBody b;
    b.name = "s" + std::to_string(i);
    b.pose = translation(pos(rng), pos(rng), 0.5 * size(rng));
    b.pose.rotate(Eigen::AngleAxisd(ang(rng), Eigen::Vector3d::UnitZ()));
    switch (i % 5) {
      case 0:
        b.collision = {geom(world::Box{{size(rng), size(rng), size(rng)}})};
        break;
      case 1:
        b.collision = {geom(world::Cylinder{0.5 * size(rng), size(rng)})};
        break;
      case 2:
        b.collision = {geom(world::Sphere{0.5 * size(rng)})};
        break;
      case 3:
        b.collision = {geom(world::Mesh{cube, Eigen::Vector3d::Constant(size(rng))})};
        break;
      case 4:
        b.collision = {geom(world::Mesh{block, {1, 1, 1}}),
                       geom(world::Box{{0.1, 0.1, 0.5}}, translation(0.3, 0, 0.25))};
        break;
    }
    w.statics.push_back(b);
  }
  Robot arm;
  arm.name = "arm";
  arm.base = world::BaseType::Planar;
  arm.position_min = {-4, -4, 0};
  arm.position_max = {4, 4, 0};
  arm.links = {
      world::Link{"base", {geom(world::Box{{0.4, 0.3, 0.2}}, translation(0, 0, 0.1))}, {}},
      world::Link{"upper",
                  {geom(world::Capsule{0.05, 0.5}, translation(0.3, 0, 0).rotate(Eigen::AngleAxisd(
                                                       kPi / 2, Eigen::Vector3d::UnitY()))),
                   geom(world::Mesh{block, {0.5, 0.5, 0.5}}, translation(0.6, 0, 0))},
                  {}}};
  arm.joints = {{"shoulder",
                 world::JointType::Revolute,
                 0,
                 1,
                 translation(0.2, 0, 0.3),
                 {0, 0, 1},
                 -kPi,
                 kPi}};
  arm.initial = {0, 0, 0, 0};
  w.robots.push_back(arm);
  Robot flyer;
  flyer.name = "flyer";
  flyer.base = world::BaseType::Free;
  flyer.position_min = {-4, -4, 0};
  flyer.position_max = {4, 4, 2};
  flyer.links = {world::Link{"body", {geom(world::Mesh{block, {2, 2, 2}})}, {}}};
  flyer.initial = {0, 0, 1, 0, 0, 0, 1};
  w.robots.push_back(flyer);
  world::Object crate;
  crate.name = "crate";
  crate.collision = {geom(world::Box{{0.3, 0.3, 0.3}})};
  w.objects.push_back(crate);
  return w;
}

struct Item {
  enum Kind { Valid, Motion, Distance } kind;
  Query query;
  Config a, b;  // motion end points
};

struct Answer {
  bool valid = false;
  int checked = 0;
  double first_invalid = 0;
  double distance = 0;
  BodyRef a, b;
  bool operator==(const Answer&) const = default;
};

std::vector<Item> make_items(const World& w, int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-3.5, 3.5), ang(-kPi, kPi), z(0.2, 1.8), u(0, 1);
  std::normal_distribution<double> nrm;
  auto arm_q = [&] { return Config{pos(rng), pos(rng), ang(rng), ang(rng)}; };
  auto flyer_q = [&] {
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(nrm(rng), nrm(rng), nrm(rng), nrm(rng)).normalized();
    return Config{pos(rng), pos(rng), z(rng), q.x(), q.y(), q.z(), q.w()};
  };
  std::vector<Item> items;
  for (int i = 0; i < n; ++i) {
    Item it;
    it.kind = static_cast<Item::Kind>(i % 3);
    const int robot = (i / 3) % 2;
    it.query = query_for(robot, robot == 0 ? arm_q() : flyer_q());
    // Some queries have the other robot and the crate around.
    if (i % 4 == 0) {
      const int other = 1 - robot;
      it.query.robots.push_back({world::Composition{other, {}}, other == 0 ? arm_q() : flyer_q()});
      it.query.objects.push_back({0, translation(pos(rng), pos(rng), 0.15), -1});
    }
    // Some carry the crate.
    if (i % 7 == 0) it.query.composition.attachments.push_back({0, 0, -1, translation(0, 0, 0.4)});
    if (it.kind == Item::Motion) {
      it.a = it.query.q;
      it.b = robot == 0 ? arm_q() : flyer_q();
      // Short motions (a tenth of the way to a random configuration): a few dozen samples.
      it.b = world::interpolate(w.robots[robot], it.a, it.b, 0.1 * u(rng));
    }
    items.push_back(std::move(it));
  }
  return items;
}

Answer run(const Checker& c, const Item& it) {
  Answer ans;
  switch (it.kind) {
    case Item::Valid: {
      CollisionReport rep;
      ans.valid = c.valid(it.query, &rep);
      ans.a = rep.a;
      ans.b = rep.b;
      break;
    }
    case Item::Motion: {
      MotionOptions o;
      o.resolution = 0.05;
      const MotionResult m = c.motion_valid(it.query, it.a, it.b, o);
      ans.valid = m.valid;
      ans.checked = m.checked;
      ans.first_invalid = m.first_invalid;
      ans.a = m.report.a;
      ans.b = m.report.b;
      break;
    }
    case Item::Distance:
      ans.distance = c.distance(it.query);
      break;
  }
  return ans;
}

void expect_counters(const Counters& got, const Counters& want, const char* what) {
  EXPECT_EQ(got.configurations, want.configurations) << what;
  EXPECT_EQ(got.motions, want.motions) << what;
  EXPECT_EQ(got.narrow_phase, want.narrow_phase) << what;
  EXPECT_EQ(got.culled, want.culled) << what;
  EXPECT_EQ(got.distances, want.distances) << what;
}

Counters times(const Counters& c, std::uint64_t k) {
  return {c.configurations * k, c.motions * k, c.narrow_phase * k, c.culled * k, c.distances * k};
}

TEST(SharedChecker, TwoThreadsGiveTheSingleThreadedAnswers) {
  const World w = make_world();
  const CollisionModel model(w);
  Checker checker(model);
  const std::vector<Item> items = make_items(w, 1800);

  // The reference: one thread, in order.
  std::vector<Answer> reference;
  for (const Item& it : items) reference.push_back(run(checker, it));
  const Counters single = checker.counters();
  // The list exercises every outcome.
  int invalid = 0, valid_motions = 0, invalid_motions = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].kind == Item::Valid && !reference[i].valid) ++invalid;
    if (items[i].kind == Item::Motion) (reference[i].valid ? valid_motions : invalid_motions)++;
  }
  EXPECT_GT(invalid, 30);
  EXPECT_LT(invalid, 570);
  EXPECT_GT(valid_motions, 30);
  EXPECT_GT(invalid_motions, 30);
  EXPECT_EQ(single.motions, 600u);
  EXPECT_EQ(single.distances, 600u);
  EXPECT_GT(single.narrow_phase, 0u);
  EXPECT_GT(single.culled, 0u);

  // Two threads over the whole list at once, one forwards, one backwards.
  checker.reset_counters();
  std::vector<Answer> fwd(items.size()), bwd(items.size());
  {
    std::thread t1([&] {
      for (std::size_t i = 0; i < items.size(); ++i) fwd[i] = run(checker, items[i]);
    });
    std::thread t2([&] {
      for (std::size_t i = items.size(); i-- > 0;) bwd[i] = run(checker, items[i]);
    });
    t1.join();
    t2.join();
  }
  int mismatches = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (!(fwd[i] == reference[i]) || !(bwd[i] == reference[i])) {
      if (++mismatches <= 5) ADD_FAILURE() << "item " << i << " (kind " << items[i].kind << ")";
    }
  }
  EXPECT_EQ(mismatches, 0);
  expect_counters(checker.counters(), times(single, 2), "both threads, whole list each");

  // Two threads splitting the list (even and odd items): the same answers and, in all, the
  // single-threaded counts.
  checker.reset_counters();
  std::vector<Answer> split(items.size());
  {
    auto half = [&](std::size_t first) {
      for (std::size_t i = first; i < items.size(); i += 2) split[i] = run(checker, items[i]);
    };
    std::thread t1(half, 0), t2(half, 1);
    t1.join();
    t2.join();
  }
  for (std::size_t i = 0; i < items.size(); ++i) EXPECT_TRUE(split[i] == reference[i]) << i;
  expect_counters(checker.counters(), single, "split list");
}

TEST(SharedChecker, SeparateCheckersOnOneModel) {
  // Each thread its own Checker on the shared model: the model alone is shared state.
  const World w = make_world();
  const CollisionModel model(w);
  const std::vector<Item> items = make_items(w, 600);
  const Checker reference_checker(model);
  std::vector<Answer> reference;
  for (const Item& it : items) reference.push_back(run(reference_checker, it));
  std::vector<Answer> r1(items.size()), r2(items.size());
  Checker c1(model), c2(model);
  std::thread t1([&] {
    for (std::size_t i = 0; i < items.size(); ++i) r1[i] = run(c1, items[i]);
  });
  std::thread t2([&] {
    for (std::size_t i = items.size(); i-- > 0;) r2[i] = run(c2, items[i]);
  });
  t1.join();
  t2.join();
  for (std::size_t i = 0; i < items.size(); ++i) {
    EXPECT_TRUE(r1[i] == reference[i]) << i;
    EXPECT_TRUE(r2[i] == reference[i]) << i;
  }
  expect_counters(c1.counters(), reference_checker.counters(), "checker 1");
  expect_counters(c2.counters(), reference_checker.counters(), "checker 2");
}

TEST(SharedMeshCache, ConcurrentLoads) {
  world::MeshCache cache;
  const std::string path = std::string(ASYMOV_TEST_DATA) + "/meshes/cube.stl";
  // Held as shared_ptr: two first loads racing may each load the file (MeshCache::get loads
  // outside its lock and keeps the first one stored), and a copy the cache did not keep lives
  // only as long as its caller holds it.
  std::vector<std::shared_ptr<const world::TriMesh>> got(8);
  std::vector<std::thread> ts;
  for (int i = 0; i < 8; ++i)
    ts.emplace_back([&, i] {
      auto r = cache.get(path);
      if (auto* m = std::get_if<std::shared_ptr<const world::TriMesh>>(&r)) got[i] = *m;
    });
  for (auto& t : ts) t.join();
  for (int i = 0; i < 8; ++i) {
    ASSERT_NE(got[i], nullptr);
    EXPECT_EQ(got[i]->triangles.size(), 12u);
    EXPECT_EQ(got[i]->vertices, got[0]->vertices);
  }
  // Once all have returned, every later get gives one and the same mesh, one of theirs.
  const auto* one = std::get<std::shared_ptr<const world::TriMesh>>(cache.get(path)).get();
  EXPECT_EQ(std::get<std::shared_ptr<const world::TriMesh>>(cache.get(path)).get(), one);
  EXPECT_NE(std::find_if(got.begin(), got.end(), [&](const auto& m) { return m.get() == one; }),
            got.end());
}

}  // namespace
}  // namespace asymov::collision

namespace asymov::symbolic {
namespace {

// The default PDDL search races two configurations on two threads (SearchOptions::race),
// sharing one Transitions: the same plan, counts and winner every time, and the same as
// with one thread (where the second runs after the first, up to its count).
TEST(PddlRace, TwoThreadsGiveTheOneThreadAnswer) {
  for (const auto& [dir, problem] :
       {std::pair{"gripper", "p02.pddl"}, {"amphibian", "p01.pddl"}, {"bank", "p01.pddl"}}) {
    SCOPED_TRACE(std::string(dir) + "/" + problem);
    auto l = test::load_dir(dir, problem);
    ASSERT_TRUE(l);
    const Transitions tr(l->task);
    Searcher searcher(tr);
    SearchOptions opt;
    opt.race_after = 0;  // tasks this small: the second configuration at once
    opt.threads = 1;
    Budget b1;
    const SearchResult one = searcher.solve(opt, b1);
    ASSERT_EQ(one.status, SearchStatus::Solved);
    ASSERT_TRUE(one.stats.raced);
    opt.threads = 2;
    for (int run = 0; run < 8; ++run) {
      Budget b2;
      const SearchResult two = searcher.solve(opt, b2);
      ASSERT_EQ(two.status, SearchStatus::Solved);
      EXPECT_EQ(two.plan, one.plan);
      EXPECT_EQ(two.stats.expanded, one.stats.expanded);
      EXPECT_EQ(two.stats.evaluated, one.stats.evaluated);
      EXPECT_EQ(two.stats.race_second_won, one.stats.race_second_won);
      EXPECT_EQ(two.stats.race_expansions, one.stats.race_expansions);
    }
  }
}

}  // namespace
}  // namespace asymov::symbolic
