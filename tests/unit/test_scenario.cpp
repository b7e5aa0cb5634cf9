// The world and scenario YAML loaders: a complete world file (tests/data/worlds/valid.yaml,
// with the hand-written meshes of tests/data/meshes) loads with exact contents; each kind of
// mistake gives a diagnostic at the right line that names the problem; several mistakes are
// all reported; and every scenario under assets/scenarios loads and starts collision-free.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "collision/collision.hpp"
#include "world/kinematics.hpp"
#include "world/scenario.hpp"

#ifndef ASYMOV_TEST_DATA
#error "ASYMOV_TEST_DATA (tests/data) must be defined by the build"
#endif
#ifndef ASYMOV_SOURCE_DIR
#error "ASYMOV_SOURCE_DIR (the project root) must be defined by the build"
#endif

namespace asymov::world {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

std::string worlds(const std::string& rel = "") {
  return std::string(ASYMOV_TEST_DATA) + "/worlds" + (rel.empty() ? "" : "/" + rel);
}

/// The file name parse_world() is given: in tests/data/worlds, so that `../meshes/...` works.
const std::string& inline_file() {
  static const std::string f = worlds("inline.yaml");
  return f;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string all(const Diagnostics& ds) {
  std::string s;
  for (const Diagnostic& d : ds) s += "\n  " + d.str();
  return s;
}

/// The diagnostics of a world text that must not load (a test failure if it does).
Diagnostics errors(const std::string& text) {
  MeshCache meshes;
  auto r = parse_world(text, inline_file(), meshes);
  if (std::holds_alternative<World>(r)) {
    ADD_FAILURE() << "loaded, but should not have:\n" << text;
    return {};
  }
  return std::get<Diagnostics>(r);
}

/// Exactly one diagnostic, at `line` (1-based), of `kind`, its message containing `what`.
void expect_error(const std::string& text, int line, const std::string& what,
                  Diagnostic::Kind kind = Diagnostic::Kind::Syntax) {
  SCOPED_TRACE(text);
  const Diagnostics ds = errors(text);
  ASSERT_EQ(ds.size(), 1u) << all(ds);
  EXPECT_EQ(ds[0].file, inline_file());
  EXPECT_EQ(ds[0].line, line) << ds[0].str();
  EXPECT_GT(ds[0].col, 0) << ds[0].str();
  EXPECT_NE(ds[0].message.find(what), std::string::npos)
      << "message: " << ds[0].message << "\nexpected to contain: " << what;
  EXPECT_EQ(ds[0].kind, kind) << ds[0].str();
  // The printed form is FILE:LINE:COL: message.
  EXPECT_EQ(ds[0].str().rfind(inline_file() + ":" + std::to_string(line) + ":", 0), 0u);
}

World load_valid() {
  MeshCache meshes;
  auto r = load_world(worlds("valid.yaml"), meshes);
  if (auto* d = std::get_if<Diagnostics>(&r)) {
    ADD_FAILURE() << "valid.yaml does not load:" << all(*d);
    return {};
  }
  return std::get<World>(std::move(r));
}

void expect_near(const Pose& p, const Pose& q, double tol = 1e-12) {
  EXPECT_LT((p.translation() - q.translation()).norm(), tol) << p.translation().transpose();
  EXPECT_LT((p.linear() - q.linear()).norm(), tol) << p.linear();
}

Pose xyz(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

Pose rot(double a, const Eigen::Vector3d& axis) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(a, axis.normalized()).toRotationMatrix();
  return p;
}

/// What `asymov check` does with a loaded world: every robot at its initial configuration
/// among the others, every grasp's contact over its family's range, every object at its
/// initial pose against the others. Empty when all is well; otherwise what failed.
std::string initial_state_problems(const World& w) {
  const collision::CollisionModel model(w);
  const collision::Checker checker(model);
  std::string out;
  for (int r = 0; r < static_cast<int>(w.robots.size()); ++r) {
    collision::CollisionReport rep;
    if (!checker.valid(collision::initial_query(w, r, w.robots[r].initial), &rep))
      out += "robot '" + w.robots[r].name + "': " + rep.describe(w) + "\n";
  }
  for (int g = 0; g < static_cast<int>(w.grasps.size()); ++g) {
    const Grasp& gr = w.grasps[g];
    for (double t : {gr.lower, 0.5 * (gr.lower + gr.upper), gr.upper}) {
      Composition c;
      c.grasp(w, g, t);
      collision::CollisionReport rep;
      if (!checker.attachment_valid(c, &rep))
        out += "grasp '" + gr.name + "' at " + std::to_string(t) + ": " + rep.describe(w) + "\n";
    }
  }
  const auto objects = collision::initial_objects(w);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    std::vector<collision::ObjectAt> others;
    for (std::size_t k = 0; k < objects.size(); ++k)
      if (k != i) others.push_back(objects[k]);
    collision::CollisionReport rep;
    if (!checker.object_valid(objects[i], others, &rep))
      out += "object '" + w.objects[i].name + "': " + rep.describe(w) + "\n";
  }
  return out;
}

// ------------------------------------------------------------------------ meshes
TEST(Meshes, HandWrittenFilesLoad) {
  auto cube = load_mesh(std::string(ASYMOV_TEST_DATA) + "/meshes/cube.stl");
  ASSERT_TRUE(std::holds_alternative<std::shared_ptr<const TriMesh>>(cube))
      << std::get<Diagnostic>(cube).str();
  const auto& c = *std::get<std::shared_ptr<const TriMesh>>(cube);
  EXPECT_EQ(c.triangles.size(), 12u);
  EXPECT_EQ(c.vertices.size(), 8u);  // JoinIdenticalVertices merges the 36 facet corners
  for (const auto& v : c.vertices) EXPECT_NEAR(v.cwiseAbs().maxCoeff(), 0.5, 1e-6);
  auto block = load_mesh(std::string(ASYMOV_TEST_DATA) + "/meshes/block.obj");
  ASSERT_TRUE(std::holds_alternative<std::shared_ptr<const TriMesh>>(block))
      << std::get<Diagnostic>(block).str();
  const auto& b = *std::get<std::shared_ptr<const TriMesh>>(block);
  EXPECT_EQ(b.triangles.size(), 12u);  // 6 quads, triangulated
  EXPECT_EQ(b.vertices.size(), 8u);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e9);
  for (const auto& v : b.vertices) hi = hi.cwiseMax(v);
  EXPECT_NEAR((hi - Eigen::Vector3d(0.2, 0.1, 0.05)).norm(), 0, 1e-6);

