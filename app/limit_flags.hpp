// The command-line flags of the documented input limits (README "Limits"): the PDDL ones
// (ground_limit_flags.hpp), those that bound the world model (meshes), and the hybrid
// loader's options from all of them. 0 keeps the default (or the environment's).
#pragma once

#include <CLI/CLI.hpp>

#include "ground_limit_flags.hpp"
#include "hybrid/problem.hpp"
#include "world/mesh_loader.hpp"

namespace asymov::app {

/// --max-triangles (one mesh file) and --max-world-triangles (all the meshes of a world).
void add_mesh_limit_flags(CLI::App& app, LimitFlags& f);

/// default_mesh_limits() (the environment's overrides), then the flags given.
world::MeshLimits mesh_limits(const LimitFlags& f);
/// The hybrid planner's problem loader's options: ground_options() and mesh_limits().
hybrid::LoadOptions load_options(const LimitFlags& f);

}  // namespace asymov::app
