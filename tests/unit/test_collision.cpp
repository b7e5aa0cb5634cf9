// Collision checking (CollisionModel + Checker over FCL) on small worlds built in code: shape
// pairs near contact with hand-computed gaps, primitives against the same shapes as meshes,
// every mesh bounding-volume type, the static broad phase against brute force, self-collision,
// resting and grasp contacts, other robots, motion checks, distances and the counters.
//
// What FCL 0.7.0 (Debian 0.7.0-3, libccd 2.1) does with tilted cylinders (fcl #122 is
// "Cylinder-Cylinder collision wrong when tilted"; PITFALLS.md lists it for cylinders in
// general), measured by the Tilted* tests below: with cylinders as FCL primitives, a cylinder
// tilted by 0 to 160 degrees over a box's top face is judged exactly as the analytic answer at
// gaps of ±1 mm and ±0.1 mm, and fcl::distance returns the gap to 1e-6; two parallel tilted
// cylinders (r = 1 cm, the #122 set-up) are judged right at ±1 mm and ±5 mm, their distance
// only to ~1.2e-5 (GJK's tolerance). So the bug of #122 does not show in this FCL. With
// cylinders_as_meshes the 32-sided mesh circumscribes the cylinder: it is conservative,
// reporting contact up to r (1 / cos(π/32) - 1) ≈ 0.5 % of the radius early (≈ 1 mm at
// r = 0.2; capsules ≈ 1 %) and never missing one. The same comparison over random poses and
// orientations (TiltedCylinderAnyOrientation) finds no disagreement either.
//
// FCL has no mesh-mesh distance for OBB trees ("distance function between node type 2 and
// node type 2 is not supported" on stderr, min_distance left at DBL_MAX):
// EveryBoundingVolumeTypeAgrees shows what Checker::distance makes of it.
#include <gtest/gtest.h>

#include "geometry_test_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "collision/box3.hpp"
#include "collision/collision.hpp"
#include "world/composition.hpp"
#include "world/kinematics.hpp"
#include "world/world.hpp"

namespace asymov::collision {
namespace {

using world::Box;
using world::Capsule;
using world::Cylinder;
using world::Geom;
using world::Mesh;
using world::Object;
using world::Robot;
using world::Shape;
using world::Sphere;
using world::StaticBody;
using world::TriMesh;
using world::World;

constexpr double kPi = 3.14159265358979323846;

using testing_util::translation;

Pose rot(double angle, const Eigen::Vector3d& axis) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return p;
}

Geom geom(Shape s, const Pose& origin = Pose::Identity()) {
  Geom g;
  g.shape = std::move(s);
  g.origin = origin;
  return g;
}

StaticBody body(const std::string& name, const Pose& pose, std::vector<Geom> geoms) {
  StaticBody b;
  b.name = name;
  b.pose = pose;
  b.collision = std::move(geoms);
  return b;
}

/// A free-flying robot with one link "body" holding `geoms`; bounds ±10.
Robot flyer(const std::string& name, std::vector<Geom> geoms) {
  Robot r;
  r.name = name;
  r.base = world::BaseType::Free;
  r.position_min = {-10, -10, -10};
  r.position_max = {10, 10, 10};
  world::Link l;
  l.name = "body";
  l.collision = std::move(geoms);
  r.links.push_back(l);
  r.initial = {0, 0, 0, 0, 0, 0, 1};
  return r;
}

Config at(double x, double y, double z,
          const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  return {x, y, z, q.x(), q.y(), q.z(), q.w()};
}

Eigen::Quaterniond quat(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

/// A box as a hand-written triangle mesh: 8 corners, 12 outward-facing triangles.
std::shared_ptr<const TriMesh> box_mesh(const Eigen::Vector3d& size) {
  auto m = std::make_shared<TriMesh>();
  const Eigen::Vector3d h = 0.5 * size;
  for (int i = 0; i < 8; ++i)
    m->vertices.emplace_back(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(),
                             i & 4 ? h.z() : -h.z());
  // Corner index = x + 2y + 4z (bits). Two triangles per face.
  m->triangles = {{0, 2, 3}, {0, 3, 1},   // z = -h
                  {4, 5, 7}, {4, 7, 6},   // z = +h
                  {0, 1, 5}, {0, 5, 4},   // y = -h
                  {2, 6, 7}, {2, 7, 3},   // y = +h
                  {0, 4, 6}, {0, 6, 2},   // x = -h
                  {1, 3, 7}, {1, 7, 5}};  // x = +h
  m->source = "box_mesh";
  return m;
}

/// Several boxes' triangles in one mesh (a triangle soup, overlapping where they meet).
std::shared_ptr<const TriMesh> soup(const std::vector<std::pair<Eigen::Vector3d, Pose>>& boxes) {
  auto m = std::make_shared<TriMesh>();
  for (const auto& [size, pose] : boxes) {
    const auto b = box_mesh(size);
    const auto base = static_cast<std::uint32_t>(m->vertices.size());
    for (const auto& v : b->vertices) m->vertices.push_back(pose * v);
    for (const auto& t : b->triangles)
      m->triangles.push_back({base + t[0], base + t[1], base + t[2]});
  }
  return m;
}

BodyRef link_ref(int robot, int link) {
  return {BodyRef::Kind::Link, robot, link};
}
BodyRef static_ref(int b) {
  return {BodyRef::Kind::Static, b, -1};
}
BodyRef object_ref(int o) {
  return {BodyRef::Kind::Object, o, -1};
}

/// A unit box "block" at the origin and a probe robot holding `shape` (at `origin`).
World block_and_probe(Shape shape, const Pose& origin = Pose::Identity()) {
  World w;
  w.statics.push_back(body("block", Pose::Identity(), {geom(Box{{1, 1, 1}})}));
  w.robots.push_back(flyer("probe", {geom(std::move(shape), origin)}));
  return w;
}

bool valid_at(const Checker& c, const Config& q, CollisionReport* rep = nullptr) {
  return c.valid(query_for(0, q), rep);
}

// ---------------------------------------------------------------------- shape pairs
TEST(CollisionShapes, BoxBoxOneMillimetre) {
  const World w = block_and_probe(Box{{1, 1, 1}});
  const CollisionModel m(w);
  const Checker c(m);
  // Faces 1 mm apart, then 1 mm deep, along each axis and side.
  for (int axis = 0; axis < 3; ++axis)
    for (double side : {-1.0, 1.0}) {
      Config sep = at(0, 0, 0), over = at(0, 0, 0);
      sep[axis] = side * 1.001;
      over[axis] = side * 0.999;
      EXPECT_TRUE(valid_at(c, sep)) << axis << side;
      CollisionReport rep;
      EXPECT_FALSE(valid_at(c, over, &rep)) << axis << side;
      EXPECT_TRUE(rep.collision);
      EXPECT_FALSE(rep.out_of_bounds);
      EXPECT_EQ(rep.a, link_ref(0, 0));
      EXPECT_EQ(rep.b, static_ref(0));
      EXPECT_EQ(rep.describe(w), "link 'probe/body' collides with static body 'block'");
    }
  // Turned 45° about z its half-width along x is √2/2: faces at 0.5 + 0.70711.
  const Eigen::Quaterniond q = quat(kPi / 4, Eigen::Vector3d::UnitZ());
  const double reach = 0.5 + std::sqrt(0.5);
  EXPECT_TRUE(valid_at(c, at(reach + 0.001, 0, 0, q)));
  EXPECT_FALSE(valid_at(c, at(reach - 0.001, 0, 0, q)));
  // Diagonal: 1 mm apart along x and y both (an edge near an edge).
  EXPECT_TRUE(valid_at(c, at(1.001, 1.001, 0)));
  EXPECT_FALSE(valid_at(c, at(0.999, 0.999, 0)));
  EXPECT_TRUE(valid_at(c, at(0.999, 1.001, 0.999)));  // apart along y only
}

TEST(CollisionShapes, SphereCapsuleCylinderBesideAndAboveTheBlock) {
  struct Case {
    const char* what;
    Shape shape;
    Eigen::Quaterniond q;
    Eigen::Vector3d dir;  // direction away from the block
    double contact;       // centre distance at contact along dir
  };
  const Eigen::Quaterniond id = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond lying = quat(kPi / 2, Eigen::Vector3d::UnitY());
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), z = Eigen::Vector3d::UnitZ();
  const std::vector<Case> cases = {
      {"sphere beside", Sphere{0.5}, id, x, 1.0},
      {"sphere above", Sphere{0.25}, id, z, 0.75},
      {"capsule beside", Capsule{0.2, 1.0}, id, x, 0.7},
      {"capsule above", Capsule{0.2, 1.0}, id, z, 0.5 + 0.5 + 0.2},
      {"capsule lying above", Capsule{0.2, 1.0}, lying, z, 0.7},
      {"cylinder beside", Cylinder{0.2, 1.0}, id, x, 0.7},
      {"cylinder above", Cylinder{0.2, 1.0}, id, z, 1.0},
      {"cylinder lying above", Cylinder{0.2, 1.0}, lying, z, 0.7},
      {"cylinder lying beside", Cylinder{0.2, 1.0}, lying, x, 1.0},
  };
  for (const Case& k : cases) {
    const World w = block_and_probe(k.shape);
    const CollisionModel prim(w), mesh(w, {MeshBV::OBBRSS, true});
    const Checker cp(prim), cm(mesh);
    for (double gap : {0.001, -0.001, 0.002, -0.002, 0.005, -0.005, 0.1, -0.1}) {
      const Eigen::Vector3d p = (k.contact + gap) * k.dir;
      const Config q = at(p.x(), p.y(), p.z(), k.q);
      EXPECT_EQ(valid_at(cp, q), gap > 0) << k.what << " primitive, gap " << gap;
      // Tessellated curved shapes stand up to 1 % of the radius (2 mm) proud of the true one:
      // compare them at ±5 mm and more. Spheres stay spheres.
      if (std::abs(gap) >= 0.005 || std::holds_alternative<Sphere>(k.shape)) {
        EXPECT_EQ(valid_at(cm, q), gap > 0) << k.what << " mesh, gap " << gap;
      }
      if (gap > 0) {
        EXPECT_NEAR(cp.distance(query_for(0, q)), gap, 1e-6) << k.what;
      }
    }
  }
}

// The tilted cylinder of fcl #122 over a box: radius 0.2, length 1, axis turned α about y,
// centred above the block's top face (z = 0.5). Its lowest point is a rim point of the lower
// cap, 0.5 |cos α| + 0.2 |sin α| below the centre, at x = -0.5 sin α + 0.2 cos α (inside the
// face for every α here), so it touches the block exactly when the centre is that far above
// z = 0.5.
TEST(CollisionShapes, TiltedCylinderOverABox) {
  const World w = block_and_probe(Cylinder{0.2, 1.0});
  const CollisionModel prim(w), mesh(w, {MeshBV::OBBRSS, true});
  const Checker cp(prim), cm(mesh);
  for (double alpha : {0.0, 0.1, 0.3, kPi / 4, 1.0, 1.3, kPi / 2, 2.0, 2.8}) {
    const double below = 0.5 * std::abs(std::cos(alpha)) + 0.2 * std::abs(std::sin(alpha));
    const Eigen::Quaterniond q = quat(alpha, Eigen::Vector3d::UnitY());
    for (double gap : {0.01, 0.002, 0.001, 0.0001, -0.0001, -0.001, -0.002, -0.01, -0.1}) {
      const Config c = at(0.05, -0.1, 0.5 + below + gap, q);
      const bool truth = gap > 0;
      EXPECT_EQ(valid_at(cp, c), truth) << "primitive α=" << alpha << " gap=" << gap;
      if (std::abs(gap) >= 0.002) {
        EXPECT_EQ(valid_at(cm, c), truth) << "mesh α=" << alpha << " gap=" << gap;
      }
      // The mesh contains the cylinder: never valid where the cylinder collides.
      if (!truth) {
        EXPECT_FALSE(valid_at(cm, c)) << "mesh α=" << alpha << " gap=" << gap;
      }
      if (truth) {
        EXPECT_NEAR(cp.distance(query_for(0, c)), gap, 1e-6) << "α=" << alpha;
      }
    }
  }
}

// The same over random orientations and positions above the face: the lowest point of a
// cylinder with unit axis a is 0.5 L |a_z| + r sqrt(1 - a_z²) below its centre, at the rim
// of the lower cap in the direction of -z projected on the cap's plane.
TEST(CollisionShapes, TiltedCylinderAnyOrientation) {
  const double r = 0.2, len = 1.0;
  const World w = block_and_probe(Cylinder{r, len});
  const CollisionModel prim(w);
  const Checker cp(prim);
  std::mt19937 rng(1);
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  int tested = 0;
  for (int i = 0; i < 600; ++i) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
    const Eigen::Vector3d a = q * Eigen::Vector3d::UnitZ();
    const double below =
        0.5 * len * std::abs(a.z()) + r * std::sqrt(std::max(0.0, 1 - a.z() * a.z()));
    Eigen::Vector3d down = a.z() * a - Eigen::Vector3d::UnitZ();  // -z in the cap's plane
    if (down.norm() > 1e-9) down.normalize();
    const Eigen::Vector3d lowest = (a.z() > 0 ? -0.5 : 0.5) * len * a + r * down;
    const double cx = u(rng), cy = u(rng);
    // Only where the lowest point is over the face (well inside its edges).
    if (std::abs(cx + lowest.x()) > 0.45 || std::abs(cy + lowest.y()) > 0.45) continue;
    ++tested;
    for (double gap : {0.001, -0.001}) {
      const Config c = at(cx, cy, 0.5 + below + gap, q);
      EXPECT_EQ(valid_at(cp, c), gap > 0) << "q = " << q.coeffs().transpose() << " gap " << gap;
    }
  }
  EXPECT_GT(tested, 300);
}

