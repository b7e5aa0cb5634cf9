// `asymov bench roadmap`: our roadmap planner beside OMPL's geometric::PRM and
// geometric::RRTConnect, with the same validity checker, on the OMPL.app problems and the
// forklift passage. Prints a table; asserts nothing. The only file of the app that includes
// OMPL's planners (heavy headers, one translation unit).
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "bench_paper.hpp"
#include "collision/collision.hpp"
#include "commands.hpp"
#include "common/budget.hpp"
#include "common/diagnostic.hpp"
#include "paths.hpp"
#include "roadmap/roadmap.hpp"
#include "world/scenario.hpp"

namespace asymov::app {

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

struct BenchArgs {
  std::string what;
  int runs = 4;
  double limit = 10;
  std::string only;
  int memory_nodes = 100000;
  std::vector<std::string> scenarios;
  std::string setting;
  int max_steps = 5000;
  bool runs_given = false, limit_given = false;
  std::string shard = "1/1", jsonl;  ///< paper: the part of the sweep, the JSON-lines output
  std::vector<std::string> files;    ///< merge: the shards' JSON-lines files
};

struct Problem {
  std::string name;
  world::Scenario scenario;
  world::Config start, goal;
  double resolution;            // our swept-distance resolution
  double ompl_fraction = 0.01;  // OMPL's longest valid segment fraction
};

struct Row {
  int ok = 0, runs = 0;
  std::vector<double> times;
  double penalised = 0;
  double nodes = 0, checks = 0;

  /// One run: solved runs count their time, failures twice the limit (penalised mean).
  void record(bool solved, double secs, double limit) {
    ++runs;
    if (solved) {
      ++ok;
      times.push_back(secs);
      penalised += secs;
    } else {
      penalised += 2 * limit;
    }
  }
};

void print_row(const std::string& problem, const char* planner, const Row& r) {
  std::vector<double> t = r.times;
  std::sort(t.begin(), t.end());
  const double median = t.empty() ? NAN : t[t.size() / 2];
  std::printf("%-18s %-12s %3d/%-3d %9.3f %11.3f %10.0f %12.0f\n", problem.c_str(), planner, r.ok,
              r.runs, median, r.penalised / std::max(1, r.runs), r.nodes / std::max(1, r.runs),
              r.checks / std::max(1, r.runs));
}

/// OMPL's state space for a robot with a planar or free base and its joints.
ob::StateSpacePtr space_for(const world::Robot& r) {
  auto compound = std::make_shared<ob::CompoundStateSpace>();
  if (r.base == world::BaseType::Planar) {
    auto se2 = std::make_shared<ob::SE2StateSpace>();
    ob::RealVectorBounds b(2);
    for (int i = 0; i < 2; ++i) b.setLow(i, r.position_min[i]), b.setHigh(i, r.position_max[i]);
    se2->setBounds(b);
    compound->addSubspace(se2, 1.0);
  } else {
    auto se3 = std::make_shared<ob::SE3StateSpace>();
    ob::RealVectorBounds b(3);
    for (int i = 0; i < 3; ++i) b.setLow(i, r.position_min[i]), b.setHigh(i, r.position_max[i]);
    se3->setBounds(b);
    compound->addSubspace(se3, 1.0);
  }
  const auto joints = r.movable_joints();
  if (!joints.empty()) {
    auto rv = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(joints.size()));
    ob::RealVectorBounds b(static_cast<unsigned>(joints.size()));
    for (std::size_t i = 0; i < joints.size(); ++i)
      b.setLow(static_cast<unsigned>(i), r.joints[joints[i]].lower),
          b.setHigh(static_cast<unsigned>(i), r.joints[joints[i]].upper);
    rv->setBounds(b);
    compound->addSubspace(rv, 1.0);
  }
  return compound;
}

void to_config(const world::Robot& r, const ob::State* s, world::Config& q) {
  const auto* c = s->as<ob::CompoundState>();
  q.assign(static_cast<std::size_t>(r.dof()), 0.0);
  std::size_t k = 0;
  if (r.base == world::BaseType::Planar) {
    const auto* se2 = c->as<ob::SE2StateSpace::StateType>(0);
    q[0] = se2->getX(), q[1] = se2->getY(), q[2] = se2->getYaw();
    k = 3;
  } else {
    const auto* se3 = c->as<ob::SE3StateSpace::StateType>(0);
    q[0] = se3->getX(), q[1] = se3->getY(), q[2] = se3->getZ();
    const auto& o = se3->rotation();
    q[3] = o.x, q[4] = o.y, q[5] = o.z, q[6] = o.w;
    k = 7;
  }
  if (k < q.size()) {
    const auto* rv = c->as<ob::RealVectorStateSpace::StateType>(1);
    for (std::size_t i = k; i < q.size(); ++i) q[i] = rv->values[i - k];
  }
}

