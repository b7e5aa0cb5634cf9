// The world model without files: kinematics (forward kinematics, configuration arithmetic,
// the swept-distance bound), compositions (objects carried by links and stacked on each
// other), supports and placements, and the summary totals. Every expected value is worked
// out by hand in the comments next to it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "world/composition.hpp"
#include "world/kinematics.hpp"
#include "world/pose_product.hpp"
#include "world/world.hpp"

namespace asymov::world {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = 1e-12;

Pose translation(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

Pose rot(double angle, const Eigen::Vector3d& axis) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return p;
}

Geom box_geom(double x, double y, double z, const Pose& origin = Pose::Identity()) {
  Geom g;
  g.shape = Box{{x, y, z}};
  g.origin = origin;
  return g;
}

void expect_pose_near(const Pose& actual, const Pose& expected, double tol = 1e-12) {
  EXPECT_LT((actual.translation() - expected.translation()).norm(), tol)
      << "translation\n"
      << actual.translation().transpose() << "\nexpected\n"
      << expected.translation().transpose();
  EXPECT_LT((actual.linear() - expected.linear()).norm(), tol) << "rotation\n"
                                                               << actual.linear() << "\nexpected\n"
                                                               << expected.linear();
}

// A planar base "base" (box 1 x 0.6 x 0.2), a prismatic lift along z at (0.5, 0, 0.2) with
// limits [0, 0.5], a shoulder about z at (0, 0, 0.3) on the lift, an elbow about y at
// (1, 0, 0) on the upper arm, and a fixed tool frame at (0.5, 0, 0) on the forearm.
// Configuration: x y θ lift shoulder elbow (6 coordinates).
Robot chain_robot() {
  Robot r;
  r.name = "chain";
  r.base = BaseType::Planar;
  r.position_min = {-5, -4, 0};
  r.position_max = {5, 4, 0};
  Link base{"base", {box_geom(1, 0.6, 0.2)}, {}};
  Link lift{"lift", {box_geom(0.2, 0.2, 0.4, translation(0, 0, 0.2))}, {}};
  Link arm1{"arm1", {box_geom(1, 0.1, 0.1, translation(0.5, 0, 0))}, {}};
  Link arm2{"arm2", {box_geom(0.5, 0.1, 0.1, translation(0.25, 0, 0))}, {}};
  Link tool{"tool", {}, {}};
  Geom ball;
  ball.shape = Sphere{0.05};
  tool.collision.push_back(ball);
  r.links = {base, lift, arm1, arm2, tool};
  Joint j_lift{"lift", JointType::Prismatic, 0, 1, translation(0.5, 0, 0.2), {0, 0, 1}, 0, 0.5};
  Joint j_sh{"shoulder", JointType::Revolute, 1, 2, translation(0, 0, 0.3), {0, 0, 1}, -kPi, kPi};
  Joint j_el{"elbow", JointType::Revolute, 2, 3, translation(1, 0, 0), {0, 1, 0}, -2, 2};
  Joint j_tool{"tool", JointType::Fixed, 3, 4, translation(0.5, 0, 0), {0, 0, 1}, 0, 0};
  r.joints = {j_lift, j_sh, j_el, j_tool};
  return r;
}

Robot free_robot() {
  Robot r;
  r.name = "flyer";
  r.base = BaseType::Free;
  r.position_min = {-1, -2, -3};
  r.position_max = {1, 2, 3};
  r.links = {Link{"body", {box_geom(0.4, 0.2, 0.1)}, {}}};
  return r;
}

// ------------------------------------------------------------------------------ basics
TEST(Kinematics, DofAndMovableJoints) {
  const Robot r = chain_robot();
  EXPECT_EQ(r.dof(), 6);  // 3 planar + lift + shoulder + elbow; the tool joint is fixed
  EXPECT_EQ(r.movable_joints(), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(r.link_index("arm2"), 3);
  EXPECT_EQ(r.link_index("nope"), -1);
  EXPECT_EQ(base_coords(BaseType::Fixed), 0);
  EXPECT_EQ(base_coords(BaseType::Planar), 3);
  EXPECT_EQ(base_coords(BaseType::Free), 7);
  EXPECT_EQ(free_robot().dof(), 7);
}

TEST(Kinematics, ForwardKinematicsOfTheChain) {
  const Robot r = chain_robot();
  // x = 1, y = 2, θ = π/2, lift = 0.4, shoulder = π/2, elbow = -π/2.
  const Config q{1, 2, kPi / 2, 0.4, kPi / 2, -kPi / 2};
  const std::vector<Pose> p = forward_kinematics(r, q);
  ASSERT_EQ(p.size(), 5u);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ(), y = Eigen::Vector3d::UnitY();
  // base: (1, 2, 0), Rz(π/2).
  expect_pose_near(p[0], translation(1, 2, 0) * rot(kPi / 2, z));
  // lift: base * (0.5, 0, 0.2 + 0.4); Rz(π/2) maps (0.5, 0, 0.6) to (0, 0.5, 0.6).
  expect_pose_near(p[1], translation(1, 2.5, 0.6) * rot(kPi / 2, z));
  // upper arm: 0.3 above the lift, turned a further π/2: Rz(π).
  expect_pose_near(p[2], translation(1, 2.5, 0.9) * rot(kPi, z));
  // forearm: (1, 0, 0) in the upper arm's frame is (-1, 0, 0) in the world; then Ry(-π/2).
  expect_pose_near(p[3], translation(0, 2.5, 0.9) * rot(kPi, z) * rot(-kPi / 2, y));
  // tool: Ry(-π/2) maps (0.5, 0, 0) to (0, 0, 0.5); Rz(π) keeps it.
  expect_pose_near(p[4], translation(0, 2.5, 1.4) * rot(kPi, z) * rot(-kPi / 2, y));
  EXPECT_NEAR(p[4].translation().z(), 1.4, kEps);

  // The output-parameter overload resizes and gives the same answer.
  std::vector<Pose> again(2, translation(9, 9, 9));
  forward_kinematics(r, q, again);
  ASSERT_EQ(again.size(), 5u);
  for (int i = 0; i < 5; ++i) expect_pose_near(again[i], p[i]);
}

TEST(Kinematics, ForwardKinematicsAtZero) {
  const Robot r = chain_robot();
  const std::vector<Pose> p = forward_kinematics(r, Config(6, 0.0));
  EXPECT_NEAR((p[1].translation() - Eigen::Vector3d(0.5, 0, 0.2)).norm(), 0, kEps);
  EXPECT_NEAR((p[2].translation() - Eigen::Vector3d(0.5, 0, 0.5)).norm(), 0, kEps);
  EXPECT_NEAR((p[3].translation() - Eigen::Vector3d(1.5, 0, 0.5)).norm(), 0, kEps);
  EXPECT_NEAR((p[4].translation() - Eigen::Vector3d(2.0, 0, 0.5)).norm(), 0, kEps);
  for (const Pose& x : p) EXPECT_LT((x.linear() - Eigen::Matrix3d::Identity()).norm(), kEps);
}

TEST(Kinematics, BasePoseFixed) {
  Robot r = chain_robot();
  r.base = BaseType::Fixed;
  r.base_origin = translation(3, -1, 0.5) * rot(0.3, Eigen::Vector3d(1, 1, 0));
  // No base coordinates: the base sits at base_origin whatever follows.
  expect_pose_near(base_pose(r, Config{0.1, 0.2, 0.3}), r.base_origin);
  EXPECT_EQ(r.dof(), 3);
  const std::vector<Pose> p = forward_kinematics(r, Config{0.25, 0, 0});
  expect_pose_near(p[1], r.base_origin * translation(0.5, 0, 0.45));
}

TEST(Kinematics, BasePosePlanar) {
  Robot r = chain_robot();
  expect_pose_near(base_pose(r, Config{1, 2, kPi, 0, 0, 0}),
                   translation(1, 2, 0) * rot(kPi, Eigen::Vector3d::UnitZ()));
  // A raised plane: x, y, θ are taken in base_origin's frame.
  r.base_origin = translation(0, 0, 0.25);
  expect_pose_near(base_pose(r, Config{1, 2, kPi, 0, 0, 0}),
                   translation(1, 2, 0.25) * rot(kPi, Eigen::Vector3d::UnitZ()));
  // A vertical plane, base_origin = Rx(π/2): the plane's y is the world's z, so
  // (x, y) = (1, 2) lands at (1, 0, 2), and θ turns about the world's -y.
  r.base_origin = rot(kPi / 2, Eigen::Vector3d::UnitX());
  const Pose p = base_pose(r, Config{1, 2, 0.5, 0, 0, 0});
  EXPECT_NEAR((p.translation() - Eigen::Vector3d(1, 0, 2)).norm(), 0, kEps);
  expect_pose_near(p, translation(1, 0, 2) * rot(kPi / 2, Eigen::Vector3d::UnitX()) *
                          rot(0.5, Eigen::Vector3d::UnitZ()));
}

TEST(Kinematics, BasePosePlanarAtTheIdentityIsTheGeneralProductBitForBit) {
  // base_pose spells out the planar base on an identity base_origin (it runs at every motion
  // sample): bit for bit what translate() and rotate() of the identity give, over random and
  // special coordinates (signed zeros, multiples of π, huge and tiny angles).
  const Robot r = chain_robot();
  ASSERT_TRUE(r.base_origin.matrix() == Pose::Identity().matrix());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-6, 6), wide(-1e6, 1e6);
  const double special[] = {0.0,    -0.0,    kPi,    -kPi,  kPi / 2, -kPi / 2, 2 * kPi,
                            1e-300, -1e-300, 5e-324, 1e300, 1e16,    -3.0,     0.5};
  std::vector<Config> qs;
  for (double x : special)
    for (double t : special) qs.push_back({x, -x, t, 0, 0, 0});
  for (int i = 0; i < 20000; ++i)
    qs.push_back({u(rng), u(rng), i % 5 ? u(rng) : wide(rng), 0, 0, 0});
  int differ = 0;
  for (const Config& q : qs) {
    Pose general = Pose::Identity();
    general.translate(Eigen::Vector3d(q[0], q[1], 0));
    general.rotate(Eigen::AngleAxisd(q[2], Eigen::Vector3d::UnitZ()));
    const Pose fast = base_pose(r, q);
    differ += std::memcmp(general.matrix().data(), fast.matrix().data(), sizeof(double) * 16) != 0;
  }
  EXPECT_EQ(differ, 0);
}

TEST(Kinematics, BasePositionIsBasePosesTranslationBitForBit) {
  // base_position() skips the rotation of the planar base at the identity origin; every base
  // gives base_pose()'s translation, the same three doubles.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-6, 6);
  Robot planar = chain_robot(), turned = chain_robot();
  turned.base_origin = rot(kPi / 3, Eigen::Vector3d::UnitX()) * translation(0.5, -1, 2);
  const Robot free = free_robot();
  int differ = 0;
  for (int i = 0; i < 5000; ++i) {
    const Config q{i % 7 ? u(rng) : -0.0, u(rng), u(rng), 0, 0, 0};
    for (const Robot* r : {&planar, &turned}) {
      const Eigen::Vector3d a = base_position(*r, q), b = base_pose(*r, q).translation();
      differ += std::memcmp(a.data(), b.data(), sizeof(double) * 3) != 0;
    }
    const Config f{u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
    const Eigen::Vector3d a = base_position(free, f), b = base_pose(free, f).translation();
    differ += std::memcmp(a.data(), b.data(), sizeof(double) * 3) != 0;
  }
  EXPECT_EQ(differ, 0);
}

TEST(Kinematics, AddBoundsIsTheHullOfTheBoxCorners) {
  // add_bounds() takes a box's extent along each axis from the absolute rotation: the hull of
  // its eight transformed corners, up to rounding, whatever the turn.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3, 3), size(0.01, 2);
  for (int i = 0; i < 2000; ++i) {
    Geom g;
    g.shape = Box{Eigen::Vector3d(size(rng), size(rng), size(rng))};
    g.origin = translation(u(rng), u(rng), u(rng)) *
               rot(u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng) + 1e-3).normalized());
    const Pose at = translation(u(rng), u(rng), u(rng)) * rot(u(rng), Eigen::Vector3d::UnitZ());
    Eigen::AlignedBox3d box;
    add_bounds({g}, at, box);
    const Pose p = at * g.origin;
    const Eigen::Vector3d half = 0.5 * std::get<Box>(g.shape).size;
    Eigen::AlignedBox3d hull;
    for (int k = 0; k < 8; ++k)
      hull.extend(p * Eigen::Vector3d(k & 1 ? half.x() : -half.x(), k & 2 ? half.y() : -half.y(),
                                      k & 4 ? half.z() : -half.z()));
    ASSERT_LT((box.min() - hull.min()).cwiseAbs().maxCoeff(), 1e-12) << i;
    ASSERT_LT((box.max() - hull.max()).cwiseAbs().maxCoeff(), 1e-12) << i;
  }
}

