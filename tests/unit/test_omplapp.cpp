// OMPL.app rigid-body problems: the three problems of ../shared/benchmarks/omplapp load the way
// OMPL.app loads them (robot re-centred on the mean of its vertices), their known-good paths
// check collision-free waypoint by waypoint and motion by motion at OMPL's resolution, and the
// same paths shifted 30 along y collide. Then the .cfg and .path readers on malformed input,
// written to temporary files, with exact line numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "collision/collision.hpp"
#include "world/mesh_loader.hpp"
#include "world/omplapp.hpp"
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

const std::string& omplapp_dir() {
  static const std::string d = std::string(ASYMOV_SOURCE_DIR) + "/../shared/benchmarks/omplapp";
  return d;
}

#define REQUIRE_OMPLAPP()                                                           \
  do {                                                                              \
    if (!fs::is_regular_file(omplapp_dir() + "/Easy.cfg"))                          \
      GTEST_SKIP() << "SKIPPED: ../shared is missing (looked for " << omplapp_dir() \
                   << "/Easy.cfg); the OMPL.app regression did NOT run";            \
  } while (0)

std::string all(const Diagnostics& ds) {
  std::string s;
  for (const Diagnostic& d : ds) s += "\n  " + d.str();
  return s;
}

Scenario load(const std::string& cfg) {
  MeshCache meshes;
  auto r = load_scenario(cfg, meshes);
  if (auto* d = std::get_if<Diagnostics>(&r)) {
    ADD_FAILURE() << cfg << " does not load:" << all(*d);
    return {};
  }
  return std::get<Scenario>(std::move(r));
}

std::vector<Config> load_path(const std::string& file) {
  auto r = load_omplapp_path(file);
  if (auto* d = std::get_if<Diagnostics>(&r)) {
    ADD_FAILURE() << file << " does not load:" << all(*d);
    return {};
  }
  return std::get<std::vector<Config>>(std::move(r));
}

/// OMPL's segment count for an SE(3) motion: ceil((|Δp| + acos|q1·q2|) / (1 % of the extent)),
/// extent = the bounds' diagonal + π/2.
int ompl_segments(const Robot& r, const Config& a, const Config& b) {
  const double extent = (r.position_max - r.position_min).norm() + kPi / 2;
  const double dp = Eigen::Vector3d(b[0] - a[0], b[1] - a[1], b[2] - a[2]).norm();
  const double dot = std::min(1.0, std::abs(a[3] * b[3] + a[4] * b[4] + a[5] * b[5] + a[6] * b[6]));
  return std::max(1, static_cast<int>(std::ceil((dp + std::acos(dot)) / (0.01 * extent))));
}

struct PathCheck {
  int invalid_waypoint = -1;  ///< 0-based index of the first invalid waypoint, or -1
  int invalid_motion = -1;    ///< 0-based index of the first invalid motion, or -1
  std::string why;
  long checked = 0;
};

PathCheck check_path(const World& w, const std::vector<Config>& path) {
  const collision::CollisionModel model(w);
  const collision::Checker checker(model);
  PathCheck out;
  collision::Query q = collision::initial_query(w, 0, path.front());
  for (std::size_t i = 0; i < path.size(); ++i) {
    q.q = path[i];
    collision::CollisionReport rep;
    ++out.checked;
    if (!checker.valid(q, &rep)) {
      out.invalid_waypoint = static_cast<int>(i);
      out.why = rep.describe(w);
      return out;
    }
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    collision::MotionOptions mo;
    mo.segments = ompl_segments(w.robots[0], path[i], path[i + 1]);
    mo.in_order = true;
    const collision::MotionResult m = checker.motion_valid(q, path[i], path[i + 1], mo);
    EXPECT_EQ(m.checked, m.valid ? mo.segments + 1 : m.checked);
    out.checked += m.checked;
    if (!m.valid) {
      out.invalid_motion = static_cast<int>(i);
      out.why = m.report.describe(w) + " at " + std::to_string(m.first_invalid);
      return out;
    }
  }
  return out;
}