  auto garbage = load_mesh(std::string(ASYMOV_TEST_DATA) + "/meshes/garbage.stl");
  ASSERT_TRUE(std::holds_alternative<Diagnostic>(garbage));
  EXPECT_EQ(std::get<Diagnostic>(garbage).kind, Diagnostic::Kind::Syntax);
  auto missing = load_mesh(std::string(ASYMOV_TEST_DATA) + "/meshes/nothere.stl");
  ASSERT_TRUE(std::holds_alternative<Diagnostic>(missing));
  EXPECT_EQ(std::get<Diagnostic>(missing).kind, Diagnostic::Kind::Io);
  EXPECT_EQ(std::get<Diagnostic>(missing).message, "mesh file not found");
  // The extension decides: a YAML file is no mesh, whatever it holds.
  auto yaml = load_mesh(worlds("valid.yaml"));
  ASSERT_TRUE(std::holds_alternative<Diagnostic>(yaml));
  EXPECT_EQ(std::get<Diagnostic>(yaml).kind, Diagnostic::Kind::Unsupported);
}

TEST(Meshes, CacheLoadsEachFileOnce) {
  MeshCache cache;
  auto a = cache.get(std::string(ASYMOV_TEST_DATA) + "/meshes/cube.stl");
  auto b = cache.get(std::string(ASYMOV_TEST_DATA) + "/worlds/../meshes/cube.stl");
  ASSERT_TRUE(std::holds_alternative<std::shared_ptr<const TriMesh>>(a));
  ASSERT_TRUE(std::holds_alternative<std::shared_ptr<const TriMesh>>(b));
  EXPECT_EQ(std::get<std::shared_ptr<const TriMesh>>(a).get(),
            std::get<std::shared_ptr<const TriMesh>>(b).get());
}

