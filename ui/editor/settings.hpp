// The editor's persisted layout and settings: $XDG_CONFIG_HOME/asymov-studio/settings.json (or
// ~/.config/asymov-studio/settings.json), JSON, written atomically (temporary file + rename).
// Never read or written in --headless script mode: screenshots and golden images must not
// depend on a user's settings.
#pragma once

#include <string>
#include <vector>

namespace asymov::ui {

struct Settings {
  // Layout, in unscaled pixels (multiplied by the window's content scale).
  float left_width = 250, right_width = 340, bottom_height = 210;
  float tree_fraction = 0.45f;  ///< of the right column given to the search tree
  bool show_left = true, show_right = true, show_bottom = true;
  bool show_tree = true, show_inspector = true;
  std::vector<std::string> recent;  ///< newest first, at most 10
  // The camera of the last scenario, restored when it is opened again.
  std::string camera_scenario;
  float camera_eye[3] = {0, 0, 0}, camera_target[3] = {0, 0, 0};
  float camera_fov = 45;
  bool camera_saved = false;
  int step_n = 10;
  float timeline_speed = 1;
  bool timeline_loop = false;
  bool roadmaps_shown = true;
};

/// The settings file's path ("" when neither XDG_CONFIG_HOME nor HOME is set).
std::string settings_path();
/// Reads `path`; missing or unreadable files give the defaults (and `error` says why, if the
/// file existed but could not be parsed).
Settings load_settings(const std::string& path, std::string& error);
/// Writes `path` atomically, creating its folder.
bool save_settings(const std::string& path, const Settings& s, std::string& error);
/// Adds `file` at the front of the recent list (no duplicates, at most 10).
void add_recent(Settings& s, const std::string& file);

}  // namespace asymov::ui
