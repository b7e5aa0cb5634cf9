// The subcommands of `asymov`. Each registers its CLI11 options and returns a runner that
// gives the process's exit code (common/diagnostic.hpp's ExitCode table). Which binary holds
// which: face.hpp.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace asymov::app {

using Runner = std::function<int()>;

// asymov (Face::Pddl): cmd_pddl.cpp.
Runner add_pddl_plan(CLI::App& app);
Runner add_validate(CLI::App& app);

struct ValidateArgs {
  std::vector<std::string> files;
  double resolution = 0.01;
  bool geometry_only = false;
};
/// `validate SCENARIO PLAN.json` (cmd_validate.cpp); in asymov, hands the command line on to
/// asymov-geometry.
int validate_hybrid(const ValidateArgs& a);

// asymov-geometry (Face::Geometry).
Runner add_check(CLI::App& app);
Runner add_plan(CLI::App& app);
Runner add_bench(CLI::App& app);
Runner add_gen_pddl(CLI::App& app);
// asymov-ui (Face::Ui). cmd_render.cpp, built only with ASYMOV_BUILD_UI (ASYMOV_HAVE_UI defined).
Runner add_render(CLI::App& app);
Runner add_export_video(CLI::App& app);
// cmd_edit.cpp (ASYMOV_HAVE_UI): the editor, windowed or headless with a script.
Runner add_edit(CLI::App& app);
/// The main job without a subcommand: the editor on the bundled forklifts-blocked scenario
/// when a display is available; headless, what to run instead (exit 0).
int run_default_editor();
/// `asymov bench render`: frame time and video export throughput (prints a table); in
/// asymov-geometry, hands the command line on to asymov-ui.
int run_bench_render();

}  // namespace asymov::app