// -------------------------------------------------------------------- a valid world
TEST(WorldFile, CompleteWorldLoadsWithExactContents) {
  const World w = load_valid();
  ASSERT_EQ(w.statics.size(), 3u);
  EXPECT_EQ(w.name, "workshop");
  const WorldStats s = stats(w);
  EXPECT_EQ(s.statics, 3);
  EXPECT_EQ(s.static_geoms, 5);
  EXPECT_EQ(s.robots, 2);
  EXPECT_EQ(s.dofs, 5);  // cart 3 + lift, arm 1 (the wrist is fixed)
  EXPECT_EQ(s.links, 5);
  EXPECT_EQ(s.objects, 3);
  EXPECT_EQ(s.grasps, 3);      // "top" for two robots, "turn" for one
  EXPECT_EQ(s.placements, 5);  // on_table, floor, tray_top; tray on floor; cup on tray
  EXPECT_EQ(s.supports, 4);    // tray_top, table_top, floor, stool (no floor added)
  EXPECT_EQ(s.zones, 1);
  EXPECT_EQ(s.triangles, 36u);  // cube.stl 12 + block.obj 12 (sculpture) + 12 (cup)

  // Static bodies: poses and shapes.
  const StaticBody& table = w.statics[1];
  EXPECT_EQ(table.name, "table");
  expect_near(table.pose, xyz(2, 0, 0));
  ASSERT_EQ(table.collision.size(), 2u);
  EXPECT_EQ(std::get<Box>(table.collision[0].shape).size, Eigen::Vector3d(1.2, 0.8, 0.05));
  expect_near(table.collision[0].origin, xyz(0, 0, 0.725));
  EXPECT_FLOAT_EQ(table.collision[0].color.r, 0.6f);
  EXPECT_FLOAT_EQ(table.collision[0].color.a, 1.0f);
  EXPECT_EQ(std::get<Cylinder>(table.collision[1].shape).radius, 0.03);
  EXPECT_EQ(std::get<Cylinder>(table.collision[1].shape).length, 0.7);
  const StaticBody& sculpture = w.statics[2];
  expect_near(sculpture.pose, xyz(-3, 3, 0.5) * rot(0.5, Eigen::Vector3d::UnitZ()));
  ASSERT_EQ(sculpture.collision.size(), 2u);
  ASSERT_EQ(sculpture.visual.size(), 1u);
  EXPECT_EQ(std::get<Sphere>(sculpture.visual[0].shape).radius, 0.7);
  const Mesh& cube = std::get<Mesh>(sculpture.collision[0].shape);
  EXPECT_EQ(cube.mesh->triangles.size(), 12u);
  EXPECT_EQ(cube.scale, Eigen::Vector3d(1, 1, 1));
  EXPECT_NE(cube.mesh->source.find("cube.stl"), std::string::npos);
  const Mesh& block = std::get<Mesh>(sculpture.collision[1].shape);
  EXPECT_EQ(block.scale, Eigen::Vector3d(2, 2, 2));
  expect_near(sculpture.collision[1].origin,
              xyz(0, 0, 0.6) * rot(kPi / 2, Eigen::Vector3d::UnitZ()), 1e-9);
  // The cup's block.obj is the same mesh, loaded once.
  EXPECT_EQ(std::get<Mesh>(w.objects[2].collision[0].shape).mesh.get(), block.mesh.get());

  // Robots.
  ASSERT_EQ(w.robots.size(), 2u);
  const Robot& cart = w.robots[0];
  EXPECT_EQ(cart.name, "cart");
  EXPECT_EQ(cart.base, BaseType::Planar);
  EXPECT_EQ(cart.position_min.head<2>(), Eigen::Vector2d(-4, -4));
  EXPECT_EQ(cart.position_max.head<2>(), Eigen::Vector2d(4, 4));
  EXPECT_EQ(cart.initial, (std::vector<double>{0, -2, 0, 0.1}));
  ASSERT_EQ(cart.joints.size(), 1u);
  EXPECT_EQ(cart.joints[0].type, JointType::Prismatic);
  EXPECT_EQ(cart.joints[0].axis, Eigen::Vector3d(0, 0, 1));  // [0, 0, 2] normalised
  EXPECT_EQ(cart.joints[0].lower, 0);
  EXPECT_EQ(cart.joints[0].upper, 1.2);
  expect_near(cart.joints[0].origin, xyz(0.55, 0, 0.1));
  // The arm's links were listed base, hand, upper; they are renumbered parent-first.
  const Robot& arm = w.robots[1];
  EXPECT_EQ(arm.base, BaseType::Fixed);
  expect_near(arm.base_origin, xyz(-2, 0, 0));
  ASSERT_EQ(arm.links.size(), 3u);
  EXPECT_EQ(arm.links[0].name, "base");
  EXPECT_EQ(arm.links[1].name, "upper");
  EXPECT_EQ(arm.links[2].name, "hand");
  ASSERT_EQ(arm.joints.size(), 2u);
  EXPECT_EQ(arm.joints[0].name, "shoulder");
  EXPECT_EQ(arm.joints[0].parent, 0);
  EXPECT_EQ(arm.joints[0].child, 1);
  EXPECT_EQ(arm.joints[1].name, "wrist");
  EXPECT_EQ(arm.joints[1].type, JointType::Fixed);
  EXPECT_EQ(arm.joints[1].parent, 1);
  EXPECT_EQ(arm.joints[1].child, 2);
  EXPECT_EQ(arm.initial, (std::vector<double>{0}));  // home: 0 within [-1.5, 1.5]
  // rpy is fixed-axis roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll).
  expect_near(arm.joints[0].origin,
              xyz(0, 0, 0.2) * rot(0.3, Eigen::Vector3d::UnitZ()) *
                  rot(0.2, Eigen::Vector3d::UnitY()) * rot(0.1, Eigen::Vector3d::UnitX()),
              1e-12);
  EXPECT_EQ(std::get<Capsule>(arm.links[1].collision[0].shape).length, 0.6);

  // Objects, grasps, placements, supports.
  ASSERT_EQ(w.objects.size(), 3u);
  EXPECT_EQ(w.object_index("cup"), 2);
  expect_near(w.objects[0].initial, xyz(2.2, 0, 0.85));
  expect_near(w.objects[2].initial, xyz(0, 2, 0.1));
  ASSERT_EQ(w.grasps.size(), 3u);
  EXPECT_EQ(w.grasps[0].name, "top");
  EXPECT_EQ(w.grasps[0].robot, 0);
  EXPECT_EQ(w.grasps[0].link, 1);  // cart/hand
  EXPECT_EQ(w.grasps[1].name, "top");
  EXPECT_EQ(w.grasps[1].robot, 1);
  EXPECT_EQ(w.grasps[1].link, 2);  // arm/hand, after renumbering
  EXPECT_EQ(w.grasps[0].kind, Grasp::Kind::Fixed);
  expect_near(w.grasps[0].base, xyz(0, 0, 0.11));
  EXPECT_EQ(w.grasps[2].name, "turn");
  EXPECT_EQ(w.grasps[2].kind, Grasp::Kind::Rotation);
  EXPECT_EQ(w.grasps[2].lower, -3.14);
  EXPECT_EQ(w.grasps[2].upper, 3.14);
  for (const Grasp& g : w.grasps) EXPECT_EQ(g.object, 0);

  ASSERT_EQ(w.supports.size(), 4u);
  EXPECT_EQ(w.supports[0].name, "tray_top");
  EXPECT_EQ(w.supports[0].object, 1);
  EXPECT_EQ(w.supports[0].body, -1);
  EXPECT_EQ(w.supports[1].name, "table_top");
  EXPECT_EQ(w.supports[1].body, 1);
  EXPECT_EQ(w.supports[1].object, -1);
  EXPECT_EQ(w.supports[1].min, Eigen::Vector2d(-0.6, -0.4));
  EXPECT_EQ(w.supports[2].name, "floor");
  EXPECT_EQ(w.supports[2].body, 0);
  EXPECT_EQ(w.supports[3].radius, 0.2);
  ASSERT_EQ(w.placements.size(), 5u);
  const std::vector<std::pair<std::string, int>> placements = {
      {"on_table", 1}, {"floor", 2}, {"tray_top", 0}, {"floor", 2}, {"tray_top", 0}};
  const std::vector<int> objects = {0, 0, 0, 1, 2};
  for (std::size_t i = 0; i < placements.size(); ++i) {
    EXPECT_EQ(w.placements[i].name, placements[i].first) << i;
    EXPECT_EQ(w.placements[i].support, placements[i].second) << i;
    EXPECT_EQ(w.placements[i].object, objects[i]) << i;
  }
  EXPECT_TRUE(w.placements[0].free_rotation);
  EXPECT_FALSE(w.placements[4].free_rotation);
  ASSERT_EQ(w.zones.size(), 1u);
  EXPECT_EQ(w.zones[0].name, "loading");
  expect_near(w.zones[0].frame, xyz(0, -2, 0));

  ASSERT_EQ(w.allowed_collisions.size(), 2u);
  EXPECT_EQ(w.allowed_collisions[0].first, (BodyRef{BodyRef::Kind::Link, 1, 0}));
  EXPECT_EQ(w.allowed_collisions[0].second, (BodyRef{BodyRef::Kind::Static, 0, -1}));
  EXPECT_EQ(w.allowed_collisions[1].first, (BodyRef{BodyRef::Kind::Link, 0, 0}));

  // Each object rests where its pose says.
  std::vector<Pose> poses;
  for (const Object& o : w.objects) poses.push_back(o.initial);
  EXPECT_EQ(w.resting_placement(0, poses[0], poses), 0);
  EXPECT_EQ(w.resting_placement(1, poses[1], poses), 3);
  EXPECT_EQ(w.resting_placement(2, poses[2], poses), 4);

  EXPECT_EQ(initial_state_problems(w), "");
}

