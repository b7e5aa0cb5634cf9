// A loaded hybrid problem: scenario (world), PDDL domain + problem, ground task, links binding,
// collision model. One owner for everything a Planner references, so the CLI, the benchmark,
// the tests and the editor load a scenario the same way.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "collision/collision.hpp"
#include "hybrid/model.hpp"
#include "pddl/ast.hpp"
#include "pddl/parser.hpp"
#include "task/ground_task.hpp"
#include "task/grounder.hpp"
#include "world/mesh_loader.hpp"
#include "world/scenario.hpp"

namespace asymov::hybrid {

struct Problem {
  world::Scenario scenario;
  pddl::Domain domain;
  pddl::Problem problem;
  task::GroundTask task;
  Model model;
  std::unique_ptr<collision::CollisionModel> collision;
  std::unique_ptr<collision::Checker> checker;
  double load_s = 0;  ///< parsing, grounding, binding, collision geometry
};

/// The input limits a load applies (README "Limits"). The defaults are the documented ones with
/// the environment's overrides (ASYMOV_GROUND_MAX_*, ASYMOV_MESH_*), read when the options are
/// made; a caller with flags sets the fields instead (app/limit_flags.hpp: load_options()).
struct LoadOptions {
  pddl::ParseLimits parse;
  /// ground.budget (optional, not owned) bounds grounding's time and memory as in task::ground.
  task::GroundOptions ground = task::default_ground_options();
  world::MeshLimits mesh = world::default_mesh_limits();
};

/// Loads a scenario with its domain, problem and links (all three must be named). Errors are
/// located diagnostics; the first one's kind gives the exit code (a limit crossed: Kind::Limit,
/// exit 34).
std::variant<std::unique_ptr<Problem>, Diagnostics> load_problem(
    const std::string& scenario_file, const LoadOptions& options = LoadOptions{});

/// The four inputs named one by one instead of by a scenario file (the editor's "open
/// separately"): the scenario takes the world file's name, default planner settings and the
/// world's camera.
struct ProblemFiles {
  std::string world, domain, problem, links;
};
std::variant<std::unique_ptr<Problem>, Diagnostics> load_problem(
    const ProblemFiles& files, const LoadOptions& options = LoadOptions{});

}  // namespace asymov::hybrid