// The configuration of fcl #122 itself: two parallel cylinders (fingers), tilted together,
// side by side with a small gap between their surfaces.
TEST(CollisionShapes, TiltedParallelCylinders) {
  const double r = 0.01, len = 0.1;
  for (double tilt : {0.0, 0.13, 0.3, 0.7, 1.2}) {
    for (const Eigen::Vector3d& tilt_axis :
         {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(1, 1, 0)}) {
      const Eigen::Quaterniond q = quat(tilt, tilt_axis);
      World w;
      StaticBody fixed = body("finger", Pose::Identity(), {geom(Cylinder{r, len})});
      fixed.pose.linear() = q.toRotationMatrix();
      w.statics.push_back(fixed);
      w.robots.push_back(flyer("other", {geom(Cylinder{r, len})}));
      const CollisionModel prim(w), mesh(w, {MeshBV::OBBRSS, true});
      const Checker cp(prim), cm(mesh);
      // Side by side along a direction perpendicular to both axes.
      // The axis stays perpendicular to the (horizontal) tilt axis, so this is a unit vector.
      const Eigen::Vector3d across =
          (q * Eigen::Vector3d::UnitZ()).cross(tilt_axis.normalized()).normalized();
      for (double gap : {0.005, 0.001, -0.001, -0.005}) {
        const Eigen::Vector3d p = (2 * r + gap) * across;
        const Config c = at(p.x(), p.y(), p.z(), q);
        EXPECT_EQ(valid_at(cp, c), gap > 0) << "tilt " << tilt << " gap " << gap;
        // The meshes stand 0.05 mm proud at this radius.
        EXPECT_EQ(valid_at(cm, c), gap > 0) << "mesh tilt " << tilt << " gap " << gap;
        // FCL's GJK distance between two cylinders is only good to ~1e-5 here (it reports
        // up to 1.2e-5 more than the gap).
        if (gap > 0) {
          EXPECT_NEAR(cp.distance(query_for(0, c)), gap, 2e-5) << "tilt " << tilt;
        }
      }
    }
  }
}

// --------------------------------------------------------------- primitives and meshes
TEST(CollisionMeshes, BoxAsMeshAgreesWithBoxPrimitive) {
  const auto cube = box_mesh({1, 1, 1});
  ASSERT_EQ(cube->triangles.size(), 12u);
  // Every triangle faces outwards: its normal points away from the centre.
  for (const auto& t : cube->triangles) {
    const Eigen::Vector3d a = cube->vertices[t[0]], b = cube->vertices[t[1]],
                          c = cube->vertices[t[2]];
    EXPECT_GT((b - a).cross(c - a).dot(a + b + c), 0);
  }
  const Shape prim = Box{{1, 1, 1}};
  const Shape mesh = Mesh{cube, {1, 1, 1}};
  // (static, robot) in all four combinations.
  std::vector<std::unique_ptr<World>> worlds;
  for (const Shape& s : {prim, mesh})
    for (const Shape& r : {prim, mesh}) {
      auto w = std::make_unique<World>();
      w->statics.push_back(body("block", Pose::Identity(), {geom(s)}));
      w->robots.push_back(flyer("probe", {geom(r)}));
      worlds.push_back(std::move(w));
    }
  std::vector<std::unique_ptr<CollisionModel>> models;
  for (const auto& w : worlds) models.push_back(std::make_unique<CollisionModel>(*w));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  std::normal_distribution<double> n;
  int collisions = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
    const Config c = at(u(rng), u(rng), u(rng), q);
    const bool expected = Checker(*models[0]).valid(query_for(0, c));
    collisions += !expected;
    for (std::size_t k = 1; k < models.size(); ++k)
      EXPECT_EQ(Checker(*models[k]).valid(query_for(0, c)), expected)
          << "pose " << i << " model " << k;
  }
  // Both answers occur often enough for the comparison to mean something.
  EXPECT_GT(collisions, 60);
  EXPECT_LT(collisions, 340);
  // The same 1 mm cases as the primitives.
  for (const auto& model : models) {
    const Checker c(*model);
    EXPECT_TRUE(valid_at(c, at(1.001, 0, 0)));
    EXPECT_FALSE(valid_at(c, at(0.999, 0, 0)));
    EXPECT_TRUE(valid_at(c, at(0, 0, -1.001)));
    EXPECT_FALSE(valid_at(c, at(0, 0, -0.999)));
  }
}