// ------------------------------------------------------------ the shared problems
struct Problem {
  const char* name;
  Eigen::Vector3d start, goal, lo, hi;
};

const Problem kProblems[] = {
    {"Easy",
     {270, 160, -200},
     {270, 160, -400},
     {14.4604492188, -24.25, -504.855102539},
     {457.960449219, 321.25, -72.8550872803}},
    {"Twistycool",
     {270, 160, -200},
     {270, 160, -400},
     {53.46, -21.25, -476.86},
     {402.96, 269.25, -91.0}},
    {"cubicles",
     {-4.96, -40.62, 70.57},
     {200, -40.62, 70.57},
     {-508.88, -230.13, -123.75},
     {319.62, 531.87, 101.0}},
};

class OmplApp : public testing::TestWithParam<Problem> {};

TEST_P(OmplApp, LoadsAsOmplAppDoes) {
  REQUIRE_OMPLAPP();
  const Problem& p = GetParam();
  const std::string cfg = omplapp_dir() + "/" + p.name + ".cfg";
  const Scenario sc = load(cfg);
  ASSERT_EQ(sc.world.robots.size(), 1u);
  EXPECT_EQ(sc.name, p.name);
  EXPECT_EQ(sc.file, cfg);
  // Start and goal: positions as given, θ = 0 about x: identity.
  const std::vector<double> id{0, 0, 0, 1};
  ASSERT_EQ(sc.start.size(), 7u);
  ASSERT_EQ(sc.goal.size(), 7u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(sc.start[i], p.start[i]);
    EXPECT_DOUBLE_EQ(sc.goal[i], p.goal[i]);
  }
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(sc.start[3 + i], id[i]);
    EXPECT_DOUBLE_EQ(sc.goal[3 + i], id[i]);
  }
  const World& w = sc.world;
  const Robot& r = w.robots[0];
  EXPECT_EQ(r.base, BaseType::Free);
  EXPECT_EQ(r.dof(), 7);
  EXPECT_EQ(r.initial, sc.start);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(r.position_min[i], p.lo[i]);
    EXPECT_DOUBLE_EQ(r.position_max[i], p.hi[i]);
  }
  ASSERT_EQ(w.statics.size(), 1u);
  ASSERT_EQ(w.statics[0].collision.size(), 1u);
  const Mesh& env = std::get<Mesh>(w.statics[0].collision[0].shape);
  EXPECT_GT(env.mesh->triangles.size(), 10u);
  ASSERT_EQ(r.links.size(), 1u);
  ASSERT_EQ(r.links[0].collision.size(), 1u);
  const Mesh& body = std::get<Mesh>(r.links[0].collision[0].shape);
  // Re-centred: the mean of the robot's vertices is the origin ...
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double extent = 0;
  for (const auto& v : body.mesh->vertices) {
    mean += v;
    extent = std::max(extent, v.norm());
  }
  mean /= static_cast<double>(body.mesh->vertices.size());
  EXPECT_LT(mean.norm(), 1e-9 * std::max(1.0, extent)) << mean.transpose();
  // ... and the vertices are those of the file, less their mean.
  auto raw = load_mesh(omplapp_dir() + "/" + p.name + "_robot.dae");
  ASSERT_TRUE(std::holds_alternative<std::shared_ptr<const TriMesh>>(raw));
  const TriMesh& rm = *std::get<std::shared_ptr<const TriMesh>>(raw);
  ASSERT_EQ(rm.vertices.size(), body.mesh->vertices.size());
  EXPECT_EQ(rm.triangles, body.mesh->triangles);
  Eigen::Vector3d raw_mean = Eigen::Vector3d::Zero();
  for (const auto& v : rm.vertices) raw_mean += v;
  raw_mean /= static_cast<double>(rm.vertices.size());
  for (std::size_t i = 0; i < rm.vertices.size(); ++i)
    ASSERT_LT((rm.vertices[i] - raw_mean - body.mesh->vertices[i]).norm(), 1e-9) << i;
  // The start is collision-free.
  const collision::CollisionModel model(w);
  const collision::Checker checker(model);
  collision::CollisionReport rep;
  EXPECT_TRUE(checker.valid(collision::initial_query(w, 0, sc.start), &rep)) << rep.describe(w);
  EXPECT_TRUE(checker.valid(collision::initial_query(w, 0, sc.goal), &rep)) << rep.describe(w);
}

