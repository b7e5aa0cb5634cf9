#include "harness.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "collision/collision.hpp"
#include "hybrid/model.hpp"
#include "pddl/parser.hpp"
#include "task/grounder.hpp"
#include "trajectory/trajectory.hpp"
#include "world/omplapp.hpp"
#include "world/scenario.hpp"

#ifndef ASYMOV_SOURCE_DIR
#error "ASYMOV_SOURCE_DIR must name the source tree (assets/, tests/data/)"
#endif

namespace asymov::fuzz {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void broken(const std::string& what) {
  std::fprintf(stderr, "fuzz harness: reader contract broken: %s\n", what.c_str());
  std::abort();
}

/// Every diagnostic has a message; those about `file` itself are located (line >= 1).
void check(const std::vector<Diagnostic>& ds, const std::string& file) {
  if (ds.empty()) broken("failure without a diagnostic");
  for (const auto& d : ds) {
    if (d.message.empty()) broken("empty message: " + d.str());
    if (d.file == file && d.kind == Diagnostic::Kind::Syntax && d.line < 1)
      broken("syntax error without a line: " + d.str());
  }
}

std::string source(const std::string& rel) {
  return std::string(ASYMOV_SOURCE_DIR) + "/" + rel;
}

/// The harnesses' own temporary folder: robot.obj and env.obj (copies of tiny test meshes),
/// removed at exit.
const std::string& sandbox() {
  static const std::string dir = [] {
    std::string tmpl = (fs::temp_directory_path() / "asymov-fuzz-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) broken("mkdtemp failed");
    fs::copy_file(source("tests/data/meshes/offset_tetra.obj"), tmpl + "/robot.obj");
    fs::copy_file(source("tests/data/meshes/block.obj"), tmpl + "/env.obj");
    static const std::string removed = tmpl;
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(removed, ec);
    });
    return tmpl;
  }();
  return dir;
}

/// No name in the text can leave the sandbox: '/' and '\' (the escape of YAML's double-quoted
/// scalars) become '_'.
std::string confined(std::string_view data) {
  std::string s(data);
  for (char& c : s)
    if (c == '/' || c == '\\') c = '_';
  return s;
}

/// One mesh cache across inputs (the two meshes load once), renewed now and then so that names
/// of missing files do not pile up.
world::MeshCache& meshes() {
  static std::unique_ptr<world::MeshCache> cache;
  static int uses = 0;
  if (!cache || ++uses % 4096 == 0) cache = std::make_unique<world::MeshCache>();
  return *cache;
}

const pddl::Domain& forklifts_domain() {
  static const pddl::Domain d = [] {
    auto r = pddl::parse_domain_file(source("assets/scenarios/forklifts-blocked/domain.pddl"));
    if (!r.ok()) broken("the forklifts domain does not parse: " + r.error.str());
    return std::move(*r.value);
  }();
  return d;
}

struct Forklifts {
  world::Scenario scenario;
  pddl::Problem problem;
  task::GroundTask task;
};

const Forklifts& forklifts() {
  static const Forklifts f = [] {
    Forklifts out;
    world::MeshCache cache;
    auto sc =
        world::load_scenario(source("assets/scenarios/forklifts-blocked/scenario.yaml"), cache);
    if (!std::holds_alternative<world::Scenario>(sc)) broken("forklifts-blocked does not load");
    out.scenario = std::move(std::get<world::Scenario>(sc));
    auto p = pddl::parse_problem_file(out.scenario.problem_file, forklifts_domain());
    if (!p.ok()) broken("the forklifts problem does not parse: " + p.error.str());
    out.problem = std::move(*p.value);
    auto g = task::ground(forklifts_domain(), out.problem);
    if (!g.ok()) broken("the forklifts problem does not ground: " + g.error.str());
    out.task = std::move(*g.task);
    return out;
  }();
  return f;
}

}  // namespace

const std::vector<std::string>& targets() {
  static const std::vector<std::string> t{"pddl_domain",   "pddl_problem", "world_yaml",
                                          "scenario_yaml", "links_yaml",   "omplapp_cfg",
                                          "plan_json",     "mesh_file"};
  return t;
}

bool run(const std::string& target, std::string_view data) {
  if (target == "pddl_domain")
    pddl_domain(data);
  else if (target == "pddl_problem")
    pddl_problem(data);
  else if (target == "world_yaml")
    world_yaml(data);
  else if (target == "scenario_yaml")
    scenario_yaml(data);
  else if (target == "links_yaml")
    links_yaml(data);
  else if (target == "omplapp_cfg")
    omplapp_cfg(data);
  else if (target == "plan_json")
    plan_json(data);
  else if (target == "mesh_file")
    mesh_file(data);
  else
    return false;
  return true;
}

void pddl_domain(std::string_view data) {
  const std::string file = "fuzz-domain.pddl";
  auto r = pddl::parse_domain_text(data, file);
  if (!r.ok()) check({r.error}, file);
}

void pddl_problem(std::string_view data) {
  std::optional<pddl::Domain> own;
  const pddl::Domain* domain = &forklifts_domain();
  std::string_view problem = data;
  if (const auto sep = data.find(kProblemSeparator); sep != std::string_view::npos) {
    const std::string file = "fuzz-domain.pddl";
    auto d = pddl::parse_domain_text(data.substr(0, sep), file);
    if (!d.ok()) return check({d.error}, file);
    own = std::move(*d.value);
    domain = &*own;
    problem = data.substr(sep + kProblemSeparator.size());
  }
  const std::string file = "fuzz-problem.pddl";
  auto p = pddl::parse_problem_text(problem, file, *domain);
  if (!p.ok()) check({p.error}, file);
}

