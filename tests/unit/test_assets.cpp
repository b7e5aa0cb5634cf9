// The paper's worlds under assets/scenarios: the clearances that make the geometry, not a
// symbolic fact, decide (issue "World model ..." §6; assets/README.md "How the clearances
// were checked").
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "collision/collision.hpp"
#include "world/composition.hpp"
#include "world/kinematics.hpp"
#include "world/scenario.hpp"

namespace asymov {
namespace {

using collision::Checker;
using collision::CollisionModel;
using collision::ObjectAt;
using collision::Query;
using world::Config;
using world::Pose;
using world::World;

constexpr double kPi = 3.14159265358979323846;

World load(const std::string& name) {
  world::MeshCache meshes;
  auto r = world::load_scenario(
      std::string(ASYMOV_SOURCE_DIR) + "/assets/scenarios/" + name + "/scenario.yaml", meshes);
  if (auto* d = std::get_if<world::Diagnostics>(&r)) {
    std::string all;
    for (const auto& x : *d) all += x.str() + "\n";
    ADD_FAILURE() << all;
    return {};
  }
  return std::get<world::Scenario>(r).world;
}

/// The forklift configuration (θ given) that holds `object` at world pose `p` with grasp g.
Config holding(const World& w, int robot, const Pose& p, const world::Grasp& g, double t,
               double theta) {
  const world::Robot& r = w.robots[robot];
  const world::Joint& lift = r.joints.at(0);
  // The object turned with the forklift (the boxes and discs are symmetric under a half turn),
  // forks pose F = p * G(t)^-1, and F = B * lift.origin * Tz(h), B = (x, y, θ) on the floor.
  Pose turned = p;
  turned.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
  const Pose f = turned * g.at(t).inverse();
  const double h = f.translation().z() - lift.origin.translation().z();
  Pose tz = Pose::Identity();
  tz.translate(h * lift.axis);
  const Pose b = f * (lift.origin * tz).inverse();
  EXPECT_NEAR(std::atan2(b.linear()(1, 0), b.linear()(0, 0)), std::remainder(theta, 2 * kPi), 1e-9);
  return {b.translation().x(), b.translation().y(), theta, h};
}

int grasp_of(const World& w, const std::string& object, int robot) {
  for (int i = 0; i < static_cast<int>(w.grasps.size()); ++i)
    if (w.grasps[i].robot == robot && w.objects[w.grasps[i].object].name == object) return i;
  return -1;
}

std::vector<ObjectAt> all_but(const World& w, const std::string& skip) {
  std::vector<ObjectAt> out;
  for (const ObjectAt& o : collision::initial_objects(w))
    if (w.objects[o.object].name != skip) out.push_back(o);
  return out;
}

class Forklifts : public ::testing::TestWithParam<const char*> {};

TEST_P(Forklifts, PassageAdmitsOneForkliftOnlyWhenClear) {
  const World w = load(GetParam());
  ASSERT_EQ(w.robots.size(), 2u);
  const CollisionModel model(w);
  const Checker checker(model);
  const std::string blocker = std::string(GetParam()) == "forklifts-blocked" ? "big-box" : "door";
  // forklift-1 alone, straight through the passage (its centre line is y = -2.35).
  Query q = collision::query_for(0, {});
  const Config a{-3.0, -2.35, 0, 0}, b{3.0, -2.35, 0, 0};
  q.objects = collision::initial_objects(w);  // blocker in place
  const auto blocked = checker.motion_valid(q, a, b);
  EXPECT_FALSE(blocked.valid);
  EXPECT_EQ(w.objects[blocked.report.b.index].name, blocker) << blocked.report.describe(w);
  q.objects = all_but(w, blocker);
  EXPECT_TRUE(checker.motion_valid(q, a, b).valid);
  // 0.15 m to spare on each side: 0.1 m off the centre line still passes, 0.2 m does not.
  EXPECT_TRUE(checker.motion_valid(q, {-3.0, -2.25, 0, 0}, {3.0, -2.25, 0, 0}).valid);
  EXPECT_FALSE(checker.motion_valid(q, {-3.0, -2.15, 0, 0}, {3.0, -2.15, 0, 0}).valid);
  // Turned 90 degrees it is 2.14 m long: it cannot stand in the passage.
  q.q = {0, -2.35, kPi / 2, 0};
  EXPECT_FALSE(checker.valid(q));
}

TEST_P(Forklifts, WindowPassesTheFlatBoxButNoForklift) {
  const World w = load(GetParam());
  const CollisionModel model(w);
  const Checker checker(model);
  // No forklift passes the window (y = 1.4), at any lift height, even with nothing else around.
  Query q = collision::query_for(0, {});
  for (double h : {0.0, 0.4, 0.8, 1.2})
    EXPECT_FALSE(checker.motion_valid(q, {-3.0, 1.4, 0, h}, {3.0, 1.4, 0, h}).valid) << h;
  // The flat-box slides through it on its own: from one side to the other at sill height + 1 cm.
  const int box = w.object_index("flat-box");
  ASSERT_GE(box, 0);
  const std::vector<ObjectAt> none;
  for (double x = -1.0; x <= 1.0; x += 0.01) {
    Pose p = Pose::Identity();
    p.translate(Eigen::Vector3d(x, 1.4, 0.81));
    ASSERT_TRUE(checker.object_valid({box, p, -1}, none)) << x;
  }
  // Wider than the box: 0.1 m to each side. 0.11 m off centre it hits the window's side.
  Pose off = Pose::Identity();
  off.translate(Eigen::Vector3d(0, 1.4 + 0.11, 0.81));
  EXPECT_FALSE(checker.object_valid({box, off, -1}, none));
  // Resting on the sill (the window support) is a contact, not a collision; sunk 2 cm it is.
  const int window = w.support_index("window");
  ASSERT_GE(window, 0);
  int placement = -1;
  for (int i = 0; i < static_cast<int>(w.placements.size()); ++i)
    if (w.placements[i].object == box && w.placements[i].support == window) placement = i;
  ASSERT_GE(placement, 0);
  const Pose on_sill = w.placement_pose(w.placements[placement], 0, 0, 0, {});
  EXPECT_TRUE(checker.object_valid({box, on_sill, window}, none));
  Pose sunk = on_sill;
  sunk.pretranslate(Eigen::Vector3d(0, 0, -0.02));
  EXPECT_FALSE(checker.object_valid({box, sunk, window}, none));
}

TEST_P(Forklifts, HandOverThroughTheWindow) {
  const World w = load(GetParam());
  const CollisionModel model(w);
  const Checker checker(model);
  const int box = w.object_index("flat-box");
  const int window = w.support_index("window");
  const Pose on_sill = w.placement_pose(w.placements[0], 0, 0, 0, {});  // unused rotation
  (void)on_sill;
  Pose sill = w.supports[window].frame;  // box frame = its bottom centre, on the sill
  for (int robot : {0, 1}) {
    const int g = grasp_of(w, "flat-box", robot);
    ASSERT_GE(g, 0);
    const double theta = robot == 0 ? 0 : kPi;  // forklift-1 from the west, -2 from the east
    Pose lifted = sill;
    lifted.pretranslate(Eigen::Vector3d(0, 0, 0.003));
    Query q = collision::query_for(robot, holding(w, robot, lifted, w.grasps[g], 0.44, theta));
    q.composition.grasp(w, g, 0.44);
    q.objects = all_but(w, "flat-box");
    collision::CollisionReport rep;
    EXPECT_TRUE(checker.valid(q, &rep)) << w.robots[robot].name << ": " << rep.describe(w);
    // Exactly on the sill: a contact between the carried box and the wall, allowed when the
    // query says the box is being put down there.
    q.q = holding(w, robot, sill, w.grasps[g], 0.44, theta);
    q.contacts.push_back({{world::BodyRef::Kind::Static, w.supports[window].body, -1},
                          {world::BodyRef::Kind::Object, box, -1}});
    EXPECT_TRUE(checker.valid(q, &rep)) << rep.describe(w);
    // Pushed 0.4 m further in, the mast would have to pass the wall: it cannot.
    q.q[0] += robot == 0 ? 0.4 : -0.4;
    EXPECT_FALSE(checker.valid(q, &rep))
        << q.q[0] << " " << q.q[1] << " " << q.q[2] << " " << q.q[3];
  }
}

INSTANTIATE_TEST_SUITE_P(Paper, Forklifts,
                         ::testing::Values("forklifts-blocked", "forklifts-door"));

TEST(ForkliftsDoor, OpenDoorFreesThePassage) {
  const World w = load("forklifts-door");
  const CollisionModel model(w);
  const Checker checker(model);
  const int door = w.object_index("door");
  const int open = w.support_index("door-open");
  int pl = -1;
  for (int i = 0; i < static_cast<int>(w.placements.size()); ++i)
    if (w.placements[i].object == door && w.placements[i].support == open) pl = i;
  ASSERT_GE(pl, 0);
  std::vector<ObjectAt> objects = all_but(w, "door");
  objects.push_back({door, w.placement_pose(w.placements[pl], 0, 0, 0, {}), open});
  EXPECT_TRUE(checker.object_valid(objects.back(), all_but(w, "door")));
  Query q = collision::query_for(0, {});
  q.objects = objects;
  EXPECT_TRUE(checker.motion_valid(q, {-3.0, -2.35, 0, 0}, {3.0, -2.35, 0, 0}).valid);
  // The zones are where a forklift can stand.
  for (const char* z : {"key-position", "door-position"}) {
    const int zi = w.zone_index(z);
    ASSERT_GE(zi, 0) << z;
    const Eigen::Vector3d c = w.zones[zi].frame.translation();
    for (double theta : {0.0, kPi}) {  // facing the wall or facing back
      q.q = {c.x(), c.y(), theta, 0};
      collision::CollisionReport rep;
      EXPECT_TRUE(checker.valid(q, &rep)) << z << " " << theta << ": " << rep.describe(w);
    }
  }
}

class Hanoi : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(Hanoi, DiscsStackAndEachIsCarriedFromEveryPeg) {
  const auto [name, discs] = GetParam();
  const World w = load(name);
  ASSERT_EQ(static_cast<int>(w.objects.size()), discs);
  const CollisionModel model(w);
  const Checker checker(model);
  // Radii strictly grow with the disc number; each disc carries a support.
  double last = 0;
  for (int i = 0; i < discs; ++i) {
    const auto& cyl = std::get<world::Cylinder>(w.objects[i].collision[0].shape);
    EXPECT_GT(cyl.radius, last);
    last = cyl.radius;
    const int top = w.support_index("disc-" + std::to_string(i + 1) + "-top");
    ASSERT_GE(top, 0);
    EXPECT_EQ(w.supports[top].object, i);
  }
  // Initially stacked on peg-1, each resting on the next larger disc (the largest on the peg).
  const auto init = collision::initial_objects(w);
  for (int i = 0; i < discs; ++i) {
    const std::string below =
        i + 1 < discs ? "disc-" + std::to_string(i + 2) + "-top" : std::string("peg-1");
    ASSERT_GE(init[i].support, 0) << i;
    EXPECT_EQ(w.supports[init[i].support].name, below);
  }
  // Every disc alone on every peg, carried there by every forklift, from its own side.
  for (int robot = 0; robot < static_cast<int>(w.robots.size()); ++robot)
    for (int d = 0; d < discs; ++d)
      for (int peg = 1; peg <= 3; ++peg) {
        const int g = grasp_of(w, "disc-" + std::to_string(d + 1), robot);
        ASSERT_GE(g, 0);
        Pose p = w.supports[w.support_index("peg-" + std::to_string(peg))].frame;
        p.pretranslate(Eigen::Vector3d(0, 0, 0.003));
        const double lo = w.grasps[g].lower;
        Query q =
            collision::query_for(robot, holding(w, robot, p, w.grasps[g], lo, robot ? kPi : 0));
        q.composition.grasp(w, g, lo);
        collision::CollisionReport rep;
        EXPECT_TRUE(checker.valid(q, &rep)) << w.robots[robot].name << " disc-" << d + 1 << " peg-"
                                            << peg << ": " << rep.describe(w);
      }
  // The top disc lifted off the stack by forklift-1: held far enough out on the tines (the
  // largest radius + 0.06) that the discs below clear the mast; held closer in, they do not.
  const int g = grasp_of(w, "disc-1", 0);
  const double t = last + 0.06;
  Pose p = w.objects[0].initial;
  p.pretranslate(Eigen::Vector3d(0, 0, 0.05));
  Query q = collision::query_for(0, holding(w, 0, p, w.grasps[g], t, 0));
  q.composition.grasp(w, g, t);
  q.objects = all_but(w, "disc-1");
  collision::CollisionReport rep;
  EXPECT_TRUE(checker.valid(q, &rep)) << rep.describe(w);
  Query close = collision::query_for(0, holding(w, 0, p, w.grasps[g], w.grasps[g].lower, 0));
  close.composition.grasp(w, g, w.grasps[g].lower);
  close.objects = q.objects;
  EXPECT_FALSE(checker.valid(close, &rep));
  EXPECT_EQ(rep.a.kind, world::BodyRef::Kind::Link) << rep.describe(w);
  // Put down 5 cm into the disc below, it collides.
  p.pretranslate(Eigen::Vector3d(0, 0, -0.1));
  q.q = holding(w, 0, p, w.grasps[g], t, 0);
  EXPECT_FALSE(checker.valid(q));
}

INSTANTIATE_TEST_SUITE_P(Thesis, Hanoi,
                         ::testing::Values(std::pair{"hanoi-p0", 3}, std::pair{"hanoi-p0bis", 4}));

}  // namespace
}  // namespace asymov