TEST_P(OmplApp, KnownPathIsCollisionFree) {
  REQUIRE_OMPLAPP();
  const Problem& p = GetParam();
  const Scenario sc = load(omplapp_dir() + "/" + p.name + ".cfg");
  ASSERT_EQ(sc.world.robots.size(), 1u);
  const std::vector<Config> path = load_path(omplapp_dir() + "/" + p.name + ".path");
  ASSERT_GE(path.size(), 2u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(path.front()[i], p.start[i], 1e-9);
    EXPECT_NEAR(path.back()[i], p.goal[i], 1e-9);
  }
  for (const Config& s : path) {
    ASSERT_EQ(s.size(), 7u);
    EXPECT_NEAR(std::sqrt(s[3] * s[3] + s[4] * s[4] + s[5] * s[5] + s[6] * s[6]), 1, 1e-12);
  }
  const PathCheck c = check_path(sc.world, path);
  EXPECT_EQ(c.invalid_waypoint, -1) << c.why;
  EXPECT_EQ(c.invalid_motion, -1) << c.why;
  EXPECT_GT(c.checked, static_cast<long>(2 * path.size()));
}

TEST_P(OmplApp, ShiftedPathCollides) {
  REQUIRE_OMPLAPP();
  const Problem& p = GetParam();
  const Scenario sc = load(omplapp_dir() + "/" + p.name + ".cfg");
  ASSERT_EQ(sc.world.robots.size(), 1u);
  std::vector<Config> path = load_path(omplapp_dir() + "/" + p.name + ".path");
  ASSERT_GE(path.size(), 2u);
  for (Config& s : path) s[1] += 30;
  const PathCheck c = check_path(sc.world, path);
  EXPECT_TRUE(c.invalid_waypoint >= 0 || c.invalid_motion >= 0)
      << "the path shifted by 30 along y checks collision-free";
}

INSTANTIATE_TEST_SUITE_P(Shared, OmplApp, testing::ValuesIn(kProblems),
                         [](const testing::TestParamInfo<Problem>& i) {
                           return std::string(i.param.name);
                         });

// ---------------------------------------------------------------- malformed input
/// A temporary folder for one test, removed afterwards.
class TempFiles : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("asymov_omplapp_" +
            std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  fs::path dir_;
};

std::string mesh(const std::string& name) {
  return std::string(ASYMOV_TEST_DATA) + "/meshes/" + name;
}

/// A valid problem, one line per entry (line k of the file is lines[k - 1]).
std::vector<std::string> base_cfg() {
  return {"[problem]",                            // 1
          "name = tiny",                          // 2
          "robot = " + mesh("offset_tetra.obj"),  // 3
          "world = " + mesh("block.obj"),         // 4
          "start.x = 5",                          // 5
          "start.y = 0",                          // 6
          "start.z = 0",                          // 7
          "start.theta = 0",                      // 8
          "start.axis.x = 1",                     // 9
          "start.axis.y = 0",                     // 10
          "start.axis.z = 0",                     // 11
          "goal.x = 6",                           // 12
          "goal.y = 1",                           // 13
          "goal.z = -0.5",                        // 14
          "goal.theta = 1.5707963267948966",      // 15
          "goal.axis.x = 0",                      // 16
          "goal.axis.y = 0",                      // 17
          "goal.axis.z = 2",                      // 18
          "volume.min.x = -10",                   // 19
          "volume.min.y = -10",                   // 20
          "volume.min.z = -1",                    // 21
          "volume.max.x = 10",                    // 22
          "volume.max.y = 10",                    // 23
          "volume.max.z = 1"};                    // 24
}

