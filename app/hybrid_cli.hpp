// Shared by `asymov plan SCENARIO` and `asymov bench paper`: the hybrid planner's options.
#pragma once

#include <cstdint>
#include <string>

#include "hybrid/planner.hpp"
#include "hybrid/problem.hpp"
#include "world/scenario.hpp"

namespace asymov::app {

struct HybridArgs {
  std::string scenario, json, trace, heuristic, strategy, roadmaps = "learn";
  /// Directories of saved roadmaps: read before the search, written after it (§5.3 reuse).
  std::string roadmaps_in, roadmaps_out;
  std::uint64_t seed = 1;
  bool seed_given = false;
  int max_steps = 20000;
  /// Static roadmaps' budget (--roadmaps static); 0: PlannerOptions' default.
  int static_nodes = 0, static_grasps = 0;
  double timeout = 600;
  /// The input limits of the load (the flags over the environment's defaults).
  hybrid::LoadOptions load;
};

/// Options from the command line, defaulting to the scenario's `planner:` block.
bool parse_hybrid_options(const HybridArgs& a, const world::PlannerDefaults& defaults,
                          hybrid::PlannerOptions& o, std::string& error);
int run_hybrid_plan(const HybridArgs& a);
/// The plan file (asymov-plan/2) of a finished run.
std::string plan_json(const hybrid::Problem& p, const hybrid::Planner& planner,
                      const hybrid::PlanResult& res, double time_s);

}  // namespace asymov::app