void from_config(const world::Robot& r, const world::Config& q, ob::State* s) {
  auto* c = s->as<ob::CompoundState>();
  std::size_t k = 0;
  if (r.base == world::BaseType::Planar) {
    auto* se2 = c->as<ob::SE2StateSpace::StateType>(0);
    se2->setXY(q[0], q[1]);
    se2->setYaw(q[2]);
    k = 3;
  } else {
    auto* se3 = c->as<ob::SE3StateSpace::StateType>(0);
    se3->setXYZ(q[0], q[1], q[2]);
    auto& o = se3->rotation();
    o.x = q[3], o.y = q[4], o.z = q[5], o.w = q[6];
    k = 7;
  }
  if (k < q.size()) {
    auto* rv = c->as<ob::RealVectorStateSpace::StateType>(1);
    for (std::size_t i = k; i < q.size(); ++i) rv->values[i - k] = q[i];
  }
}

Row run_ompl(const Problem& p, bool prm, const BenchArgs& a) {
  Row row;
  const world::World& w = p.scenario.world;
  const world::Robot& r = w.robots[0];
  const collision::CollisionModel model(w);
  for (int run = 0; run < a.runs; ++run) {
    const collision::Checker checker(model);
    auto space = space_for(r);
    og::SimpleSetup ss(space);
    collision::Query q = collision::query_for(0, {});
    ss.setStateValidityChecker([&](const ob::State* s) {
      to_config(r, s, q.q);
      return checker.valid(q);
    });
    ss.getSpaceInformation()->setStateValidityCheckingResolution(p.ompl_fraction);
    ob::ScopedState<> start(space), goal(space);
    from_config(r, p.start, start.get());
    from_config(r, p.goal, goal.get());
    ss.setStartAndGoalStates(start, goal);
    if (prm)
      ss.setPlanner(std::make_shared<og::PRM>(ss.getSpaceInformation()));
    else
      ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
    ss.setup();
    const auto t0 = Clock::now();
    const ob::PlannerStatus st = ss.solve(a.limit);
    const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
    const bool ok = st == ob::PlannerStatus::EXACT_SOLUTION && secs <= a.limit;
    ob::PlannerData pd(ss.getSpaceInformation());
    ss.getPlannerData(pd);
    row.record(ok, secs, a.limit);
    row.nodes += pd.numVertices();
    row.checks += static_cast<double>(checker.counters().configurations);
  }
  return row;
}

Row run_ours(const Problem& p, const BenchArgs& a, Row* reuse, double* bytes_node,
             double* bytes_edge) {
  Row row;
  const world::World& w = p.scenario.world;
  const collision::CollisionModel model(w);
  for (int run = 0; run < a.runs; ++run) {
    const collision::Checker checker(model);
    roadmap::Params params;
    params.seed = static_cast<std::uint32_t>(run + 1);
    params.resolution = p.resolution;
    params.nn_epsilon = 0.5;  // as asymov plan: approximate neighbours in large SE(3) roadmaps
    roadmap::Roadmap rm(checker, world::Composition{0, {}}, roadmap::RoadType::Transit, params);
    Budget budget;
    budget.set_timeout(a.limit);
    const auto t0 = Clock::now();
    const roadmap::Solution sol = roadmap::solve(rm, p.start, p.goal, &budget, 2000000, 0);
    const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
    const bool ok = sol.status == roadmap::Solution::Status::Solved;
    row.record(ok, secs, a.limit);
    row.nodes += rm.node_count();
    row.checks += static_cast<double>(checker.counters().configurations);
    if (run == 0 && rm.edge_count() > 0) {
      // Memory: the roadmap's bytes split by what nodes and edges hold.
      const double edge_part = static_cast<double>(rm.edge_count()) *
                               (sizeof(roadmap::Edge) + 2 * sizeof(std::pair<int, int>));
      *bytes_edge = edge_part / rm.edge_count();
      *bytes_node = (static_cast<double>(rm.memory_bytes()) - edge_part) / rm.node_count();
    }
    if (ok && reuse) {
      // The reuse case: the same roadmap saved, loaded, and asked a new query (goal to start).
      const std::string file =
          (std::filesystem::temp_directory_path() / ("asymov-bench-" + p.name + ".rm")).string();
      std::string err;
      if (rm.save(file, &err)) {
        auto l = roadmap::Roadmap::load(file, checker, world::Composition{0, {}},
                                        roadmap::RoadType::Transit, params);
        if (auto* loaded = std::get_if<roadmap::Roadmap>(&l)) {
          const auto c0 = checker.counters().configurations;
          Budget b2;
          b2.set_timeout(a.limit);
          const auto t1 = Clock::now();
          const roadmap::Solution s2 = roadmap::solve(*loaded, p.goal, p.start, &b2, 2000000, 0);
          const double s2t = std::chrono::duration<double>(Clock::now() - t1).count();
          reuse->record(s2.status == roadmap::Solution::Status::Solved, s2t, a.limit);
          reuse->nodes += loaded->node_count();
          reuse->checks += static_cast<double>(checker.counters().configurations - c0);
        }
        std::error_code ec;
        std::filesystem::remove(file, ec);
      }
    }
  }
  return row;
}