TEST(Kinematics, PoseProductIsEigensBitForBit) {
  // pose_product(a, b) spells out Eigen's a * b for the kinematic loops: the same 16 doubles
  // over random rigid poses (turned about any axis, or not at all, translated or not).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-5, 5), ang(-4, 4);
  auto random_pose = [&](int i) {
    Pose p = Pose::Identity();
    if (i % 5 != 0) p.translate(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    if (i % 3 == 1) p.rotate(Eigen::AngleAxisd(ang(rng), Eigen::Vector3d::UnitZ()));
    if (i % 3 == 2)
      p.rotate(Eigen::AngleAxisd(ang(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()));
    return p;
  };
  int differ = 0;
  for (int i = 0; i < 50000; ++i) {
    const Pose a = random_pose(i), b = random_pose(i / 7);
    const Pose eigen = a * b, ours = pose_product(a, b);
    differ += std::memcmp(eigen.matrix().data(), ours.matrix().data(), sizeof(double) * 16) != 0;
  }
  EXPECT_EQ(differ, 0);
}

TEST(Kinematics, BasePoseFree) {
  const Robot r = free_robot();
  const double s = std::sqrt(0.5);
  // Quaternion stored x y z w: (s, 0, 0, s) is Rx(π/2).
  expect_pose_near(base_pose(r, Config{1, 2, 3, s, 0, 0, s}),
                   translation(1, 2, 3) * rot(kPi / 2, Eigen::Vector3d::UnitX()));
  // A quaternion of length 2 is normalised: (0, 0, 2, 0) is Rz(π).
  expect_pose_near(base_pose(r, Config{0, 0, 0, 0, 0, 2, 0}), rot(kPi, Eigen::Vector3d::UnitZ()));
}

TEST(Kinematics, HomeConfig) {
  Robot r = chain_robot();
  r.position_min = {1, -2, 0};
  r.position_max = {3, -1, 0};
  r.joints[0].lower = 0.1;  // lift [0.1, 0.5]: 0 clamps to 0.1
  r.joints[2].lower = 0.2;  // elbow [0.2, 2]: 0 clamps to 0.2
  // x clamps to 1, y to -1, θ = 0, shoulder [-π, π] keeps 0.
  EXPECT_EQ(home_config(r), (Config{1, -1, 0, 0.1, 0, 0.2}));
  EXPECT_EQ(home_config(free_robot()), (Config{0, 0, 0, 0, 0, 0, 1}));
  Robot f = free_robot();
  f.position_min = {0.5, -2, -3};
  EXPECT_EQ(home_config(f), (Config{0.5, 0, 0, 0, 0, 0, 1}));
  r.base = BaseType::Fixed;
  EXPECT_EQ(home_config(r), (Config{0.1, 0, 0.2}));
  for (const Robot& x : {r, f, chain_robot()}) EXPECT_EQ(check_bounds(x, home_config(x)), "");
}

TEST(Kinematics, CheckBounds) {
  const Robot r = chain_robot();
  EXPECT_EQ(check_bounds(r, Config{0, 0, 0, 0, 0, 0}), "");
  // At the bounds, and θ far outside (-π, π]: θ is unbounded.
  EXPECT_EQ(check_bounds(r, Config{5, -4, 100, 0.5, kPi, -2}), "");
  // Within the 1e-9 tolerance.
  EXPECT_EQ(check_bounds(r, Config{5 + 1e-10, 0, 0, 0.5 + 1e-10, 0, 0}), "");

  EXPECT_EQ(check_bounds(r, Config{0, 0, 0, 0, 0}),
            "robot 'chain' has 6 configuration coordinates, got 5");
  EXPECT_EQ(check_bounds(r, Config(7, 0.0)),
            "robot 'chain' has 6 configuration coordinates, got 7");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_bounds(r, Config{0, 0, 0, nan, 0, 0}),
            "coordinate 3 of robot 'chain' is not a finite number");
  EXPECT_EQ(check_bounds(r, Config{0, 0, inf, 0, 0, 0}),
            "coordinate 2 of robot 'chain' is not a finite number");
  EXPECT_EQ(check_bounds(r, Config{6, 0, 0, 0, 0, 0}),
            "base x = 6 of robot 'chain' is outside its bounds [-5, 5]");
  EXPECT_EQ(check_bounds(r, Config{0, -4.5, 0, 0, 0, 0}),
            "base y = -4.5 of robot 'chain' is outside its bounds [-4, 4]");
  EXPECT_EQ(check_bounds(r, Config{0, 0, 0, 0.6, 0, 0}),
            "joint 'lift' of robot 'chain' = 0.6 is outside its limits [0, 0.5]");
  EXPECT_EQ(check_bounds(r, Config{0, 0, 0, 0, 0, -2.5}),
            "joint 'elbow' of robot 'chain' = -2.5 is outside its limits [-2, 2]");

  // Reversed limits (which the loaders refuse) admit no value at all.
  Robot rev = r;
  rev.joints[0].lower = 0.5;
  rev.joints[0].upper = 0.1;
  for (double v : {0.0, 0.1, 0.3, 0.5})
    EXPECT_NE(check_bounds(rev, Config{0, 0, 0, v, 0, 0}), "") << v;

  const Robot f = free_robot();
  EXPECT_EQ(check_bounds(f, Config{1, 2, 3, 0, 0, 0, 1}), "");
  EXPECT_EQ(check_bounds(f, Config{0, 0, 3.5, 0, 0, 0, 1}),
            "base z = 3.5 of robot 'flyer' is outside its bounds [-3, 3]");
  EXPECT_EQ(check_bounds(f, Config{0, 0, 0, 0, 0, 0, 1.001}),
            "base orientation of robot 'flyer' is not a unit quaternion");
  EXPECT_EQ(check_bounds(f, Config{0, 0, 0, 0, 0, 0, 0}),
            "base orientation of robot 'flyer' is not a unit quaternion");
  EXPECT_EQ(check_bounds(f, Config{0, 0, 0, 0, 0, 0, 1 + 5e-7}), "");
}

TEST(Kinematics, NormalizeWrapsThetaAndQuaternion) {
  const Robot r = chain_robot();
  auto theta = [&](double t) {
    Config q{0.5, -0.5, t, 0.2, 4.0, 1.0};
    normalize(r, q);
    // Nothing but θ changes (the shoulder's 4 rad stays: joints are bounded, not wrapped).
    EXPECT_EQ(q[0], 0.5);
    EXPECT_EQ(q[1], -0.5);
    EXPECT_EQ(q[3], 0.2);
    EXPECT_EQ(q[4], 4.0);
    EXPECT_EQ(q[5], 1.0);
    return q[2];
  };
  EXPECT_NEAR(theta(1.5 * kPi), -0.5 * kPi, kEps);
  EXPECT_NEAR(theta(-1.5 * kPi), 0.5 * kPi, kEps);
  EXPECT_NEAR(theta(2.5 * kPi), 0.5 * kPi, kEps);
  EXPECT_NEAR(theta(0.25), 0.25, kEps);
  EXPECT_NEAR(theta(-0.25), -0.25, kEps);
  // The interval is (-π, π]: -π maps to π, π stays.
  EXPECT_NEAR(theta(kPi), kPi, kEps);
  EXPECT_NEAR(theta(-kPi), kPi, kEps);

  const Robot f = free_robot();
  Config q{0.1, 0.2, 0.3, 0, 0, 2, 2};
  normalize(f, q);
  const double s = std::sqrt(0.5);
  EXPECT_EQ(q[0], 0.1);
  EXPECT_EQ(q[1], 0.2);
  EXPECT_EQ(q[2], 0.3);
  EXPECT_NEAR(q[3], 0, kEps);
  EXPECT_NEAR(q[4], 0, kEps);
  EXPECT_NEAR(q[5], s, kEps);
  EXPECT_NEAR(q[6], s, kEps);
  EXPECT_EQ(check_bounds(f, q), "");
}

TEST(Kinematics, InterpolatePlanarTakesTheShortWayRound) {
  const Robot r = chain_robot();
  // θ from 3 to -3: the short way crosses π, a turn of 2π - 6 ≈ 0.283 (not -6).
  const Config a{0, 0, 3, 0, 0, -1}, b{2, -4, -3, 0.5, 1, 1};
  const Config q0 = interpolate(r, a, b, 0), q1 = interpolate(r, a, b, 1);
  EXPECT_NEAR(q0[2], 3, kEps);
  EXPECT_NEAR(q1[2], -3, kEps);
  const Config q = interpolate(r, a, b, 0.25);
  EXPECT_NEAR(q[0], 0.5, kEps);
  EXPECT_NEAR(q[1], -1, kEps);
  EXPECT_NEAR(q[2], 3 + 0.25 * (2 * kPi - 6), kEps);  // 3.0708
  EXPECT_NEAR(q[3], 0.125, kEps);
  EXPECT_NEAR(q[4], 0.25, kEps);
  EXPECT_NEAR(q[5], -0.5, kEps);
  // Past π it comes back wrapped: 3 + 0.75 * 0.283 - 2π = -1.5 - π/2 ≈ -3.0708.
  EXPECT_NEAR(interpolate(r, a, b, 0.75)[2], -1.5 - kPi / 2, kEps);
  // And the other way round from -3 to 3.
  EXPECT_NEAR(interpolate(r, b, a, 0.25)[2], -1.5 - kPi / 2, kEps);
  // Joints interpolate linearly, never wrapped.
  EXPECT_NEAR(interpolate(r, Config{0, 0, 0, 0, -3, 0}, Config{0, 0, 0, 0, 3, 0}, 0.5)[4], 0, kEps);
}

TEST(Kinematics, InterpolateFreeSlerps) {
  const Robot r = free_robot();
  const Config a{0, 0, 0, 0, 0, 0, 1};
  const double s = std::sqrt(0.5);
  const Config b{1, -2, 3, 0, 0, s, s};  // Rz(π/2)
  const Config m = interpolate(r, a, b, 0.5);
  EXPECT_NEAR(m[0], 0.5, kEps);
  EXPECT_NEAR(m[1], -1, kEps);
  EXPECT_NEAR(m[2], 1.5, kEps);
  // Rz(π/4) = (0, 0, sin π/8, cos π/8).
  EXPECT_NEAR(m[3], 0, kEps);
  EXPECT_NEAR(m[4], 0, kEps);
  EXPECT_NEAR(m[5], std::sin(kPi / 8), kEps);
  EXPECT_NEAR(m[6], std::cos(kPi / 8), kEps);
  // The same rotation written as -q: slerp still takes the short arc (Rz(π/4), not Rz(-3π/4)).
  const Config nb{1, -2, 3, 0, 0, -s, -s};
  const Pose pm = base_pose(r, interpolate(r, a, nb, 0.5));
  expect_pose_near(pm, translation(0.5, -1, 1.5) * rot(kPi / 4, Eigen::Vector3d::UnitZ()), 1e-9);
  // End points are the inputs' rotations, and results are unit quaternions.
  const Config e = interpolate(r, a, b, 1);
  EXPECT_NEAR(e[5], s, kEps);
  EXPECT_NEAR(e[6], s, kEps);
  EXPECT_EQ(check_bounds(r, interpolate(r, a, b, 0.3)), "");
}

// ------------------------------------------------------------------------- swept bound
TEST(Kinematics, LinkRadius) {
  const Robot r = chain_robot();
  EXPECT_NEAR(link_radius(r.links[0]), 0.5 * std::sqrt(1.4), kEps);  // half the diagonal
  // Offsets add: 0.2 + half the diagonal of 0.2 x 0.2 x 0.4.
  EXPECT_NEAR(link_radius(r.links[1]), 0.2 + 0.5 * std::sqrt(0.24), kEps);
  EXPECT_NEAR(link_radius(r.links[2]), 0.5 + 0.5 * std::sqrt(1.02), kEps);
  EXPECT_NEAR(link_radius(r.links[4]), 0.05, kEps);
  EXPECT_EQ(link_radius(Link{"empty", {}, {}}), 0);
  // A mesh: its farthest scaled vertex.
  auto m = std::make_shared<TriMesh>();
  m->vertices = {{1, 0, 0}, {0, 2, 0}, {0, 0, -0.5}};
  m->triangles = {{0, 1, 2}};
  Geom g;
  g.shape = Mesh{m, {1, 0.5, 3}};
  g.origin = translation(0, 0, 1);
  // Scaled vertices (1, 0, 0), (0, 1, 0), (0, 0, -1.5); moved up 1: norms √2, √2, 0.5.
  EXPECT_NEAR(link_radius(Link{"m", {g}, {}}), std::sqrt(2.0), kEps);
}

TEST(Kinematics, SweptBoundHandComputed) {
  const Robot r = chain_robot();
  const Config z(6, 0.0);
  // Pure base translation by (3, 4): exactly 5, what every point moves.
  EXPECT_NEAR(swept_bound(r, z, Config{3, 4, 0, 0, 0, 0}), 5, kEps);
  // Pure lift by 0.3.
  EXPECT_NEAR(swept_bound(r, z, Config{0, 0, 0, 0.3, 0, 0}), 0.3, kEps);
  // Elbow by 1 rad: lever = the forearm's reach = max(its box 0.25 + ½√0.27, tool 0.5 + 0.05).
  EXPECT_NEAR(swept_bound(r, z, Config{0, 0, 0, 0, 0, 1}), 0.55, kEps);
  // Shoulder by 0.5: lever = max(arm1 box 0.5 + ½√1.02, 1 + 0.55) = 1.55.
  EXPECT_NEAR(swept_bound(r, z, Config{0, 0, 0, 0, 0.5, 0}), 0.5 * 1.55, kEps);
  // θ by 1: reach of the whole robot from the base frame =
  // |(0.5, 0, 0.2)| + (lift reach 0.3 + 1.55 = 1.85) + (largest extension 0.5).
  const double reach0 = std::sqrt(0.29) + 1.85 + 0.5;
  EXPECT_NEAR(swept_bound(r, z, Config{0, 0, 1, 0, 0, 0}), reach0, kEps);
  // θ from 3 to -3 turns by 2π - 6, not 6.
  EXPECT_NEAR(swept_bound(r, Config{0, 0, 3, 0, 0, 0}, Config{0, 0, -3, 0, 0, 0}),
              (2 * kPi - 6) * reach0, 1e-9);
  // Everything together is the sum of the parts; the bound is symmetric.
  const Config b{3, 4, 1, 0.3, 0.5, 1};
  const double sum = 5 + reach0 + 0.3 + 0.5 * 1.55 + 0.55;
  EXPECT_NEAR(swept_bound(r, z, b), sum, 1e-9);
  EXPECT_NEAR(swept_bound(r, b, z), sum, 1e-9);
  // link_extra widens a link (an object on the tool reaching 0.1 beyond it): the elbow's
  // lever becomes 0.5 + 0.05 + 0.1.
  const std::vector<double> extra{0, 0, 0, 0, 0.1};
  EXPECT_NEAR(swept_bound(r, z, Config{0, 0, 0, 0, 0, 1}, &extra), 0.65, kEps);
  EXPECT_EQ(swept_bound(r, z, z), 0);

  // Free base: translation + rotation angle × reach (the box's half diagonal ½√0.21).
  const Robot f = free_robot();
  const double s = std::sqrt(0.5);
  EXPECT_NEAR(swept_bound(f, Config{0, 0, 0, 0, 0, 0, 1}, Config{1, 2, 2, 0, 0, 0, 1}), 3, kEps);
  EXPECT_NEAR(swept_bound(f, Config{0, 0, 0, 0, 0, 0, 1}, Config{0, 0, 0, s, 0, 0, s}),
              kPi / 2 * 0.5 * std::sqrt(0.21), 1e-9);
}

// Sample points of every link's collision box (corners, face centres, the centre) and follow
// them along interpolate(): their path length (and so their displacement) never exceeds the
// bound.
TEST(Kinematics, SweptBoundIsAnUpperBoundOnPointMotion) {
  const Robot r = chain_robot();
  std::vector<std::vector<Eigen::Vector3d>> points(r.links.size());  // in link frames
  for (std::size_t l = 0; l < r.links.size(); ++l)
    for (const Geom& g : r.links[l].collision) {
      Eigen::Vector3d h;
      if (const auto* b = std::get_if<Box>(&g.shape))
        h = 0.5 * b->size;
      else
        h = Eigen::Vector3d::Constant(std::get<Sphere>(g.shape).radius);
      for (int i = -1; i <= 1; ++i)
        for (int j = -1; j <= 1; ++j)
          for (int k = -1; k <= 1; ++k)
            points[l].push_back(g.origin * Eigen::Vector3d(i * h.x(), j * h.y(), k * h.z()));
    }
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> ux(-5, 5), uy(-4, 4), ut(-kPi, kPi), ul(0, 0.5), ue(-2, 2),
      u01(0, 1);
  auto random_config = [&] { return Config{ux(rng), uy(rng), ut(rng), ul(rng), ut(rng), ue(rng)}; };
  constexpr int kSteps = 16;
  double worst_ratio = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const Config a = random_config();
    Config b = random_config();
    // Short motions too, where the linear terms do not dominate.
    if (trial % 2) b = interpolate(r, a, b, 0.05 * u01(rng));
    const double bound = swept_bound(r, a, b);
    std::vector<Pose> prev = forward_kinematics(r, a), cur;
    std::vector<double> path(r.links.size() * 27, 0.0);
    for (int s = 1; s <= kSteps; ++s) {
      forward_kinematics(r, interpolate(r, a, b, static_cast<double>(s) / kSteps), cur);
      for (std::size_t l = 0; l < r.links.size(); ++l)
        for (std::size_t k = 0; k < points[l].size(); ++k)
          path[l * 27 + k] += (cur[l] * points[l][k] - prev[l] * points[l][k]).norm();
      prev.swap(cur);
    }
    const std::vector<Pose> pa = forward_kinematics(r, a), pb = forward_kinematics(r, b);
    for (std::size_t l = 0; l < r.links.size(); ++l)
      for (std::size_t k = 0; k < points[l].size(); ++k) {
        const double disp = (pb[l] * points[l][k] - pa[l] * points[l][k]).norm();
        ASSERT_LE(disp, bound + 1e-9) << "trial " << trial << " link " << l << " point " << k;
        ASSERT_LE(path[l * 27 + k], bound + 1e-9) << "trial " << trial << " link " << l;
        worst_ratio = std::max(worst_ratio, path[l * 27 + k] / std::max(bound, 1e-12));
      }
  }
  // Not absurdly loose either: some point travels at least a fifth of the bound.
  EXPECT_GT(worst_ratio, 0.2);
}