TEST(WorldFile, ParseWorldGivesTheSameWorldAsLoadWorld) {
  MeshCache meshes;
  auto r = parse_world(read(worlds("valid.yaml")), worlds("valid.yaml"), meshes);
  ASSERT_TRUE(std::holds_alternative<World>(r)) << all(std::get<Diagnostics>(r));
  const World& a = std::get<World>(r);
  const World b = load_valid();
  const WorldStats sa = stats(a), sb = stats(b);
  EXPECT_EQ(sa.triangles, sb.triangles);
  EXPECT_EQ(sa.placements, sb.placements);
  EXPECT_EQ(a.robots[1].links[2].name, b.robots[1].links[2].name);
  // A minimal world: one static box; the floor support is added.
  auto m =
      parse_world("static:\n  - name: b\n    shapes: [{box: [1, 2, 3]}]\n", inline_file(), meshes);
  ASSERT_TRUE(std::holds_alternative<World>(m)) << all(std::get<Diagnostics>(m));
  const World& mw = std::get<World>(m);
  ASSERT_EQ(mw.supports.size(), 1u);
  EXPECT_EQ(mw.supports[0].name, "floor");
  EXPECT_TRUE(mw.robots.empty());
}

TEST(WorldFile, LoadScenarioOfAWorldFileAndOfABundle) {
  MeshCache meshes;
  auto direct = load_scenario(worlds("valid.yaml"), meshes);
  ASSERT_TRUE(std::holds_alternative<Scenario>(direct)) << all(std::get<Diagnostics>(direct));
  const Scenario& d = std::get<Scenario>(direct);
  EXPECT_EQ(d.name, "workshop");
  EXPECT_EQ(d.world_file, worlds("valid.yaml"));
  EXPECT_TRUE(d.domain_file.empty());
  EXPECT_EQ(d.world.robots.size(), 2u);
  EXPECT_TRUE(d.start.empty());

  auto bundle = load_scenario(worlds("scene.yaml"), meshes);
  ASSERT_TRUE(std::holds_alternative<Scenario>(bundle)) << all(std::get<Diagnostics>(bundle));
  const Scenario& s = std::get<Scenario>(bundle);
  EXPECT_EQ(s.name, "workshop-scene");
  EXPECT_EQ(fs::path(s.world_file).lexically_normal(),
            fs::path(worlds("valid.yaml")).lexically_normal());
  EXPECT_EQ(s.planner.seed, 7u);
  EXPECT_EQ(s.planner.heuristic, "symbolic");
  EXPECT_EQ(s.planner.strategy, "uniform");
  EXPECT_EQ(s.camera.eye, Eigen::Vector3d(5, -5, 4));
  EXPECT_EQ(s.camera.fov_deg, 50);
  EXPECT_EQ(stats(s.world).triangles, 36u);

  auto missing = load_scenario(worlds("no-such-world.yaml"), meshes);
  ASSERT_TRUE(std::holds_alternative<Diagnostics>(missing));
  const Diagnostics& md = std::get<Diagnostics>(missing);
  ASSERT_EQ(md.size(), 1u);
  EXPECT_EQ(md[0].kind, Diagnostic::Kind::Io);
  EXPECT_EQ(md[0].exit_code(), ExitCode::MissingFile);
}

// -------------------------------------------------------------------- mistakes, one each
// Each text is a whole world file; the line numbers in the comments are 1-based.
TEST(WorldErrors, MissingMeshFile) {
  expect_error(R"(static:
  - name: statue
    shapes:
      - mesh: ../meshes/nothere.stl
)",
               4, "cannot load mesh '../meshes/nothere.stl'", Diagnostic::Kind::Io);
  const Diagnostics ds = errors("static:\n  - name: s\n    shapes: [{mesh: nothere.obj}]\n");
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_NE(ds[0].message.find("mesh file not found"), std::string::npos) << ds[0].message;
  EXPECT_EQ(ds[0].exit_code(), ExitCode::MissingFile);
}

TEST(WorldErrors, UnreadableMesh) {
  expect_error(R"(objects:
  - name: junk
    shapes:
      - box: [1, 1, 1]
      - mesh: ../meshes/garbage.stl
)",
               5, "cannot read mesh", Diagnostic::Kind::Syntax);
  // An unsupported format is its own kind.
  expect_error("static:\n  - name: s\n    shapes: [{mesh: valid.yaml}]\n", 3,
               "unsupported mesh format '.yaml'", Diagnostic::Kind::Unsupported);
}

