// Limits on huge or adversarial inputs (README "Limits"): each ends with a located error or a
// documented limit, fast, never by exhausting memory, a crash or a hang. The inputs are
// generated here, in a temporary folder, never committed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/budget.hpp"
#include "hybrid/problem.hpp"
#include "pddl/parser.hpp"
#include "task/grounder.hpp"
#include "temp_dir.hpp"
#include "world/mesh_loader.hpp"
#include "world/omplapp.hpp"
#include "world/scenario.hpp"
#include "world/urdf_loader.hpp"

namespace fs = std::filesystem;
using namespace asymov;
using namespace asymov::world;

namespace {

using test::TempDir;

/// An OBJ strip of `n` triangles (n + 2 vertices), optionally with one vertex at `far`.
std::string obj_strip(std::size_t n, double far = 0) {
  std::ostringstream o;
  for (std::size_t i = 0; i < n + 2; ++i)
    o << "v " << (i == 1 && far != 0 ? far : static_cast<double>(i / 2)) << ' ' << (i % 2)
      << " 0\n";
  for (std::size_t i = 1; i <= n; ++i) o << "f " << i << ' ' << i + 1 << ' ' << i + 2 << '\n';
  return o.str();
}

const std::string kTetra =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

const Diagnostic& diag_of(const std::variant<std::shared_ptr<const TriMesh>, Diagnostic>& r) {
  static const Diagnostic none = Diagnostic::at(Diagnostic::Kind::Syntax, "", 0, 0, "loaded");
  const auto* d = std::get_if<Diagnostic>(&r);
  return d ? *d : none;
}

/// Sets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedEnv() { ::unsetenv(name_); }

 private:
  const char* name_;
};

}  // namespace

// ------------------------------------------------------------------------------- meshes

TEST(MeshLimits, ImportsInAChildProcessAndInProcessAlike) {
  TempDir t("asymov-limits");
  const std::string f = t.file("tetra.obj", kTetra);
  MeshLimits child, here;
  here.isolate = false;
  auto a = load_mesh(f, child);
  auto b = load_mesh(f, here);
  ASSERT_TRUE(std::holds_alternative<std::shared_ptr<const TriMesh>>(a)) << diag_of(a).str();
  ASSERT_TRUE(std::holds_alternative<std::shared_ptr<const TriMesh>>(b)) << diag_of(b).str();
  const TriMesh& ma = *std::get<std::shared_ptr<const TriMesh>>(a);
  const TriMesh& mb = *std::get<std::shared_ptr<const TriMesh>>(b);
  ASSERT_EQ(ma.triangles.size(), 4u);
  EXPECT_EQ(ma.triangles, mb.triangles);
  ASSERT_EQ(ma.vertices.size(), mb.vertices.size());
  for (std::size_t i = 0; i < ma.vertices.size(); ++i) EXPECT_EQ(ma.vertices[i], mb.vertices[i]);
  EXPECT_EQ(ma.source, f);
}

TEST(MeshLimits, TriangleLimitIsCheckedBeforeTheMeshIsBuilt) {
  TempDir t("asymov-limits");
  const std::string f = t.file("strip.obj", obj_strip(5000));
  for (bool isolate : {true, false}) {
    MeshLimits lim;
    lim.isolate = isolate;
    lim.max_triangles = 1000;
    const Diagnostic d = diag_of(load_mesh(f, lim));
    EXPECT_EQ(d.kind, Diagnostic::Kind::Limit) << d.str();
    EXPECT_EQ(d.exit_code(), ExitCode::InputTooLarge);
    EXPECT_EQ(d.file, f);
    EXPECT_NE(d.message.find("more than 1 000 triangles (the limit"), std::string::npos) << d.str();
    lim.max_triangles = 5000;
    EXPECT_TRUE(std::holds_alternative<std::shared_ptr<const TriMesh>>(load_mesh(f, lim)));
  }
}

TEST(MeshLimits, HugeAndNonFiniteVerticesAreRefused) {
  TempDir t("asymov-limits");
  const Diagnostic far = diag_of(load_mesh(t.file("far.obj", obj_strip(4, 5e7))));
  EXPECT_EQ(far.kind, Diagnostic::Kind::Limit) << far.str();
  EXPECT_NE(far.message.find("beyond +-1e6"), std::string::npos) << far.str();
  const Diagnostic nan =
      diag_of(load_mesh(t.file("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")));
  EXPECT_NE(nan.str(), "loaded");
  EXPECT_NE(nan.message, "loaded") << "a NaN vertex must not load";
}

