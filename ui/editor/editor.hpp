// The editor application (issue 7): `asymov edit`. One window (GLFW + Dear ImGui 1.86) around
// the 3D viewport, with the planner in a worker thread (session/session.hpp) and the search
// panels (search_panels.hpp); or the same editor headless on EGL, driven by a script, for
// screenshots, demos and golden images (README "The editor").
//
// Layout (no docking in ImGui 1.86: one host window split by draggable splitters):
//   menu bar | left column: scenario files, outliner (+ the selected body's editor), roadmaps |
//   centre: tabs — 3D viewport, load errors, text files | right column: search tree over the
//   inspector | bottom: planner controls over tabs — timeline, log, plots | status bar.
//
// Threads: the frame loop only calls PlannerSession::snapshot() and send(); it never waits for
// the planner (wait_idle is for scripts only). The scene of the shown world is rebuilt only
// when what is shown changes (state, time, edits, selection, a new publication with overlays).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace asymov::ui {

/// Exit codes of `asymov edit` beyond the common table (README "Exit codes").
inline constexpr int kExitNoDisplay = 24;  ///< no display and no --headless

struct EditorOptions {
  std::string scenario;               ///< loaded at start ("" : start empty)
  bool headless = false;              ///< EGL, no window: run `script`, write `screenshot`
  int width = 1280, height = 720;     ///< window (or headless image) size
  std::string script;                 ///< `;`-separated commands (script.hpp)
  std::string screenshot;             ///< PNG of the whole window after the script
  std::optional<std::uint64_t> seed;  ///< overrides the scenario's planner seed
  std::string trace;                  ///< an asymov-trace/1 file to replay instead of planning
  double load_timeout_s = 120;        ///< scripts: waiting for a load
  /// Window mode only: where layout and settings persist ("" : settings_path()).
  std::string settings_file;
  /// Window mode: > 0 runs the search flat out once loaded, draws this many frames, prints the
  /// frame times (each from the start of a frame to the return of its buffer swap) and quits.
  /// No settings are read or written then.
  int measure_frames = 0;
};

/// Runs the editor; returns the process exit code. Headless: the script's commands, then a few
/// frames, then the screenshot. Window: until the user quits.
int run_editor(const EditorOptions& options);

}  // namespace asymov::ui
