// URDF loading (world/urdf_loader.hpp) on the hand-written robots of tests/data/urdf: tree
// order, joint conversion, origins, meshes found through package://, and one test per class
// of error, each at its known LINE:COL.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "world/kinematics.hpp"
#include "world/urdf_loader.hpp"

#ifndef ASYMOV_TEST_DATA
#error "ASYMOV_TEST_DATA (tests/data) must be defined by the build"
#endif

namespace asymov::world {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

std::string data(const std::string& rel) {
  return std::string(ASYMOV_TEST_DATA) + "/urdf/" + rel;
}

using Result = std::variant<Robot, std::vector<Diagnostic>>;

// The robot, or a test failure listing the diagnostics.
Robot ok(const Result& r) {
  if (const auto* errs = std::get_if<std::vector<Diagnostic>>(&r)) {
    std::string all;
    for (const Diagnostic& d : *errs) all += "\n  " + d.str();
    ADD_FAILURE() << "expected a robot, got:" << all;
    return Robot{};
  }
  return std::get<Robot>(r);
}

std::vector<Diagnostic> errors(const Result& r) {
  if (const auto* errs = std::get_if<std::vector<Diagnostic>>(&r)) return *errs;
  ADD_FAILURE() << "expected errors, got robot '" << std::get<Robot>(r).name << "'";
  return {};
}

Result load(const std::string& rel, const UrdfOptions& opts = {}) {
  MeshCache cache;
  return load_urdf(data(rel), opts, cache);
}

// Asserts one diagnostic's location, kind and a piece of its message.
void expect_diag(const Diagnostic& d, int line, int col, Diagnostic::Kind kind,
                 const std::string& part) {
  EXPECT_EQ(d.line, line) << d.str();
  EXPECT_EQ(d.col, col) << d.str();
  EXPECT_EQ(d.kind, kind) << d.str();
  EXPECT_NE(d.message.find(part), std::string::npos) << d.str() << "\n  expected: " << part;
}

std::vector<std::string> link_names(const Robot& r) {
  std::vector<std::string> n;
  for (const Link& l : r.links) n.push_back(l.name);
  return n;
}
std::vector<std::string> joint_names(const Robot& r) {
  std::vector<std::string> n;
  for (const Joint& j : r.joints) n.push_back(j.name);
  return n;
}

// A fresh folder under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("asymov_urdf_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  std::string write(const std::string& rel, const std::string& text) const {
    const fs::path p = path_ / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

 private:
  fs::path path_;
};

// ------------------------------------------------------------------------------- robots

