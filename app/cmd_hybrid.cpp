// `asymov plan SCENARIO` (hybrid planning, seed §5) and `asymov gen-pddl SCENARIO`.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "common/atomic_write.hpp"
#include "common/budget.hpp"
#include "common/diagnostic.hpp"
#include "hybrid/model.hpp"
#include "hybrid/planner.hpp"
#include "hybrid/problem.hpp"
#include "hybrid_cli.hpp"
#include "trajectory/trajectory.hpp"

namespace asymov::app {

namespace {
int report(const std::vector<Diagnostic>& ds) {
  int rc = 0;
  for (const auto& d : ds) {
    std::fprintf(stderr, "%s\n", d.str().c_str());
    if (!rc) rc = static_cast<int>(d.exit_code());
  }
  return rc ? rc : static_cast<int>(ExitCode::BadInput);
}
}  // namespace

bool parse_hybrid_options(const HybridArgs& a, const world::PlannerDefaults& defaults,
                          hybrid::PlannerOptions& o, std::string& error) {
  o.seed = a.seed_given ? a.seed : defaults.seed;
  const std::string h = a.heuristic.empty() ? defaults.heuristic : a.heuristic;
  if (auto x = hybrid::parse_heuristic(h)) {
    o.heuristic = *x;
  } else {
    error = "--heuristic: '" + h + "'; expected hybrid, symbolic, relaxed or none";
    return false;
  }
  const std::string s = a.strategy.empty() ? defaults.strategy : a.strategy;
  if (auto x = hybrid::parse_strategy(s)) {
    o.strategy = *x;
  } else {
    error = "--strategy: '" + s + "'; expected plan-guided or uniform";
    return false;
  }
  if (a.roadmaps == "learn")
    o.learning = true;
  else if (a.roadmaps == "static")
    o.learning = false;
  else {
    error = "--roadmaps: '" + a.roadmaps + "'; expected learn or static";
    return false;
  }
  if (a.static_nodes > 0) o.static_nodes = a.static_nodes;
  if (a.static_grasps > 0) o.static_grasps = a.static_grasps;
  return true;
}

std::string plan_json(const hybrid::Problem& p, const hybrid::Planner& planner,
                      const hybrid::PlanResult& res, double time_s) {
  nlohmann::json j;
  j["schema"] = "asymov-plan/2";
  j["scenario"] = p.scenario.name;
  j["status"] = hybrid::to_string(res.status);
  const auto& c = planner.counters();
  j["steps"] = c.steps;
  j["time_s"] = time_s;
  j["load_s"] = p.load_s;
  j["roadmap_s"] = res.roadmap_s;
  j["search_s"] = res.search_s;
  j["post_s"] = res.post_s;
  j["learning_steps"] = c.learning_steps;
  j["states"] = c.states;
  j["validations"] = c.validations;
  j["validation_failures"] = c.validation_failures;
  j["reinstantiations"] = c.reinstantiations;
  j["symbolic_plans"] = c.symbolic_plans;
  nlohmann::json plan = nlohmann::json::array();
  for (const auto& a : res.coordinated.schedule)
    plan.push_back({{"action", a.action}, {"start", a.start}, {"end", a.end}});
  j["plan"] = plan;
  j["duration_s"] = res.coordinated.trajectory.duration();
  nlohmann::json roadmaps = nlohmann::json::array();
  const auto names = planner.roadmap_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto& rm = planner.roadmaps()[i];
    roadmaps.push_back({{"name", names[i]},
                        {"nodes", rm.node_count()},
                        {"edges", rm.edge_count()},
                        {"components", rm.component_count()}});
  }
  j["roadmaps"] = roadmaps;
  std::string text = j.dump(1);
  // The trajectories (large) are appended as written by the engine.
  if (res.status == hybrid::Status::Solved) {
    text.pop_back();  // '}'
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    text += ",\n \"trajectories\": " +
            trajectory::trajectories_json(p.scenario.world, res.coordinated.trajectory) + "\n}";
  }
  return text + "\n";
}