TEST(CollisionMeshes, EveryBoundingVolumeTypeAgrees) {
  // A U of three slabs 0.1 thick as one non-convex triangle soup, and the same U as three box
  // primitives; the probe is a 0.3 cube (as a mesh, scaled from a unit cube), too thick to
  // fit inside a slab, so mesh-vs-mesh (surface) and primitive (solid) answers coincide.
  const std::vector<std::pair<Eigen::Vector3d, Pose>> slabs = {
      {{1.0, 0.4, 0.1}, translation(0, 0, -0.45)},
      {{0.1, 0.4, 1.0}, translation(-0.45, 0, 0)},
      {{0.1, 0.4, 1.0}, translation(0.45, 0, 0)}};
  const auto u_mesh = soup(slabs);
  EXPECT_EQ(u_mesh->triangles.size(), 36u);
  World mesh_world, prim_world;
  mesh_world.statics.push_back(
      body("u", rot(0.4, Eigen::Vector3d(1, 2, 3)), {geom(Mesh{u_mesh, {1, 1, 1}})}));
  mesh_world.robots.push_back(flyer("probe", {geom(Mesh{box_mesh({1, 1, 1}), {0.3, 0.3, 0.3}})}));
  std::vector<Geom> prim_slabs;
  for (const auto& [size, pose] : slabs) prim_slabs.push_back(geom(Box{size}, pose));
  prim_world.statics.push_back(body("u", mesh_world.statics[0].pose, prim_slabs));
  prim_world.robots.push_back(flyer("probe", {geom(Box{{0.3, 0.3, 0.3}})}));
  const CollisionModel prim(prim_world);
  const Checker cprim(prim);
  const MeshBV bvs[] = {MeshBV::OBBRSS, MeshBV::RSS, MeshBV::OBB, MeshBV::AABB, MeshBV::kIOS};
  std::vector<std::unique_ptr<CollisionModel>> models;
  for (MeshBV bv : bvs) {
    models.push_back(std::make_unique<CollisionModel>(mesh_world, ModelOptions{bv, false}));
    EXPECT_EQ(models.back()->options().mesh_bv, bv);
  }
  EXPECT_STREQ(to_string(MeshBV::OBBRSS), "OBBRSS");
  EXPECT_STREQ(to_string(MeshBV::RSS), "RSS");
  EXPECT_STREQ(to_string(MeshBV::OBB), "OBB");
  EXPECT_STREQ(to_string(MeshBV::AABB), "AABB");
  EXPECT_STREQ(to_string(MeshBV::kIOS), "kIOS");
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  std::normal_distribution<double> n;
  int collisions = 0;
  std::vector<int> wrong_valid(models.size(), 0), wrong_distance(models.size(), 0);
  std::vector<std::string> example(models.size());
  for (int i = 0; i < 300; ++i) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
    const Config c = at(u(rng), u(rng), u(rng), q);
    const bool expected = cprim.valid(query_for(0, c));
    collisions += !expected;
    // Distances agree too where apart (mesh-vs-mesh distance is between surfaces).
    const double d = expected && i % 3 == 0 ? cprim.distance(query_for(0, c)) : 0;
    for (std::size_t k = 0; k < models.size(); ++k) {
      const Checker ck(*models[k]);
      if (ck.valid(query_for(0, c)) != expected) ++wrong_valid[k];
      if (expected && i % 3 == 0) {
        const double dk = ck.distance(query_for(0, c));
        if (!(std::abs(dk - d) <= 1e-6)) {
          if (wrong_distance[k]++ == 0)
            example[k] = "pose " + std::to_string(i) + ": " + (std::ostringstream() << dk).str() +
                         " instead of " + (std::ostringstream() << d).str();
        }
      }
    }
  }
  for (std::size_t k = 0; k < models.size(); ++k) {
    EXPECT_EQ(wrong_valid[k], 0) << to_string(bvs[k]);
    EXPECT_EQ(wrong_distance[k], 0) << to_string(bvs[k]) << " distance wrong, e.g. " << example[k];
  }
  EXPECT_GT(collisions, 30);
  EXPECT_LT(collisions, 270);
  // Inside the U's opening, clear of all three slabs: valid for every type.
  for (const auto& model : models) {
    const Eigen::Vector3d p = mesh_world.statics[0].pose * Eigen::Vector3d(0, 0, 0.1);
    EXPECT_TRUE(Checker(*model).valid(query_for(
        0, at(p.x(), p.y(), p.z(), Eigen::Quaterniond(mesh_world.statics[0].pose.linear())))));
  }
}

// ------------------------------------------------------------------ static broad phase
TEST(CollisionBroadPhase, ManyStaticBoxesMatchBruteForce) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(-4, 4), size(0.1, 0.8), u01(0, 1);
  std::normal_distribution<double> n;
  auto random_rotation = [&] {
    return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
  };
  World all;
  const Robot probe =
      flyer("probe", {geom(Box{{0.5, 0.3, 0.2}}), geom(Sphere{0.15}, translation(0.3, 0, 0))});
  all.robots.push_back(probe);
  for (int i = 0; i < 120; ++i) {
    Pose p = translation(pos(rng), pos(rng), pos(rng));
    p.linear() = random_rotation().toRotationMatrix();
    std::vector<Geom> g{geom(Box{{size(rng), size(rng), size(rng)}})};
    if (i % 10 == 0) g.push_back(geom(Box{{0.2, 0.2, 0.2}}, translation(0.6, 0, 0)));  // two parts
    if (i % 15 == 0) g.push_back(geom(Sphere{0.3}, translation(0, -0.6, 0)));
    all.statics.push_back(body("s" + std::to_string(i), p, g));
  }
  // One world per static body, the probe alone with it.
  std::vector<std::unique_ptr<World>> singles;
  std::vector<std::unique_ptr<CollisionModel>> single_models;
  for (const StaticBody& b : all.statics) {
    auto w = std::make_unique<World>();
    w->statics.push_back(b);
    w->robots.push_back(probe);
    single_models.push_back(std::make_unique<CollisionModel>(*w));
    singles.push_back(std::move(w));
  }
  const CollisionModel model(all);
  const Checker checker(model);
  int invalid = 0;
  for (int i = 0; i < 300; ++i) {
    const Config q = at(pos(rng), pos(rng), pos(rng), random_rotation());
    std::vector<int> hits;
    for (std::size_t b = 0; b < single_models.size(); ++b)
      if (!Checker(*single_models[b]).valid(query_for(0, q))) hits.push_back(static_cast<int>(b));
    CollisionReport rep;
    const bool ok = checker.valid(query_for(0, q), &rep);
    EXPECT_EQ(ok, hits.empty()) << "query " << i;
    if (!ok) {
      ++invalid;
      EXPECT_EQ(rep.a, link_ref(0, 0));
      EXPECT_EQ(rep.b.kind, BodyRef::Kind::Static);
      EXPECT_NE(std::find(hits.begin(), hits.end(), rep.b.index), hits.end())
          << "query " << i << " reports body " << rep.b.index << " which does not collide alone";
    }
    // Distance: the smallest over the bodies alone.
    if (i % 10 == 0) {
      double best = std::numeric_limits<double>::infinity();
      for (const auto& sm : single_models)
        best = std::min(best, Checker(*sm).distance(query_for(0, q)));
      EXPECT_NEAR(checker.distance(query_for(0, q)), best, 1e-9) << "query " << i;
    }
  }
  EXPECT_GT(invalid, 20);
  EXPECT_LT(invalid, 280);
}

// -------------------------------------------------------------------- self-collision
// A fixed base (0.4 x 0.4 x 0.2 about the origin), an upper arm (0.1 x 0.1 x 1) on a joint
// about y at the base's top (z = 0.1), a forearm 1.1 long on a joint about y at the upper
// arm's end.
World arm_world() {
  World w;
  Robot r;
  r.name = "arm";
  r.base = world::BaseType::Fixed;
  world::Link base{"base", {geom(Box{{0.4, 0.4, 0.2}})}, {}};
  world::Link upper{"upper", {geom(Box{{0.1, 0.1, 1.0}}, translation(0, 0, 0.5))}, {}};
  world::Link fore{"fore", {geom(Box{{0.1, 0.1, 1.1}}, translation(0, 0, 0.55))}, {}};
  r.links = {base, upper, fore};
  r.joints = {
      {"j1", world::JointType::Revolute, 0, 1, translation(0, 0, 0.1), {0, 1, 0}, -kPi, kPi},
      {"j2", world::JointType::Revolute, 1, 2, translation(0, 0, 1.0), {0, 1, 0}, -kPi, kPi}};
  r.initial = {0, 0};
  w.robots.push_back(r);
  return w;
}

TEST(CollisionSelf, FoldingArm) {
  World w = arm_world();
  {
    const CollisionModel m(w);
    const Checker c(m);
    EXPECT_TRUE(valid_at(c, {0, 0}));
    // Upper arm laid flat along x: it overlaps the base, but they are adjacent (skipped).
    EXPECT_TRUE(valid_at(c, {kPi / 2, 0}));
    // Forearm folded 135°: its tip reaches (0.78, 0, 0.32), clear of the base.
    EXPECT_TRUE(valid_at(c, {0, 3 * kPi / 4}));
    // Folded right back (π): the forearm runs from z = 1.1 down to 0.0, 0.1 into the base.
    CollisionReport rep;
    EXPECT_FALSE(valid_at(c, {0, kPi}, &rep));
    EXPECT_TRUE(rep.collision);
    EXPECT_EQ(rep.a, link_ref(0, 0));
    EXPECT_EQ(rep.b, link_ref(0, 2));
    EXPECT_EQ(rep.describe(w), "link 'arm/base' collides with link 'arm/fore'");
    // Without the self-collision check it passes (nothing else is in the world).
    Query q = query_for(0, {0, kPi});
    q.self_collision = false;
    EXPECT_TRUE(c.valid(q));
    // Folded to 170°: the forearm's tip is at z ≈ 0.02, still in the base.
    EXPECT_FALSE(valid_at(c, {0, kPi * 170 / 180}));
    // Folded to 150°: tip at 1.1 - 1.1 cos 30° ≈ 0.147 minus the box's half-width 0.05 ·
    // sin 30°: above the base's top (0.1), and 0.55 out along x, beyond the base's 0.2.
    EXPECT_TRUE(valid_at(c, {0, kPi * 150 / 180}));
  }
  // allowed_collisions honoured when the model is built.
  w.allowed_collisions.emplace_back(link_ref(0, 2), link_ref(0, 0));
  const CollisionModel m(w);
  const Checker c(m);
  EXPECT_TRUE(valid_at(c, {0, kPi}));
}

// -------------------------------------------------------------------------- contacts
// A table (2 x 1 x 0.1 at z = 0.7, top at 0.75) whose top is support 0 (body = the table),
// a crate (0.2 cube) that rests on it, a tray on the floor carrying a support of its own, a
// cup on the tray, and a free probe robot.
World table_world() {
  World w;
  w.statics.push_back(body("table", translation(0, 0, 0.7), {geom(Box{{2, 1, 0.1}})}));
  w.robots.push_back(flyer("probe", {geom(Box{{0.2, 0.2, 0.2}})}));
  Object crate;
  crate.name = "crate";
  crate.collision = {geom(Box{{0.2, 0.2, 0.2}})};
  crate.initial = translation(0.3, 0, 0.85);
  Object tray;
  tray.name = "tray";
  tray.collision = {geom(Box{{0.6, 0.6, 0.1}})};
  tray.initial = translation(3, 0, 0.05);
  Object cup;
  cup.name = "cup";
  cup.collision = {geom(Cylinder{0.05, 0.1})};
  cup.initial = translation(3, 0, 0.15);
  w.objects = {crate, tray, cup};
  world::Support top;
  top.name = "table_top";
  top.body = 0;
  top.frame = translation(0, 0, 0.75);
  top.min = {-1, -0.5};
  top.max = {1, 0.5};
  world::Support floor;
  floor.name = "floor";
  floor.min = {-10, -10};
  floor.max = {10, 10};
  world::Support tray_top;
  tray_top.name = "tray_top";
  tray_top.object = 1;
  tray_top.frame = translation(0, 0, 0.05);
  tray_top.min = {-0.3, -0.3};
  tray_top.max = {0.3, 0.3};
  w.supports = {top, floor, tray_top};
  w.placements.push_back({"on_table", 0, 0, translation(0, 0, 0.1), true});
  w.placements.push_back({"tray_on_floor", 1, 1, translation(0, 0, 0.05), true});
  w.placements.push_back({"cup_on_tray", 2, 2, translation(0, 0, 0.05), true});
  return w;
}

