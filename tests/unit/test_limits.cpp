// Limits on huge or adversarial inputs (README "Limits"): each ends with a located error or a
// documented limit, fast, never by exhausting memory, a crash or a hang. The inputs are
// generated here, in a temporary folder, never committed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "pddl/parser.hpp"
#include "task/grounder.hpp"
#include "temp_dir.hpp"
#include "world/mesh_loader.hpp"
#include "world/omplapp.hpp"
#include "world/scenario.hpp"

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
                        const task::GroundOptions& opt) {
  auto d = pddl::parse_domain_text(domain, "d.pddl");
  if (!d.ok()) return d.error;
  auto p = pddl::parse_problem_text(many_objects(objects), "p.pddl", *d.value);
  if (!p.ok()) return p.error;
  auto g = task::ground(*d.value, *p.value, opt);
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
            "d.pddl:2:2: more than 1000 reachable ground operators (the limit); "
            "expected a smaller task");
  opt = {};
  opt.max_facts = 1000;
  d = ground_error(std::string(kHead) +
                       " (:action a :parameters (?x - o) :precondition (p ?x)"
                       " :effect (forall (?y - o) (q ?x ?y))))",
                   2000, opt);
  EXPECT_EQ(d.kind, Diagnostic::Kind::Limit) << d.str();
  EXPECT_NE(d.message.find("more than 1000 reachable ground facts (the limit)"), std::string::npos)
      << d.str();
  opt = {};
  opt.max_formula_nodes = 10000;
  d = ground_error(std::string(kHead) +
                       " (:action a :parameters () :precondition (forall (?x ?y - o) (q ?x ?y))"
                       " :effect (g)))",
                   2000, opt);
  EXPECT_EQ(d.kind, Diagnostic::Kind::Limit) << d.str();
  EXPECT_NE(d.message.find("exceeds 10000 formula nodes (the limit)"), std::string::npos)
      << d.str();
  opt = {};
  opt.max_ground_size = 5000;
  d = ground_error(std::string(kHead) +
                       " (:action a :parameters (?x - o) :precondition (p ?x)"
                       " :effect (and (g) (forall (?y - o) (when (p ?y) (q ?x ?y))))))",
                   200, opt);
  EXPECT_EQ(d.kind, Diagnostic::Kind::Limit) << d.str();
  EXPECT_NE(d.message.find("more than 5000 effects and conditions in all (the limit)"),
            std::string::npos)
      << d.str();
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