void world_yaml(std::string_view data) {
  const std::string file = sandbox() + "/world.yaml";
  auto r = world::parse_world(confined(data), file, meshes());
  if (auto* ds = std::get_if<world::Diagnostics>(&r)) check(*ds, file);
}

void scenario_yaml(std::string_view data) {
  // load_scenario reads a file: the text goes to the sandbox's scenario.yaml (it may name
  // itself, or the two meshes, and nothing else).
  const std::string file = sandbox() + "/scenario.yaml";
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    const std::string text = confined(data);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) broken("cannot write " + file);
  }
  auto r = world::load_scenario(file, meshes());
  if (auto* ds = std::get_if<world::Diagnostics>(&r)) check(*ds, file);
}

void links_yaml(std::string_view data) {
  const Forklifts& f = forklifts();
  const std::string file = "fuzz-links.yaml";
  auto r = hybrid::parse_links(std::string(data), file, f.scenario.world);
  if (auto* ds = std::get_if<world::Diagnostics>(&r)) return check(*ds, file);
  auto m = hybrid::bind(forklifts_domain(), f.problem, f.task, f.scenario.world,
                        std::move(std::get<hybrid::Links>(r)));
  if (auto* ds = std::get_if<world::Diagnostics>(&m)) {
    if (ds->empty()) broken("bind failed without a diagnostic");
    for (const auto& d : *ds)
      if (d.message.empty()) broken("empty message: " + d.str());
  }
}

void omplapp_cfg(std::string_view data) {
  const std::string file = sandbox() + "/problem.cfg";
  auto r = world::parse_omplapp(confined(data), file, meshes());
  if (auto* ds = std::get_if<world::Diagnostics>(&r)) check(*ds, file);
}

void plan_json(std::string_view data) {
  const std::string file = "fuzz-plan.json";
  auto r = trajectory::parse_plan(std::string(data), file, forklifts().scenario.world);
  if (auto* d = std::get_if<Diagnostic>(&r)) check({*d}, file);
}

}  // namespace asymov::fuzz

namespace asymov::fuzz {

namespace {

/// Small limits, so that what comes back stays cheap to check and to build.
world::MeshLimits fuzz_mesh_limits() {
  world::MeshLimits l;
  l.max_triangles = 20000;
  l.max_world_triangles = 20000;
  l.importer_memory_mb = 512;
  l.importer_timeout_s = 5;
  l.isolate = true;
  return l;
}

/// The loader's promises about a mesh it returns.
void check_mesh(const world::TriMesh& m, const world::MeshLimits& lim) {
  if (m.triangles.empty()) broken("a mesh without triangles");
  if (m.triangles.size() > lim.max_triangles) broken("a mesh over the triangle limit");
  if (m.vertices.size() > lim.max_vertices()) broken("a mesh over the vertex limit");
  for (const auto& t : m.triangles)
    for (std::uint32_t i : t)
      if (i >= m.vertices.size()) broken("a triangle with a vertex out of range");
  for (const auto& v : m.vertices)
    if (!v.allFinite() || v.cwiseAbs().maxCoeff() > world::kMaxMeshCoordinate)
      broken("a vertex that is not finite or beyond +-1e6");
}

}  // namespace

void mesh_file(std::string_view data) {
  if (data.empty()) return;
  const auto mode = static_cast<unsigned char>(data[0]);
  const auto scale_byte = data.size() > 1 ? static_cast<unsigned char>(data[1]) : 0;
  const std::string_view body = data.substr(1);
  const world::MeshLimits lim = fuzz_mesh_limits();
  constexpr std::size_t kNames = sizeof kMeshNames / sizeof kMeshNames[0];
  const std::string file = sandbox() + "/" + kMeshNames[(mode / 2) % kNames];
  std::variant<std::shared_ptr<const world::TriMesh>, Diagnostic> r;
  if (mode % 2 == 0) {
    {
      std::ofstream out(file, std::ios::binary | std::ios::trunc);
      out.write(body.data(), static_cast<std::streamsize>(body.size()));
      if (!out) broken("cannot write " + file);
    }
    r = world::load_mesh(file, lim);
    std::error_code ec;
    fs::remove(file, ec);
  } else {
    // The reply as the importer process would write it into its pipe (a pipe holds 64 KiB:
    // inputs are shorter).
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) broken("pipe failed");
    std::size_t off = 0;
    while (off < body.size()) {
      const ssize_t w = ::write(fds[1], body.data() + off, body.size() - off);
      if (w <= 0) broken("cannot write the reply into a pipe");
      off += static_cast<std::size_t>(w);
    }
    ::close(fds[1]);
    r = world::detail::read_importer_reply(fds[0], file, lim);
    ::close(fds[0]);
  }
  if (const auto* d = std::get_if<Diagnostic>(&r)) {
    if (d->message.empty()) broken("empty message: " + d->str());
    if (d->file != file) broken("a mesh diagnostic about another file: " + d->str());
    return;
  }
  const auto& mesh = std::get<std::shared_ptr<const world::TriMesh>>(r);
  if (!mesh) broken("a null mesh");
  check_mesh(*mesh, lim);
  // What our code does with it: a shape in a world (scaled, as a world file may), its
  // statistics and its collision model.
  world::World w;
  world::StaticBody b;
  b.name = "m";
  world::Mesh shape;
  shape.mesh = mesh;
  shape.scale = Eigen::Vector3d::Constant(std::ldexp(1.0, static_cast<int>(scale_byte % 16) - 8));
  world::Geom g;
  g.shape = shape;
  b.collision.push_back(g);
  w.statics.push_back(std::move(b));
  if (world::stats(w).triangles != mesh->triangles.size()) broken("stats miscount a mesh");
  const collision::CollisionModel model(w);
}

}  // namespace asymov::fuzz