TEST(CollisionContacts, BoxRestingOnATable) {
  const World w = table_world();
  const CollisionModel m(w);
  const Checker c(m);
  const Pose rest = translation(0.3, 0, 0.85);  // bottom exactly on the top (z = 0.75)
  EXPECT_TRUE(c.object_valid({0, rest, 0}, {}));
  // Lifted 1 mm: valid with or without the support named.
  EXPECT_TRUE(c.object_valid({0, translation(0, 0, 0.001) * rest, 0}, {}));
  EXPECT_TRUE(c.object_valid({0, translation(0, 0, 0.001) * rest, -1}, {}));
  // Sunk 2 mm: a resting contact within the 5 mm tolerance, but a collision without the
  // support, or with a tolerance of 1 mm.
  const Pose sunk2mm = translation(0, 0, -0.002) * rest;
  EXPECT_TRUE(c.object_valid({0, sunk2mm, 0}, {}));
  EXPECT_FALSE(c.object_valid({0, sunk2mm, -1}, {}));
  EXPECT_FALSE(c.object_valid({0, sunk2mm, 0}, {}, nullptr, 0.001));
  // Sunk 2 cm: deeper than the tolerance.
  CollisionReport rep;
  EXPECT_FALSE(c.object_valid({0, translation(0, 0, -0.02) * rest, 0}, {}, &rep));
  EXPECT_TRUE(rep.collision);
  EXPECT_EQ(rep.a, object_ref(0));
  EXPECT_EQ(rep.b, static_ref(0));
  EXPECT_EQ(rep.describe(w), "object 'crate' collides with static body 'table'");
  // Resting on the floor support (no body) the table is no contact: pushed 2 mm into its
  // side it collides.
  EXPECT_FALSE(c.object_valid({0, translation(1.098, 0, 0.7), 1}, {}));
  EXPECT_TRUE(c.object_valid({0, translation(1.102, 0, 0.7), 1}, {}));

  // The cup on the tray (a support carried by an object): a resting contact with the tray.
  const std::vector<ObjectAt> tray{{1, w.objects[1].initial, 1}};
  EXPECT_TRUE(c.object_valid({2, w.objects[2].initial, 2}, tray));
  EXPECT_TRUE(c.object_valid({2, translation(0, 0, -0.003) * w.objects[2].initial, 2}, tray));
  EXPECT_FALSE(c.object_valid({2, translation(0, 0, -0.003) * w.objects[2].initial, -1}, tray));
  EXPECT_FALSE(c.object_valid({2, translation(0, 0, -0.03) * w.objects[2].initial, 2}, tray, &rep));
  EXPECT_EQ(rep.a, object_ref(2));
  EXPECT_EQ(rep.b, object_ref(1));
  // The tray, checked with the cup resting on it among the others, is fine too.
  EXPECT_TRUE(c.object_valid(tray[0], {{2, translation(0, 0, -0.003) * w.objects[2].initial, 2}}));

  // The initial state: each object rests on the support its pose realises.
  const std::vector<ObjectAt> init = initial_objects(w);
  ASSERT_EQ(init.size(), 3u);
  EXPECT_EQ(init[0].support, 0);
  EXPECT_EQ(init[1].support, 1);
  EXPECT_EQ(init[2].support, 2);
  for (std::size_t i = 0; i < init.size(); ++i) {
    std::vector<ObjectAt> others;
    for (std::size_t k = 0; k < init.size(); ++k)
      if (k != i) others.push_back(init[k]);
    EXPECT_TRUE(c.object_valid(init[i], others)) << w.objects[i].name;
  }
}

TEST(CollisionContacts, RobotAmongRestingObjects) {
  World w = table_world();
  w.robots.push_back(flyer("second", {geom(Box{{0.2, 0.2, 0.2}})}));
  w.robots[1].initial = at(-3, 0, 0.1);
  const CollisionModel m(w);
  const Checker c(m);
  const Query init = initial_query(w, 0, at(0, 2, 0.5));
  ASSERT_EQ(init.objects.size(), 3u);
  ASSERT_EQ(init.robots.size(), 1u);
  EXPECT_EQ(init.robots[0].composition.robot, 1);
  EXPECT_EQ(init.robots[0].q, w.robots[1].initial);
  EXPECT_TRUE(c.valid(init));
  // Next to the crate (and 5 cm above the table), 1 mm apart; then 1 mm into it.
  Query q = init;
  q.q = at(0.501, 0, 0.9);
  EXPECT_TRUE(c.valid(q));
  q.q = at(0.499, 0, 0.9);
  CollisionReport rep;
  EXPECT_FALSE(c.valid(q, &rep));
  EXPECT_EQ(rep.a, link_ref(0, 0));
  EXPECT_EQ(rep.b, object_ref(0));
  // On the other robot.
  q.q = at(-2.9, 0.05, 0.1);
  EXPECT_FALSE(c.valid(q, &rep));
  EXPECT_EQ(rep.b, link_ref(1, 0));
  EXPECT_EQ(rep.describe(w), "link 'probe/body' collides with link 'second/body'");
  // An object the query does not list is not there.
  q.q = at(0.3, 0, 0.9);  // where the crate is
  q.objects.clear();
  EXPECT_TRUE(c.valid(q));
  // An allowed pair is no collision.
  w.allowed_collisions.emplace_back(link_ref(0, 0), object_ref(0));
  q = init;
  q.q = at(0.45, 0, 0.9);
  EXPECT_TRUE(c.valid(q));
}

// A forklift: planar base "body" (1 x 0.6 x 0.5 on the floor), forks (0.4 x 0.4 x 0.02) on
// a prismatic lift at (0.7, 0, 0.05); a crate 0.6 long that overhangs the forks by 0.1 in
// front, held by a grasp that sets it exactly on the forks (its bottom on their top); a
// wall 0.2 thick whose face is at x = 1.95.
World forklift_world() {
  World w;
  w.statics.push_back(body("wall", translation(2.05, 0, 1), {geom(Box{{0.2, 2, 2}})}));
  Robot r;
  r.name = "fork";
  r.base = world::BaseType::Planar;
  r.position_min = {-5, -5, 0};
  r.position_max = {5, 5, 0};
  world::Link b{"body", {geom(Box{{1, 0.6, 0.5}}, translation(0, 0, 0.25))}, {}};
  world::Link f{"forks", {geom(Box{{0.4, 0.4, 0.02}}, translation(0, 0, 0.01))}, {}};
  r.links = {b, f};
  r.joints = {
      {"lift", world::JointType::Prismatic, 0, 1, translation(0.7, 0, 0.05), {0, 0, 1}, 0, 1.5}};
  r.initial = {0, 0, 0, 0};
  w.robots.push_back(r);
  Object crate;
  crate.name = "crate";
  crate.collision = {geom(Box{{0.6, 0.2, 0.2}})};
  crate.initial = translation(-3, 0, 0.1);
  w.objects.push_back(crate);
  world::Grasp g;
  g.name = "on_forks";
  g.object = 0;
  g.robot = 0;
  g.link = 1;
  g.base = translation(0, 0, 0.02 + 0.1);
  w.grasps.push_back(g);
  world::Grasp sunk = g;
  sunk.name = "sunk_2cm";
  sunk.base = translation(0, 0, 0.1);
  w.grasps.push_back(sunk);
  world::Grasp sunk_little = g;
  sunk_little.name = "sunk_2mm";
  sunk_little.base = translation(0, 0, 0.118);
  w.grasps.push_back(sunk_little);
  return w;
}