// A robot "cart" with links chassis + hand, used by the reference cases below.
const char* kCart = R"(robots:
  - name: cart
    bounds: {x: [-4, 4], y: [-4, 4]}
    links:
      - name: chassis
        shapes: [{box: [0.8, 0.5, 0.3]}]
      - name: hand
    joints:
      - {name: lift, type: prismatic, parent: chassis, child: hand, limits: [0, 1]}
)";

TEST(WorldErrors, UnknownRobotInAGrasp) {
  expect_error(std::string(kCart) + R"(objects:
  - name: crate
    shapes: [{box: [0.2, 0.2, 0.2]}]
    grasps:
      - name: top
        robots: [cart, ghost]
        link: hand
)",
               15, "unknown robot 'ghost' in a grasp of 'crate'");
}

TEST(WorldErrors, UnknownLink) {
  // In a grasp (line 15),
  expect_error(std::string(kCart) + R"(objects:
  - name: crate
    shapes: [{box: [0.2, 0.2, 0.2]}]
    grasps:
      - name: top
        robot: cart
        link: claw
)",
               16, "robot 'cart' has no link 'claw'");
  // in a joint,
  expect_error(R"(robots:
  - name: cart
    bounds: {x: [-4, 4], y: [-4, 4]}
    links:
      - name: chassis
      - name: hand
    joints:
      - name: lift
        type: prismatic
        parent: chassis
        child: elbow
        limits: [0, 1]
)",
               11, "unknown link 'elbow' in robot 'cart'");
  // and in allowed_collisions.
  expect_error(std::string(kCart) + "allowed_collisions:\n  - [cart/chassis, cart/wheel]\n", 11,
               "robot 'cart' has no link 'wheel'");
  expect_error(std::string(kCart) + "allowed_collisions:\n  - [truck/chassis, cart/hand]\n", 11,
               "unknown robot 'truck' in 'truck/chassis'");
}

TEST(WorldErrors, UnknownSupport) {
  expect_error(R"(objects:
  - name: crate
    shapes: [{box: [0.2, 0.2, 0.2]}]
    placements:
      - {support: floor}
      - {supports: [floor, shelf]}
)",
               6, "unknown support 'shelf'");
  expect_error(R"(supports:
  - name: top
    body: bench
    region: {min: [0, 0], max: [1, 1]}
)",
               3, "unknown static body 'bench'");
}

TEST(WorldErrors, UnknownObjectInAllowedCollisions) {
  expect_error(R"(static:
  - name: wall
    shapes: [{box: [1, 1, 1]}]
allowed_collisions:
  - [wall, ghost]
)",
               5, "unknown body 'ghost'");
}

TEST(WorldErrors, BadYamlSyntax) {
  // Line 5 is indented by 3 where the list of line 2 is at 2.
  expect_error(R"(static:
  - name: a
    shapes:
      - box: [1, 1, 1]
   - name: b
)",
               5, "malformed YAML");
  // A tab in the indentation of line 4.
  expect_error("static:\n  - name: a\n    shapes:\n\t- box: [1, 1, 1]\n", 4, "malformed YAML");
  // An unclosed flow list runs to the end of the text (line 3).
  expect_error("name: x\nstatic: [\n", 3, "malformed YAML");
  // Not a map at the top.
  expect_error("- 1\n- 2\n", 1, "expected a YAML map at the top level");
}

TEST(WorldErrors, NonFiniteNumbers) {
  expect_error("static:\n  - name: a\n    shapes:\n      - box: [1, .nan, 1]\n", 4,
               "box size is .nan; expected a finite number");
  expect_error("static:\n  - name: a\n    shapes:\n      - sphere: .inf\n", 4,
               "sphere radius is .inf; expected a finite number");
  expect_error("static:\n  - name: a\n    pose: {xyz: [0, -.inf, 0]}\n    shapes: [{sphere: 1}]\n",
               3, "xyz is -.inf; expected a finite number");
  expect_error("static:\n  - name: a\n    shapes: [{sphere: nan}]\n", 3,
               "sphere radius is nan; expected a finite number");
  expect_error("static:\n  - name: a\n    shapes: [{box: [1, 1e999, 1]}]\n", 3,
               "expected a finite number");
  expect_error("static:\n  - name: a\n    shapes: [{box: [1, one, 1]}]\n", 3,
               "expected a number for box size, got 'one'");
}

TEST(WorldErrors, NegativeSizes) {
  expect_error("static:\n  - name: a\n    shapes:\n      - box: [1, -1, 1]\n", 4,
               "box size -1 is not positive");
  expect_error("static:\n  - name: a\n    shapes:\n      - box: [0, 1, 1]\n", 4,
               "box size 0 is not positive");
  expect_error("static:\n  - name: a\n    shapes:\n      - sphere: -0.5\n", 4,
               "sphere radius is -0.5; expected a positive number");
  expect_error(
      "static:\n  - name: a\n    shapes:\n      - cylinder:\n          radius: -0.1\n"
      "          length: 1\n",
      5, "radius is -0.1; expected a positive number");
  expect_error("static:\n  - name: a\n    shapes:\n      - capsule: {radius: 0.1, length: -2}\n", 4,
               "length is -2; expected a positive number");
  expect_error("supports:\n  - name: s\n    radius: -1\n", 3,
               "support radius is -1; expected a positive number");
  expect_error("static:\n  - name: a\n    shapes: [{mesh: ../meshes/cube.stl, scale: -2}]\n", 3,
               "scale is -2; expected a positive number");
}