TEST(Kinematics, SweptBoundIsTightForPureTranslation) {
  const Robot r = chain_robot();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-4, 4);
  for (int i = 0; i < 50; ++i) {
    const Config a{u(rng), u(rng), 0.3, 0.2, 0.1, 0.5};
    Config b = a;
    b[0] = u(rng);
    b[1] = u(rng);
    const double d = std::hypot(b[0] - a[0], b[1] - a[1]);
    EXPECT_NEAR(swept_bound(r, a, b), d, 1e-12);
    // Every point moves exactly d.
    const auto pa = forward_kinematics(r, a), pb = forward_kinematics(r, b);
    EXPECT_NEAR(
        (pb[3] * Eigen::Vector3d(0.5, 0.05, 0.05) - pa[3] * Eigen::Vector3d(0.5, 0.05, 0.05))
            .norm(),
        d, 1e-9);
  }
  const Robot f = free_robot();
  EXPECT_NEAR(swept_bound(f, Config{0, 0, 0, 0, 0, 0, 1}, Config{0.3, -0.4, 1.2, 0, 0, 0, 1}), 1.3,
              kEps);
}

// ---------------------------------------------------------------------------- composition
// The chain robot, a crate (box 0.2) with a fixed grasp on the tool and a rotation family,
// a translation family, and two more crates for stacking.
World composition_world() {
  World w;
  w.name = "compose";
  w.robots.push_back(chain_robot());
  for (const char* n : {"crate", "lid", "cap"}) {
    Object o;
    o.name = n;
    o.collision = {box_geom(0.2, 0.2, 0.2)};
    w.objects.push_back(o);
  }
  Grasp fixed;
  fixed.name = "top";
  fixed.object = 0;
  fixed.robot = 0;
  fixed.link = 4;
  fixed.base = translation(0.3, 0, 0.1);
  Grasp fam = fixed;
  fam.name = "turn";
  fam.kind = Grasp::Kind::Rotation;
  fam.base = translation(0.3, 0, 0);
  fam.axis = {0, 0, 2};  // normalised by at()
  fam.lower = -kPi / 2;
  fam.upper = kPi / 2;
  Grasp slide = fixed;
  slide.name = "slide";
  slide.kind = Grasp::Kind::Translation;
  slide.base = Pose::Identity();
  slide.axis = {1, 0, 0};
  slide.lower = 0;
  slide.upper = 0.5;
  w.grasps = {fixed, fam, slide};
  return w;
}

