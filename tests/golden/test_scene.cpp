// Unit tests of engine/scene (no GL): what build_scene and the overlays put in a Scene. They
// live beside the golden tests, whose images they explain, and run in every build (label unit).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scene/scene.hpp"
#include "trajectory/trajectory.hpp"
#include "world/scenario.hpp"

namespace {

using namespace asymov;

world::Scenario load(const std::string& name) {
  world::MeshCache meshes;
  auto r = world::load_scenario(
      std::string(ASYMOV_SOURCE_DIR) + "/assets/scenarios/" + name + "/scenario.yaml", meshes);
  if (auto* ds = std::get_if<world::Diagnostics>(&r)) {
    ADD_FAILURE() << name << ": " << (ds->empty() ? "?" : ds->front().str());
    return {};
  }
  return std::get<world::Scenario>(std::move(r));
}

std::size_t visual_shapes(const world::World& w) {
  std::size_t n = 0;
  const auto count = [&](const auto& visual, const auto& collision) {
    n += visual.empty() ? collision.size() : visual.size();
  };
  for (const auto& s : w.statics) count(s.visual, s.collision);
  for (const auto& r : w.robots)
    for (const auto& l : r.links) count(l.visual, l.collision);
  for (const auto& o : w.objects) count(o.visual, o.collision);
  return n;
}

TEST(Scene, EveryShapeOfEveryAssetWorldIsABody) {
  for (const char* name : {"forklifts-blocked", "forklifts-door", "hanoi-p0", "hanoi-p0bis"}) {
    const world::Scenario sc = load(name);
    scene::MeshCache meshes;
    const scene::Scene s =
        scene::build_scene(sc.world, trajectory::initial_state(sc.world), sc.camera, meshes);
    EXPECT_EQ(s.bodies.size(), visual_shapes(sc.world)) << name;
    ASSERT_FALSE(s.bounds.empty()) << name;
    EXPECT_NEAR(s.bounds.min.z(), 0.0f, 1e-4f) << name;  // everything stands on the floor
    EXPECT_FLOAT_EQ(s.camera.eye.x(), static_cast<float>(sc.camera.eye.x())) << name;
  }
}

TEST(Scene, BoxTransformCarriesSizeAndPose) {
  world::World w;
  world::StaticBody b;
  b.name = "slab";
  b.pose.translation() = Eigen::Vector3d(1, 2, 3);
  world::Geom g;
  g.shape = world::Box{Eigen::Vector3d(2, 4, 6)};
  g.color = {0.1f, 0.2f, 0.3f, 1};
  b.collision.push_back(g);
  w.statics.push_back(b);
  scene::MeshCache meshes;
  const scene::Scene s = scene::build_scene(w, {}, world::Camera{}, meshes);
  ASSERT_EQ(s.bodies.size(), 1u);
  EXPECT_EQ(s.bodies[0].primitive, scene::Primitive::Box);
  // The unit cube's corner (0.5, 0.5, 0.5) lands at pose + size / 2.
  const Eigen::Vector3f corner = s.bodies[0].transform * Eigen::Vector3f(0.5f, 0.5f, 0.5f);
  EXPECT_TRUE(corner.isApprox(Eigen::Vector3f(2, 4, 6), 1e-6f));
  EXPECT_TRUE(s.bounds.min.isApprox(Eigen::Vector3f(0, 0, 0), 1e-6f));
  EXPECT_FLOAT_EQ(s.bodies[0].color.b, 0.3f);
}

TEST(Scene, CapsuleIsACylinderAndTwoSpheres) {
  world::World w;
  world::StaticBody b;
  world::Geom g;
  g.shape = world::Capsule{0.2, 1.0};
  b.collision.push_back(g);
  w.statics.push_back(b);
  scene::MeshCache meshes;
  const scene::Scene s = scene::build_scene(w, {}, world::Camera{}, meshes);
  ASSERT_EQ(s.bodies.size(), 3u);
  EXPECT_EQ(s.bodies[0].primitive, scene::Primitive::Cylinder);
  EXPECT_EQ(s.bodies[1].primitive, scene::Primitive::Sphere);
  EXPECT_NEAR(s.bounds.max.z(), 0.7f, 1e-5f);  // half length + radius
}

TEST(Scene, MeshesAreConvertedOnceWithFlatNormals) {
  auto tri = std::make_shared<world::TriMesh>();
  tri->vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri->triangles = {{0, 1, 2}};
  world::World w;
  for (int i = 0; i < 2; ++i) {
    world::StaticBody b;
    world::Geom g;
    g.shape = world::Mesh{tri, Eigen::Vector3d(1, 1, 1)};
    b.collision.push_back(g);
    w.statics.push_back(b);
  }
  scene::MeshCache meshes;
  const scene::Scene s = scene::build_scene(w, {}, world::Camera{}, meshes);
  ASSERT_EQ(s.bodies.size(), 2u);
  EXPECT_EQ(s.bodies[0].mesh, s.bodies[1].mesh);
  ASSERT_EQ(s.bodies[0].mesh->positions.size(), 3u);
  EXPECT_TRUE(s.bodies[0].mesh->normals[0].isApprox(Eigen::Vector3f(0, 0, 1)));
}

TEST(Scene, RobotLinksFollowTheConfiguration) {
  const world::Scenario sc = load("forklifts-blocked");
  trajectory::WorldState ws = trajectory::initial_state(sc.world);
  ws.robots[0] = {1.0, -1.0, 0.0, 0.0};
  scene::MeshCache meshes;
  const scene::Scene s = scene::build_scene(sc.world, ws, sc.camera, meshes);
  bool found = false;
  for (const auto& b : s.bodies)
    if (b.ref.kind == scene::BodyRef::Kind::Link && b.ref.index == 0 && b.ref.link == 0) {
      // The chassis' first box is centred at (0, 0, 0.35) in the base frame.
      EXPECT_TRUE(b.transform.translation().isApprox(Eigen::Vector3f(1.0f, -1.0f, 0.35f), 1e-5f));
      found = true;
      break;
    }
  EXPECT_TRUE(found);
}

TEST(Scene, HighlightMarksOnlyTheNamedBody) {
  const world::Scenario sc = load("forklifts-blocked");
  scene::MeshCache meshes;
  scene::Scene s =
      scene::build_scene(sc.world, trajectory::initial_state(sc.world), sc.camera, meshes);
  const int big = sc.world.object_index("big-box");
  scene::highlight(s, {scene::BodyRef::Kind::Object, big, -1});
  int marked = 0;
  for (const auto& b : s.bodies) {
    const bool is_big = b.ref.kind == scene::BodyRef::Kind::Object && b.ref.index == big;
    EXPECT_EQ(is_big, (b.flags & scene::kHighlight) != 0);
    marked += is_big;
  }
  EXPECT_EQ(marked, 6);  // big-box has six shapes
}

TEST(Scene, RoadmapOverlayHasAPointPerNodeAndAnIndexPairPerEdge) {
  const world::Scenario sc = load("forklifts-blocked");
  scene::RoadmapGraph g;
  g.robot = 0;
  g.nodes = {{-3, 0, 0, 0}, {-2, 1, 0, 0}, {-1, 2, 0, 0}, {2, 2, 0, 0}};
  g.edges = {{0, 1}, {1, 2}, {7, 0}};  // the last one names no node: dropped
  g.component = {5, 5, 5, 9};
  scene::Scene s;
  scene::add_roadmap(s, sc.world, g, scene::ColorBy::Component);
  ASSERT_EQ(s.points.size(), 1u);
  ASSERT_EQ(s.lines.size(), 1u);
  EXPECT_EQ(s.points[0].positions.size(), 4u);
  EXPECT_EQ(s.lines[0].vertices.size(), 4u);  // one per node
  EXPECT_EQ(s.lines[0].indices, (std::vector<std::uint32_t>{0, 1, 1, 2}));
  EXPECT_NEAR(s.points[0].positions[1].x(), -2.0f, 1e-6f);
  EXPECT_GT(s.points[0].positions[1].z(), 0.0f);  // lifted off the floor
  // The larger component gets the first palette colour, the other a different one.
  const auto c0 = s.points[0].colors[0], c3 = s.points[0].colors[3];
  EXPECT_FALSE(c0.r == c3.r && c0.g == c3.g && c0.b == c3.b);
}

TEST(Scene, TrajectoryOverlayDrawsPathsAndGhostsOfMovingRobotsOnly) {
  const world::Scenario sc = load("forklifts-blocked");
  trajectory::Trajectory tr = trajectory::standing(sc.world);
  tr.robots[0].t = {0, 2};
  tr.robots[0].q = {{-3, 0, 0, 0}, {-2, 1, 0.5, 0.3}};
  scene::MeshCache meshes;
  scene::Scene s;
  scene::TrajectoryStyle style;
  style.ghosts = 3;
  style.samples = 50;
  scene::add_trajectory(s, sc.world, tr, 1.0, meshes, style);
  ASSERT_EQ(s.lines.size(), 1u);  // forklift-2 stands still
  EXPECT_EQ(s.lines[0].vertices.size(), 100u);
  std::size_t links = 0;
  for (const auto& l : sc.world.robots[0].links)
    links += l.visual.empty() ? l.collision.size() : l.visual.size();
  // Ghosts at t = 0, 1, 2; the one at t = 1 is where the robot is, so it is not drawn.
  EXPECT_EQ(s.bodies.size(), 2 * links);
  for (const auto& b : s.bodies) EXPECT_TRUE(b.flags & scene::kGhost);
}

TEST(Scene, LabelsNameEveryRobotAndObject) {
  const world::Scenario sc = load("forklifts-blocked");
  const trajectory::WorldState ws = trajectory::initial_state(sc.world);
  scene::MeshCache meshes;
  scene::Scene s = scene::build_scene(sc.world, ws, sc.camera, meshes);
  scene::add_labels(s, sc.world, ws);
  ASSERT_EQ(s.labels.size(), sc.world.robots.size() + sc.world.objects.size());
  EXPECT_EQ(s.labels[0].text, "forklift-1");
  EXPECT_GT(s.labels[0].position.z(), 1.9f);  // above the mast
}

}  // namespace