int run_hybrid_plan(const HybridArgs& a) {
  auto loaded = hybrid::load_problem(a.scenario, a.load);
  if (auto* ds = std::get_if<std::vector<Diagnostic>>(&loaded)) return report(*ds);
  const hybrid::Problem& p = *std::get<std::unique_ptr<hybrid::Problem>>(loaded);
  hybrid::PlannerOptions opt;
  std::string err;
  if (!parse_hybrid_options(a, p.scenario.planner, opt, err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return static_cast<int>(ExitCode::Usage);
  }
  opt.roadmaps_in = a.roadmaps_in;
  if (!a.roadmaps_in.empty() && !std::filesystem::is_directory(a.roadmaps_in)) {
    std::fprintf(stderr, "%s: --roadmap-in: not a directory of saved roadmaps\n",
                 a.roadmaps_in.c_str());
    return static_cast<int>(ExitCode::MissingFile);
  }
  hybrid::Planner planner(p.task, p.model, *p.checker, opt);
  if (!a.roadmaps_in.empty()) {
    // A refused roadmap file is bad input, not a failed search.
    if (planner.roadmaps_loaded() == 0 || !planner.error().empty()) {
      std::fprintf(
          stderr, "%s\n",
          planner.error().empty()
              ? (a.roadmaps_in + ": --roadmap-in: no roadmap of this scenario there").c_str()
              : planner.error().c_str());
      return static_cast<int>(planner.error().empty() ? ExitCode::MissingFile : ExitCode::BadInput);
    }
    std::fprintf(stderr, "loaded %d roadmaps from %s\n", planner.roadmaps_loaded(),
                 a.roadmaps_in.c_str());
  }
  std::string trace;
  if (!a.trace.empty()) planner.set_event_sink([&](const std::string& e) { trace += e + "\n"; });
  Budget budget;
  budget.set_timeout(a.timeout);
  planner.prepare(&budget);
  const auto t1 = std::chrono::steady_clock::now();
  hybrid::Status st = planner.run(a.max_steps, &budget);
  hybrid::PlanResult res = planner.post_process();
  const double time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  const auto& c = planner.counters();
  // stdout is deterministic (no times); times go to stderr.
  std::printf(
      "scenario %s: %s after %d steps (%d learning), %d states, %d validations (%d "
      "failed), %d re-instantiations\n",
      p.scenario.name.c_str(), hybrid::to_string(st), c.steps, c.learning_steps, c.states,
      c.validations, c.validation_failures, c.reinstantiations);
  if (st == hybrid::Status::Solved) {
    for (const auto& s : res.coordinated.schedule)
      std::printf("%8.2f %8.2f  %s\n", s.start, s.end, s.action.c_str());
    std::printf("duration %.2f s of coordinated trajectory\n",
                res.coordinated.trajectory.duration());
  }
  std::fprintf(stderr,
               "time %.3f s (search %.3f: learning %.3f, validation %.3f, adaptation %.3f, "
               "symbolic %.3f; post-processing %.3f), static roadmaps %.3f s, load %.3f s\n",
               time_s, res.search_s, c.learn_s, c.validate_s, c.adapt_s, c.heuristic_s, res.post_s,
               res.roadmap_s, p.load_s);
  if (!a.roadmaps_out.empty() && !planner.save_roadmaps(a.roadmaps_out, err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return static_cast<int>(ExitCode::MissingFile);
  }
  if (!a.trace.empty() && !write_file_atomic(a.trace, trace, err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return static_cast<int>(ExitCode::MissingFile);
  }
  if (!a.json.empty() && !write_file_atomic(a.json, plan_json(p, planner, res, time_s), err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return static_cast<int>(ExitCode::MissingFile);
  }
  switch (st) {
    case hybrid::Status::Solved:
      return 0;
    case hybrid::Status::NoPlan:
      return static_cast<int>(ExitCode::Exhausted);
    case hybrid::Status::StepLimit:
      return static_cast<int>(ExitCode::StepLimit);
    case hybrid::Status::Stopped:
      return static_cast<int>(budget.stopped() == Budget::Stop::Cancelled ? ExitCode::Cancelled
                                                                          : ExitCode::TimeLimit);
    case hybrid::Status::Running:
      break;
  }
  return static_cast<int>(ExitCode::Internal);
}

namespace {
struct GenArgs {
  std::string scenario, out_dir;
};
int run_gen_pddl(const GenArgs& a) {
  world::MeshCache meshes;
  auto sc = world::load_scenario(a.scenario, meshes);
  if (auto* ds = std::get_if<world::Diagnostics>(&sc)) return report(*ds);
  const world::Scenario& s = std::get<world::Scenario>(sc);
  if (s.links_file.empty()) {
    std::fprintf(stderr,
                 "%s: the scenario names no links file; expected 'links: FILE' with the goals "
                 "of the basic problem\n",
                 a.scenario.c_str());
    return static_cast<int>(ExitCode::BadInput);
  }
  auto links = hybrid::load_links(s.links_file, s.world);
  if (auto* ds = std::get_if<std::vector<Diagnostic>>(&links)) return report(*ds);
  auto gen = hybrid::generate_basic(s.world, std::get<hybrid::Links>(links), s.name);
  if (auto* ds = std::get_if<std::vector<Diagnostic>>(&gen)) return report(*ds);
  const auto& g = std::get<hybrid::GeneratedPddl>(gen);
  if (a.out_dir.empty()) {
    std::printf("%s\n%s", g.domain.c_str(), g.problem.c_str());
    return 0;
  }
  std::string err;
  for (auto [name, text] :
       {std::pair{"domain.pddl", &g.domain}, std::pair{"problem.pddl", &g.problem},
        std::pair{"links.yaml", &g.links}})
    if (!write_file_atomic(a.out_dir + "/" + name, *text, err)) {
      std::fprintf(stderr, "%s\n", err.c_str());
      return static_cast<int>(ExitCode::MissingFile);
    }
  std::printf("wrote %s/domain.pddl, problem.pddl, links.yaml\n", a.out_dir.c_str());
  return 0;
}
}  // namespace

Runner add_gen_pddl(CLI::App& app) {
  auto a = std::make_shared<GenArgs>();
  app.add_option("scenario", a->scenario, "Scenario whose world + links goals describe the problem")
      ->required();
  app.add_option("-o,--out", a->out_dir,
                 "Folder to write domain.pddl, problem.pddl and links.yaml (default: print the "
                 "PDDL)");
  return [a] { return run_gen_pddl(*a); };
}

}  // namespace asymov::app