TEST(CollisionContacts, CarriedBoxOnForks) {
  const World w = forklift_world();
  const CollisionModel m(w);
  Checker c(m);
  auto carrying = [&](int grasp, Config q) {
    Query out;
    out.composition.grasp(w, grasp);
    out.q = std::move(q);
    return out;
  };
  auto composition = [&](int grasp) { return carrying(grasp, {}).composition; };
  // The grasp contact (the crate on the forks) is checked once per composition, by
  // attachment_valid: exactly on the forks, and 2 mm into them, are contacts within the
  // 5 mm tolerance; 2 cm into them is a collision with the link that carries it.
  CollisionReport rep;
  EXPECT_TRUE(c.attachment_valid(composition(0), &rep)) << rep.describe(w);
  EXPECT_TRUE(c.attachment_valid(composition(2)));
  EXPECT_FALSE(c.attachment_valid(composition(1), &rep));
  EXPECT_TRUE(rep.collision);
  EXPECT_EQ(rep.a, object_ref(0));
  EXPECT_EQ(rep.b, link_ref(0, 1));
  EXPECT_EQ(rep.describe(w), "object 'crate' collides with link 'fork/forks'");
  // A tighter tolerance turns the 2 mm contact into a collision, a looser one accepts 2 cm.
  EXPECT_FALSE(c.attachment_valid(composition(2), nullptr, 0.001));
  EXPECT_TRUE(c.attachment_valid(composition(1), nullptr, 0.03));
  // Nothing carried: nothing to check.
  EXPECT_TRUE(c.attachment_valid(query_for(0, {}).composition));
  // valid() leaves the grasp contact to attachment_valid (header: "skipped by every query"),
  // so even the 2 cm grasp passes there.
  EXPECT_TRUE(c.valid(carrying(1, {0.9, 0, 0, 1.0})));

  // Lifted 1 m, 1 m from the wall: the crate's front is at 1.9, the wall's face at 1.95.
  EXPECT_TRUE(c.valid(carrying(0, {0.9, 0, 0, 1.0}), &rep)) << rep.describe(w);
  // 10 cm further: the crate's front (2.0) is in the wall, the forks' (1.9) are not.
  EXPECT_FALSE(c.valid(carrying(0, {1.0, 0, 0, 1.0}), &rep));
  EXPECT_EQ(rep.a, object_ref(0));
  EXPECT_EQ(rep.b, static_ref(0));
  EXPECT_EQ(rep.describe(w), "object 'crate' collides with static body 'wall'");
  // Without the crate the forklift is fine there.
  EXPECT_TRUE(c.valid(query_for(0, {1.0, 0, 0, 1.0})));
  // Lowered, the crate (0.4 to 1.0 along x) meets the forklift's own body (front at 0.5):
  // that is no grasp contact, and valid() catches it.
  EXPECT_FALSE(c.valid(carrying(0, {0, 0, 0, 0}), &rep));
  EXPECT_EQ(rep.a, object_ref(0));
  EXPECT_EQ(rep.b, link_ref(0, 0));
  EXPECT_TRUE(c.valid(carrying(0, {0, 0, 0, 0.5})));
  // Turned away from the wall (θ = π): the crate points away from it.
  EXPECT_TRUE(c.valid(carrying(0, {1.0, 0, kPi, 1.0})));

  // A lid stacked on the crate: its contact with the crate is checked the same way.
  World w2 = w;
  Object lid;
  lid.name = "lid";
  lid.collision = {geom(Box{{0.6, 0.2, 0.02}})};
  w2.objects.push_back(lid);
  const CollisionModel m2(w2);
  const Checker c2(m2);
  world::Composition stack = composition(0);
  stack.stack(1, 0, translation(0, 0, 0.11));  // lid bottom on the crate's top
  EXPECT_EQ(stack.check(w2), "");
  EXPECT_TRUE(c2.attachment_valid(stack));
  world::Composition sunk_lid = composition(0);
  sunk_lid.stack(1, 0, translation(0, 0, 0.09));  // 2 cm into the crate
  EXPECT_FALSE(c2.attachment_valid(sunk_lid, &rep));
  EXPECT_EQ(rep.a, object_ref(1));
  EXPECT_EQ(rep.b, object_ref(0));
  // With the stack, lifted 1 m beside the wall: fine; 0.06 further the crate hits it.
  Query sq;
  sq.composition = stack;
  sq.q = {0.9, 0, 0, 1.0};
  EXPECT_TRUE(c2.valid(sq));
  sq.q = {0.96, 0, 0, 1.0};
  EXPECT_FALSE(c2.valid(sq, &rep));
  EXPECT_EQ(rep.b, static_ref(0));
}

TEST(CollisionContacts, OtherRobotsBlock) {
  World w;
  w.robots.push_back(flyer("a", {geom(Box{{1, 1, 1}})}));
  w.robots.push_back(flyer("b", {geom(Box{{1, 1, 1}})}));
  Object crate;
  crate.name = "crate";
  crate.collision = {geom(Box{{0.4, 0.4, 0.4}})};
  w.objects.push_back(crate);
  const CollisionModel m(w);
  const Checker c(m);
  Query q = query_for(0, at(0, 0, 0));
  q.robots.push_back({world::Composition{1, {}}, at(1.001, 0, 0)});
  EXPECT_TRUE(c.valid(q));
  q.robots[0].q = at(0.999, 0, 0);
  CollisionReport rep;
  EXPECT_FALSE(c.valid(q, &rep));
  EXPECT_EQ(rep.a, link_ref(0, 0));
  EXPECT_EQ(rep.b, link_ref(1, 0));
  // Robot b carries the crate 0.7 above its centre (crate spans z 0.5 to 0.9 there).
  world::Composition carrying{1, {}};
  carrying.attachments.push_back({0, 0, -1, translation(0, 0, 0.7)});
  EXPECT_EQ(carrying.check(w), "");
  q.robots[0] = {carrying, at(0, 0, -2)};  // b below a: crate spans z -1.5 to -1.1
  EXPECT_TRUE(c.valid(q));
  q.robots[0].q = at(0, 0, -1.41);  // crate top at -0.51: clear by 1 cm; b's top at -0.91
  EXPECT_TRUE(c.valid(q));
  q.robots[0].q = at(0, 0, -1.39);  // crate top at -0.49: 1 cm into a
  EXPECT_FALSE(c.valid(q, &rep));
  EXPECT_EQ(rep.a, link_ref(0, 0));
  EXPECT_EQ(rep.b, object_ref(0));
  EXPECT_NEAR(c.distance([&] {
    Query d = q;
    d.robots[0].q = at(0, 0, -1.5);  // crate top at -0.6
    return d;
  }()),
              0.1, 1e-6);
}

// ----------------------------------------------------------------------- motions
// A planar robot with a 2 cm cube, moving along x at z = 0 through walls 5 mm thick.
World wall_world(const std::vector<double>& wall_x) {
  World w;
  for (std::size_t i = 0; i < wall_x.size(); ++i)
    w.statics.push_back(
        body("wall" + std::to_string(i), translation(wall_x[i], 0, 0), {geom(Box{{0.005, 2, 2}})}));
  Robot r;
  r.name = "slider";
  r.base = world::BaseType::Planar;
  r.position_min = {-2, -2, 0};
  r.position_max = {2, 2, 0};
  r.links = {world::Link{"cube", {geom(Box{{0.02, 0.02, 0.02}})}, {}}};
  w.robots.push_back(r);
  return w;
}

TEST(CollisionMotion, ThinWall) {
  const World w = wall_world({0.0});
  const CollisionModel m(w);
  const Checker c(m);
  const Config a{-1, 0, 0}, b{1, 0, 0};
  const Query q = query_for(0, {});
  EXPECT_TRUE(valid_at(c, a));
  EXPECT_TRUE(valid_at(c, b));
  // Resolution 0.01: 2 m of swept distance in 200 steps; the cube meets the wall whenever
  // |x| < 0.0125, an interval of 0.025 > 0.01, so some sample lands in it. The middle (x = 0),
  // checked first, is it: one exact check (the ends' boxes are far from the wall).
  MotionResult r = c.motion_valid(q, a, b);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.checked, 1);
  EXPECT_DOUBLE_EQ(r.first_invalid, 0.5);
  EXPECT_EQ(r.report.b, static_ref(0));
  // In order the first invalid sample is k = 99 (x = -0.01: the cube spans [-0.02, 0]);
  // k = 98 (x = -0.02) is 7.5 mm clear. 100 checks (k = 0 .. 99).
  MotionOptions in_order;
  in_order.in_order = true;
  r = c.motion_valid(q, a, b, in_order);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.checked, 100);
  EXPECT_DOUBLE_EQ(r.first_invalid, 99.0 / 200);
  // Coarse segments step over it: 3 segments sample x = -1, -1/3, 1/3, 1 and miss the wall.
  MotionOptions coarse;
  coarse.segments = 3;
  r = c.motion_valid(q, a, b, coarse);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.checked, 0);  // every sample's box is clear of the wall's
  EXPECT_EQ(r.first_invalid, 1);
  coarse.in_order = true;
  EXPECT_TRUE(c.motion_valid(q, a, b, coarse).valid);
  coarse.segments = 2;  // x = 0 is a sample
  r = c.motion_valid(q, a, b, coarse);
  EXPECT_FALSE(r.valid);
  EXPECT_DOUBLE_EQ(r.first_invalid, 0.5);
  // A finer resolution than the default finds it too; a coarse one can miss it.
  MotionOptions res;
  res.resolution = 0.3;  // ceil(2 / 0.3) = 7 segments: x = -1 + 2k/7, never within 1.25 cm of 0
  EXPECT_TRUE(c.motion_valid(q, a, b, res).valid);
  res.resolution = 0.001;
  EXPECT_FALSE(c.motion_valid(q, a, b, res).valid);

  // Parallel to the wall, 1 m from it: valid; in order every sample is checked
  // (segments = ceil(2 / 0.01)); box advancement needs no exact check at all.
  const int n = static_cast<int>(std::ceil(2.0 / 0.01));
  r = c.motion_valid(q, Config{-1, -1, 0}, Config{-1, 1, 0}, in_order);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.checked, n + 1);
  r = c.motion_valid(q, Config{-1, -1, 0}, Config{-1, 1, 0});
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.checked, 0);
  // Turning on the spot: swept distance = π/2 × the cube's half diagonal (√3 / 100).
  const double turn = kPi / 2 * 0.01 * std::sqrt(3.0);
  r = c.motion_valid(q, Config{-1, 0, 0}, Config{-1, 0, kPi / 2}, in_order);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.checked, static_cast<int>(std::ceil(turn / 0.01)) + 1);
  // A zero-length motion checks its end points (in order); far from the wall, none exactly.
  EXPECT_EQ(c.motion_valid(q, a, a, in_order).checked, 2);
  EXPECT_EQ(c.motion_valid(q, a, a).checked, 0);
  // An invalid end point is reported at once.
  r = c.motion_valid(q, Config{0, 0, 0}, b);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.checked, 1);
  EXPECT_EQ(r.first_invalid, 0);
  // Towards the wall, the samples are walked in order: the first invalid one is x = -0.01
  // (k = 99 of 100); the ones before it whose boxes touch the wall's are checked exactly.
  r = c.motion_valid(q, a, Config{0, 0, 0});
  EXPECT_FALSE(r.valid);
  EXPECT_DOUBLE_EQ(r.first_invalid, 0.99);
  EXPECT_LE(r.checked, 3);
}

