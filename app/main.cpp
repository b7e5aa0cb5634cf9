// `asymov`: the one executable of aSyMov Studio. Subcommands are the contract (DESIGN.md
// "Faces"); exit codes follow common/diagnostic.hpp.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "common/diagnostic.hpp"
#include "git_version.hpp"  // ASYMOV_GIT_COMMIT, generated at build time (cmake/git_version.cmake)

#ifndef ASYMOV_VERSION
#define ASYMOV_VERSION "0.0.0"
#endif

namespace asymov::app {

/// Every floating-point option of every subcommand takes finite numbers of a sane size only:
/// CLI11 reads "nan" and "inf" as numbers, and `x <= 0` checks let NaN through. Checked before
/// the option's own validators (a transform runs first), so the message is this one.
void check_numbers(CLI::App& app) {
  const CLI::Validator finite(
      [](std::string& s) -> std::string {
        std::istringstream words(s);  // a vector option's value may list several
        for (std::string w; words >> w;) {
          char* end = nullptr;
          const double v = std::strtod(w.c_str(), &end);
          if (end != w.c_str() + w.size()) continue;  // not a number: CLI11 says so itself
          if (!std::isfinite(v)) return "'" + w + "' is not a finite number";
          if (std::abs(v) > 1e15) return "'" + w + "' is beyond +-1e15 (the limit)";
        }
        return {};
      },
      "", "finite");
  for (CLI::Option* o : app.get_options())
    if (o->get_type_name().rfind("FLOAT", 0) == 0) o->transform(finite);  // "FLOAT:POSITIVE"
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) check_numbers(*sub);
}

}  // namespace asymov::app

int main(int argc, char** argv) {
  using asymov::ExitCode;
  CLI::App app{"aSyMov Studio: hybrid task + motion + manipulation planning (PDDL 2.1 + roadmaps)",
               "asymov"};
  // "asymov X.Y.Z" (CMake's PROJECT_VERSION), then the commit built when it is known.
  std::string version = std::string("asymov ") + ASYMOV_VERSION;
  if (std::string commit = ASYMOV_GIT_COMMIT; !commit.empty()) version += "\ncommit " + commit;
  app.set_version_flag("--version", version);
  app.require_subcommand(0, 1);
  app.footer(
      "Exit codes: 0 success; 10-19 no plan (10 proven unsolvable, 11 search space exhausted);\n"
      "20-29 limits (20 time, 21 memory, 22 steps, 23 cancelled); 30-39 bad input (30 syntax or\n"
      "semantic error, 31 unsupported construct, 32 missing file, 33 invalid plan, 34 input over "
      "a\n"
      "limit, 35 bad command line); 40+ internal error.");
  std::map<CLI::App*, asymov::app::Runner> runners;
  {
    CLI::App* sub =
        app.add_subcommand("pddl-plan", "Plan a PDDL 2.1 domain + problem (symbolic only)");
    runners[sub] = asymov::app::add_pddl_plan(*sub);
  }
  {
    CLI::App* sub =
        app.add_subcommand("validate", "Validate a plan against a PDDL domain + problem");
    runners[sub] = asymov::app::add_validate(*sub);
  }
  {
    CLI::App* sub = app.add_subcommand(
        "plan", "Motion planning with a roadmap: an OMPL.app .cfg, or one scenario robot");
    runners[sub] = asymov::app::add_plan(*sub);
  }
  {
    CLI::App* sub = app.add_subcommand(
        "bench", "Reproducible benchmark tables: roadmap (vs OMPL PRM, RRTConnect)");
    runners[sub] = asymov::app::add_bench(*sub);
  }
  {
    CLI::App* sub = app.add_subcommand(
        "check", "Load and validate a scenario or an OMPL.app .cfg (--path: check a path)");
    runners[sub] = asymov::app::add_check(*sub);
  }
#ifdef ASYMOV_HAVE_UI
  {
    CLI::App* sub = app.add_subcommand(
        "render", "Headless screenshot (PNG) of a scenario, optionally at time t of a plan");
    runners[sub] = asymov::app::add_render(*sub);
  }
  {
    CLI::App* sub = app.add_subcommand("export-video", "Headless MP4 video of a plan");
    runners[sub] = asymov::app::add_export_video(*sub);
  }
  {
    CLI::App* sub = app.add_subcommand(
        "edit", "The editor (GLFW window); --headless: scripted on EGL, with a screenshot");
    runners[sub] = asymov::app::add_edit(*sub);
  }
#endif
  {
    CLI::App* sub = app.add_subcommand(
        "gen-pddl", "Generate the PDDL of a basic problem from a scenario's world + links goals");
    runners[sub] = asymov::app::add_gen_pddl(*sub);
  }
  asymov::app::check_numbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : static_cast<int>(ExitCode::Usage);
  }
  try {
    for (auto& [sub, run] : runners) {
      if (sub->parsed()) return run();
    }
    // No subcommand: the main job. With a display it is the editor on the bundled
    // forklifts-blocked scenario; headless it says what to run instead (README "The editor").
#ifdef ASYMOV_HAVE_UI
    return asymov::app::run_default_editor();
#else
    std::fputs(app.help().c_str(), stdout);
    return 0;
#endif
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "asymov: out of memory\n");
    return static_cast<int>(ExitCode::MemoryLimit);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "asymov: internal error: %s (please report it)\n", e.what());
    return static_cast<int>(ExitCode::Internal);
  }
}