TEST(WorldErrors, ReversedLimitsAndBounds) {
  expect_error(R"(robots:
  - name: arm
    base: fixed
    links:
      - name: a
      - name: b
    joints:
      - name: j
        type: revolute
        parent: a
        child: b
        limits: [1, -1]
)",
               12, "joint limits [1, -1] is reversed");
  expect_error(R"(robots:
  - name: cart
    bounds:
      x: [3, -3]
      y: [-3, 3]
    links:
      - name: chassis
)",
               4, "x [3, -3] is reversed");
  expect_error("supports:\n  - name: s\n    region:\n      min: [0, 0]\n      max: [-1, 1]\n", 4,
               "region min exceeds max");
  expect_error(R"(objects:
  - name: crate
    shapes: [{box: [0.2, 0.2, 0.2]}]
    grasps:
      - {name: g, robot: cart, link: hand, family: {type: rotation, range: [2, 1]}}
)",
               5, "family range [2, 1] is reversed");
}

TEST(WorldErrors, UnknownKey) {
  expect_error(
      "static:\n  - name: a\n    shapes:\n      - box: [1, 1, 1]\n        colour: [1, 0, 0]\n", 5,
      "unknown key 'colour' in a shape");
  expect_error("name: w\nstatics: []\n", 2, "unknown key 'statics' in the world");
  expect_error(
      std::string(kCart).replace(std::string(kCart).find("    links:"), 0, "    speed: 3\n"), 4,
      "unknown key 'speed' in a robot");
  expect_error(
      "static:\n  - name: a\n    pose: {xyz: [0, 0, 0], ypr: [0, 0, 0]}\n    shapes: [{sphere: "
      "1}]\n",
      3, "unknown key 'ypr' in body pose");
}

TEST(WorldErrors, MissingBoundsForAMovingBase) {
  // Reported at the robot (its first key, line 2).
  expect_error(R"(robots:
  - name: cart
    base: planar
    links:
      - name: chassis
)",
               2, "robot 'cart' has a moving base but no 'bounds'");
  // A free base needs z too.
  expect_error(R"(robots:
  - name: drone
    base: free
    bounds: {x: [-1, 1], y: [-1, 1]}
    links:
      - name: body
)",
               4, "bounds has no 'z'");
}

TEST(WorldErrors, InitialConfigurationOutOfBounds) {
  expect_error(R"(robots:
  - name: cart
    bounds: {x: [-4, 4], y: [-4, 4]}
    initial: [9, 0, 0]
    links:
      - name: chassis
)",
               4,
               "initial configuration: base x = 9 of robot 'cart' is outside its bounds [-4, 4]");
  expect_error(R"(robots:
  - name: cart
    bounds: {x: [-4, 4], y: [-4, 4]}
    initial: [0, 0]
    links:
      - name: chassis
)",
               4, "expected a list of 3 numbers for initial configuration, got a list of 2");
  expect_error(std::string(kCart).replace(std::string(kCart).find("    links:"), 0,
                                          "    initial: [0, 0, 0, 1.5]\n"),
               4, "joint 'lift' of robot 'cart' = 1.5 is outside its limits [0, 1]");
  // θ is wrapped, not bounded: 7 rad is fine.
  MeshCache meshes;
  auto ok = parse_world(std::string(kCart).replace(std::string(kCart).find("    links:"), 0,
                                                   "    initial: [0, 0, 7, 0.5]\n"),
                        inline_file(), meshes);
  ASSERT_TRUE(std::holds_alternative<World>(ok)) << all(std::get<Diagnostics>(ok));
  EXPECT_NEAR(std::get<World>(ok).robots[0].initial[2], 7 - 2 * kPi, 1e-12);
}

TEST(WorldErrors, DuplicateNames) {
  // Within one kind, reported where the second one is defined.
  expect_error(R"(supports:
  - name: top
    region: {min: [0, 0], max: [1, 1]}
  - name: top
    radius: 1
)",
               4, "support 'top' is defined twice");
  expect_error(R"(robots:
  - name: arm
    base: fixed
    links:
      - name: a
      - name: a
)",
               6, "link 'a' is defined twice");
  // Across static bodies, robots and objects, which share one name space: reported at the
  // second definition (line 6 / line 11), naming the first.
  expect_error(R"(static:
  - name: block
    shapes: [{box: [1, 1, 1]}]
  - name: wall
    shapes: [{box: [1, 1, 1]}]
  - name: block
    shapes: [{box: [2, 2, 2]}]
)",
               6, "name 'block' is already used by a static body (line 2)");
  expect_error(std::string(kCart) + R"(objects:
  - name: cart
    shapes: [{box: [0.2, 0.2, 0.2]}]
)",
               11, "name 'cart' is already used by a robot (line 2)");
}

TEST(WorldErrors, RepeatedMapKey) {
  // YAML forbids a key twice in one map; yaml-cpp accepts it, so the loader must say so
  // rather than silently keep one of the values.
  expect_error(
      "static:\n  - name: a\n    shapes:\n      - box: [1, 1, 1]\n        box: [2, 2, 2]\n", 5,
      "box");
}