TEST(CollisionMotion, InOrderReportsTheFirstCollision) {
  // Wall 0 at x = -0.3, wall 1 at x = 0.
  const World w = wall_world({-0.3, 0.0});
  const CollisionModel m(w);
  const Checker c(m);
  const Config a{-1, 0, 0}, b{1, 0, 0};
  const Query q = query_for(0, {});
  MotionResult r = c.motion_valid(q, a, b);  // bisection: the midpoint x = 0 first
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.report.b, static_ref(1));
  EXPECT_DOUBLE_EQ(r.first_invalid, 0.5);
  MotionOptions o;
  o.in_order = true;
  r = c.motion_valid(q, a, b, o);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.report.b, static_ref(0));
  // x = -1 + k / 100 first within 1.25 cm of -0.3 at k = 69 (x = -0.31).
  EXPECT_DOUBLE_EQ(r.first_invalid, 69.0 / 200);
  EXPECT_EQ(r.checked, 70);
  EXPECT_EQ(r.report.describe(w), "link 'slider/cube' collides with static body 'wall0'");
  // Backwards, in order, wall 1 comes first.
  r = c.motion_valid(q, b, a, o);
  EXPECT_EQ(r.report.b, static_ref(1));
  EXPECT_DOUBLE_EQ(r.first_invalid, 99.0 / 200);
}

TEST(CollisionMotion, ContinuousFindsWallsOfAnyThickness) {
  // A wall 1 mm thick at x = 0 (the cube meets it when |x| < 0.0105), and a coarse
  // resolution of 0.5 m: the sampled check steps over the wall, the continuous one does not.
  World w = wall_world({});
  w.statics.push_back(body("foil", Pose::Identity(), {geom(Box{{0.001, 2, 2}})}));
  const CollisionModel m(w);
  const Checker c(m);
  const Config a{-1, 0, 0}, b{1, 0, 0};
  const Query q = query_for(0, {});
  MotionOptions coarse;
  coarse.resolution = 0.3;  // 7 segments, none within 1 cm of x = 0
  const MotionResult stepped = c.motion_valid(q, a, b, coarse);
  EXPECT_TRUE(stepped.valid);
  EXPECT_FALSE(stepped.clear_between) << "the boxes' gaps do not cover the step over the foil";
  MotionOptions cont = coarse;
  cont.continuous = true;
  MotionResult r = c.motion_valid(q, a, b, cont);
  EXPECT_FALSE(r.valid);
  // It stops where the clearance drops under 1e-4: x within 0.1 mm before contact at
  // x = -0.0105, i.e. s = (1 - 0.0105) / 2 = 0.49475, less at most 0.00005.
  EXPECT_LE(r.first_invalid, 0.49475 + 1e-9);
  EXPECT_GE(r.first_invalid, 0.49475 - 0.00005 - 1e-9);
  EXPECT_TRUE(r.report.collision);
  EXPECT_EQ(r.report.b, static_ref(0));
  // Parallel to the foil, 2 cm away: valid, in few steps (the clearance is large). At a 1 cm
  // resolution the grid's gaps (the 2 cm less the cube's half-width of 1.05 cm) cover it.
  r = c.motion_valid(q, Config{-0.03, -1, 0}, Config{-0.03, 1, 0}, cont);
  EXPECT_TRUE(r.valid);
  EXPECT_GE(r.checked, 2);
  EXPECT_TRUE(c.motion_valid(q, Config{-0.03, -1, 0}, Config{-0.03, 1, 0}).clear_between);
  // Ending 1 cm short of the foil: valid.
  r = c.motion_valid(q, a, Config{-0.0205, 0, 0}, cont);
  EXPECT_TRUE(r.valid);
  // A start already in contact.
  r = c.motion_valid(q, Config{0, 0, 0}, b, cont);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.first_invalid, 0);
}

/// forklift_world() with a second forklift, "other", the same as the first.
World two_forklifts_world() {
  World w = forklift_world();
  w.robots.push_back(w.robots[0]);
  w.robots[1].name = "other";
  return w;
}

TEST(CollisionMotion, BoxAdvancementGivesTheGridsAnswer) {
  // Box advancement skips samples, never changes the answer: over random motions of the
  // forklift (alone, and carrying the crate) among the wall, the crate and a second forklift,
  // with statics on or off, it agrees with checking every sample in order, and checks fewer.
  const World w = two_forklifts_world();
  const CollisionModel m(w);
  const Checker c(m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-4.5, 4.5), th(-kPi, kPi), lift(0, 1.5);
  auto random_q = [&] { return Config{xy(rng), xy(rng), th(rng), lift(rng)}; };
  MotionOptions all;
  all.in_order = true;
  int agree = 0, invalid = 0;
  long exact = 0, every = 0;
  for (int i = 0; i < 300; ++i) {
    Query q = query_for(0, {});
    if (i % 2) q.composition.grasp(w, 0);
    q.statics = i % 3 != 0;
    q.self_collision = q.statics;
    q.check_bounds = q.statics;
    q.objects = {{0, translation(xy(rng), xy(rng), 0.1), -1}};
    q.robots = {{world::Composition{1, {}}, random_q()}};
    const Config a = random_q(), b = random_q();
    const MotionResult fast = c.motion_valid(q, a, b), full = c.motion_valid(q, a, b, all);
    agree += fast.valid == full.valid;
    invalid += !full.valid;
    if (full.valid) {
      exact += fast.checked;
      every += full.checked;
    }
  }
  EXPECT_EQ(agree, 300);
  EXPECT_GT(invalid, 30);  // both answers are exercised
  EXPECT_LT(exact, every / 2);
}

/// Motion i, a -> b, checked on the grid: found invalid (counted in `invalid`), it must not be
/// certified clear between the samples; certified (counted in `certified`), the continuous
/// check must pass it too.
void expect_certificate_holds(const Checker& c, const Query& q, const Config& a, const Config& b,
                              int i, int& certified, int& invalid) {
  MotionOptions grid, continuous;
  continuous.continuous = true;
  const MotionResult g = c.motion_valid(q, a, b, grid);
  if (!g.valid) {
    ++invalid;
    EXPECT_FALSE(g.clear_between) << "motion " << i;
    return;
  }
  if (!g.clear_between) return;
  ++certified;
  EXPECT_TRUE(c.motion_valid(q, a, b, continuous).valid)
      << "motion " << i << " certified but refused continuously";
}

TEST(CollisionMotion, BoxGapsCoveringTheMotionMeanTheContinuousCheckPasses) {
  // MotionResult::clear_between: the grid's boxes cover every configuration between the
  // samples, so the continuous check (which callers then skip) would find the motion valid.
  // Random motions of the forklift (alone and carrying the crate) among the wall, the crate
  // and a second forklift; short ones in the open room are certified, and none that a
  // continuous check refuses.
  const World w = two_forklifts_world();
  const CollisionModel m(w);
  const Checker c(m);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> xy(-4.5, 4.5), th(-kPi, kPi), lift(0, 1.5),
      step(-0.6, 0.6);
  MotionOptions grid;
  int certified = 0, invalid_grid = 0;
  for (int i = 0; i < 400; ++i) {
    Query q = query_for(0, {});
    if (i % 2) q.composition.grasp(w, 0);
    q.objects = {{0, translation(xy(rng), xy(rng), 0.1), -1}};
    q.robots = {{world::Composition{1, {}}, Config{xy(rng), xy(rng), th(rng), lift(rng)}}};
    const Config a{xy(rng), xy(rng), th(rng), lift(rng)};
    // Short motions as often as long ones: those are the ones the boxes can cover.
    const Config b = i % 4 < 2 ? Config{a[0] + step(rng), a[1] + step(rng), a[2] + step(rng), a[3]}
                               : Config{xy(rng), xy(rng), th(rng), lift(rng)};
    expect_certificate_holds(c, q, a, b, i, certified, invalid_grid);
  }
  EXPECT_GT(certified, 100);  // 225 of 400 when written
  EXPECT_GT(invalid_grid, 50);
  // Far from everything and not moving at all.
  const Query alone = query_for(0, {});
  EXPECT_TRUE(
      c.motion_valid(alone, Config{0, 0, 0, 0.5}, Config{0.3, 0.2, 0.4, 0.5}, grid).clear_between);
  EXPECT_FALSE(
      c.motion_valid(alone, Config{0, 0, 0, 0.5}, Config{0, 0, 0, 0.5}, grid).clear_between);
}

TEST(CollisionMotion, BodiesOnlyBoxGapsCoverFromTheMiddleOut) {
  // Against bodies alone (no statics, no self-collision: the roadmaps' checks per body), the
  // gaps cover samples on both sides of each sample they are taken at, spans split round their
  // middle: the grid's answer still (every sample in order), and motions certified clear
  // between the samples pass the continuous check.
  const World w = two_forklifts_world();
  const CollisionModel m(w);
  const Checker c(m);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> xy(-4.5, 4.5), th(-kPi, kPi), lift(0, 1.5),
      step(-1.5, 1.5);
  MotionOptions grid, all;
  all.in_order = true;
  int certified = 0, invalid = 0;
  for (int i = 0; i < 400; ++i) {
    Query q = query_for(0, {});
    if (i % 2) q.composition.grasp(w, 0);
    q.statics = false;
    q.self_collision = false;
    q.check_bounds = false;
    const Config a{xy(rng), xy(rng), th(rng), lift(rng)};
    const Config b{a[0] + step(rng), a[1] + step(rng), a[2] + step(rng), lift(rng)};
    // The other forklift, or the crate, near the motion's middle.
    const double u = std::uniform_real_distribution<double>(0.2, 0.8)(rng);
    const double x = a[0] + u * (b[0] - a[0]) + step(rng), y = a[1] + u * (b[1] - a[1]) + step(rng);
    if (i % 4 < 2)
      q.robots = {{world::Composition{1, {}}, Config{x, y, th(rng), lift(rng)}}};
    else
      q.objects = {{0, translation(x, y, 0.1), -1}};
    ASSERT_EQ(c.motion_valid(q, a, b, grid).valid, c.motion_valid(q, a, b, all).valid)
        << "motion " << i;
    expect_certificate_holds(c, q, a, b, i, certified, invalid);
  }
  EXPECT_GT(certified, 100);
  EXPECT_GT(invalid, 50);
}

