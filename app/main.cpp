// `asymov`: the program of aSyMov Studio. Subcommands are the contract (DESIGN.md "Faces");
// exit codes follow common/diagnostic.hpp. This file is the main() of each of its three
// binaries (face.hpp), built with ASYMOV_FACE = 0 (asymov), 1 (asymov-geometry) or 2
// (asymov-ui): each registers every command, runs those of its face and below, and hands the
// others on to their face's binary before parsing.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <sstream>
#include <string>
#include <string_view>

#include "commands.hpp"
#include "common/diagnostic.hpp"
#include "face.hpp"
#include "git_version.hpp"  // ASYMOV_GIT_COMMIT, generated at build time (cmake/git_version.cmake)

#ifndef ASYMOV_VERSION
#define ASYMOV_VERSION "0.0.0"
#endif
#ifndef ASYMOV_FACE
#error "ASYMOV_FACE: 0 (asymov), 1 (asymov-geometry) or 2 (asymov-ui); app/CMakeLists.txt"
#endif

// A command's registration where this binary runs it, nullptr where it hands the command on.
#if ASYMOV_FACE >= 1
#define ASYMOV_IN_GEOMETRY(add) &(add)
#else
#define ASYMOV_IN_GEOMETRY(add) nullptr
#endif
#if ASYMOV_FACE >= 2
#define ASYMOV_IN_UI(add) &(add)
#else
#define ASYMOV_IN_UI(add) nullptr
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

namespace {

constexpr Face kFace = static_cast<Face>(ASYMOV_FACE);

struct Command {
  const char* name;
  const char* description;
  Face face;                     ///< the binary that runs it
  Runner (*add)(CLI::App& app);  ///< its options and runner; nullptr below its face
};

/// Every command, in the order of `asymov --help`.
const Command kCommands[] = {
    {"pddl-plan", "Plan a PDDL 2.1 domain + problem (symbolic only)", Face::Pddl, &add_pddl_plan},
    {"validate", "Validate a plan against a PDDL domain + problem", Face::Pddl, &add_validate},
    {"plan", "Motion planning with a roadmap: an OMPL.app .cfg, or one scenario robot",
     Face::Geometry, ASYMOV_IN_GEOMETRY(add_plan)},
    {"bench", "Reproducible benchmark tables: roadmap (vs OMPL PRM, RRTConnect)", Face::Geometry,
     ASYMOV_IN_GEOMETRY(add_bench)},
    {"check", "Load and validate a scenario or an OMPL.app .cfg (--path: check a path)",
     Face::Geometry, ASYMOV_IN_GEOMETRY(add_check)},
#ifdef ASYMOV_HAVE_UI
    {"render", "Headless screenshot (PNG) of a scenario, optionally at time t of a plan", Face::Ui,
     ASYMOV_IN_UI(add_render)},
    {"export-video", "Headless MP4 video of a plan", Face::Ui, ASYMOV_IN_UI(add_export_video)},
    {"edit", "The editor (GLFW window); --headless: scripted on EGL, with a screenshot", Face::Ui,
     ASYMOV_IN_UI(add_edit)},
#endif
    {"gen-pddl", "Generate the PDDL of a basic problem from a scenario's world + links goals",
     Face::Geometry, ASYMOV_IN_GEOMETRY(add_gen_pddl)},
};

/// The command the command line names: its first argument that is not an option (the top level
/// has flags only), if that is a command's name.
const Command* named_command(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] == '-') continue;
    for (const Command& c : kCommands)
      if (std::string_view(argv[i]) == c.name) return &c;
    return nullptr;
  }
  return nullptr;
}

}  // namespace

// What this binary hands on after parsing (commands.hpp).
#if ASYMOV_FACE == 0
int validate_hybrid(const ValidateArgs&) {
  return run_in_face(Face::Geometry, "validate SCENARIO PLAN.json");
}
#endif
#if ASYMOV_FACE == 1 && defined(ASYMOV_HAVE_UI)
int run_bench_render() {
  return run_in_face(Face::Ui, "bench render");
}
#endif

}  // namespace asymov::app

int main(int argc, char** argv) {
  using asymov::ExitCode;
  using asymov::app::Face;
  if (const asymov::app::Command* c = asymov::app::named_command(argc, argv);
      c != nullptr && c->face > asymov::app::kFace)
    return asymov::app::run_in_face(c->face, c->name);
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
  for (const asymov::app::Command& c : asymov::app::kCommands) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    if (c.add != nullptr) runners[sub] = c.add(*sub);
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
#if defined(ASYMOV_HAVE_UI) && ASYMOV_FACE == 2
    return asymov::app::run_default_editor();
#elif defined(ASYMOV_HAVE_UI)
    return asymov::app::run_in_face(Face::Ui, "the editor");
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