TEST(WorldErrors, LinkNotConnected) {
  // Reported at the link that no joint reaches (line 8), not at the start of the list.
  expect_error(R"(robots:
  - name: cart
    bounds: {x: [-4, 4], y: [-4, 4]}
    links:
      - name: chassis
      - name: hand
        shapes: [{box: [0.1, 0.1, 0.1]}]
      - name: wheel
        shapes: [{cylinder: {radius: 0.1, length: 0.05}}]
    joints:
      - {name: lift, type: prismatic, parent: chassis, child: hand, limits: [0, 1]}
)",
               8, "link 'wheel' is not connected by a joint");
  // A joint whose child is the base.
  expect_error(R"(robots:
  - name: cart
    bounds: {x: [-4, 4], y: [-4, 4]}
    links:
      - name: chassis
      - name: hand
    joints:
      - {name: lift, type: prismatic, parent: hand, child: chassis, limits: [0, 1]}
)",
               8, "the first link is the base");
}

TEST(WorldErrors, OtherReferenceAndValueErrors) {
  expect_error(std::string(kCart).replace(std::string(kCart).find("prismatic"), 9, "telescopic"), 9,
               "unknown joint type 'telescopic'");
  expect_error("robots:\n  - name: r\n    base: wheeled\n    links: [{name: a}]\n", 3,
               "unknown base type 'wheeled'");
  expect_error(R"(objects:
  - name: crate
    shapes: [{box: [0.2, 0.2, 0.2]}]
    supports:
      - {name: lid, region: {min: [0, 0], max: [1, 1]}}
    placements:
      - {support: lid}
)",
               7, "object 'crate' cannot rest on its own support");
  expect_error("static:\n  - name: a\n    shapes: [{box: [1, 1, 1], sphere: 1}]\n", 3,
               "a shape needs exactly one of box, cylinder, sphere, capsule, mesh; got 2");
  expect_error("static:\n  - name: a\n    shapes: [{box: [1, 1, 1], color: [2, 0, 0]}]\n", 3,
               "color components must lie in [0, 1]");
  expect_error("static:\n  - name: a\n    pose: {quat: [0, 0, 0, 0]}\n    shapes: [{sphere: 1}]\n",
               3, "quat is zero");
  expect_error(
      "static:\n  - name: a\n    pose: {rpy: [0, 0, 0], quat: [0, 0, 0, 1]}\n    shapes: [{sphere: "
      "1}]\n",
      3, "gives more than one of rpy, quat, axis_angle");
  expect_error("static:\n  - name: a\n", 2, "a static body has no 'shapes'");
}

TEST(WorldErrors, EveryErrorOfAFileIsReported) {
  const std::string text = R"(static:
  - name: wall
    shapes:
      - box: [1, -2, 1]
  - name: post
    shapes: [{cylinder: {radius: 0.1, length: 1}}]
robots:
  - name: cart
    bounds: {x: [2, 1], y: [-1, 1]}
    links:
      - name: chassis
  - name: arm
    base: fixed
    links:
      - name: base
objects:
  - name: crate
    shapes: [{box: [0.2, 0.2, 0.2]}]
    grasps:
      - {name: g, robot: ghost, link: hand}
    placements:
      - {support: nowhere}
  - name: box
    colour: red
    shapes: [{box: [0.2, 0.2, 0.2]}]
allowed_collisions:
  - [post, phantom]
)";
  const Diagnostics ds = errors(text);
  // Line and message of each, in the order the items come.
  const std::vector<std::pair<int, std::string>> expected = {
      {4, "box size -2 is not positive"},        {9, "x [2, 1] is reversed"},
      {24, "unknown key 'colour' in an object"}, {20, "unknown robot 'ghost'"},
      {22, "unknown support 'nowhere'"},         {27, "unknown body 'phantom'"},
  };
  ASSERT_EQ(ds.size(), expected.size()) << all(ds);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(ds[i].line, expected[i].first) << ds[i].str();
    EXPECT_NE(ds[i].message.find(expected[i].second), std::string::npos) << ds[i].str();
    EXPECT_EQ(ds[i].file, inline_file());
  }
}

TEST(WorldErrors, FilesThatCannotBeRead) {
  MeshCache meshes;
  auto dir = load_world(worlds(), meshes);
  ASSERT_TRUE(std::holds_alternative<Diagnostics>(dir));
  EXPECT_EQ(std::get<Diagnostics>(dir)[0].kind, Diagnostic::Kind::Io);
  EXPECT_NE(std::get<Diagnostics>(dir)[0].message.find("is a directory"), std::string::npos);
  auto none = load_world(worlds("missing.yaml"), meshes);
  ASSERT_TRUE(std::holds_alternative<Diagnostics>(none));
  EXPECT_EQ(std::get<Diagnostics>(none)[0].message, "cannot open file");
  // A NUL byte: binary, not YAML.
  const std::string nul = (fs::temp_directory_path() / "asymov_test_nul.yaml").string();
  {
    std::ofstream out(nul, std::ios::binary);
    out << "name: x\n" << '\0' << "\n";
  }
  auto bin = load_world(nul, meshes);
  fs::remove(nul);
  ASSERT_TRUE(std::holds_alternative<Diagnostics>(bin));
  EXPECT_EQ(std::get<Diagnostics>(bin)[0].kind, Diagnostic::Kind::Syntax);
  EXPECT_NE(std::get<Diagnostics>(bin)[0].message.find("binary data"), std::string::npos);
}