TEST(MeshLimits, OnlyTheExtensionsImporterReadsTheFile) {
  // A PLY file named .stl: assimp alone would try its other importers and read it as PLY.
  TempDir t("asymov-limits");
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  ASSERT_TRUE(
      std::holds_alternative<std::shared_ptr<const TriMesh>>(load_mesh(t.file("real.ply", ply))));
  const Diagnostic d = diag_of(load_mesh(t.file("fake.stl", ply)));
  EXPECT_EQ(d.kind, Diagnostic::Kind::Syntax) << d.str();
  EXPECT_NE(d.message.find("cannot read mesh"), std::string::npos) << d.str();
}

TEST(MeshLimits, ACrashInTheImporterIsAnErrorNotACrash) {
  TempDir t("asymov-limits");
  const std::string f = t.file("crash-me.obj", kTetra);
  const std::string ok = t.file("fine.obj", kTetra);
  ScopedEnv env("ASYMOV_TEST_MESH_IMPORTER_CRASH", "crash-me");
  const Diagnostic d = diag_of(load_mesh(f));
  EXPECT_EQ(d.str(), f + ": the mesh importer crashed (signal 11, SIGSEGV); the file is broken "
                         "or uses what assimp cannot read");
  EXPECT_EQ(d.exit_code(), ExitCode::BadInput);
  // This process is alive and goes on loading other files.
  EXPECT_TRUE(std::holds_alternative<std::shared_ptr<const TriMesh>>(load_mesh(ok)));
  // Through a cache and a world file: the error is located at the world's `mesh:` key.
  const std::string world =
      t.file("w.yaml", "static:\n  - name: a\n    shapes:\n      - mesh: crash-me.obj\n");
  MeshCache cache;
  auto w = load_world(world, cache);
  ASSERT_TRUE(std::holds_alternative<Diagnostics>(w));
  const Diagnostic& wd = std::get<Diagnostics>(w).front();
  EXPECT_EQ(wd.line, 4);
  EXPECT_NE(wd.message.find("the mesh importer crashed (signal 11, SIGSEGV)"), std::string::npos)
      << wd.str();
}

TEST(MeshLimits, AHangingImporterIsStoppedAtItsTimeLimit) {
  TempDir t("asymov-limits");
  const std::string f = t.file("hang-me.obj", kTetra);
  ScopedEnv env("ASYMOV_TEST_MESH_IMPORTER_HANG", "hang-me");
  MeshLimits lim;
  lim.importer_timeout_s = 0.3;
  const Diagnostic d = diag_of(load_mesh(f, lim));
  EXPECT_EQ(d.kind, Diagnostic::Kind::Limit) << d.str();
  EXPECT_NE(d.message.find("did not finish within 0.3 s (the limit"), std::string::npos) << d.str();
}

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
TEST(MeshLimits, TheImporterMemoryIsBounded) {
  TempDir t("asymov-limits");
  const std::string f = t.file("big.obj", obj_strip(300000));
  MeshLimits lim;
  lim.importer_memory_mb = 16;
  const Diagnostic d = diag_of(load_mesh(f, lim));
  EXPECT_EQ(d.kind, Diagnostic::Kind::Limit) << d.str();
  EXPECT_NE(d.message.find("needed more than 16 MiB (the limit"), std::string::npos) << d.str();
  lim.importer_memory_mb = 4096;
  EXPECT_TRUE(std::holds_alternative<std::shared_ptr<const TriMesh>>(load_mesh(f, lim)));
}
#endif

