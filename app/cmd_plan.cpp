// `asymov plan`: hybrid planning of a whole scenario (cmd_hybrid.cpp), or single-robot motion
// planning with our roadmap (an OMPL.app `.cfg`, or one robot of a scenario between its initial
// configuration and --goal).
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "collision/collision.hpp"
#include "commands.hpp"
#include "common/atomic_write.hpp"
#include "common/budget.hpp"
#include "common/diagnostic.hpp"
#include "hybrid_cli.hpp"
#include "limit_flags.hpp"
#include "roadmap/roadmap.hpp"
#include "world/scenario.hpp"

namespace asymov::app {

namespace {

struct PlanArgs {
  HybridArgs hybrid;
  std::string scenario, json, roadmap_in, roadmap_out, robot, goal;
  std::uint32_t seed = 1;
  double timeout = 60, resolution = 0, bridge = 0, nn_epsilon = 0.5;
  int max_nodes = 200000, shortcut = 200;
  std::uint64_t max_work = 0;  ///< samples drawn (counted work; 0: no limit)
  LimitFlags limits;
};

int fail(const std::string& msg, ExitCode code) {
  std::fprintf(stderr, "%s\n", msg.c_str());
  return static_cast<int>(code);
}

int run_plan(const PlanArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  world::MeshCache meshes(mesh_limits(a.limits));
  auto loaded = world::load_scenario(a.scenario, meshes);
  if (auto* ds = std::get_if<world::Diagnostics>(&loaded)) {
    int rc = 0;
    for (const auto& d : *ds) {
      std::fprintf(stderr, "%s\n", d.str().c_str());
      if (!rc) rc = static_cast<int>(d.exit_code());
    }
    return rc;
  }
  const world::Scenario& sc = std::get<world::Scenario>(loaded);
  const world::World& w = sc.world;
  int robot = 0;
  world::Config start, goal;
  if (!sc.start.empty()) {
    start = sc.start;
    goal = sc.goal;
  } else {
    if (a.robot.empty() || a.goal.empty())
      return fail(a.scenario +
                      ": hybrid planning of a whole scenario is not built yet; for one robot "
                      "give --robot NAME --goal \"q1 q2 ...\"",
                  ExitCode::Unsupported);
    robot = w.robot_index(a.robot);
    if (robot < 0) return fail("unknown robot '" + a.robot + "' in " + a.scenario, ExitCode::Usage);
    start = w.robots[robot].initial;
    const std::string need = "expected " + std::to_string(w.robots[robot].dof()) +
                             " numbers for robot '" + a.robot + "'";
    std::istringstream in(a.goal);
    for (std::string word; in >> word;) {
      // Each word a whole finite number within +-1e6, as a configuration in a world file.
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(word.c_str(), &end);
      const std::string at = "--goal: number " + std::to_string(goal.size() + 1) + " '" + word;
      if (end != word.c_str() + word.size())
        return fail(at + "' is not a number; " + need, ExitCode::Usage);
      const bool overflow = errno == ERANGE && std::abs(v) > 1;  // 1e400 (not 1e-400)
      if (!overflow && !std::isfinite(v))
        return fail(at + "' is not a finite number; " + need, ExitCode::Usage);
      if (overflow || std::abs(v) > 1e6)
        return fail(at + "' is beyond +-1e6 (the limit); " + need, ExitCode::Usage);
      goal.push_back(v);
    }
    if (static_cast<int>(goal.size()) != w.robots[robot].dof())
      return fail("--goal: got " + std::to_string(goal.size()) + " number" +
                      (goal.size() == 1 ? "" : "s") + "; " + need,
                  ExitCode::Usage);
    world::normalize(w.robots[robot], goal);
  }
  const world::Robot& r = w.robots[robot];
  const collision::CollisionModel model(w);
  const collision::Checker checker(model);
  roadmap::Params params;
  params.seed = a.seed;
  params.bridge = a.bridge;
  params.nn_epsilon = a.nn_epsilon;
  // OMPL.app problems are in mesh units: 1 % of the volume's diagonal, as OMPL's default.
  params.resolution = a.resolution > 0   ? a.resolution
                      : sc.start.empty() ? 0.01
                                         : 0.01 * (r.position_max - r.position_min).norm();
  world::Composition comp;
  comp.robot = robot;
  std::optional<roadmap::Roadmap> rm;
  if (!a.roadmap_in.empty()) {
    auto l =
        roadmap::Roadmap::load(a.roadmap_in, checker, comp, roadmap::RoadType::Transit, params);
    if (auto* d = std::get_if<Diagnostic>(&l)) return fail(d->str(), d->exit_code());
    rm.emplace(std::move(std::get<roadmap::Roadmap>(l)));
  } else {
    rm.emplace(checker, comp, roadmap::RoadType::Transit, params);
  }
  const int loaded_nodes = rm->node_count();
  // Start and goal are checked among the other robots and objects at their initial places.
  for (const auto* q : {&start, &goal}) {
    collision::CollisionReport rep;
    if (!checker.valid(collision::initial_query(w, robot, *q), &rep))
      return fail(a.scenario + ": " + (q == &start ? "start" : "goal") +
                      " configuration is invalid: " + rep.describe(w),
                  ExitCode::BadInput);
  }
  Budget budget;
  budget.set_timeout(a.timeout);
  if (a.max_work > 0) budget.set_work_limit(a.max_work);
  // The other robots and the objects stand where they start: the path avoids them too.
  const collision::Query env = collision::initial_query(w, robot, start);
  const roadmap::Solution sol =
      roadmap::solve(*rm, start, goal, &budget, a.max_nodes, a.shortcut, env.objects, env.robots);
  std::string status = "solved";
  ExitCode rc = ExitCode::Ok;
  if (sol.status == roadmap::Solution::Status::NodeLimit) {
    status = "node-limit";
    rc = ExitCode::StepLimit;
  } else if (sol.status == roadmap::Solution::Status::Stopped &&
             budget.stopped() == Budget::Stop::Work) {
    status = "work-limit";  // counted work, so the same seed stops at the same place
    rc = ExitCode::StepLimit;
  } else if (sol.status == roadmap::Solution::Status::Stopped) {
    status = "timeout";
    rc = ExitCode::TimeLimit;
  } else if (sol.status != roadmap::Solution::Status::Solved) {
    status = "invalid-endpoint";
    rc = ExitCode::BadInput;
  }
  const std::vector<world::Config>& path = sol.path;
  const double length = sol.length;
  const roadmap::ExtendStats& total = sol.growth;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto counters = checker.counters();
  // Time on its own line (stderr): stdout is a pure function of the inputs and the seed.
  std::printf(
      "%s: %s; path of %zu waypoints, length %.6g; roadmap %d nodes (%d loaded), %d "
      "edges, %d components; %llu samples, %llu collision checks\n",
      sc.name.c_str(), status.c_str(), path.size(), length, rm->node_count(), loaded_nodes,
      rm->edge_count(), rm->component_count(), static_cast<unsigned long long>(total.samples),
      static_cast<unsigned long long>(counters.configurations));
  std::fprintf(stderr, "time: %.3f s\n", secs);
  if (!a.roadmap_out.empty()) {
    std::string err;
    if (!rm->save(a.roadmap_out, &err)) return fail(err, ExitCode::MissingFile);
  }
  if (!a.json.empty()) {
    nlohmann::json j;
    j["status"] = status;
    j["time_s"] = secs;
    j["seed"] = a.seed;
    j["robot"] = r.name;
    j["path_length"] = length;
    j["path"] = path;
    j["roadmap"] = {{"nodes", rm->node_count()},
                    {"loaded_nodes", loaded_nodes},
                    {"edges", rm->edge_count()},
                    {"components", rm->component_count()},
                    {"bytes", rm->memory_bytes()}};
    j["samples"] = total.samples;
    j["collision_checks"] = counters.configurations;
    std::string err;
    if (!write_file_atomic(a.json, j.dump(2) + "\n", err)) return fail(err, ExitCode::MissingFile);
  }
  return static_cast<int>(rc);
}

}  // namespace

Runner add_plan(CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  app.add_option("scenario", a->scenario, "OMPL.app .cfg, or a scenario with --robot and --goal")
      ->required();
  app.add_option("--seed", a->seed, "Seed of the roadmap's sampler (same seed, same run)");
  app.add_option("--timeout", a->timeout, "Wall-clock limit in seconds (exit 20)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-work", a->max_work,
                 "Work budget: configurations sampled (deterministic, unlike --timeout; exit 22 "
                 "when reached)");
  app.add_option("--max-nodes", a->max_nodes, "Roadmap node budget (exit 22 when reached)")
      ->check(CLI::PositiveNumber);
  app.add_option("--resolution", a->resolution,
                 "Motion-check resolution (swept distance; default 1 % of the volume's "
                 "diagonal for .cfg, 0.01 m otherwise)")
      ->check(CLI::PositiveNumber);
  app.add_option("--bridge", a->bridge,
                 "Fraction of bridge-test samples (narrow passages), 0 to 1 (default 0)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--shortcut", a->shortcut, "Shortcut attempts on the path")
      ->check(CLI::NonNegativeNumber);
  app.add_option(
         "--nn-epsilon", a->nn_epsilon,
         "Free bases (OMPL.app problems), roadmaps of 4096 nodes or more: neighbours within "
         "(1 + E) of the nearest, "
         "0 = exact; a scenario's robots are searched exactly (default 0.5)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--json", a->json, "Write status, time, roadmap figures and the path as JSON");
  app.add_option("--roadmap-in", a->roadmap_in,
                 "Start from a saved roadmap (one robot: a FILE; a scenario: the DIRECTORY "
                 "--roadmap-out wrote, in the same world)");
  app.add_option("--roadmap-out", a->roadmap_out,
                 "Save the roadmap afterwards (one robot: a FILE; a scenario: a DIRECTORY, one "
                 "file per robot and composition)");
  app.add_option("--robot", a->robot,
                 "Scenario robot to plan for (from its initial configuration)");
  app.add_option("--goal", a->goal, "Goal configuration of --robot: \"q1 q2 ...\"");
  app.add_option("--heuristic", a->hybrid.heuristic,
                 "Hybrid search heuristic: hybrid, symbolic (plan length), relaxed (relaxed "
                 "plan length) or none (default: the scenario's)");
  app.add_option("--strategy", a->hybrid.strategy,
                 "Roadmap extension strategy: plan-guided or uniform (default: the scenario's)");
  app.add_option("--roadmaps", a->hybrid.roadmaps,
                 "learn (grow roadmaps during the search) or static (built first, no learning)");
  app.add_option("--static-nodes", a->hybrid.static_nodes,
                 "--roadmaps static: nodes built per transit and transfer roadmap before the "
                 "search (default 800)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--static-grasps", a->hybrid.static_grasps,
                 "--roadmaps static: grasp-placement samples per position (default 60)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--max-steps", a->hybrid.max_steps, "Step limit of the hybrid search (exit 22)")
      ->check(CLI::PositiveNumber);
  app.add_option("--trace", a->hybrid.trace,
                 "Write every step's events as JSON lines (schema asymov-trace/1)");
  add_ground_limit_flags(app, a->limits);
  add_mesh_limit_flags(app, a->limits);
  auto* seed = app.get_option("--seed");
  return [a, seed] {
    const bool cfg =
        a->scenario.size() > 4 && a->scenario.compare(a->scenario.size() - 4, 4, ".cfg") == 0;
    if (!cfg && a->robot.empty() && a->goal.empty()) {
      HybridArgs h = a->hybrid;
      h.scenario = a->scenario;
      h.json = a->json;
      h.seed = a->seed;
      h.seed_given = seed->count() > 0;
      h.timeout = a->timeout;
      h.roadmaps_in = a->roadmap_in;
      h.roadmaps_out = a->roadmap_out;
      h.load = load_options(a->limits);
      return run_hybrid_plan(h);
    }
    return run_plan(*a);
  };
}

}  // namespace asymov::app