int run_bench(const BenchArgs& a) {
  if (a.what == "merge") return run_bench_merge(a.files);
  if (a.what == "paper") {
    PaperArgs pa;
    char slash = 0;
    std::istringstream sh(a.shard);
    if (!(sh >> pa.shard >> slash >> pa.shards) || slash != '/' || !sh.eof() || pa.shards < 1 ||
        pa.shard < 1 || pa.shard > pa.shards) {
      std::fprintf(stderr, "--shard '%s': expected I/N with 1 <= I <= N (e.g. 3/8)\n",
                   a.shard.c_str());
      return static_cast<int>(ExitCode::Usage);
    }
    pa.jsonl = a.jsonl;
    pa.runs = a.runs_given ? a.runs : 10;
    pa.scenarios = a.scenarios;
    pa.setting = a.setting;
    pa.max_steps = a.max_steps;
    pa.timeout = a.limit_given ? a.limit : 120;
    return run_bench_paper(pa);
  }
  if (a.what == "render") {
#ifdef ASYMOV_HAVE_UI
    return run_bench_render();
#else
    std::fprintf(stderr, "asymov bench render: built without the renderer (ASYMOV_BUILD_UI=OFF)\n");
    return static_cast<int>(ExitCode::Unsupported);
#endif
  }
  if (a.what != "roadmap") {
    std::fprintf(stderr,
                 "asymov bench: unknown benchmark '%s'; expected: paper, merge, roadmap, render\n",
                 a.what.c_str());
    return static_cast<int>(ExitCode::Usage);
  }
  // One seed for OMPL's process-global RNG, before any exists (PITFALLS.md): the OMPL rows are
  // repeatable within this binary; ours are seeded per run (1..N).
  ompl::RNG::setSeed(1);
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  std::vector<Problem> problems;
  world::MeshCache meshes;
  const std::string root = project_root();
  if (root.empty()) {
    std::fprintf(stderr, "asymov bench: cannot find the assets folder next to the executable\n");
    return static_cast<int>(ExitCode::MissingFile);
  }
  const std::string shared = root + "/../shared/benchmarks/omplapp/";
  for (const char* name : {"Easy", "cubicles", "Twistycool"}) {
    if (!a.only.empty() && a.only != name) continue;
    if (!std::filesystem::exists(shared + name + ".cfg")) {
      std::printf("%s: SKIPPED, %s not found (../shared is absent)\n", name, shared.c_str());
      continue;
    }
    auto l = world::load_scenario(shared + name + ".cfg", meshes);
    if (auto* d = std::get_if<world::Diagnostics>(&l)) {
      std::fprintf(stderr, "%s\n", d->front().str().c_str());
      return static_cast<int>(d->front().exit_code());
    }
    Problem p;
    p.name = name;
    p.scenario = std::move(std::get<world::Scenario>(l));
    p.start = p.scenario.start;
    p.goal = p.scenario.goal;
    const auto& r = p.scenario.world.robots[0];
    p.resolution = 0.01 * (r.position_max - r.position_min).norm();
    problems.push_back(std::move(p));
  }
  if (a.only.empty() || a.only == "forklift") {
    auto l =
        world::load_scenario(root + "/assets/scenarios/forklifts-blocked/scenario.yaml", meshes);
    if (auto* d = std::get_if<world::Diagnostics>(&l)) {
      std::fprintf(stderr, "%s\n", d->front().str().c_str());
      return static_cast<int>(d->front().exit_code());
    }
    Problem p;
    p.name = "forklift-passage";
    p.scenario = std::move(std::get<world::Scenario>(l));
    // forklift-1 alone from the west room to the east room, turned round: the wall is in the
    // straight line, the passage (static world: the big-box is not in it) is the way.
    p.start = {-3.0, 0.5, 0, 0};
    p.goal = {3.0, 0.5, 3.14159265358979, 0};
    p.resolution = 0.01;
    const auto& r = p.scenario.world.robots[0];
    const double extent = (r.position_max - r.position_min).norm() + 3.14159265358979 + 1.3;
    p.ompl_fraction = 0.01 / extent;  // the same 1 cm for OMPL's motion validator
    problems.push_back(std::move(p));
  }
  std::printf(
      "%d runs per planner, %.0f s limit; times of successful runs; penalised mean counts "
      "a failure as 2x the limit\n",
      a.runs, a.limit);
  std::printf("%-18s %-12s %7s %9s %11s %10s %12s\n", "problem", "planner", "solved", "median s",
              "penalised s", "nodes", "checks");
  for (const Problem& p : problems) {
    Row reuse;
    double bn = 0, be = 0;
    const Row ours = run_ours(p, a, &reuse, &bn, &be);
    print_row(p.name, "asymov", ours);
    print_row(p.name, "asymov-reuse", reuse);
    print_row(p.name, "ompl-PRM", run_ompl(p, true, a));
    print_row(p.name, "ompl-RRTC", run_ompl(p, false, a));
    std::printf("%-18s memory: %.0f bytes per node, %.0f bytes per edge\n", p.name.c_str(), bn, be);
    std::fflush(stdout);
  }
  if (a.memory_nodes > 0 && (a.only.empty() || a.only == "forklift")) {
    // Memory: one large SE(2)+lift roadmap (forklift-1 transit roads in forklifts-blocked).
    const Problem& p = problems.back();
    const collision::CollisionModel model(p.scenario.world);
    const collision::Checker checker(model);
    roadmap::Params params;
    params.resolution = 0.01;
    roadmap::Roadmap rm(checker, world::Composition{0, {}}, roadmap::RoadType::Transit, params);
    const auto t0 = Clock::now();
    const roadmap::ExtendStats st = rm.extend(a.memory_nodes);
    const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
    const double mb = static_cast<double>(rm.memory_bytes()) / (1 << 20);
    std::printf(
        "memory: forklift roadmap of %d nodes, %d edges, %d components: %.1f MiB (%.0f "
        "bytes per node incl. its edges), built in %.1f s (%llu samples, %llu checks, "
        "success rate %.2f)\n",
        rm.node_count(), rm.edge_count(), rm.component_count(), mb,
        static_cast<double>(rm.memory_bytes()) / rm.node_count(), secs,
        static_cast<unsigned long long>(st.samples), static_cast<unsigned long long>(st.checks),
        st.success_rate());
  }
  return 0;
}

}  // namespace

