// `asymov validate SCENARIO PLAN.json` (asymov-geometry, face.hpp): a hybrid plan file against
// its scenario: its actions against the scenario's PDDL, its trajectories replayed for
// collisions. `validate DOMAIN PROBLEM PLAN` is cmd_pddl.cpp's.
#include <cstdio>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "collision/collision.hpp"
#include "commands.hpp"
#include "common/diagnostic.hpp"
#include "pddl_cli.hpp"
#include "symbolic/validate.hpp"
#include "trajectory/replay.hpp"
#include "trajectory/trajectory.hpp"
#include "world/scenario.hpp"

namespace asymov::app {

namespace {

/// The hybrid plan's actions, in plan order, against the scenario's domain and problem.
/// Returns an exit code (0: valid) and, when valid, what to print.
int validate_actions(const world::Scenario& sc, const trajectory::PlanFile& pf,
                     const std::string& plan, std::string& summary) {
  if (sc.domain_file.empty() || sc.problem_file.empty()) {
    std::fprintf(stderr,
                 "%s: the scenario names no PDDL %s ('domain:' and 'problem:'); expected both, to "
                 "validate the plan's actions (--geometry-only checks the trajectories alone)\n",
                 sc.file.c_str(), sc.domain_file.empty() ? "domain" : "problem");
    return static_cast<int>(ExitCode::BadInput);
  }
  LoadedPddl in;
  if (int rc = load_pddl(sc.domain_file, sc.problem_file, {}, in)) return rc;
  std::vector<symbolic::PlanStep> steps;
  for (const trajectory::PlannedAction& pa : pf.plan) {
    auto one = symbolic::parse_plan_text(pa.action, plan);
    if (!one.steps || one.steps->size() != 1) {
      std::fprintf(stderr,
                   "%s:%d:%d: expected one ground action '(name arg ...)' in 'action', "
                   "got '%s'\n",
                   plan.c_str(), pa.line, pa.col, pa.action.c_str());
      return static_cast<int>(ExitCode::BadInput);
    }
    symbolic::PlanStep st = one.steps->front();
    st.line = pa.line;
    st.col = pa.col;
    steps.push_back(std::move(st));
  }
  const auto v = symbolic::validate_plan(*in.domain, *in.problem, steps, plan);
  if (int rc = report_validation(v, steps, plan)) return rc;
  summary = "actions valid against " + in.domain->name + " / " + in.problem->name + " (" +
            (v.has_metric ? "metric" : "plan length") + " = " + plan_number(v.metric) + ")";
  return 0;
}

}  // namespace

/// `validate SCENARIO PLAN.json`: symbolic replay of the actions, then geometric replay of the
/// trajectories (trajectory/replay.hpp) at a time step from the fastest body and --resolution.
int validate_hybrid(const ValidateArgs& a) {
  const std::string& scenario = a.files[0];
  const std::string& plan = a.files[1];
  world::MeshCache meshes;
  auto loaded = world::load_scenario(scenario, meshes);
  if (auto* ds = std::get_if<world::Diagnostics>(&loaded)) return report_all(*ds);
  const world::Scenario& sc = std::get<world::Scenario>(loaded);
  auto read = trajectory::read_plan(plan, sc.world);
  if (auto* d = std::get_if<Diagnostic>(&read)) return report(*d);
  const trajectory::PlanFile& pf = std::get<trajectory::PlanFile>(read);
  if (!pf.status.empty() && pf.status != "solved") {
    std::fprintf(stderr, "%s: the plan file's status is '%s'; expected a solved plan\n",
                 plan.c_str(), pf.status.c_str());
    return static_cast<int>(ExitCode::InvalidPlan);
  }
  std::string symbolic_summary = "actions not checked (--geometry-only)";
  if (!a.geometry_only)
    if (int rc = validate_actions(sc, pf, plan, symbolic_summary)) return rc;

  const collision::CollisionModel model(sc.world);
  const collision::Checker checker(model);
  const double dt = trajectory::replay_step(sc.world, pf.trajectory, a.resolution);
  const trajectory::ReplayResult r = trajectory::replay(checker, pf.trajectory, dt);
  if (!r.valid) {
    std::string during;
    for (const trajectory::PlannedAction& pa : pf.plan)
      if (pa.start <= r.time && r.time <= pa.end)
        during += (during.empty() ? "" : ", ") + pa.action;
    std::fprintf(stderr, "%s: plan invalid: collision at t = %.4f s (%s): %s\n", plan.c_str(),
                 r.time, during.empty() ? "between actions" : ("during " + during).c_str(),
                 r.message.c_str());
    return static_cast<int>(ExitCode::InvalidPlan);
  }
  std::printf(
      "plan valid: %zu actions; %s; trajectories collision-free over %s s (%d instants "
      "at dt <= %.4g s, %d checks)\n",
      pf.plan.size(), symbolic_summary.c_str(), plan_number(pf.trajectory.duration()).c_str(),
      r.instants, dt, r.checks);
  return 0;
}

}  // namespace asymov::app