std::string text(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

class OmplAppCfg : public TempFiles {
 protected:
  std::variant<Scenario, Diagnostics> load_lines(const std::vector<std::string>& lines) {
    MeshCache meshes;
    return load_scenario(write("p.cfg", text(lines)), meshes);
  }
  /// Exactly one diagnostic at `line`, naming `what`.
  void expect_error(const std::vector<std::string>& lines, int line, const std::string& what,
                    Diagnostic::Kind kind = Diagnostic::Kind::Syntax) {
    auto r = load_lines(lines);
    ASSERT_TRUE(std::holds_alternative<Diagnostics>(r)) << "loaded:\n" << text(lines);
    const Diagnostics& ds = std::get<Diagnostics>(r);
    ASSERT_EQ(ds.size(), 1u) << all(ds);
    EXPECT_EQ(ds[0].file, (dir_ / "p.cfg").string());
    EXPECT_EQ(ds[0].line, line) << ds[0].str();
    EXPECT_NE(ds[0].message.find(what), std::string::npos) << ds[0].str() << "\nwanted: " << what;
    EXPECT_EQ(ds[0].kind, kind) << ds[0].str();
  }
};

TEST_F(OmplAppCfg, ValidProblem) {
  auto r = load_lines(base_cfg());
  ASSERT_TRUE(std::holds_alternative<Scenario>(r)) << all(std::get<Diagnostics>(r));
  const Scenario& sc = std::get<Scenario>(r);
  EXPECT_EQ(sc.name, "tiny");
  EXPECT_EQ(sc.start, (std::vector<double>{5, 0, 0, 0, 0, 0, 1}));
  // θ = π/2 about z (the axis [0, 0, 2] normalised): (0, 0, sin π/4, cos π/4).
  ASSERT_EQ(sc.goal.size(), 7u);
  EXPECT_EQ(sc.goal[0], 6);
  EXPECT_EQ(sc.goal[1], 1);
  EXPECT_EQ(sc.goal[2], -0.5);
  EXPECT_NEAR(sc.goal[3], 0, 1e-15);
  EXPECT_NEAR(sc.goal[4], 0, 1e-15);
  EXPECT_NEAR(sc.goal[5], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(sc.goal[6], std::sqrt(0.5), 1e-15);
  const Robot& robot = sc.world.robots.at(0);
  EXPECT_EQ(robot.position_min, Eigen::Vector3d(-10, -10, -1));
  EXPECT_EQ(robot.position_max, Eigen::Vector3d(10, 10, 1));
  // The tetrahedron's vertices less their mean (1.25, 1.25, 1.25).
  const auto& v = std::get<Mesh>(robot.links[0].collision[0].shape).mesh->vertices;
  ASSERT_EQ(v.size(), 4u);
  for (const Eigen::Vector3d& want :
       {Eigen::Vector3d(-0.25, -0.25, -0.25), Eigen::Vector3d(0.75, -0.25, -0.25),
        Eigen::Vector3d(-0.25, 0.75, -0.25), Eigen::Vector3d(-0.25, -0.25, 0.75)}) {
    double nearest = 1e9;
    for (const auto& x : v) nearest = std::min(nearest, (x - want).norm());
    EXPECT_LT(nearest, 1e-6) << want.transpose();  // assimp reads floats
  }
  // The environment as is.
  const auto& e = std::get<Mesh>(sc.world.statics.at(0).collision[0].shape).mesh->vertices;
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e9);
  for (const auto& x : e) hi = hi.cwiseMax(x);
  EXPECT_LT((hi - Eigen::Vector3d(0.2, 0.1, 0.05)).norm(), 1e-6);
  // No name: the file's stem.
  std::vector<std::string> unnamed = base_cfg();
  unnamed.erase(unnamed.begin() + 1);
  auto u = load_lines(unnamed);
  ASSERT_TRUE(std::holds_alternative<Scenario>(u)) << all(std::get<Diagnostics>(u));
  EXPECT_EQ(std::get<Scenario>(u).name, "p");
}

TEST_F(OmplAppCfg, UnknownKeyInProblem) {
  std::vector<std::string> l = base_cfg();
  l.insert(l.begin() + 11, "start.w = 1");  // becomes line 12
  expect_error(l, 12, "unknown key 'start.w' in [problem]");
}

TEST_F(OmplAppCfg, RepeatedKeyInProblem) {
  std::vector<std::string> l = base_cfg();
  l.push_back("start.x = 7");  // line 25
  expect_error(l, 25, "key 'start.x' repeated in [problem] (first at line 5)");
}

TEST_F(OmplAppCfg, MissingRobotMesh) {
  std::vector<std::string> l = base_cfg();
  l[2] = "robot = " + mesh("nothere.dae");
  expect_error(l, 3, "robot mesh", Diagnostic::Kind::Io);
  auto r = load_lines(l);
  EXPECT_NE(all(std::get<Diagnostics>(r)).find("mesh file not found"), std::string::npos);
  // Relative to the .cfg's folder.
  l[2] = "robot = nothere.dae";
  expect_error(l, 3, (dir_ / "nothere.dae").string(), Diagnostic::Kind::Io);
}

TEST_F(OmplAppCfg, NonFiniteAndMalformedNumbers) {
  for (const char* bad : {"nan", "inf", "-inf", "1e999", "1.0.0", "five", ""}) {
    SCOPED_TRACE(bad);
    std::vector<std::string> l = base_cfg();
    l[5] = std::string("start.y = ") + bad;  // line 6
    expect_error(l, 6, std::string("'start.y' = '") + bad + "' is not a finite number");
  }
  // A comment after the value is not part of it.
  std::vector<std::string> l = base_cfg();
  l[5] = "start.y = 2.5   # metres";
  auto r = load_lines(l);
  ASSERT_TRUE(std::holds_alternative<Scenario>(r)) << all(std::get<Diagnostics>(r));
  EXPECT_EQ(std::get<Scenario>(r).start[1], 2.5);
}

TEST_F(OmplAppCfg, MissingProblemSection) {
  expect_error({"[benchmark]", "time_limit = 20", "", "[planner]", "rrt="}, 1,
               "no [problem] section");
  expect_error({"# only a comment"}, 1, "no [problem] section");
  // A second [problem] section.
  std::vector<std::string> l = base_cfg();
  l.push_back("[problem]");  // line 25
  expect_error(l, 25, "section [problem] appears twice");
  // An unterminated header.
  l = base_cfg();
  l[0] = "[problem";
  auto r = load_lines(l);
  ASSERT_TRUE(std::holds_alternative<Diagnostics>(r));
  EXPECT_EQ(std::get<Diagnostics>(r)[0].line, 1);
  EXPECT_NE(std::get<Diagnostics>(r)[0].message.find("unterminated section header"),
            std::string::npos);
  // A line without '='.
  l = base_cfg();
  l.insert(l.begin() + 4, "start.x 5");  // line 5
  expect_error(l, 5, "expected 'key = value' in [problem]");
}

TEST_F(OmplAppCfg, MissingKeyAndBadVolume) {
  std::vector<std::string> l = base_cfg();
  l.erase(l.begin() + 13);  // goal.z
  auto r = load_lines(l);
  ASSERT_TRUE(std::holds_alternative<Diagnostics>(r));
  ASSERT_EQ(std::get<Diagnostics>(r).size(), 1u) << all(std::get<Diagnostics>(r));
  EXPECT_NE(std::get<Diagnostics>(r)[0].message.find("[problem] has no 'goal.z'"),
            std::string::npos);
  EXPECT_EQ(std::get<Diagnostics>(r)[0].line, 1);  // located at the [problem] header
  l = base_cfg();
  l[18] = "volume.min.x = 11";  // line 19, above volume.max.x
  expect_error(l, 19, "volume.min.x exceeds volume.max.x");
  l = base_cfg();
  l[17] = "goal.axis.z = 0";  // line 18: the axis (0, 0, 0), with θ = π/2
  expect_error(l, 16, "goal.axis is zero but goal.theta is not");
}

TEST_F(OmplAppCfg, OtherSectionsRepeatedKeysAndCommentsAccepted) {
  std::vector<std::string> l = base_cfg();
  l.insert(l.begin() + 1, "# a comment in [problem]");
  l.insert(l.begin() + 2, "; another one");
  l.insert(l.begin() + 3, "");
  l.insert(l.begin() + 4, "   ");
  for (const char* extra :
       {"", "[benchmark]", "time_limit=20.0", "time_limit=30.0",
        "# repeated keys are OMPL.app's business here", "mem_limit=1000.0", "run_count=30", "",
        "[planner]", "rrt=", "rrt=", "prm=", "; the end", "whatever without an equals sign"})
    l.push_back(extra);
  auto r = load_lines(l);
  ASSERT_TRUE(std::holds_alternative<Scenario>(r)) << all(std::get<Diagnostics>(r));
  EXPECT_EQ(std::get<Scenario>(r).name, "tiny");
  EXPECT_EQ(std::get<Scenario>(r).start[0], 5);
  // CRLF line ends are fine too.
  std::string crlf;
  for (const auto& x : base_cfg()) crlf += x + "\r\n";
  MeshCache meshes;
  auto c = load_scenario(write("crlf.cfg", crlf), meshes);
  ASSERT_TRUE(std::holds_alternative<Scenario>(c)) << all(std::get<Diagnostics>(c));
  EXPECT_EQ(std::get<Scenario>(c).goal[1], 1);
}

TEST_F(OmplAppCfg, SeveralErrorsAllReported) {
  std::vector<std::string> l = base_cfg();
  l[5] = "start.yy = 0";        // line 6: unknown key
  l.push_back("goal.x = 1");    // line 25: repeated
  l.push_back("colour = red");  // line 26: unknown
  auto r = load_lines(l);
  ASSERT_TRUE(std::holds_alternative<Diagnostics>(r));
  const Diagnostics& ds = std::get<Diagnostics>(r);
  ASSERT_EQ(ds.size(), 3u) << all(ds);
  EXPECT_EQ(ds[0].line, 6);
  EXPECT_EQ(ds[1].line, 25);
  EXPECT_EQ(ds[2].line, 26);
}

TEST_F(OmplAppCfg, UnreadableFiles) {
  MeshCache meshes;
  auto none = load_scenario((dir_ / "none.cfg").string(), meshes);
  ASSERT_TRUE(std::holds_alternative<Diagnostics>(none));
  EXPECT_EQ(std::get<Diagnostics>(none)[0].kind, Diagnostic::Kind::Io);
  EXPECT_EQ(std::get<Diagnostics>(none)[0].message, "cannot open file");
  static const char kBinary[] = "[problem]\nname = a\0b\n";
  auto bin = load_scenario(write("bin.cfg", std::string(kBinary, sizeof kBinary - 1)), meshes);
  ASSERT_TRUE(std::holds_alternative<Diagnostics>(bin));
  EXPECT_EQ(std::get<Diagnostics>(bin)[0].line, 2);
  EXPECT_NE(std::get<Diagnostics>(bin)[0].message.find("binary data"), std::string::npos);
}

// ---------------------------------------------------------------------- path files
class OmplAppPath : public TempFiles {
 protected:
  std::variant<std::vector<Config>, Diagnostics> path(const std::string& t) {
    return load_omplapp_path(write("p.path", t));
  }
  void expect_error(const std::string& t, int line, const std::string& what, int col = 1) {
    SCOPED_TRACE(t);
    auto r = path(t);
    ASSERT_TRUE(std::holds_alternative<Diagnostics>(r));
    const Diagnostics& ds = std::get<Diagnostics>(r);
    ASSERT_EQ(ds.size(), 1u) << all(ds);
    EXPECT_EQ(ds[0].line, line) << ds[0].str();
    EXPECT_EQ(ds[0].col, col) << ds[0].str();
    EXPECT_EQ(ds[0].file, (dir_ / "p.path").string());
    EXPECT_NE(ds[0].message.find(what), std::string::npos) << ds[0].str() << "\nwanted: " << what;
  }
};

TEST_F(OmplAppPath, TrailingSpacesAndBlankLinesAccepted) {
  auto r = path(
      "1 2 3 0 0 0 1   \n\n   \n\t4 5 6 0 0 1 0\t\n\n7 8 9 0.5 0.5 0.5 0.5\r\n10 11 12 0 1 0 0");
  ASSERT_TRUE(std::holds_alternative<std::vector<Config>>(r)) << all(std::get<Diagnostics>(r));
  const auto& s = std::get<std::vector<Config>>(r);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0], (Config{1, 2, 3, 0, 0, 0, 1}));
  EXPECT_EQ(s[1], (Config{4, 5, 6, 0, 0, 1, 0}));
  EXPECT_EQ(s[2], (Config{7, 8, 9, 0.5, 0.5, 0.5, 0.5}));
  EXPECT_EQ(s[3], (Config{10, 11, 12, 0, 1, 0, 0}));  // no newline at the end
  // Within 1e-3 of unit length: renormalised.
  auto n = path("0 0 0 0 0 0 1.0005\n");
  ASSERT_TRUE(std::holds_alternative<std::vector<Config>>(n)) << all(std::get<Diagnostics>(n));
  EXPECT_DOUBLE_EQ(std::get<std::vector<Config>>(n)[0][6], 1.0);
}