Runner add_bench(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  app.add_option("benchmark", a->what,
                 "Which benchmark: paper, roadmap, render; or merge (the JSON lines of paper "
                 "shards)")
      ->required();
  app.add_option("files", a->files, "merge: the --jsonl files of the shards");
  app.add_option("--shard", a->shard,
                 "paper: run only part I of N of the sweep (scenario x setting x seed), e.g. "
                 "2/8; combine the parts with bench merge")
      ->capture_default_str();
  app.add_option("--jsonl", a->jsonl,
                 "paper: write one JSON line per run (schema asymov-bench-paper/1) to FILE");
  auto* runs = app.add_option("--runs", a->runs,
                              "Runs per planner and problem (paper: seeds per setting, 10)")
                   ->check(CLI::PositiveNumber);
  auto* limit = app.add_option("--time-limit", a->limit, "Seconds per run (paper: 120)")
                    ->check(CLI::PositiveNumber);
  app.add_option("--scenario", a->scenarios,
                 "paper: scenarios to run (names under assets/scenarios or files; default: all)");
  app.add_option("--setting", a->setting,
                 "paper: only this setting, e.g. \"static, symbolic\" or \"learn, hybrid\"");
  app.add_option("--max-steps", a->max_steps, "paper: step limit per run (5000)")
      ->check(CLI::PositiveNumber);
  app.add_option("--problem", a->only, "Only this problem: Easy, cubicles, Twistycool, forklift");
  app.add_option("--memory-nodes", a->memory_nodes,
                 "Nodes of the forklift roadmap whose memory is measured (0: skip)")
      ->check(CLI::NonNegativeNumber);
  return [a, runs, limit] {
    a->runs_given = runs->count() > 0;
    a->limit_given = limit->count() > 0;
    return run_bench(*a);
  };
}

}  // namespace asymov::app