TEST(Composition, GraspAt) {
  const World w = composition_world();
  expect_pose_near(w.grasps[0].at(0), translation(0.3, 0, 0.1));
  expect_pose_near(w.grasps[0].at(12), translation(0.3, 0, 0.1));  // discrete: t is ignored
  expect_pose_near(w.grasps[1].at(kPi / 4),
                   translation(0.3, 0, 0) * rot(kPi / 4, Eigen::Vector3d::UnitZ()));
  // Clamped to the family's range.
  expect_pose_near(w.grasps[1].at(3),
                   translation(0.3, 0, 0) * rot(kPi / 2, Eigen::Vector3d::UnitZ()));
  expect_pose_near(w.grasps[1].at(-3),
                   translation(0.3, 0, 0) * rot(-kPi / 2, Eigen::Vector3d::UnitZ()));
  expect_pose_near(w.grasps[2].at(0.25), translation(0.25, 0, 0));
  expect_pose_near(w.grasps[2].at(0.9), translation(0.5, 0, 0));
  expect_pose_near(w.grasps[2].at(-1), Pose::Identity());
}

TEST(Composition, ObjectOnALinkAndStacked) {
  const World w = composition_world();
  const Config q{1, 2, kPi / 2, 0.4, kPi / 2, -kPi / 2};
  const std::vector<Pose> links = forward_kinematics(w.robots[0], q);
  // Tool at (0, 2.5, 1.4) with rotation R = Rz(π) Ry(-π/2): R maps x to z, y to -y, z to x.
  const Eigen::Matrix3d R = links[4].linear();
  EXPECT_NEAR((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitZ()).norm(), 0, kEps);
  EXPECT_NEAR((R * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitY()).norm(), 0, kEps);
  EXPECT_NEAR((R * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 0, kEps);

  Composition c;
  c.grasp(w, 0);                          // crate: (0.3, 0, 0.1) on the tool
  c.stack(1, 0, translation(0, 0, 0.2));  // lid on the crate
  c.stack(2, 1, translation(0, 0, 0.2) * rot(kPi / 2, Eigen::Vector3d::UnitZ()));  // cap on lid
  EXPECT_EQ(c.robot, 0);
  ASSERT_EQ(c.attachments.size(), 3u);
  EXPECT_EQ(c.attachments[0].object, 0);
  EXPECT_EQ(c.attachments[0].link, 4);
  EXPECT_EQ(c.attachments[0].parent_attachment, -1);
  EXPECT_EQ(c.attachments[2].parent_attachment, 1);
  EXPECT_EQ(c.check(w), "");
  EXPECT_TRUE(c.carries(2));

  std::vector<Pose> att;
  attachment_poses(c, links, att);
  ASSERT_EQ(att.size(), 3u);
  // crate: tool + R (0.3, 0, 0.1) = (0, 2.5, 1.4) + (0.1, 0, 0.3).
  EXPECT_NEAR((att[0].translation() - Eigen::Vector3d(0.1, 2.5, 1.7)).norm(), 0, kEps);
  EXPECT_LT((att[0].linear() - R).norm(), kEps);
  // lid: + R (0, 0, 0.2) = + (0.2, 0, 0).
  EXPECT_NEAR((att[1].translation() - Eigen::Vector3d(0.3, 2.5, 1.7)).norm(), 0, kEps);
  // cap: a further 0.2 along the lid's z (world x), turned π/2 about it.
  EXPECT_NEAR((att[2].translation() - Eigen::Vector3d(0.5, 2.5, 1.7)).norm(), 0, kEps);
  EXPECT_LT((att[2].linear() -
             R * Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix())
                .norm(),
            kEps);

  // A rotation family at t = π/2: the crate sits at R (0.3, 0, 0) and turns about the tool's z.
  Composition f;
  f.grasp(w, 1, kPi / 2);
  attachment_poses(f, links, att);
  ASSERT_EQ(att.size(), 1u);
  EXPECT_NEAR((att[0].translation() - Eigen::Vector3d(0, 2.5, 1.7)).norm(), 0, kEps);
  // Its x axis = tool's y = world -y.
  EXPECT_NEAR((att[0].linear().col(0) + Eigen::Vector3d::UnitY()).norm(), 0, kEps);
  EXPECT_NEAR((att[0].linear().col(2) - Eigen::Vector3d::UnitX()).norm(), 0, kEps);
  EXPECT_FALSE(f.carries(1));
}

TEST(Composition, CheckRejectsBadCompositions) {
  const World w = composition_world();
  Composition none;
  EXPECT_EQ(none.check(w), "no such robot");
  Composition bad_robot;
  bad_robot.robot = 1;
  EXPECT_EQ(bad_robot.check(w), "no such robot");

  Composition ok;
  ok.robot = 0;
  EXPECT_EQ(ok.check(w), "");  // nothing carried is fine

  Composition no_object = ok;
  no_object.attachments.push_back({7, 4, -1, Pose::Identity()});
  EXPECT_EQ(no_object.check(w), "attachment 0 names no object");
  Composition negative = ok;
  negative.attachments.push_back({-1, 4, -1, Pose::Identity()});
  EXPECT_EQ(negative.check(w), "attachment 0 names no object");

  Composition twice = ok;
  twice.grasp(w, 0).stack(0, 0, Pose::Identity());
  EXPECT_EQ(twice.check(w), "object 'crate' is attached twice");

  Composition later = ok;
  later.attachments.push_back({0, -1, 1, Pose::Identity()});
  later.attachments.push_back({1, 4, -1, Pose::Identity()});
  EXPECT_EQ(later.check(w), "attachment 0 hangs on a later attachment");
  Composition self = ok;
  self.attachments.push_back({0, 4, -1, Pose::Identity()});
  self.attachments.push_back({1, -1, 1, Pose::Identity()});
  EXPECT_EQ(self.check(w), "attachment 1 hangs on a later attachment");

  Composition no_link = ok;
  no_link.attachments.push_back({0, 5, -1, Pose::Identity()});
  EXPECT_EQ(no_link.check(w), "attachment 0 names no link of robot 'chain'");
  Composition neg_link = ok;
  neg_link.attachments.push_back({0, -1, -1, Pose::Identity()});
  EXPECT_EQ(neg_link.check(w), "attachment 0 names no link of robot 'chain'");
}

TEST(Composition, AttachmentReach) {
  const World w = composition_world();
  const double r = 0.5 * std::sqrt(0.12);  // half diagonal of a 0.2 cube
  Composition c;
  c.grasp(w, 0);
  c.stack(1, 0, translation(0, 0, 0.2));
  c.stack(2, 1, translation(0, 0, 0.2));
  const std::vector<double> e = attachment_reach(w, c);
  ASSERT_EQ(e.size(), 5u);
  // cap r; lid max(r, 0.2 + r); crate max(r, 0.2 + 0.2 + r); tool |(0.3, 0, 0.1)| + that.
  EXPECT_NEAR(e[4], std::sqrt(0.1) + 0.4 + r, kEps);
  for (int l = 0; l < 4; ++l) EXPECT_EQ(e[l], 0) << l;

  // Two objects on two links: each link gets its own.
  Composition two;
  two.grasp(w, 0);
  two.attachments.push_back({1, 2, -1, translation(0, 0.5, 0)});
  const std::vector<double> e2 = attachment_reach(w, two);
  EXPECT_NEAR(e2[4], std::sqrt(0.1) + r, kEps);
  EXPECT_NEAR(e2[2], 0.5 + r, kEps);
  EXPECT_EQ(e2[0], 0);
  // Nothing carried: all zero.
  Composition empty;
  empty.robot = 0;
  EXPECT_EQ(attachment_reach(w, empty), std::vector<double>(5, 0.0));
  // Used by swept_bound: the elbow's lever grows to 0.5 + the tool ball's 0.05 + the stack.
  EXPECT_NEAR(swept_bound(w.robots[0], Config(6, 0.0), Config{0, 0, 0, 0, 0, 1}, &e),
              0.5 + 0.05 + e[4], kEps);
}

// -------------------------------------------------------------------- supports and placing
TEST(World, SupportContains) {
  Support rect;
  rect.min = {-1, -0.5};
  rect.max = {1, 0.5};
  EXPECT_TRUE(rect.contains(0, 0));
  EXPECT_TRUE(rect.contains(0.9, 0.4));
  EXPECT_TRUE(rect.contains(1, 0.5));  // the boundary belongs to the region
  EXPECT_TRUE(rect.contains(-1, -0.5));
  EXPECT_FALSE(rect.contains(1.01, 0));
  EXPECT_FALSE(rect.contains(0, -0.51));
  EXPECT_FALSE(rect.contains(-1.5, 0.6));
  EXPECT_FALSE(
      rect.contains(0.9, 0, 0.2));  // margin shrinks the region to [-0.8, 0.8] x [-0.3, 0.3]
  EXPECT_TRUE(rect.contains(0.79, 0.29, 0.2));
  EXPECT_TRUE(rect.contains(-0.79, -0.29, 0.2));
  EXPECT_FALSE(rect.contains(0, 0.31, 0.2));

  Support disc;
  disc.radius = 0.5;
  disc.min = {5, 5};  // ignored for a disc
  disc.max = {6, 6};
  EXPECT_TRUE(disc.contains(0, 0.5));  // exactly on the rim
  EXPECT_TRUE(disc.contains(0.29, 0.4));
  EXPECT_TRUE(disc.contains(0, 0));
  EXPECT_FALSE(disc.contains(0.3, 0.41));
  EXPECT_FALSE(disc.contains(5.5, 5.5));
  EXPECT_FALSE(disc.contains(0.3, 0.3, 0.1));  // |(0.3, 0.3)| = 0.424 > 0.4
  EXPECT_TRUE(disc.contains(0.2, 0.2, 0.1));
}

// A table top (support 0, frame at (2, 0, 0.75) turned π/2), a floor (support 1), and a tray
// object carrying a support (support 2) 0.05 above its frame. The crate (object 0) has a
// free-rotation placement on the table, a fixed one on the floor and one on the tray.
World placing_world() {
  World w;
  StaticBody table;
  table.name = "table";
  table.pose = translation(2, 0, 0.7);
  table.collision = {box_geom(2, 1, 0.1)};
  w.statics.push_back(table);
  Object crate;
  crate.name = "crate";
  crate.collision = {box_geom(0.2, 0.2, 0.2)};
  Object tray;
  tray.name = "tray";
  tray.collision = {box_geom(0.6, 0.6, 0.1)};
  tray.initial = translation(-1, -1, 0.05);
  w.objects = {crate, tray};
  Support top;
  top.name = "table_top";
  top.body = 0;
  top.frame = translation(2, 0, 0.75) * rot(kPi / 2, Eigen::Vector3d::UnitZ());
  top.min = {-0.5, -1};
  top.max = {0.5, 1};
  Support floor;
  floor.name = "floor";
  floor.min = {-10, -10};
  floor.max = {10, 10};
  Support on_tray;
  on_tray.name = "tray_top";
  on_tray.object = 1;
  on_tray.frame = translation(0, 0, 0.05);
  on_tray.radius = 0.25;
  w.supports = {top, floor, on_tray};
  w.placements.push_back({"on_table", 0, 0, translation(0, 0, 0.1), true});
  w.placements.push_back({"on_floor", 0, 1, translation(0, 0, 0.1), false});
  w.placements.push_back({"on_tray", 0, 2, translation(0, 0, 0.1), true});
  return w;
}

TEST(World, NamesAndAllowedCollisions) {
  World w = placing_world();
  EXPECT_EQ(w.static_index("table"), 0);
  EXPECT_EQ(w.object_index("tray"), 1);
  EXPECT_EQ(w.object_index("table"), -1);
  EXPECT_EQ(w.support_index("tray_top"), 2);
  EXPECT_EQ(w.robot_index("crate"), -1);
  const BodyRef t{BodyRef::Kind::Static, 0, -1}, c{BodyRef::Kind::Object, 0, -1},
      l{BodyRef::Kind::Link, 0, 1};
  w.allowed_collisions.emplace_back(t, c);
  EXPECT_TRUE(w.collision_allowed(t, c));
  EXPECT_TRUE(w.collision_allowed(c, t));  // symmetric
  EXPECT_FALSE(w.collision_allowed(t, l));
  EXPECT_FALSE(w.collision_allowed(c, BodyRef{BodyRef::Kind::Object, 1, -1}));
}

TEST(World, PlacementPose) {
  const World w = placing_world();
  const std::vector<Pose> objects{Pose::Identity(), w.objects[1].initial};
  // Free rotation on the table at (0.3, 0.1), θ = π/2: the frame's Rz(π/2) maps (0.3, 0.1) to
  // (-0.1, 0.3); the crate is 0.1 above the top and turned π in all.
  const Pose p = w.placement_pose(w.placements[0], 0.3, 0.1, kPi / 2, objects);
  expect_pose_near(p, translation(1.9, 0.3, 0.85) * rot(kPi, Eigen::Vector3d::UnitZ()));
  // Fixed rotation on the floor: θ is ignored.
  expect_pose_near(w.placement_pose(w.placements[1], 1, -2, 1.0, objects), translation(1, -2, 0.1));
  // On the tray: support pose = tray pose * (0, 0, 0.05).
  expect_pose_near(w.support_pose(2, objects), translation(-1, -1, 0.1));
  expect_pose_near(w.placement_pose(w.placements[2], 0.1, 0, 0, objects),
                   translation(-0.9, -1, 0.2));
  // The tray moved: the support follows.
  const std::vector<Pose> moved{Pose::Identity(),
                                translation(3, 3, 1) * rot(kPi, Eigen::Vector3d::UnitZ())};
  expect_pose_near(w.placement_pose(w.placements[2], 0.1, 0, 0, moved),
                   translation(2.9, 3, 1.15) * rot(kPi, Eigen::Vector3d::UnitZ()));
  // Too few object poses: the object's initial pose stands in.
  expect_pose_near(w.support_pose(2, {}), translation(-1, -1, 0.1));
  expect_pose_near(w.support_pose(0, {}), w.supports[0].frame);
}

TEST(World, RestingPlacement) {
  const World w = placing_world();
  const std::vector<Pose> objects{Pose::Identity(), w.objects[1].initial};
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ(), x = Eigen::Vector3d::UnitX();
  const Pose on_table = w.placement_pose(w.placements[0], 0.3, 0.1, 1.0, objects);
  EXPECT_EQ(w.resting_placement(0, on_table, objects), 0);
  // The tray is not the crate: no placement of object 1 matches.
  EXPECT_EQ(w.resting_placement(1, on_table, objects), -1);
  // Lifted 2 mm (tolerance 1 mm): not resting; 0.5 mm: resting.
  EXPECT_EQ(w.resting_placement(0, translation(0, 0, 0.002) * on_table, objects), -1);
  EXPECT_EQ(w.resting_placement(0, translation(0, 0, 0.0005) * on_table, objects), 0);
  EXPECT_EQ(w.resting_placement(0, translation(0, 0, -0.002) * on_table, objects), -1);
  // Tilted by 0.01 rad about x: not resting. A larger tolerance accepts it.
  const Pose tilted = on_table * rot(0.01, x);
  EXPECT_EQ(w.resting_placement(0, tilted, objects), -1);
  EXPECT_EQ(w.resting_placement(0, tilted, objects, 0.02), 0);
  // Outside the table's region (region x in [-0.5, 0.5] of the support frame).
  EXPECT_EQ(w.resting_placement(0, w.placement_pose(w.placements[0], 0.6, 0, 0, objects), objects),
            -1);

  // On the floor the placement has fixed rotation: turned about z it is not that placement.
  EXPECT_EQ(w.resting_placement(0, translation(4, 4, 0.1), objects), 1);
  EXPECT_EQ(w.resting_placement(0, translation(4, 4, 0.1) * rot(0.3, z), objects), -1);
  EXPECT_EQ(w.resting_placement(0, translation(4, 4, 0.1) * rot(2 * kPi, z), objects), 1);
  // Upside down is not resting either.
  EXPECT_EQ(w.resting_placement(0, translation(4, 4, 0.1) * rot(kPi, x), objects), -1);

  // On the tray (a disc of radius 0.25 at (-1, -1, 0.1)): within the disc, then off it.
  EXPECT_EQ(w.resting_placement(0, translation(-0.85, -1.1, 0.2) * rot(2, z), objects), 2);
  EXPECT_EQ(w.resting_placement(0, translation(-0.7, -1, 0.2), objects), -1);
  // Where the tray is now matters, not where it started.
  const std::vector<Pose> moved{Pose::Identity(), translation(5, 5, 0.05)};
  EXPECT_EQ(w.resting_placement(0, translation(5, 5, 0.2), moved), 2);
  EXPECT_EQ(w.resting_placement(0, translation(-1, -1, 0.2), moved), -1);
}

TEST(World, Stats) {
  World w = placing_world();
  auto tri = std::make_shared<TriMesh>();
  tri->vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tri->triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  Geom mesh;
  mesh.shape = Mesh{tri, {1, 1, 1}};
  StaticBody wall;
  wall.name = "wall";
  wall.collision = {box_geom(1, 1, 1), mesh, mesh};  // 8 triangles
  wall.visual = {mesh};                              // visual shapes are not counted
  w.statics.push_back(wall);
  w.robots.push_back(chain_robot());
  w.robots.push_back(free_robot());
  w.robots[1].links[0].collision.push_back(mesh);  // 4 more
  w.objects[0].collision.push_back(mesh);          // 4 more
  w.grasps.resize(5);
  const WorldStats s = stats(w);
  EXPECT_EQ(s.statics, 2);
  EXPECT_EQ(s.static_geoms, 4);
  EXPECT_EQ(s.robots, 2);
  EXPECT_EQ(s.dofs, 13);
  EXPECT_EQ(s.links, 6);
  EXPECT_EQ(s.objects, 2);
  EXPECT_EQ(s.grasps, 5);
  EXPECT_EQ(s.placements, 3);
  EXPECT_EQ(s.supports, 3);
  EXPECT_EQ(s.triangles, 16u);

  const WorldStats empty = stats(World{});
  EXPECT_EQ(empty.statics, 0);
  EXPECT_EQ(empty.dofs, 0);
  EXPECT_EQ(empty.triangles, 0u);
}

}  // namespace
}  // namespace asymov::world
