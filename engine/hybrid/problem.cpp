#include "hybrid/problem.hpp"

#include <chrono>
#include <filesystem>

#include "pddl/parser.hpp"
#include "task/grounder.hpp"

namespace asymov::hybrid {

namespace {

/// Parses, grounds and binds what p->scenario names (its world already loaded).
std::variant<std::unique_ptr<Problem>, Diagnostics> finish(
    std::unique_ptr<Problem> p, const LoadOptions& o,
    const std::chrono::steady_clock::time_point t0) {
  const world::Scenario& s = p->scenario;
  for (auto [key, path] :
       {std::pair{"domain", &s.domain_file}, std::pair{"problem", &s.problem_file},
        std::pair{"links", &s.links_file}})
    if (path->empty())
      return Diagnostics{Diagnostic::at(Diagnostic::Kind::Syntax, s.file, 1, 1,
                                        std::string("the scenario names no ") + key +
                                            " file; expected '" + key +
                                            ": FILE' for hybrid planning")};
  auto d = pddl::parse_domain_file(s.domain_file, o.parse);
  if (!d.ok()) return Diagnostics{d.error};
  p->domain = std::move(*d.value);
  auto pr = pddl::parse_problem_file(s.problem_file, p->domain, o.parse);
  if (!pr.ok()) return Diagnostics{pr.error};
  p->problem = std::move(*pr.value);
  auto g = task::ground(p->domain, p->problem, o.ground);
  if (!g.ok()) return Diagnostics{g.error};
  p->task = std::move(*g.task);
  auto links = load_links(s.links_file, s.world);
  if (auto* ds = std::get_if<Diagnostics>(&links)) return *ds;
  auto m = bind(p->domain, p->problem, p->task, s.world, std::move(std::get<Links>(links)));
  if (auto* ds = std::get_if<Diagnostics>(&m)) return *ds;
  p->model = std::move(std::get<Model>(m));
  p->collision = std::make_unique<collision::CollisionModel>(p->scenario.world);
  p->checker = std::make_unique<collision::Checker>(*p->collision);
  p->load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

}  // namespace

std::variant<std::unique_ptr<Problem>, Diagnostics> load_problem(const std::string& file,
                                                                 const LoadOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  auto p = std::make_unique<Problem>();
  world::MeshCache meshes(options.mesh);
  auto sc = world::load_scenario(file, meshes);
  if (auto* ds = std::get_if<world::Diagnostics>(&sc)) return *ds;
  p->scenario = std::move(std::get<world::Scenario>(sc));
  return finish(std::move(p), options, t0);
}

std::variant<std::unique_ptr<Problem>, Diagnostics> load_problem(const ProblemFiles& files,
                                                                 const LoadOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  auto p = std::make_unique<Problem>();
  world::MeshCache meshes(options.mesh);
  auto wr = world::load_world(files.world, meshes);
  if (auto* ds = std::get_if<world::Diagnostics>(&wr)) return *ds;
  world::Scenario& s = p->scenario;
  s.world = std::move(std::get<world::World>(wr));
  s.file = files.world;
  s.name = std::filesystem::path(files.world).stem().string();
  s.world_file = files.world;
  s.domain_file = files.domain;
  s.problem_file = files.problem;
  s.links_file = files.links;
  return finish(std::move(p), options, t0);
}

}  // namespace asymov::hybrid
