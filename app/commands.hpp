// The subcommands of `asymov`. Each registers its CLI11 options and returns a runner that
// gives the process's exit code (common/diagnostic.hpp's ExitCode table).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace asymov::app {

using Runner = std::function<int()>;

Runner add_pddl_plan(CLI::App& app);
Runner add_validate(CLI::App& app);
Runner add_check(CLI::App& app);
Runner add_plan(CLI::App& app);
Runner add_bench(CLI::App& app);

}  // namespace asymov::app
