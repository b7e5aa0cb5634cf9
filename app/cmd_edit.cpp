// `asymov edit [SCENARIO]`: the editor (ui/editor/editor.hpp). With --headless it runs on EGL
// without a window, executes a `;`-separated script (--do) and writes a screenshot of the whole
// window (--screenshot), for tests, golden images and demos. And `asymov` without a
// subcommand: the editor on the bundled scenario when a display is available.
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "common/diagnostic.hpp"
#include "editor/editor.hpp"
#include "editor/script.hpp"
#include "paths.hpp"
#include "render/context.hpp"

namespace asymov::app {

namespace {

struct EditArgs {
  std::string scenario, size = "1280x720", script, screenshot, trace, settings;
  bool headless = false;
  std::uint64_t seed = 0;
  bool seed_given = false;
  double load_timeout = 120;
  int measure_frames = 0;
};

bool parse_size(const std::string& s, int& w, int& h) {
  char x = 0;
  std::istringstream in(s);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || !in.eof()) return false;
  return w >= 64 && h >= 64 && w <= 8192 && h <= 8192;
}

int run_edit(const EditArgs& a) {
  ui::EditorOptions o;
  if (!parse_size(a.size, o.width, o.height)) {
    std::fprintf(stderr, "asymov edit: --size: '%s' is not WIDTHxHEIGHT (64 to 8192 each)\n",
                 a.size.c_str());
    return static_cast<int>(ExitCode::Usage);
  }
  if (!a.headless && !a.screenshot.empty()) {
    std::fprintf(stderr, "asymov edit: --screenshot needs --headless\n");
    return static_cast<int>(ExitCode::Usage);
  }
  o.scenario = a.scenario;
  o.headless = a.headless;
  o.script = a.script;
  o.screenshot = a.screenshot;
  o.trace = a.trace;
  o.settings_file = a.settings;
  o.load_timeout_s = a.load_timeout;
  o.measure_frames = a.measure_frames;
  if (a.seed_given) o.seed = a.seed;
  return ui::run_editor(o);
}

}  // namespace

Runner add_edit(CLI::App& app) {
  auto a = std::make_shared<EditArgs>();
  app.add_option("scenario", a->scenario, "Scenario YAML to open");
  app.add_flag("--headless", a->headless,
               "No window: EGL, run the --do script, write the --screenshot");
  app.add_option("--size", a->size, "Window size WIDTHxHEIGHT")->capture_default_str();
  app.add_option(
      "--do", a->script,
      std::string("Script: ';'-separated commands, run once the scenario is loaded (in the "
                  "window, which then stays open unless the script ends with quit):\n") +
          ui::script_reference());
  app.add_option("--screenshot", a->screenshot,
                 "PNG of the whole window (3D view and UI) after the script (--headless)");
  app.add_option("--seed", a->seed, "Planner seed (instead of the scenario's)")
      ->each([a](const std::string&) { a->seed_given = true; });
  app.add_option("--trace", a->trace,
                 "Replay a recorded search (asymov plan --trace FILE) instead of planning");
  app.add_option("--settings", a->settings,
                 "Settings file of the window mode (default: "
                 "$XDG_CONFIG_HOME/asymov-studio/settings.json); never used headless");
  app.add_option("--load-timeout", a->load_timeout, "Seconds a script waits for a load")
      ->capture_default_str();
  app.add_option("--measure-frames", a->measure_frames,
                 "Window mode: run the search, draw N frames, print their times (to buffer "
                 "swap), quit");
  app.footer(
      "Exit codes: 0 done; 20 a script's run timed out; 24 no display (and no --headless);\n"
      "30 a script command could not run, or the scenario did not load (the screenshot,\n"
      "showing the errors, is still written); 32 a file could not be written; 35 bad command\n"
      "line or unknown script command; 40 internal error.");
  return [a] { return run_edit(*a); };
}

int run_default_editor() {
  const std::string root = project_root();
  const std::string sc =
      root.empty() ? std::string() : root + "/assets/scenarios/forklifts-blocked/scenario.yaml";
  if (!ui::display_available()) {
    std::printf(
        "asymov: no display, so the editor window does not open. Headless, try:\n"
        "  asymov plan %s               # plan the paper's problem 1\n"
        "  asymov export-video %s -o out.mp4\n"
        "  asymov edit %s --headless --do \"run-steps 40; select-state 5\" --screenshot "
        "editor.png\n"
        "  asymov --help                                 # every subcommand\n",
        sc.empty() ? "SCENARIO" : sc.c_str(), sc.empty() ? "SCENARIO" : sc.c_str(),
        sc.empty() ? "SCENARIO" : sc.c_str());
    return 0;
  }
  ui::EditorOptions o;
  o.scenario = sc;
  return ui::run_editor(o);
}

}  // namespace asymov::app
