// The command-line flags of the documented input limits (README "Limits"), shared by the
// subcommands that read the inputs they bound: 0 keeps the default (or the environment's).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>

#include "hybrid/problem.hpp"
#include "task/grounder.hpp"
#include "world/mesh_loader.hpp"

namespace asymov::app {

struct LimitFlags {
  std::uint64_t ground_facts = 0, ground_operators = 0, formula_nodes = 0, ground_size = 0;
  std::uint64_t triangles = 0, world_triangles = 0;
};

/// --max-ground-facts, --max-ground-operators, --max-formula-nodes, --max-ground-size.
void add_ground_limit_flags(CLI::App& app, LimitFlags& f);
/// --max-triangles (one mesh file) and --max-world-triangles (all the meshes of a world).
void add_mesh_limit_flags(CLI::App& app, LimitFlags& f);

/// default_ground_options() (the environment's overrides), then the flags given.
task::GroundOptions ground_options(const LimitFlags& f);
/// default_mesh_limits() (the environment's overrides), then the flags given.
world::MeshLimits mesh_limits(const LimitFlags& f);
/// The hybrid planner's problem loader's options: ground_options() and mesh_limits().
hybrid::LoadOptions load_options(const LimitFlags& f);

}  // namespace asymov::app