TEST(MeshLimits, EnvironmentOverridesTheDefaults) {
  {
    ScopedEnv a("ASYMOV_MESH_MAX_TRIANGLES", "1234");
    ScopedEnv b("ASYMOV_MESH_IMPORT_MEMORY_MB", "100");
    ScopedEnv c("ASYMOV_MESH_IMPORT_TIMEOUT_S", "2.5");
    ScopedEnv d("ASYMOV_MESH_IMPORT_INPROCESS", "1");
    const MeshLimits l = default_mesh_limits();
    EXPECT_EQ(l.max_triangles, 1234u);
    EXPECT_EQ(l.importer_memory_mb, 100u);
    EXPECT_EQ(l.importer_timeout_s, 2.5);
    EXPECT_FALSE(l.isolate);
  }
  ScopedEnv bad("ASYMOV_MESH_MAX_TRIANGLES", "nan");
  EXPECT_EQ(default_mesh_limits().max_triangles, MeshLimits{}.max_triangles);
  ScopedEnv world("ASYMOV_MESH_MAX_WORLD_TRIANGLES", "77");
  EXPECT_EQ(default_mesh_limits().max_world_triangles, 77u);
}

namespace {

/// The importer process's reply (mesh_loader.cpp's Header, then vertices and triangles), as
/// bytes in a pipe, decoded by the parent's side.
/// `status` 1: an error reply, with no message (vertices and triangles then ignored).
Diagnostic reply_error(const std::vector<Eigen::Vector3d>& v,
                       const std::vector<std::array<std::uint32_t, 3>>& t,
                       std::size_t cut = std::string::npos, std::uint32_t status = 0) {
  struct {
    std::uint32_t magic = 0x4d534831, status = 0, kind = 0, pad = 0;
    std::uint64_t vertices, triangles, message_bytes = 0;
  } h;
  h.status = status;
  h.vertices = v.size();
  h.triangles = t.size();
  std::string bytes(reinterpret_cast<const char*>(&h), sizeof h);
  bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof v[0]);
  bytes.append(reinterpret_cast<const char*>(t.data()), t.size() * sizeof t[0]);
  bytes = bytes.substr(0, cut);
  int fds[2];
  EXPECT_EQ(::pipe(fds), 0);
  EXPECT_EQ(::write(fds[1], bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  ::close(fds[1]);
  auto r = detail::read_importer_reply(fds[0], "m.obj", MeshLimits{});
  ::close(fds[0]);
  return diag_of(r);
}

}  // namespace

// What the parent accepts from the importer process holds the same promises as an import in
// process (found while writing fuzz_mesh_file: a reply with no triangles, or a vertex at 1e300,
// was accepted, and an OMPL.app robot of no vertices is centred on 0 / 0; later, an error reply
// without a message).
TEST(MeshLimits, TheImportersReplyIsChecked) {
  const std::vector<Eigen::Vector3d> v{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_EQ(reply_error(v, {{0, 1, 2}}).message, "loaded");
  EXPECT_EQ(reply_error({}, {}).message, "the mesh importer sent no triangles");
  EXPECT_EQ(reply_error({{0, 0, 0}, {1e300, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}).message,
            "the mesh importer sent a vertex that is not finite or beyond +-1e6");
  EXPECT_EQ(reply_error(v, {{0, 1, 3}}).message,
            "the mesh importer sent a triangle with a vertex out of range");
  EXPECT_EQ(reply_error(v, {{0, 1, 2}}, 50).message, "the mesh importer's triangles were cut off");
  EXPECT_EQ(reply_error(v, {{0, 1, 2}}, 10).message, "the mesh importer stopped without a result");
  // (fuzz_mesh_file: an error reply with no message gave a diagnostic with none.)
  EXPECT_EQ(reply_error({}, {}, std::string::npos, 1).message,
            "the mesh importer sent an error without a message");
}

// All the meshes of one world together: the error is at the shape that passes the limit,
// whether the meshes are bodies' shapes, the same file placed twice, or a URDF robot's links.
TEST(MeshLimits, TrianglesOfAWorldTogetherAreBounded) {
  TempDir t("asymov-limits");
  t.file("strip.obj", obj_strip(3000));
  t.file("tetra.obj", kTetra);
  const std::string text =
      "name: w\nstatic:\n  - name: a\n    shapes:\n      - mesh: strip.obj\n"
      "  - name: b\n    shapes:\n      - {box: [1, 1, 1]}\n      - mesh: strip.obj\n";
  MeshLimits lim = default_mesh_limits();
  lim.max_world_triangles = 5000;
  {
    MeshCache cache(lim);
    auto w = parse_world(text, t.path("w.yaml"), cache);
    ASSERT_TRUE(std::holds_alternative<Diagnostics>(w));
    const Diagnostic& d = std::get<Diagnostics>(w).front();
    EXPECT_EQ(d.kind, Diagnostic::Kind::Limit) << d.str();
    EXPECT_EQ(d.line, 9) << d.str();
    EXPECT_EQ(d.col, 15) << d.str();
    EXPECT_NE(d.message.find("the world's meshes have more than 5 000 triangles in all by here "
                             "(the limit; --max-world-triangles"),
              std::string::npos)
        << d.str();
  }
  {
    lim.max_world_triangles = 6000;
    MeshCache cache(lim);
    auto w = parse_world(text, t.path("w.yaml"), cache);
    EXPECT_TRUE(std::holds_alternative<World>(w));
  }
  // A URDF robot's link meshes count at its `urdf:` key.
  t.file("r.urdf",
         "<robot name=\"r\"><link name=\"l\"><collision><geometry><mesh "
         "filename=\"tetra.obj\"/></geometry></collision><visual><geometry><mesh "
         "filename=\"tetra.obj\"/></geometry></visual></link></robot>\n");
  const std::string robot = "name: w\nrobots:\n  - name: r\n    base: fixed\n    urdf: r.urdf\n";
  lim.max_world_triangles = 7;
  MeshCache cache(lim);
  auto w = parse_world(robot, t.path("w.yaml"), cache);
  ASSERT_TRUE(std::holds_alternative<Diagnostics>(w));
  const Diagnostic& d = std::get<Diagnostics>(w).front();
  EXPECT_EQ(d.kind, Diagnostic::Kind::Limit) << d.str();
  EXPECT_EQ(d.line, 5) << d.str();
  EXPECT_NE(d.message.find("more than 7 triangles in all"), std::string::npos) << d.str();
}

// URDF numbers: finite and within +-1e6, as in the world YAML (a limit: exit 34).
TEST(UrdfLimits, NumbersBeyondAMillionAreRefusedWhereTheyAre) {
  TempDir t("asymov-limits");
  const std::string f = t.file(
      "r.urdf",
      "<robot name=\"r\">\n  <link name=\"a\">\n    <collision>\n"
      "      <origin xyz=\"0 0 2e6\"/>\n      <geometry><box size=\"1 1e300 1\"/></geometry>\n"
      "    </collision>\n  </link>\n  <link name=\"b\"/>\n"
      "  <joint name=\"j\" type=\"revolute\">\n    <parent link=\"a\"/><child link=\"b\"/>\n"
      "    <limit lower=\"-1e400\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n"
      "  </joint>\n</robot>\n");
  MeshCache cache;
  auto r = load_urdf(f, {}, cache);
  ASSERT_TRUE(std::holds_alternative<std::vector<Diagnostic>>(r));
  const auto& e = std::get<std::vector<Diagnostic>>(r);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].str(), f + ":4:24: link 'a': <origin> xyz: '2e6' is beyond +-1e6 (the limit); "
                            "expected 3 numbers within +-1e6");
  EXPECT_EQ(e[0].kind, Diagnostic::Kind::Limit);
  EXPECT_EQ(e[1].line, 5);
  EXPECT_NE(e[1].message.find("'1e300' is beyond +-1e6 (the limit)"), std::string::npos)
      << e[1].str();
  EXPECT_EQ(e[2].line, 11);
  EXPECT_EQ(e[2].kind, Diagnostic::Kind::Limit);
  EXPECT_NE(e[2].message.find("'-1e400' is out of range; expected a finite number within +-1e6"),
            std::string::npos)
      << e[2].str();
}

// --------------------------------------------------------------------------------- PDDL

namespace {

/// A problem with `n` objects of type o, (p o_i) for each.
std::string many_objects(std::size_t n) {
  std::string s = "(define (problem big) (:domain big) (:objects";
  for (std::size_t i = 0; i < n; ++i) s += " o" + std::to_string(i);
  s += " - o) (:init";
  for (std::size_t i = 0; i < n; ++i) s += " (p o" + std::to_string(i) + ")";
  return s + ") (:goal (g)))";
}

Diagnostic ground_error(const std::string& domain, std::size_t objects,
                        const task::GroundOptions& opt, Budget::Stop* stop = nullptr) {
  auto d = pddl::parse_domain_text(domain, "d.pddl");
  if (!d.ok()) return d.error;
  auto p = pddl::parse_problem_text(many_objects(objects), "p.pddl", *d.value);
  if (!p.ok()) return p.error;
  auto g = task::ground(*d.value, *p.value, opt);
  if (stop) *stop = g.stop;
  return g.ok() ? Diagnostic::at(Diagnostic::Kind::Syntax, "", 0, 0, "grounded") : g.error;
}

const char* kHead =
    "(define (domain big) (:requirements :adl :typing) (:types o)"
    " (:predicates (p ?x - o) (q ?x ?y - o) (g))\n";

}  // namespace

TEST(GroundLimits, EachLimitTripsAtTheActionBeforeTheMemoryIsSpent) {
  task::GroundOptions opt;
  opt.max_operators = 1000;
  Diagnostic d = ground_error(
      std::string(kHead) +
          " (:action a :parameters (?x ?y - o) :precondition (p ?x) :effect (q ?x ?y)))",
      2000, opt);
  EXPECT_EQ(d.str(),
            "d.pddl:2:2: more than 1000 reachable ground operators (the limit; "
            "--max-ground-operators); expected a smaller task");
  opt = {};
  opt.max_facts = 1000;
  d = ground_error(std::string(kHead) +
                       " (:action a :parameters (?x - o) :precondition (p ?x)"
                       " :effect (forall (?y - o) (q ?x ?y))))",
                   2000, opt);
  EXPECT_EQ(d.kind, Diagnostic::Kind::Limit) << d.str();
  EXPECT_NE(d.message.find("more than 1000 reachable ground facts (the limit; --max-ground-facts)"),
            std::string::npos)
      << d.str();
  opt = {};
  opt.max_formula_nodes = 10000;
  d = ground_error(std::string(kHead) +
                       " (:action a :parameters () :precondition (forall (?x ?y - o) (q ?x ?y))"
                       " :effect (g)))",
                   2000, opt);
  EXPECT_EQ(d.kind, Diagnostic::Kind::Limit) << d.str();
  EXPECT_NE(d.message.find("exceeds 10000 formula nodes (the limit; --max-formula-nodes)"),
            std::string::npos)
      << d.str();
  opt = {};
  opt.max_ground_size = 5000;
  d = ground_error(std::string(kHead) +
                       " (:action a :parameters (?x - o) :precondition (p ?x)"
                       " :effect (and (g) (forall (?y - o) (when (p ?y) (q ?x ?y))))))",
                   200, opt);
  EXPECT_EQ(d.kind, Diagnostic::Kind::Limit) << d.str();
  EXPECT_NE(
      d.message.find("more than 5000 effects and conditions in all (the limit; --max-ground-size)"),
      std::string::npos)
      << d.str();
}

// With the default limits, inputs far over one are refused from counts taken before anything
// is built: under a 16 MB budget the error is the count's, never the memory limit's (which
// would come first if the facts, operators or formula nodes were built up to the limit).
TEST(GroundLimits, FarOverALimitTripsBeforeAnythingIsBuilt) {
  Budget budget;
  budget.set_memory_limit_bytes(16u << 20);
  task::GroundOptions opt;
  opt.budget = &budget;
  struct Case {
    const char* action;
    const char* message;
  };
  const Case cases[] = {
      // 4e8 formula nodes: the product of the domains times the body, before expanding
      {" (:action a :parameters () :precondition (forall (?x ?y - o) (q ?x ?y)) :effect (g)))",
       "exceeds 5000000 formula nodes (the limit"},
      // the same under a negated existential
      {" (:action a :parameters () :precondition (not (exists (?x - o) (not (forall (?y - o)"
       " (q ?x ?y))))) :effect (g)))",
       "exceeds 5000000 formula nodes (the limit"},
      // 4e8 operators: the static (p ?x)'s 20 000 facts times the free ?y's 20 000 objects
      {" (:action a :parameters (?x ?y - o) :precondition (p ?x) :effect (q ?x ?y)))",
       "more than 5000000 reachable ground operators (the limit"},
      // ... and with no precondition at all
      {" (:action a :parameters (?x ?y - o) :precondition (and) :effect (q ?x ?y)))",
       "more than 5000000 reachable ground operators (the limit"},
      // 4e8 facts from a forall effect in each of 20 000 operators
      {" (:action a :parameters (?x - o) :precondition (p ?x)"
       " :effect (and (g) (forall (?y - o) (q ?x ?y)))))",
       "more than 5000000 reachable ground facts (the limit"},
      // ... under a condition
      {" (:action a :parameters (?x - o) :precondition (p ?x)"
       " :effect (and (g) (forall (?y - o) (when (p ?y) (q ?x ?y))))))",
       "more than 5000000 reachable ground facts (the limit"},
  };
  for (const Case& c : cases) {
    Budget::Stop stop = Budget::Stop::Time;
    const Diagnostic d = ground_error(std::string(kHead) + c.action, 20000, opt, &stop);
    EXPECT_EQ(stop, Budget::Stop::None) << d.str();
    EXPECT_EQ(d.kind, Diagnostic::Kind::Limit) << d.str();
    EXPECT_EQ(d.file, "d.pddl") << d.str();
    EXPECT_EQ(d.line, 2) << d.str();
    EXPECT_NE(d.message.find(c.message), std::string::npos) << c.action << "\n" << d.str();
  }
}

// The early counts are exact or lower bounds: a task just under each limit still grounds.
TEST(GroundLimits, TasksUnderTheLimitsStillGround) {
  task::GroundOptions opt;
  opt.max_operators = 40000;
  opt.max_facts = 40000 + 2 * 200 + 1;
  Diagnostic d = ground_error(
      std::string(kHead) +
          " (:action a :parameters (?x ?y - o) :precondition (p ?x) :effect (q ?x ?y)))",
      200, opt);
  EXPECT_EQ(d.message, "grounded") << d.str();
  opt.max_operators = 39999;
  d = ground_error(
      std::string(kHead) +
          " (:action a :parameters (?x ?y - o) :precondition (p ?x) :effect (q ?x ?y)))",
      200, opt);
  EXPECT_NE(d.message.find("more than 39999 reachable ground operators"), std::string::npos)
      << d.str();
  // neq filters the free pairs: 200 * 199 operators, under a limit of 39 800
  opt.max_operators = 39800;
  d = ground_error(std::string(kHead) +
                       " (:action a :parameters (?x ?y - o) :precondition (and (p ?x) (not (= ?x "
                       "?y))) :effect (q ?x ?y)))",
                   200, opt);
  EXPECT_EQ(d.message, "grounded") << d.str();
  // a forall whose variable the effect does not use is one fact per operator
  opt = {};
  opt.max_facts = 200 + 200 + 1;
  d = ground_error(std::string(kHead) +
                       " (:action a :parameters (?x - o) :precondition (p ?x)"
                       " :effect (forall (?y - o) (q ?x ?x))))",
                   200, opt);
  EXPECT_EQ(d.message, "grounded") << d.str();
}

// --memory-limit and --timeout reach grounding through the budget: a located error, and the
// stop says which (the CLI's exit 21 or 20).
TEST(GroundLimits, TheBudgetStopsGrounding) {
  const std::string domain =
      std::string(kHead) +
      " (:action a :parameters (?x - o) :precondition (p ?x) :effect (q ?x ?x)))";
  {
    Budget budget;
    budget.set_memory_limit_bytes(1u << 20);
    task::GroundOptions opt;
    opt.budget = &budget;
    Budget::Stop stop = Budget::Stop::None;
    const Diagnostic d = ground_error(domain, 100000, opt, &stop);
    EXPECT_EQ(stop, Budget::Stop::Memory) << d.str();
    EXPECT_EQ(d.kind, Diagnostic::Kind::Limit) << d.str();
    EXPECT_EQ(d.file, "p.pddl") << d.str();
    EXPECT_GE(d.line, 1) << d.str();
    EXPECT_NE(d.message.find("memory limit of 1 MB reached while reading the initial state"),
              std::string::npos)
        << d.str();
  }
  {
    Budget budget;
    budget.set_timeout(1e-9);
    task::GroundOptions opt;
    opt.budget = &budget;
    Budget::Stop stop = Budget::Stop::None;
    const Diagnostic d = ground_error(domain, 100000, opt, &stop);
    EXPECT_EQ(stop, Budget::Stop::Time) << d.str();
    EXPECT_NE(d.message.find("time limit reached while"), std::string::npos) << d.str();
  }
  {
    Budget budget;
    budget.set_memory_limit_bytes(1u << 30);
    task::GroundOptions opt;
    opt.budget = &budget;
    EXPECT_EQ(ground_error(domain, 1000, opt).message, "grounded");
  }
}

TEST(GroundLimits, EnvironmentOverridesTheDefaults) {
  {
    ScopedEnv a("ASYMOV_GROUND_MAX_FACTS", "1234");
    ScopedEnv b("ASYMOV_GROUND_MAX_OPERATORS", "99");
    ScopedEnv c("ASYMOV_GROUND_MAX_FORMULA_NODES", "1e3");
    ScopedEnv d("ASYMOV_GROUND_MAX_SIZE", "7");
    const task::GroundOptions o = task::default_ground_options();
    EXPECT_EQ(o.max_facts, 1234u);
    EXPECT_EQ(o.max_operators, 99u);
    EXPECT_EQ(o.max_formula_nodes, 1000u);
    EXPECT_EQ(o.max_ground_size, 7u);
  }
  ScopedEnv bad("ASYMOV_GROUND_MAX_FACTS", "nan");
  ScopedEnv zero("ASYMOV_GROUND_MAX_OPERATORS", "0");
  EXPECT_EQ(task::default_ground_options().max_facts, task::GroundOptions{}.max_facts);
  EXPECT_EQ(task::default_ground_options().max_operators, task::GroundOptions{}.max_operators);
}

// `plan SCENARIO`'s loader takes its limits as options (the flags); the environment only gives
// the defaults the options start from.
TEST(GroundLimits, TheHybridLoaderTakesItsLimitsAsOptions) {
  const std::string fb =
      std::string(ASYMOV_SOURCE_DIR) + "/assets/scenarios/forklifts-blocked/scenario.yaml";
  ::unsetenv("ASYMOV_GROUND_MAX_OPERATORS");
  {
    hybrid::LoadOptions o;
    o.ground.max_operators = 3;
    auto r = hybrid::load_problem(fb, o);
    ASSERT_TRUE(std::holds_alternative<hybrid::Diagnostics>(r));
    const Diagnostic& d = std::get<hybrid::Diagnostics>(r).front();
    EXPECT_EQ(d.kind, Diagnostic::Kind::Limit) << d.str();
    EXPECT_EQ(static_cast<int>(d.exit_code()), 34);
    EXPECT_NE(d.file.find("forklifts-blocked/domain.pddl"), std::string::npos) << d.str();
    EXPECT_GT(d.line, 0);
    EXPECT_NE(d.message.find("more than 3 reachable ground operators (the limit; "
                             "--max-ground-operators)"),
              std::string::npos)
        << d.str();
  }
  {
    // An option set explicitly wins over the environment's default.
    ScopedEnv env("ASYMOV_GROUND_MAX_OPERATORS", "3");
    hybrid::LoadOptions o;
    EXPECT_EQ(o.ground.max_operators, 3u);
    o.ground.max_operators = task::GroundOptions{}.max_operators;
    auto r = hybrid::load_problem(fb, o);
    ASSERT_TRUE(std::holds_alternative<std::unique_ptr<hybrid::Problem>>(r));
  }
  {
    // The mesh limits too: a world over its triangle budget stops the load at the shape.
    TempDir t("asymov-limits");
    t.file("strip.obj", obj_strip(3000));
    for (const char* f : {"d.pddl", "p.pddl", "l.yaml"}) t.file(f, "");
    t.file("w.yaml", "name: w\nstatic:\n  - name: a\n    shapes:\n      - mesh: strip.obj\n");
    const std::string sc = t.file("s.yaml",
                                  "name: s\nworld: w.yaml\ndomain: d.pddl\nproblem: p.pddl\n"
                                  "links: l.yaml\n");
    hybrid::LoadOptions o;
    o.mesh.max_world_triangles = 2000;
    auto r = hybrid::load_problem(sc, o);
    ASSERT_TRUE(std::holds_alternative<hybrid::Diagnostics>(r));
    const Diagnostic& d = std::get<hybrid::Diagnostics>(r).front();
    EXPECT_EQ(static_cast<int>(d.exit_code()), 34) << d.str();
    EXPECT_NE(d.message.find("--max-world-triangles"), std::string::npos) << d.str();
  }
}

// The reader's forest views the text (or its lower-cased copy) and finds objects in a table of
// its own: a large problem keeps every error located at its line and column, and reads back
// what it was given.
TEST(ParseLimits, ALargeProblemKeepsItsErrorsLocated) {
  auto d = pddl::parse_domain_text(std::string(kHead) + " (:functions (w ?x - o)))", "d.pddl");
  ASSERT_TRUE(d.ok()) << d.error.str();
  const std::size_t n = 50000;
  // Line 1 the header, lines 2..n+1 the objects, line n+2 "- o) (:init", then 2 lines each.
  // Appended piece by piece: GCC 12's -Wrestrict misfires on `"o" + std::to_string(i)`.
  std::string text = "(define (problem big) (:domain big) (:objects\n";
  for (std::size_t i = 0; i < n; ++i) ((text += i % 7 ? 'o' : 'O') += std::to_string(i)) += '\n';
  text += " - o) (:init\n";
  for (std::size_t i = 0; i < n; ++i) {
    const std::string k = std::to_string(i);
    ((text += "  ; ") += k) += '\n';
    ((((((text += i % 5 ? "\t(p o" : "\t(P O") += k) += ") (= (w o") += k) += ") ") += k) += ")\n";
  }
  const std::string tail = ") (:goal (g)))\n";
  auto ok = pddl::parse_problem_text(text + tail, "p.pddl", *d.value);
  ASSERT_TRUE(ok.ok()) << ok.error.str();
  EXPECT_EQ(ok.value->objects.size(), n);
  ASSERT_EQ(ok.value->init.size(), n);
  EXPECT_EQ(ok.value->objects[49999].name, "o49999");
  EXPECT_EQ(ok.value->init[49995].args, std::vector<std::string>{"o49995"});
  EXPECT_EQ(ok.value->init[49995].loc.line, static_cast<int>(n + 4 + 2 * 49995));
  EXPECT_EQ(ok.value->init[49995].loc.col, 2);  // after the tab
  EXPECT_EQ(ok.value->numeric_init[123].value, 123.0);
  const int last = static_cast<int>(n + 2 + 2 * n + 1);  // the line after the last fact
  struct Case {
    std::string text, where, what;
  };
  for (const Case& c : std::vector<Case>{
           {"  (p o12 o13)", ":1:3", "predicate 'p' takes 1 argument but is given 2"},
           {"  (p Nobody)", ":1:6", "unknown object or constant 'nobody'"},
           {"  (p ?x)", ":1:6", "unbound variable '?x'"},
           {"  (= (w o1) x1)", ":1:13", "expected a number as the initial value of w"},
           {std::string("  ; \x01 fine \x80 ") + '\0', ":1:14",
            "binary data (a NUL byte) in a comment"},
           {"  (p o\xc3\xa9)", ":1:7", "non-ASCII byte 0xc3 in a name"},
       }) {
    auto r = pddl::parse_problem_text(text + c.text + "\n" + tail, "p.pddl", *d.value);
    ASSERT_FALSE(r.ok()) << c.what;
    const std::string want = "p.pddl:" + std::to_string(last) + c.where.substr(2);
    EXPECT_EQ(r.error.str().rfind(want + ": " + c.what, 0), 0u) << r.error.str();
  }
  // A duplicate object is reported where it is repeated, upper case or not.
  auto dup = pddl::parse_problem_text(
      "(define (problem big) (:domain big) (:objects a b\n  A - o)"
      " (:init) (:goal (g)))",
      "p.pddl", *d.value);
  ASSERT_FALSE(dup.ok());
  EXPECT_EQ(dup.error.str(), "p.pddl:2:3: duplicate object 'a'; expected distinct names");
}

TEST(ParseLimits, AHundredThousandObjectsParseInLinearTime) {
  auto d = pddl::parse_domain_text(
      std::string(kHead) + " (:action a :parameters (?x - o) :precondition (p ?x) :effect (g)))",
      "d.pddl");
  ASSERT_TRUE(d.ok()) << d.error.str();
  auto p = pddl::parse_problem_text(many_objects(100000), "p.pddl", *d.value);
  ASSERT_TRUE(p.ok()) << p.error.str();
  EXPECT_EQ(p.value->objects.size(), 100000u);
}
