// The command-line flags of the documented input limits (README "Limits"), shared by the
// subcommands that read the inputs they bound: 0 keeps the default (or the environment's).
// These are the PDDL ones; limit_flags.hpp adds the mesh limits and the hybrid loader's
// options, which need the world model (not linked into asymov's PDDL face: face.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "task/grounder.hpp"

namespace asymov::app {

struct LimitFlags {
  std::uint64_t ground_facts = 0, ground_operators = 0, formula_nodes = 0, ground_size = 0;
  std::uint64_t triangles = 0, world_triangles = 0;
};

/// --max-ground-facts, --max-ground-operators, --max-formula-nodes, --max-ground-size.
void add_ground_limit_flags(CLI::App& app, LimitFlags& f);

/// default_ground_options() (the environment's overrides), then the flags given.
task::GroundOptions ground_options(const LimitFlags& f);

/// One count flag NAME into OUT, within [1, MOST], its help "WHAT (default D; README "Limits")".
void add_count_flag(CLI::App& app, const char* name, std::uint64_t& out, const std::string& what,
                    std::uint64_t default_value, std::uint64_t most = 1'000'000'000'000ull);

}  // namespace asymov::app