TEST(CollisionMotion, ContinuousChecksContactPairsWithWhatOtherRobotsCarry) {
  // A contact allowance (the mover's forks against the crate, as transit roadmaps give) is
  // left out of the distances the advancement steps by; between the end points it is checked
  // on the grid, also when the crate rides on another robot. The mover's forks pass through
  // the crate that "fork" holds up, nothing else touching.
  World w = forklift_world();
  w.robots.push_back(w.robots[0]);
  w.robots[1].name = "mover";
  const CollisionModel m(w);
  const Checker c(m);
  Query q = query_for(1, {});
  world::Composition holding{0, {}};
  holding.grasp(w, 0);
  q.robots = {{holding, Config{0, 0, 0, 0.5}}};
  q.contacts = {{link_ref(1, 1), {BodyRef::Kind::Object, 0, -1}, 0.005}};
  const Config a{1.4, -2, kPi, 0.6}, b{1.4, 2, kPi, 0.6};
  q.q = a;
  EXPECT_TRUE(c.valid(q));
  q.q = Config{1.4, 0, kPi, 0.6};
  EXPECT_FALSE(c.valid(q)) << "the forks are in the crate";
  MotionOptions grid, continuous;
  continuous.continuous = true;
  EXPECT_FALSE(c.motion_valid(q, a, b, grid).valid);
  EXPECT_FALSE(c.motion_valid(q, a, b, continuous).valid);
  // Past the crate's end it is clear.
  const Config a2{1.4, -2, kPi, 0.9}, b2{1.4, 2, kPi, 0.9};
  EXPECT_TRUE(c.motion_valid(q, a2, b2, continuous).valid);
}

TEST(CollisionMotion, CarriedObjectWidensTheSweep) {
  // The forklift turning on the spot with the crate: its swept distance counts the crate's
  // reach, so more samples are checked than without it.
  const World w = forklift_world();
  const CollisionModel m(w);
  const Checker c(m);
  Query with;
  with.composition.grasp(w, 0);
  const Query without = query_for(0, {});
  const Config a{-2, 0, 0, 1.0}, b{-2, 0, 1.0, 1.0};
  MotionOptions all;  // every sample checked, so the counts are the sample counts
  all.in_order = true;
  const MotionResult r1 = c.motion_valid(with, a, b, all), r0 = c.motion_valid(without, a, b, all);
  EXPECT_TRUE(r1.valid);
  EXPECT_TRUE(r0.valid);
  const auto extra = world::attachment_reach(w, with.composition);
  const int n1 = static_cast<int>(std::ceil(world::swept_bound(w.robots[0], a, b, &extra) / 0.01));
  const int n0 = static_cast<int>(std::ceil(world::swept_bound(w.robots[0], a, b) / 0.01));
  EXPECT_GT(n1, n0);
  EXPECT_EQ(r1.checked, n1 + 1);
  EXPECT_EQ(r0.checked, n0 + 1);
}

TEST(CollisionMotion, CarryingMetricKeptPerCompositionGivesTheSameResults) {
  // motion_valid keeps the swept metric of the last carrying composition per thread: motions
  // of alternating compositions (alone, the crate on the forks, the crate 2 cm lower, which
  // widens the levers differently) give exactly the results of a fresh thread, whose caches
  // are empty, checking each motion alone.
  const World w = forklift_world();
  const CollisionModel m(w);
  const Checker c(m);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> xy(-1.5, 1.5), th(-kPi, kPi), lift(0, 1.5);
  auto random_q = [&] { return Config{xy(rng), xy(rng), th(rng), lift(rng)}; };
  int invalid = 0;
  for (int i = 0; i < 60; ++i) {
    Query q = query_for(0, {});
    if (i % 3 == 1) q.composition.grasp(w, 0);
    if (i % 3 == 2) q.composition.grasp(w, 1);
    const Config a = random_q(), b = random_q();
    const MotionResult warm = c.motion_valid(q, a, b);
    MotionResult fresh;
    std::thread([&] { fresh = c.motion_valid(q, a, b); }).join();
    EXPECT_EQ(warm.valid, fresh.valid) << i;
    EXPECT_EQ(warm.checked, fresh.checked) << i;
    EXPECT_EQ(warm.first_invalid, fresh.first_invalid) << i;
    EXPECT_EQ(warm.clear_between, fresh.clear_between) << i;
    invalid += !warm.valid;
  }
  EXPECT_GT(invalid, 5);  // the wall is within reach: both answers are exercised
  EXPECT_LT(invalid, 55);
}

TEST(CollisionMotion, BoxAdvancementAmongManyStaticsGivesTheGridsAnswer) {
  // The static parts near a sample are walked nearest first and dropped whole once their gap
  // to the union of the moving boxes reaches the best so far: among 40 scattered boxes (turned
  // about z, some tilted), the forklift alone and carrying the crate gets the answer of
  // checking every sample in order.
  World w = forklift_world();
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> pos(-4.5, 4.5), size(0.1, 0.4), th(-kPi, kPi),
      tilt(-0.4, 0.4), lift(0, 1.5);
  for (int i = 0; i < 40; ++i) {
    Pose p = translation(pos(rng), pos(rng), size(rng));
    p.rotate(Eigen::AngleAxisd(th(rng), Eigen::Vector3d::UnitZ()));
    if (i % 4 == 0) p.rotate(Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitX()));
    std::string name = "box ";  // (not "s" + to_string(i): GCC 12 warns, -Wrestrict)
    name += std::to_string(i);
    w.statics.push_back(body(name, p, {geom(Box{{size(rng), size(rng), size(rng)}})}));
  }
  const CollisionModel m(w);
  const Checker c(m);
  MotionOptions all;
  all.in_order = true;
  int agree = 0, invalid = 0;
  for (int i = 0; i < 200; ++i) {
    Query q = query_for(0, {});
    if (i % 2) q.composition.grasp(w, 0);
    const Config a{pos(rng), pos(rng), th(rng), lift(rng)};
    // Short motions as often as long ones, so that valid ones come up among the boxes.
    const Config b =
        i % 4 < 2 ? Config{a[0] + 0.3 * tilt(rng), a[1] + 0.3 * tilt(rng), a[2] + tilt(rng), a[3]}
                  : Config{pos(rng), pos(rng), th(rng), lift(rng)};
    const MotionResult fast = c.motion_valid(q, a, b), full = c.motion_valid(q, a, b, all);
    agree += fast.valid == full.valid;
    invalid += !full.valid;
  }
  EXPECT_EQ(agree, 200);
  EXPECT_GT(invalid, 20);
  EXPECT_LT(invalid, 180);
}

TEST(CollisionBoxes, GapIsEigensNormBitForBit) {
  // Box3::distance spells out (o.lo - hi).cwiseMax(lo - o.hi).cwiseMax(0).norm(): the same
  // double, bit for bit, for boxes apart, touching, overlapping and sharing coordinates (the
  // other order of the squares' sum, x + (y + z), differs on a few per cent of such boxes).
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> pos(-5, 5), size(0, 2);
  std::uniform_int_distribution<int> pick(0, 3);
  int differ = 0, apart = 0;
  for (int i = 0; i < 200000; ++i) {
    detail::Box3 a, b;
    for (int k = 0; k < 3; ++k) {
      a.lo[k] = pos(rng);
      a.hi[k] = a.lo[k] + size(rng);
      b.lo[k] = pick(rng) == 0 ? a.hi[k] : pos(rng);  // touching faces, now and then
      b.hi[k] = pick(rng) == 0 ? b.lo[k] : b.lo[k] + size(rng);
      if (i % 7 == 0) b.lo[k] = -0.0, a.hi[k] = 0.0;
    }
    const Eigen::Vector3d gap =
        (b.lo - a.hi).cwiseMax(a.lo - b.hi).cwiseMax(Eigen::Vector3d::Zero());
    const double eigen = gap.norm(), ours = a.distance(b);
    differ += std::memcmp(&eigen, &ours, sizeof(double)) != 0;
    apart += ours > 0;
  }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(apart, 100000);
}