TEST(UrdfArm, LinksJointsAndLimits) {
  const Robot r = ok(load("arm2.urdf"));
  EXPECT_EQ(r.name, "arm2");
  EXPECT_EQ(r.base, BaseType::Fixed);
  EXPECT_EQ(link_names(r), (std::vector<std::string>{"base", "link1", "link2"}));
  // The file lists elbow first; the loader orders joints parent before child.
  ASSERT_EQ(joint_names(r), (std::vector<std::string>{"shoulder", "elbow"}));
  const Joint& sh = r.joints[0];
  EXPECT_EQ(sh.type, JointType::Revolute);
  EXPECT_EQ(sh.parent, 0);
  EXPECT_EQ(sh.child, 1);
  EXPECT_DOUBLE_EQ(sh.lower, -3);
  EXPECT_DOUBLE_EQ(sh.upper, 3);
  EXPECT_TRUE(sh.axis.isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_TRUE(sh.origin.translation().isApprox(Eigen::Vector3d(0, 0, 0.1)));
  EXPECT_TRUE(sh.origin.linear().isApprox(
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
  const Joint& el = r.joints[1];
  EXPECT_EQ(el.parent, 1);
  EXPECT_EQ(el.child, 2);
  EXPECT_DOUBLE_EQ(el.lower, -2.5);
  EXPECT_DOUBLE_EQ(el.upper, 2.5);
  EXPECT_EQ(el.axis, Eigen::Vector3d(0, 0, 1));  // "0 0 2", normalised
  EXPECT_TRUE(el.origin.isApprox(Pose(Eigen::Translation3d(0.5, 0, 0))));
  EXPECT_EQ(r.dof(), 2);
}

TEST(UrdfArm, Geometry) {
  const Robot r = ok(load("arm2.urdf"));
  ASSERT_EQ(r.links.size(), 3u);
  const Link& base = r.links[0];
  ASSERT_EQ(base.collision.size(), 1u);
  EXPECT_TRUE(base.visual.empty());
  const auto* cyl = std::get_if<Cylinder>(&base.collision[0].shape);
  ASSERT_NE(cyl, nullptr);
  EXPECT_DOUBLE_EQ(cyl->radius, 0.1);
  EXPECT_DOUBLE_EQ(cyl->length, 0.1);
  EXPECT_TRUE(base.collision[0].origin.translation().isApprox(Eigen::Vector3d(0, 0, 0.05)));

  // Every <collision> is kept, in file order.
  const Link& l2 = r.links[2];
  ASSERT_EQ(l2.collision.size(), 2u);
  const auto* box = std::get_if<Box>(&l2.collision[0].shape);
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->size, Eigen::Vector3d(0.4, 0.04, 0.04));
  const auto* sph = std::get_if<Sphere>(&l2.collision[1].shape);
  ASSERT_NE(sph, nullptr);
  EXPECT_DOUBLE_EQ(sph->radius, 0.03);
  EXPECT_TRUE(l2.collision[1].origin.translation().isApprox(Eigen::Vector3d(0.4, 0, 0)));

  // Colours: a robot-level material by name, and an inline one.
  ASSERT_EQ(r.links[1].visual.size(), 1u);
  const Rgba steel = r.links[1].visual[0].color;
  EXPECT_FLOAT_EQ(steel.r, 0.5f);
  EXPECT_FLOAT_EQ(steel.g, 0.5f);
  EXPECT_FLOAT_EQ(steel.b, 0.6f);
  EXPECT_FLOAT_EQ(steel.a, 1.0f);
  ASSERT_EQ(l2.visual.size(), 1u);
  EXPECT_FLOAT_EQ(l2.visual[0].color.r, 1.0f);
  EXPECT_FLOAT_EQ(l2.visual[0].color.g, 0.5f);
  EXPECT_FLOAT_EQ(l2.visual[0].color.b, 0.0f);
  // Collision shapes keep the default colour.
  EXPECT_FLOAT_EQ(l2.collision[0].color.r, Rgba{}.r);
}

TEST(UrdfArm, ForwardKinematics) {
  const Robot r = ok(load("arm2.urdf"));
  ASSERT_EQ(r.links.size(), 3u);
  const std::vector<Pose> p = forward_kinematics(r, {0.5, -0.25});
  // shoulder at z = 0.1 turned by π/2 + 0.5; link2's frame 0.5 m along link1's x.
  const double a = kPi / 2 + 0.5;
  EXPECT_TRUE(p[1].translation().isApprox(Eigen::Vector3d(0, 0, 0.1)));
  EXPECT_TRUE(
      p[2].translation().isApprox(Eigen::Vector3d(0.5 * std::cos(a), 0.5 * std::sin(a), 0.1)));
  const Eigen::Matrix3d rz =
      Eigen::AngleAxisd(a - 0.25, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(p[2].linear().isApprox(rz, 1e-12));
}

TEST(UrdfTree, DepthFirstInJointNameOrder) {
  UrdfOptions opts;
  opts.base = BaseType::Planar;
  const Robot r = ok(load("tree.urdf", opts));
  EXPECT_EQ(r.name, "torso_bot");
  EXPECT_EQ(r.base, BaseType::Planar);
  // torso's children by joint name: neck (head, then camera below it) before z_lift.
  EXPECT_EQ(link_names(r),
            (std::vector<std::string>{"torso", "head", "camera", "lift", "wrist", "hand"}));
  EXPECT_EQ(joint_names(r),
            (std::vector<std::string>{"neck", "camera_mount", "z_lift", "wrist_roll", "palm"}));
  for (const Joint& j : r.joints) {
    EXPECT_LT(j.parent, j.child) << j.name;
    EXPECT_EQ(r.joints[j.child - 1].name, j.name) << "joint i has child link i + 1";
  }
  EXPECT_EQ(r.joints[0].parent, 0);
  EXPECT_EQ(r.joints[1].parent, 1);
  EXPECT_EQ(r.joints[2].parent, 0);
  EXPECT_EQ(r.joints[3].parent, 3);
  EXPECT_EQ(r.joints[4].parent, 4);
}

TEST(UrdfTree, JointTypes) {
  const Robot r = ok(load("tree.urdf"));
  ASSERT_EQ(r.joints.size(), 5u);
  const Joint& neck = r.joints[0];  // continuous, no <axis>: URDF's default x
  EXPECT_EQ(neck.type, JointType::Revolute);
  EXPECT_DOUBLE_EQ(neck.lower, -kPi);
  EXPECT_DOUBLE_EQ(neck.upper, kPi);
  EXPECT_EQ(neck.axis, Eigen::Vector3d(1, 0, 0));
  EXPECT_TRUE(neck.origin.translation().isApprox(Eigen::Vector3d(0, 0, 1)));
  const Joint& cam = r.joints[1];
  EXPECT_EQ(cam.type, JointType::Fixed);
  EXPECT_TRUE(cam.origin.translation().isApprox(Eigen::Vector3d(0.1, 0, 0)));
  EXPECT_TRUE(cam.origin.linear().isApprox(
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix(), 1e-12));
  const Joint& lift = r.joints[2];
  EXPECT_EQ(lift.type, JointType::Prismatic);
  EXPECT_DOUBLE_EQ(lift.lower, 0);
  EXPECT_DOUBLE_EQ(lift.upper, 0.4);
  EXPECT_EQ(r.joints[3].type, JointType::Revolute);
  EXPECT_EQ(r.joints[4].type, JointType::Fixed);
  EXPECT_EQ(r.dof(), 3);  // fixed base + neck, z_lift, wrist_roll
}

// ------------------------------------------------------------------------------- meshes

TEST(UrdfMeshes, PackageInTheUrdfFolderAndRelativePaths) {
  MeshCache cache;
  const Robot r = ok(load_urdf(data("meshes.urdf"), {}, cache));
  ASSERT_EQ(r.links.size(), 1u);
  const Link& body = r.links[0];
  ASSERT_EQ(body.visual.size(), 1u);
  ASSERT_EQ(body.collision.size(), 1u);
  const auto* vis = std::get_if<Mesh>(&body.visual[0].shape);
  ASSERT_NE(vis, nullptr);
  ASSERT_NE(vis->mesh, nullptr);
  EXPECT_EQ(fs::path(vis->mesh->source).filename(), "tetra.obj");
  EXPECT_EQ(vis->mesh->triangles.size(), 4u);
  EXPECT_EQ(vis->scale, Eigen::Vector3d(0.5, 0.5, 0.5));
  const auto* col = std::get_if<Mesh>(&body.collision[0].shape);
  ASSERT_NE(col, nullptr);
  ASSERT_NE(col->mesh, nullptr);
  EXPECT_EQ(fs::path(col->mesh->source).filename(), "tetra.stl");
  EXPECT_EQ(col->mesh->triangles.size(), 4u);
  EXPECT_EQ(col->scale, Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(body.collision[0].origin.translation().isApprox(Eigen::Vector3d(0, 0, 1)));
}

TEST(UrdfMeshes, PackageIsTheUrdfFoldersParent) {
  MeshCache cache;
  const Robot r = ok(load_urdf(data("pkg/urdf/gripper.urdf"), {}, cache));
  ASSERT_EQ(r.links.size(), 1u);
  ASSERT_EQ(r.links[0].collision.size(), 1u);
  const auto* m = std::get_if<Mesh>(&r.links[0].collision[0].shape);
  ASSERT_NE(m, nullptr);
  ASSERT_NE(m->mesh, nullptr);
  EXPECT_EQ(fs::path(m->mesh->source).lexically_normal(),
            fs::path(data("pkg/meshes/tetra.stl")).lexically_normal());
  // The cache hands out the same mesh to a second robot.
  const Robot again = ok(load_urdf(data("pkg/urdf/gripper.urdf"), {}, cache));
  ASSERT_EQ(again.links.size(), 1u);
  EXPECT_EQ(std::get<Mesh>(again.links[0].collision[0].shape).mesh, m->mesh);
}

TEST(UrdfMeshes, SearchPathEnvironmentAndFileUri) {
  TempDir tmp;
  fs::create_directories(tmp.path() / "share/otherpkg/meshes");
  fs::copy_file(data("pkg/meshes/tetra.stl"), tmp.path() / "share/otherpkg/meshes/m.stl");
  const std::string abs = (tmp.path() / "share/otherpkg/meshes/m.stl").string();
  const std::string urdf = tmp.write("robots/r.urdf",
                                     "<robot name=\"r\">\n"
                                     "  <link name=\"a\">\n"
                                     "    <collision><geometry>\n"
                                     "      <mesh filename=\"package://otherpkg/meshes/m.stl\"/>\n"
                                     "    </geometry></collision>\n"
                                     "    <collision><geometry>\n"
                                     "      <mesh filename=\"file://" +
                                         abs +
                                         "\"/>\n"
                                         "    </geometry></collision>\n"
                                         "  </link>\n"
                                         "</robot>\n");
  ::unsetenv("ASYMOV_PACKAGE_PATH");
  const char* ros = std::getenv("ROS_PACKAGE_PATH");
  const std::string saved_ros = ros ? ros : "";
  ::unsetenv("ROS_PACKAGE_PATH");
  MeshCache cache;
  {
    // Not found: the message lists every place tried, in order.
    const auto errs = errors(load_urdf(urdf, {}, cache));
    ASSERT_EQ(errs.size(), 1u);
    const std::string robots = (tmp.path() / "robots").lexically_normal().string();
    expect_diag(errs[0], 4, 23, Diagnostic::Kind::Io,
                "mesh 'package://otherpkg/meshes/m.stl' not found; looked for " +
                    tmp.path().lexically_normal().string() + "/otherpkg/meshes/m.stl, " + robots +
                    "/otherpkg/meshes/m.stl");
  }
  {
    UrdfOptions opts;
    opts.search_path = {(tmp.path() / "nothing_here").string(), (tmp.path() / "share").string()};
    const Robot r = ok(load_urdf(urdf, opts, cache));
    ASSERT_EQ(r.links.size(), 1u);
    ASSERT_EQ(r.links[0].collision.size(), 2u);
    const auto& m0 = std::get<Mesh>(r.links[0].collision[0].shape);
    const auto& m1 = std::get<Mesh>(r.links[0].collision[1].shape);
    EXPECT_EQ(m0.mesh, m1.mesh);  // both name the same file
  }
  {
    const std::string env = "/no/such/root:" + (tmp.path() / "share").string();
    ::setenv("ASYMOV_PACKAGE_PATH", env.c_str(), 1);
    ok(load_urdf(urdf, {}, cache));
    ::unsetenv("ASYMOV_PACKAGE_PATH");
  }
  {
    // A ROS_PACKAGE_PATH entry may be the package itself.
    ::setenv("ROS_PACKAGE_PATH", (tmp.path() / "share/otherpkg").c_str(), 1);
    ok(load_urdf(urdf, {}, cache));
  }
  if (ros)
    ::setenv("ROS_PACKAGE_PATH", saved_ros.c_str(), 1);
  else
    ::unsetenv("ROS_PACKAGE_PATH");
}

TEST(UrdfMeshes, MissingAndUnsupportedMeshesAreLocated) {
  const auto errs = errors(load("errors/missing-mesh.urdf"));
  ASSERT_EQ(errs.size(), 2u);
  expect_diag(errs[0], 6, 25, Diagnostic::Kind::Io,
              "link 'a': mesh 'package://pkg/meshes/nope.stl' not found; looked for ");
  EXPECT_NE(errs[0].message.find("tests/data/urdf/pkg/meshes/nope.stl"), std::string::npos);
  EXPECT_EQ(errs[0].file, data("errors/missing-mesh.urdf"));
  expect_diag(errs[1], 10, 33, Diagnostic::Kind::Unsupported,
              "mesh 'pkg/meshes/tetra.3ds' has an unsupported format '.3ds'; expected .stl");
}

TEST(UrdfMeshes, OtherUriSchemesAreRefused) {
  TempDir tmp;
  const std::string urdf = tmp.write(
      "r.urdf",
      "<robot name=\"r\"><link name=\"a\"><visual><geometry>\n"
      "<mesh filename=\"https://example.com/m.stl\"/></geometry></visual></link></robot>");
  MeshCache cache;
  const auto errs = errors(load_urdf(urdf, {}, cache));
  ASSERT_EQ(errs.size(), 1u);
  expect_diag(errs[0], 2, 17, Diagnostic::Kind::Unsupported, "mesh URI scheme 'https'");
}

// ---------------------------------------------------------------------- malformed files

TEST(UrdfErrors, XmlWellFormedness) {
  {
    const auto e = errors(load("errors/unquoted-attribute.urdf"));
    ASSERT_EQ(e.size(), 1u);
    expect_diag(e[0], 5, 14, Diagnostic::Kind::Syntax, "value of attribute 'name' is not quoted");
  }
  {
    const auto e = errors(load("errors/unclosed-element.urdf"));
    ASSERT_EQ(e.size(), 1u);
    expect_diag(e[0], 3, 3, Diagnostic::Kind::Syntax,
                "element <link> is not closed before </robot> at line 8:1");
  }
  {
    const auto e = errors(load("errors/unterminated-comment.urdf"));
    ASSERT_EQ(e.size(), 1u);
    expect_diag(e[0], 3, 3, Diagnostic::Kind::Syntax, "unterminated comment");
  }
  {
    const auto e = errors(load("errors/mismatched-tag.urdf"));
    ASSERT_EQ(e.size(), 1u);
    expect_diag(e[0], 5, 5, Diagnostic::Kind::Syntax,
                "closing tag </colision> does not match <collision> opened at line 3:5");
  }
}

TEST(UrdfErrors, ReversedLimitsAndZeroAxisBothReported) {
  const auto e = errors(load("errors/reversed-limits.urdf"));
  ASSERT_EQ(e.size(), 2u);
  expect_diag(e[0], 9, 19, Diagnostic::Kind::Syntax,
              "joint 'j1': limit lower 1.5 is greater than upper -1.5; expected lower <= upper");
  expect_diag(e[1], 14, 16, Diagnostic::Kind::Syntax,
              "joint 'j2': <axis> xyz is zero; expected a non-zero direction");
}

TEST(UrdfErrors, UnknownParentLink) {
  const auto e = errors(load("errors/unknown-parent.urdf"));
  ASSERT_EQ(e.size(), 1u);
  expect_diag(e[0], 6, 19, Diagnostic::Kind::Syntax,
              "joint 'j': parent link 'ghost' is not defined; expected the name of one of the "
              "robot's links ('a', 'b')");
}

TEST(UrdfErrors, NonFiniteOrigins) {
  const auto e = errors(load("errors/nan-origin.urdf"));
  ASSERT_EQ(e.size(), 2u);
  expect_diag(e[0], 5, 24, Diagnostic::Kind::Syntax,
              "link 'a': <origin> xyz: 'inf' is not a finite number; expected 3 numbers");
  expect_diag(e[1], 13, 20, Diagnostic::Kind::Syntax,
              "joint 'j': <origin> xyz: 'nan' is not a finite number");
}

TEST(UrdfErrors, FloatingAndPlanarJointsUnsupported) {
  const auto e = errors(load("errors/floating.urdf"));
  ASSERT_EQ(e.size(), 2u);
  expect_diag(e[0], 6, 28, Diagnostic::Kind::Unsupported,
              "joint 'free': floating joints are not supported");
  expect_diag(e[1], 10, 29, Diagnostic::Kind::Unsupported,
              "joint 'slide': planar joints are not supported");
  EXPECT_EQ(e[0].exit_code(), ExitCode::Unsupported);
}

TEST(UrdfErrors, NegativeAndMissingSizes) {
  const auto e = errors(load("errors/negative-size.urdf"));
  ASSERT_EQ(e.size(), 3u);
  expect_diag(e[0], 5, 30, Diagnostic::Kind::Syntax, "<box> size '-2' is negative");
  expect_diag(e[1], 8, 33, Diagnostic::Kind::Syntax, "<sphere> radius '-0.5' is negative");
  expect_diag(e[2], 11, 17, Diagnostic::Kind::Syntax, "<cylinder> has no length attribute");
}

TEST(UrdfErrors, NotATree) {
  {
    const auto e = errors(load("errors/cycle.urdf"));
    ASSERT_EQ(e.size(), 2u);
    expect_diag(e[0], 6, 3, Diagnostic::Kind::Syntax,
                "joint 'bc' is part of a cycle: its child link 'c' is not reachable from the "
                "root link 'a'");
    expect_diag(e[1], 7, 3, Diagnostic::Kind::Syntax, "joint 'cb' is part of a cycle");
  }
  {
    const auto e = errors(load("errors/two-parents.urdf"));
    ASSERT_EQ(e.size(), 1u);
    expect_diag(e[0], 8, 51, Diagnostic::Kind::Syntax,
                "link 'c' is the child of two joints, 'ac' (line 7) and 'bc'");
  }
  {
    const auto e = errors(load("errors/two-roots.urdf"));
    ASSERT_EQ(e.size(), 1u);
    expect_diag(e[0], 5, 3, Diagnostic::Kind::Syntax,
                "link 'c' is not connected: neither it nor link 'a' (line 3) is the child of a "
                "joint");
  }
}

TEST(UrdfErrors, RejectedByUrdfdomIsLocated) {
  // urdfdom drops the broken <inertial> with a log message only: still a failure, placed at
  // the value its message quotes.
  const auto e = errors(load("errors/bad-inertial.urdf"));
  ASSERT_EQ(e.size(), 1u);
  expect_diag(e[0], 5, 20, Diagnostic::Kind::Syntax,
              "urdfdom rejects the robot: Inertial: mass [lots] is not a float");
  const auto v = errors(load("errors/version.urdf"));
  ASSERT_EQ(v.size(), 1u);
  expect_diag(v[0], 2, 31, Diagnostic::Kind::Syntax, "only version 1.0 is currently supported");
}

TEST(UrdfErrors, XacroIsNotUrdf) {
  const auto e = errors(load("errors/xacro.urdf"));
  ASSERT_EQ(e.size(), 1u);
  expect_diag(e[0], 3, 3, Diagnostic::Kind::Unsupported, "this is a xacro file");
}

TEST(UrdfErrors, UnreadableFiles) {
  {
    const auto e = errors(load("errors/no-such-file.urdf"));
    ASSERT_EQ(e.size(), 1u);
    expect_diag(e[0], 0, 0, Diagnostic::Kind::Io, "cannot open: no such file");
    EXPECT_EQ(e[0].file, data("errors/no-such-file.urdf"));
    EXPECT_EQ(e[0].exit_code(), ExitCode::MissingFile);
  }
  {
    const auto e = errors(load("errors"));
    ASSERT_EQ(e.size(), 1u);
    expect_diag(e[0], 0, 0, Diagnostic::Kind::Io, "it is a directory");
  }
  TempDir tmp;
  MeshCache cache;
  {
    const auto e = errors(load_urdf(tmp.write("empty.urdf", ""), {}, cache));
    ASSERT_EQ(e.size(), 1u);
    expect_diag(e[0], 1, 1, Diagnostic::Kind::Syntax, "empty file");
  }
  {
    // Larger than 64 MiB: refused from its size alone (a sparse file, never read).
    const std::string big = tmp.write("big.urdf", "<robot name=\"r\"/>");
    fs::resize_file(big, (64u << 20) + 1);
    const auto e = errors(load_urdf(big, {}, cache));
    ASSERT_EQ(e.size(), 1u);
    expect_diag(e[0], 0, 0, Diagnostic::Kind::Limit, "over the limit of 64 MiB");
    EXPECT_EQ(e[0].exit_code(), ExitCode::InputTooLarge);
  }
}

TEST(UrdfErrors, BinaryDepthAndStrayText) {
  TempDir tmp;
  MeshCache cache;
  {
    const auto e = errors(load_urdf(
        tmp.write("nul.urdf", std::string("<robot name=\"r\">\n  <li\0k/>\n</robot>\n", 36)), {},
        cache));
    ASSERT_EQ(e.size(), 1u);
    expect_diag(e[0], 2, 6, Diagnostic::Kind::Syntax, "binary data (a NUL byte)");
  }
  {
    std::string deep = "<robot name=\"r\">\n<link name=\"a\"/>\n";
    for (int i = 0; i < 300; ++i) deep += "<x>\n";
    const auto e = errors(load_urdf(tmp.write("deep.urdf", deep), {}, cache));
    ASSERT_EQ(e.size(), 1u);
    // <robot> is level 1; the 256th <x> (line 258) is level 257.
    expect_diag(e[0], 258, 1, Diagnostic::Kind::Limit, "nested deeper than 256 levels");
  }
  {
    const auto e = errors(
        load_urdf(tmp.write("after.urdf", "<robot name=\"r\"><link name=\"a\"/></robot>\n  junk\n"),
                  {}, cache));
    ASSERT_EQ(e.size(), 1u);
    expect_diag(e[0], 2, 3, Diagnostic::Kind::Syntax, "text after the end of the root element");
  }
  {
    const auto e =
        errors(load_urdf(tmp.write("none.urdf", "<?xml version=\"1.0\"?>\n<!-- -->\n"), {}, cache));
    ASSERT_EQ(e.size(), 1u);
    expect_diag(e[0], 1, 1, Diagnostic::Kind::Syntax, "no XML element; expected <robot");
  }
  {
    const auto e = errors(load_urdf(tmp.write("root.urdf", "<model name=\"m\"/>"), {}, cache));
    ASSERT_EQ(e.size(), 1u);
    expect_diag(e[0], 1, 1, Diagnostic::Kind::Syntax, "root element is <model>; expected <robot");
  }
}

// ------------------------------------------------------------------------ text handling

TEST(UrdfText, WhitespaceInNumberListsAndEntitiesInNames) {
  TempDir tmp;
  MeshCache cache;
  const Robot r =
      ok(load_urdf(tmp.write("ws.urdf",
                             "<?xml version=\"1.0\"?>\n<!DOCTYPE robot>\n<robot name=\"r&amp;d\">\n"
                             "  <link name=\"a&#x26;b\"><collision><geometry>\n"
                             "    <box size=\"1\t2\n 3\"/></geometry></collision></link>\n"
                             "  <![CDATA[ <not an element> ]]>\n"
                             "</robot>\n"),
                   {}, cache));
  EXPECT_EQ(r.name, "r&d");
  ASSERT_EQ(r.links.size(), 1u);
  EXPECT_EQ(r.links[0].name, "a&b");
  ASSERT_EQ(r.links[0].collision.size(), 1u);
  EXPECT_EQ(std::get<Box>(r.links[0].collision[0].shape).size, Eigen::Vector3d(1, 2, 3));
}

TEST(UrdfText, NothingReachesTheConsole) {
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  ok(load("arm2.urdf"));
  errors(load("errors/bad-inertial.urdf"));
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
}

TEST(UrdfText, LongChain) {
  // 5000 links named so that urdfdom's std::map order is the reverse of the chain's.
  constexpr int kN = 5000;
  std::string s = "<robot name=\"chain\">\n";
  // (std::string("l").append(...) rather than "l" + ...: GCC 12 warns -Wrestrict on the latter.)
  auto name = [](int i) { return std::string("l").append(std::to_string(100000 - i)); };
  for (int i = 0; i < kN; ++i) s += "<link name=\"" + name(i) + "\"/>\n";
  for (int i = 1; i < kN; ++i)
    s += "<joint name=\"j" + name(i) + "\" type=\"revolute\"><parent link=\"" + name(i - 1) +
         "\"/><child link=\"" + name(i) +
         "\"/><origin xyz=\"0 0 0.01\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
         "velocity=\"1\"/></joint>\n";
  s += "</robot>\n";
  TempDir tmp;
  MeshCache cache;
  const Robot r = ok(load_urdf(tmp.write("chain.urdf", s), {}, cache));
  ASSERT_EQ(r.links.size(), static_cast<std::size_t>(kN));
  ASSERT_EQ(r.joints.size(), static_cast<std::size_t>(kN - 1));
  for (int i = 0; i < kN; ++i) ASSERT_EQ(r.links[i].name, name(i));
  for (int i = 0; i + 1 < kN; ++i) {
    ASSERT_EQ(r.joints[i].parent, i);
    ASSERT_EQ(r.joints[i].child, i + 1);
  }
  const std::vector<Pose> p = forward_kinematics(r, std::vector<double>(kN - 1, 0.0));
  EXPECT_NEAR(p.back().translation().z(), 0.01 * (kN - 1), 1e-9);
}

TEST(UrdfText, ConcurrentLoads) {
  // console_bridge is global: parses from several threads must not mix their messages.
  MeshCache cache;
  std::vector<std::thread> threads;
  std::vector<int> good(4, 0);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 10; ++i) {
        const auto a = load_urdf(data("meshes.urdf"), {}, cache);
        const auto b = load_urdf(data("errors/bad-inertial.urdf"), {}, cache);
        const auto* ea = std::get_if<std::vector<Diagnostic>>(&b);
        if (std::holds_alternative<Robot>(a) && ea && ea->size() == 1 && ea->front().line == 5 &&
            ea->front().message ==
                "urdfdom rejects the robot: Inertial: mass [lots] is not a float; Could not "
                "parse inertial element for Link [a]")
          ++good[t];
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(good, std::vector<int>(4, 10));
}

}  // namespace
}  // namespace asymov::world