TEST(ScenarioErrors, BundleMistakesAreLocated) {
  const fs::path dir = fs::temp_directory_path() / "asymov_test_scenario";
  fs::create_directories(dir);
  const fs::path file = dir / "scenario.yaml";
  auto load = [&](const std::string& text) {
    std::ofstream(file) << text;
    MeshCache meshes;
    return load_scenario(file.string(), meshes);
  };
  const std::string world = "world: " + worlds("valid.yaml") + "\n";
  auto ok = load(world);
  ASSERT_TRUE(std::holds_alternative<Scenario>(ok)) << all(std::get<Diagnostics>(ok));
  EXPECT_EQ(std::get<Scenario>(ok).name, "asymov_test_scenario");  // the folder's name
  auto check = [&](const std::string& text, int line, const std::string& what) {
    SCOPED_TRACE(text);
    auto r = load(text);
    ASSERT_TRUE(std::holds_alternative<Diagnostics>(r));
    const Diagnostics& ds = std::get<Diagnostics>(r);
    ASSERT_EQ(ds.size(), 1u) << all(ds);
    EXPECT_EQ(ds[0].line, line) << ds[0].str();
    EXPECT_NE(ds[0].message.find(what), std::string::npos) << ds[0].str();
  };
  check(world + "domain: nothere.pddl\n", 2, "domain file 'nothere.pddl' not found");
  check(world + "planner: {seed: -1}\n", 2, "seed must be a non-negative integer");
  check(world + "planner:\n  heuristic: magic\n", 3, "unknown heuristic 'magic'");
  check(world + "camera: {eye: [1, 1, 1], target: [1, 1, 1]}\n", 2,
        "camera eye and target coincide");
  check(world + "camera: {fov: 180}\n", 2, "camera fov must lie in (1, 179) degrees");
  check(world + "cameras: {}\n", 2, "unknown key 'cameras' in a scenario");
  check("name: s\n", 1, "scenario has no 'world'");
  // Errors of the world file come with the world file's name.
  std::ofstream(dir / "w.yaml") << "static:\n  - name: a\n    shapes: [{box: [1, 1, -1]}]\n";
  auto bad = load("world: w.yaml\n");
  ASSERT_TRUE(std::holds_alternative<Diagnostics>(bad));
  ASSERT_EQ(std::get<Diagnostics>(bad).size(), 1u);
  EXPECT_EQ(std::get<Diagnostics>(bad)[0].file, (dir / "w.yaml").string());
  EXPECT_EQ(std::get<Diagnostics>(bad)[0].line, 3);
  fs::remove_all(dir);
}

// ------------------------------------------------------------ the shipped scenarios
TEST(ShippedScenarios, EveryScenarioLoadsAndStartsCollisionFree) {
  const fs::path root = fs::path(ASYMOV_SOURCE_DIR) / "assets" / "scenarios";
  std::vector<fs::path> files;
  std::error_code ec;
  if (fs::is_directory(root, ec))
    for (const auto& e : fs::directory_iterator(root))
      if (e.is_directory() && fs::is_regular_file(e.path() / "scenario.yaml"))
        files.push_back(e.path() / "scenario.yaml");
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty()) << "no " << root.string() << "/*/scenario.yaml found";
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    MeshCache meshes;
    auto r = load_scenario(f.string(), meshes);
    if (auto* d = std::get_if<Diagnostics>(&r)) {
      ADD_FAILURE() << f << " does not load:" << all(*d);
      continue;
    }
    const Scenario& sc = std::get<Scenario>(r);
    EXPECT_FALSE(sc.world.robots.empty() && sc.world.objects.empty() && sc.world.statics.empty())
        << f << " has an empty world";
    EXPECT_EQ(initial_state_problems(sc.world), "") << f;
    for (const std::string* p : {&sc.domain_file, &sc.problem_file, &sc.links_file})
      if (!p->empty()) {
        EXPECT_TRUE(fs::is_regular_file(*p)) << *p;
      }
  }
}

}  // namespace
}  // namespace asymov::world

namespace asymov::world {
namespace {

// A robot described by URDF inside a world file: loaded through urdfdom, with the world's base
// type, origin, bounds and initial configuration applied on top.
TEST(WorldFile, RobotFromUrdf) {
  const std::string text = R"(robots:
  - name: arm
    urdf: ../urdf/arm2.urdf
    base: fixed
    base_origin: {xyz: [1, 2, 0.5]}
    initial: [0.1, -0.2]
  - name: rover
    urdf: ../urdf/arm2.urdf
    base: planar
    bounds: {x: [-3, 3], y: [-3, 3]}
)";
  MeshCache meshes;
  const std::string file = std::string(ASYMOV_TEST_DATA) + "/worlds/inline.yaml";
  auto r = parse_world(text, file, meshes);
  ASSERT_TRUE(std::holds_alternative<World>(r)) << std::get<Diagnostics>(r).front().str();
  const World& w = std::get<World>(r);
  ASSERT_EQ(w.robots.size(), 2u);
  const Robot& arm = w.robots[0];
  EXPECT_EQ(arm.name, "arm");  // the world's name wins over the URDF's
  EXPECT_EQ(arm.base, BaseType::Fixed);
  EXPECT_EQ(arm.links.size(), 3u);
  EXPECT_EQ(arm.links[0].name, "base");
  EXPECT_EQ(arm.dof(), 2);
  EXPECT_EQ(arm.initial, (Config{0.1, -0.2}));
  EXPECT_TRUE(arm.base_origin.translation().isApprox(Eigen::Vector3d(1, 2, 0.5)));
  EXPECT_EQ(w.robots[1].dof(), 5);  // planar base + the two revolute joints
  // A broken URDF is reported at the world's `urdf:` line, with the URDF's own location.
  auto bad = parse_world(
      "robots:\n  - name: arm\n    base: fixed\n    urdf: ../urdf/errors/reversed-limits.urdf\n",
      file, meshes);
  ASSERT_TRUE(std::holds_alternative<Diagnostics>(bad));
  const Diagnostic& d = std::get<Diagnostics>(bad).front();
  EXPECT_EQ(d.line, 4);
  EXPECT_NE(d.message.find("reversed-limits.urdf:"), std::string::npos) << d.message;
}

}  // namespace
}  // namespace asymov::world