// ----------------------------------------------------------------------- distances
TEST(CollisionDistance, HandComputed) {
  {
    const World w = block_and_probe(Box{{1, 1, 1}});
    const CollisionModel m(w);
    const Checker c(m);
    auto d = [&](const Config& q) { return c.distance(query_for(0, q)); };
    EXPECT_NEAR(d(at(1.3, 0, 0)), 0.3, 1e-6);
    EXPECT_NEAR(d(at(0, -1.25, 0)), 0.25, 1e-6);
    EXPECT_NEAR(d(at(1.3, 1.4, 0)), 0.5, 1e-6);  // gap (0.3, 0.4, 0)
    EXPECT_NEAR(d(at(2, 2, 2)), std::sqrt(3.0), 1e-6);
    EXPECT_NEAR(d(at(0.5 + std::sqrt(0.5) + 0.2, 0, 0, quat(kPi / 4, Eigen::Vector3d::UnitZ()))),
                0.2, 1e-6);
    EXPECT_NEAR(d(at(1.001, 0, 0)), 0.001, 1e-6);
    EXPECT_EQ(d(at(1.0, 0, 0)), 0);  // touching
    EXPECT_EQ(d(at(0.9, 0, 0)), 0);  // overlapping
    EXPECT_EQ(d(at(0, 0, 0)), 0);
  }
  {
    const World w = block_and_probe(Sphere{0.5});
    const CollisionModel m(w);
    const Checker c(m);
    EXPECT_NEAR(c.distance(query_for(0, at(0, 0, 2))), 1.0, 1e-6);
    // Nearest point of the block to (1.5, 1.5, 0) is its edge (0.5, 0.5, 0): √2 away.
    EXPECT_NEAR(c.distance(query_for(0, at(1.5, 1.5, 0))), std::sqrt(2.0) - 0.5, 1e-6);
    EXPECT_EQ(c.distance(query_for(0, at(0.8, 0, 0))), 0);
  }
  {
    const World w = block_and_probe(Capsule{0.2, 1.0});
    const CollisionModel m(w);
    const Checker c(m);
    EXPECT_NEAR(c.distance(query_for(0, at(1, 0, 0))), 0.3, 1e-6);
    EXPECT_NEAR(c.distance(query_for(0, at(0, 0, 2))), 2 - 0.5 - 0.5 - 0.2, 1e-6);
  }
  {
    // Sphere against sphere, and the nearest of several bodies, objects and robots.
    World w;
    w.statics.push_back(body("ball", Pose::Identity(), {geom(Sphere{0.3})}));
    w.statics.push_back(body("far", translation(0, 10, 0), {geom(Box{{1, 1, 1}})}));
    w.robots.push_back(flyer("probe", {geom(Sphere{0.5})}));
    w.robots.push_back(flyer("other", {geom(Box{{1, 1, 1}})}));
    Object o;
    o.name = "crate";
    o.collision = {geom(Box{{0.2, 0.2, 0.2}})};
    w.objects.push_back(o);
    const CollisionModel m(w);
    const Checker c(m);
    EXPECT_NEAR(c.distance(query_for(0, at(1, 0, 0))), 0.2, 1e-6);
    EXPECT_NEAR(c.distance(query_for(0, at(0, 8, 0))), 1.0, 1e-6);  // to "far": 10 - 0.5 - 8.5
    Query q = query_for(0, at(0, 8, 0));
    q.objects.push_back({0, translation(0, 7.2, 0), -1});  // crate top face at 7.3: 0.2 away
    EXPECT_NEAR(c.distance(q), 0.2, 1e-6);
    q.robots.push_back({world::Composition{1, {}}, at(1.1, 8, 0)});  // face at x 0.6: 0.1 away
    EXPECT_NEAR(c.distance(q), 0.1, 1e-6);
    // An allowed pair does not count.
    w.allowed_collisions.emplace_back(link_ref(0, 0), link_ref(1, 0));
    EXPECT_NEAR(c.distance(q), 0.2, 1e-6);
  }
  {
    // Self-distances are not included: the folded arm is 0 only against the world.
    const World w = arm_world();
    const CollisionModel m(w);
    const Checker c(m);
    EXPECT_EQ(c.distance(query_for(0, {0, kPi})), std::numeric_limits<double>::infinity());
  }
}

TEST(CollisionDistance, NearestOfManyBoxesMatchesBruteForce) {
  // Axis-aligned boxes: the distance of two is the gap between them, so the nearest of many
  // (found through the statics' tree and the boxes' bounds, nearest first) can be checked
  // against every pair. Some statics stand on top of each other and some probes touch.
  World w;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-4, 4), size(0.1, 1.2);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes;  // lo, hi
  for (int i = 0; i < 60; ++i) {
    const Eigen::Vector3d c(pos(rng), pos(rng), pos(rng)), e(size(rng), size(rng), size(rng));
    std::string name = "box-";
    name += std::to_string(i);
    w.statics.push_back(body(name, translation(c.x(), c.y(), c.z()), {geom(Box{e})}));
    boxes.emplace_back(c - e / 2, c + e / 2);
  }
  const Eigen::Vector3d probe(0.3, 0.5, 0.2);
  w.robots.push_back(flyer("probe", {geom(Box{probe})}));
  const CollisionModel m(w);
  const Checker c(m);
  int touching = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d p(pos(rng), pos(rng), pos(rng));
    double want = std::numeric_limits<double>::infinity();
    for (const auto& [lo, hi] : boxes) {
      const Eigen::Vector3d gap =
          (lo - (p + probe / 2)).cwiseMax((p - probe / 2) - hi).cwiseMax(Eigen::Vector3d::Zero());
      want = std::min(want, gap.norm());
    }
    touching += want == 0;
    const double got = c.distance(query_for(0, at(p.x(), p.y(), p.z())));
    if (want == 0)
      EXPECT_EQ(got, 0) << "probe at " << p.transpose();
    else
      EXPECT_NEAR(got, want, 1e-6) << "probe at " << p.transpose();
  }
  EXPECT_GT(touching, 5);
  EXPECT_LT(touching, 150);
}

// --------------------------------------------------------------- counters and bounds
TEST(CollisionCounters, CountExactly) {
  World w = block_and_probe(Box{{1, 1, 1}});
  Object o;
  o.name = "crate";
  o.collision = {geom(Box{{0.2, 0.2, 0.2}})};
  w.objects.push_back(o);
  const CollisionModel m(w);
  Checker c(m);
  Counters k = c.counters();
  EXPECT_EQ(k.configurations, 0u);
  EXPECT_EQ(k.motions, 0u);
  EXPECT_EQ(k.narrow_phase, 0u);
  EXPECT_EQ(k.culled, 0u);
  EXPECT_EQ(k.distances, 0u);
  // Far from the block (the static tree rejects it without a count), an object far away:
  // one culled pair, no narrow phase.
  Query q = query_for(0, at(5, 0, 0));
  q.objects.push_back({0, translation(-5, 0, 0), -1});
  EXPECT_TRUE(c.valid(q));
  k = c.counters();
  EXPECT_EQ(k.configurations, 1u);
  EXPECT_EQ(k.narrow_phase, 0u);
  EXPECT_EQ(k.culled, 1u);
  // Overlapping the block: one narrow-phase test that collides.
  q.q = at(0.5, 0, 0);
  EXPECT_FALSE(c.valid(q));
  k = c.counters();
  EXPECT_EQ(k.configurations, 2u);
  EXPECT_EQ(k.narrow_phase, 1u);
  // AABBs overlapping, shapes apart (the rotated probe's corner region): one narrow phase.
  q.q = at(1.05, 1.05, 0, quat(kPi / 4, Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(c.valid(q));
  k = c.counters();
  EXPECT_EQ(k.narrow_phase, 2u);
  EXPECT_EQ(k.culled, 2u);
  // A motion of 3 segments along y far away: box advancement proves its 4 samples clear (their
  // boxes are 4 m from the block) without an exact check; in order, all 4 are checked.
  MotionOptions o3;
  o3.segments = 3;
  EXPECT_TRUE(c.motion_valid(q, at(5, 0, 0), at(5, 3, 0), o3).valid);
  k = c.counters();
  EXPECT_EQ(k.motions, 1u);
  EXPECT_EQ(k.configurations, 3u);
  o3.in_order = true;
  EXPECT_TRUE(c.motion_valid(q, at(5, 0, 0), at(5, 3, 0), o3).valid);
  k = c.counters();
  EXPECT_EQ(k.motions, 2u);
  EXPECT_EQ(k.configurations, 7u);
  EXPECT_EQ(k.culled, 6u);
  // The rotated probe's face is |(0.55, 0.55)| - 0.5 from the block's edge.
  EXPECT_NEAR(c.distance(q), 0.55 * std::sqrt(2.0) - 0.5, 1e-6);
  EXPECT_NEAR(c.distance(q), 0.55 * std::sqrt(2.0) - 0.5, 1e-6);
  k = c.counters();
  EXPECT_EQ(k.distances, 2u);
  EXPECT_EQ(k.configurations, 7u);
  EXPECT_EQ(k.narrow_phase, 2u);
  EXPECT_TRUE(c.object_valid({0, translation(0, 3, 0), -1}, {}));
  EXPECT_EQ(c.counters().configurations, 8u);
  // Out of bounds: counted as a configuration, no geometry.
  EXPECT_FALSE(valid_at(c, at(20, 0, 0)));
  k = c.counters();
  EXPECT_EQ(k.configurations, 9u);
  EXPECT_EQ(k.narrow_phase, 2u);
  c.reset_counters();
  k = c.counters();
  EXPECT_EQ(k.configurations + k.motions + k.narrow_phase + k.culled + k.distances, 0u);
}

TEST(CollisionBounds, ReportedAsOutOfBounds) {
  const World w = block_and_probe(Box{{1, 1, 1}});
  const CollisionModel m(w);
  const Checker c(m);
  CollisionReport rep;
  EXPECT_FALSE(valid_at(c, at(20, 0, 0), &rep));
  EXPECT_TRUE(rep.out_of_bounds);
  EXPECT_FALSE(rep.collision);
  EXPECT_EQ(rep.bounds_message, "base x = 20 of robot 'probe' is outside its bounds [-10, 10]");
  EXPECT_EQ(rep.describe(w), rep.bounds_message);
  // Wrong size, NaN, non-unit quaternion.
  EXPECT_FALSE(valid_at(c, Config{0, 0, 0}, &rep));
  EXPECT_TRUE(rep.out_of_bounds);
  EXPECT_EQ(rep.bounds_message, "robot 'probe' has 7 configuration coordinates, got 3");
  EXPECT_FALSE(valid_at(c, at(std::nan(""), 5, 5), &rep));
  EXPECT_TRUE(rep.out_of_bounds);
  EXPECT_FALSE(valid_at(c, Config{5, 5, 5, 0, 0, 0, 2}, &rep));
  EXPECT_EQ(rep.bounds_message, "base orientation of robot 'probe' is not a unit quaternion");
  // The report is reset by the next query.
  EXPECT_TRUE(valid_at(c, at(5, 5, 5), &rep));
  EXPECT_FALSE(rep.out_of_bounds);
  EXPECT_FALSE(rep.collision);
  EXPECT_EQ(rep.describe(w), "no collision");
  // check_bounds = false: only geometry.
  Query q = query_for(0, at(20, 0, 0));
  q.check_bounds = false;
  EXPECT_TRUE(c.valid(q));
  // A motion that leaves the bounds.
  const MotionResult r = c.motion_valid(query_for(0, {}), at(5, 5, 5), at(12, 5, 5));
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(r.report.out_of_bounds);
  EXPECT_EQ(r.first_invalid, 1);
}

}  // namespace
}  // namespace asymov::collision