TEST_F(OmplAppPath, WrongCountRejectedAtItsLine) {
  expect_error("1 2 3 0 0 0 1\n\n1 2 3 0 0 1\n", 3,
               "expected 7 numbers 'x y z qx qy qz qw', got 6");
  expect_error("1 2 3 0 0 0 1 5\n", 1, "got 8");
}

TEST_F(OmplAppPath, NonUnitQuaternionRejected) {
  expect_error("1 2 3 0 0 0 1\n1 2 3 0.5 0.5 0.5 0.6\n", 2, "quaternion has length");
  expect_error("1 2 3 0 0 0 0\n", 1, "quaternion has length 0");
}

TEST_F(OmplAppPath, BadNumbersAndEmptyFiles) {
  expect_error("1 2 3 0 0 0 1\n1 nan 3 0 0 0 1\n", 2, "'nan' is not a finite number", 3);
  expect_error("1 2 3 0 0 0 1\n  1 2 x 0 0 0 1\n", 2, "'x' is not a finite number", 7);
  expect_error("", 1, "path file has no states");
  expect_error("\n  \n", 1, "path file has no states");
  // Every broken line is reported.
  auto r = path("1 2 3 0 0 0 1\n1 2\n1 2 3 0 0 0 1\n1 2 3 0 0 0 9\n");
  ASSERT_TRUE(std::holds_alternative<Diagnostics>(r));
  const Diagnostics& ds = std::get<Diagnostics>(r);
  ASSERT_EQ(ds.size(), 2u) << all(ds);
  EXPECT_EQ(ds[0].line, 2);
  EXPECT_EQ(ds[1].line, 4);
  auto none = load_omplapp_path((dir_ / "none.path").string());
  ASSERT_TRUE(std::holds_alternative<Diagnostics>(none));
  EXPECT_EQ(std::get<Diagnostics>(none)[0].kind, Diagnostic::Kind::Io);
}

}  // namespace
}  // namespace asymov::world
