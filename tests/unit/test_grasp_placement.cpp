// Grasp ∩ placement configurations: inverse kinematics and the sampler, on the paper's worlds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "roadmap/grasp_placement.hpp"
#include "roadmap/roadmap.hpp"
#include "world/scenario.hpp"

namespace asymov::roadmap {
namespace {

world::World load(const std::string& name) {
  world::MeshCache meshes;
  auto r = world::load_scenario(
      std::string(ASYMOV_SOURCE_DIR) + "/assets/scenarios/" + name + "/scenario.yaml", meshes);
  EXPECT_TRUE(std::holds_alternative<world::Scenario>(r));
  return std::get<world::Scenario>(r).world;
}

TEST(InverseKinematics, ForkliftReachesAGraspPoseExactly) {
  const world::World w = load("forklifts-blocked");
  const world::Robot& r = w.robots[0];
  const int forks = r.link_index("forks");
  // A pose the forks reach at (1, -1, 0.5 rad, lift 0.3): IK from elsewhere finds it again.
  const world::Config truth{1.0, -1.0, 0.5, 0.3};
  const world::Pose target = world::forward_kinematics(r, truth)[forks];
  const auto q = solve_ik(r, forks, target, {-2.0, 1.0, -1.0, 1.0});
  ASSERT_TRUE(q.has_value());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR((*q)[i], truth[i], 1e-6) << i;
  // A tilted pose is out of a planar forklift's reach: no solution, not a wrong one.
  world::Pose tilted = target;
  tilted.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  EXPECT_FALSE(solve_ik(r, forks, tilted, {-2.0, 1.0, -1.0, 1.0}).has_value());
  // Out of the lift's range (1.3 m): none either.
  world::Pose high = target;
  high.pretranslate(Eigen::Vector3d(0, 0, 2.0));
  EXPECT_FALSE(solve_ik(r, forks, high, truth).has_value());
}

TEST(GraspPlacementSampler, SamplesHoldTheObjectWhereItRests) {
  const world::World w = load("forklifts-blocked");
  const collision::CollisionModel model(w);
  const collision::Checker checker(model);
  const int box = w.object_index("flat-box");
  GraspPlacementSampler sampler(checker, 0, box, 1);
  const auto others = collision::initial_objects(w);
  int found = 0;
  for (int i = 0; i < 20; ++i) {
    const auto gp = sampler.sample(others, 200);
    if (!gp) continue;
    ++found;
    // The grasp puts the object exactly at the placement pose.
    const world::Grasp& g = w.grasps[gp->grasp];
    const world::Pose held = world::forward_kinematics(w.robots[0], gp->q)[g.link] * g.at(gp->t);
    EXPECT_LT((held.matrix() - gp->object_pose.matrix()).norm(), 1e-5);
    EXPECT_EQ(w.resting_placement(box, gp->object_pose, {}) >= 0, true);
    EXPECT_TRUE(world::check_bounds(w.robots[0], gp->q).empty());
  }
  EXPECT_GE(found, 15) << "grasp ∩ placement samples found: " << found;
  // Same seed, same samples.
  GraspPlacementSampler a(checker, 0, box, 7), b(checker, 0, box, 7);
  const auto x = a.sample(others, 200), y = b.sample(others, 200);
  ASSERT_TRUE(x && y);
  EXPECT_EQ(x->q, y->q);
}

TEST(GraspPlacementSampler, HanoiDiscsOnEveryPeg) {
  const world::World w = load("hanoi-p0");
  const collision::CollisionModel model(w);
  const collision::Checker checker(model);
  // disc-3 alone (the others out of the way): it can be taken from each peg.
  GraspPlacementSampler sampler(checker, 0, w.object_index("disc-3"), 3);
  std::set<int> supports;
  for (int i = 0; i < 60; ++i)
    if (const auto gp = sampler.sample({}, 100))
      supports.insert(w.placements[gp->placement].support);
  for (const char* peg : {"peg-1", "peg-2", "peg-3"})
    EXPECT_TRUE(supports.count(w.support_index(peg))) << peg;
}

TEST(RoadmapDensify, StepsAtMostTheResolutionAndKeepsWaypoints) {
  const world::World w = load("forklifts-blocked");
  const collision::CollisionModel model(w);
  const collision::Checker checker(model);
  Roadmap rm(checker, world::Composition{0, {}}, RoadType::Transit, Params{});
  const std::vector<world::Config> path{{-3, 0, 0, 0}, {-3, 1, 0.5, 0.2}, {-2, 1, 0.5, 0.2}};
  const auto dense = rm.densify(path, 0.05);
  ASSERT_GE(dense.size(), 3u);
  EXPECT_EQ(dense.front(), path.front());
  EXPECT_EQ(dense.back(), path.back());
  std::size_t kept = 0;
  for (const auto& q : dense) kept += std::count(path.begin(), path.end(), q);
  EXPECT_EQ(kept, path.size());
  double total = 0;
  for (std::size_t i = 0; i + 1 < dense.size(); ++i) {
    const double d = rm.distance(dense[i], dense[i + 1]);
    EXPECT_LE(d, 0.05 + 1e-9) << i;
    total += d;
  }
  // Straight interpolation: the resampled length is the original one.
  EXPECT_NEAR(total, rm.distance(path[0], path[1]) + rm.distance(path[1], path[2]), 1e-9);
  EXPECT_EQ(rm.densify({}, 0.05).size(), 0u);
}

}  // namespace
}  // namespace asymov::roadmap
