#include "editor/settings.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/atomic_write.hpp"
#include "common/text_limits.hpp"

namespace asymov::ui {

std::string settings_path() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  if (xdg && *xdg) return std::string(xdg) + "/asymov-studio/settings.json";
  const char* home = std::getenv("HOME");
  if (home && *home) return std::string(home) + "/.config/asymov-studio/settings.json";
  return {};
}

namespace {
template <class T>
void get(const nlohmann::json& j, const char* key, T& v) {
  if (auto it = j.find(key); it != j.end() && !it->is_null()) {
    try {
      v = it->get<T>();
    } catch (const nlohmann::json::exception&) {  // wrong type: keep the default
    }
  }
}
}  // namespace

Settings load_settings(const std::string& path, std::string& error) {
  Settings s;
  if (path.empty()) return s;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return s;
  // At most 1 MiB (README "Limits"): the file is ours, a few hundred bytes.
  Diagnostic d;
  const auto text = read_text_limited(path, 1u << 20, d);
  if (!text) {
    error = d.str() + "; using the default settings";
    return s;
  }
  nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    error = path + ": not a JSON object; using the default settings";
    return s;
  }
  get(j, "left_width", s.left_width);
  get(j, "right_width", s.right_width);
  get(j, "bottom_height", s.bottom_height);
  get(j, "tree_fraction", s.tree_fraction);
  get(j, "show_left", s.show_left);
  get(j, "show_right", s.show_right);
  get(j, "show_bottom", s.show_bottom);
  get(j, "show_tree", s.show_tree);
  get(j, "show_inspector", s.show_inspector);
  get(j, "recent", s.recent);
  get(j, "step_n", s.step_n);
  get(j, "timeline_speed", s.timeline_speed);
  get(j, "timeline_loop", s.timeline_loop);
  get(j, "roadmaps_shown", s.roadmaps_shown);
  if (auto c = j.find("camera"); c != j.end() && c->is_object()) {
    std::vector<float> eye, target;
    get(*c, "scenario", s.camera_scenario);
    get(*c, "eye", eye);
    get(*c, "target", target);
    get(*c, "fov", s.camera_fov);
    const auto sane = [](const std::vector<float>& v) {
      return v.size() == 3 && std::all_of(v.begin(), v.end(), [](float x) {
               return std::isfinite(x) && std::abs(x) <= 1e6f;
             });
    };
    if (sane(eye) && sane(target) && eye != target) {
      std::copy(eye.begin(), eye.end(), s.camera_eye);
      std::copy(target.begin(), target.end(), s.camera_target);
      s.camera_saved = true;
    }
  }
  // Sane ranges: a hand-edited file must not make the layout unusable.
  s.left_width = std::clamp(s.left_width, 120.0f, 2000.0f);
  s.right_width = std::clamp(s.right_width, 120.0f, 2000.0f);
  s.bottom_height = std::clamp(s.bottom_height, 80.0f, 2000.0f);
  s.tree_fraction = std::clamp(s.tree_fraction, 0.1f, 0.9f);
  s.step_n = std::clamp(s.step_n, 1, 100000);
  s.timeline_speed = std::clamp(s.timeline_speed, 0.25f, 8.0f);
  s.camera_fov = std::isfinite(s.camera_fov) ? std::clamp(s.camera_fov, 1.0f, 179.0f) : 45.0f;
  s.recent.erase(std::remove_if(s.recent.begin(), s.recent.end(),
                                [](const std::string& r) { return r.empty() || r.size() > 4096; }),
                 s.recent.end());
  if (s.recent.size() > 10) s.recent.resize(10);
  return s;
}

bool save_settings(const std::string& path, const Settings& s, std::string& error) {
  if (path.empty()) {
    error = "no settings folder (neither XDG_CONFIG_HOME nor HOME is set)";
    return false;
  }
  nlohmann::json j;
  j["schema"] = "asymov-studio-settings/1";
  j["left_width"] = s.left_width;
  j["right_width"] = s.right_width;
  j["bottom_height"] = s.bottom_height;
  j["tree_fraction"] = s.tree_fraction;
  j["show_left"] = s.show_left;
  j["show_right"] = s.show_right;
  j["show_bottom"] = s.show_bottom;
  j["show_tree"] = s.show_tree;
  j["show_inspector"] = s.show_inspector;
  j["recent"] = s.recent;
  j["step_n"] = s.step_n;
  j["timeline_speed"] = s.timeline_speed;
  j["timeline_loop"] = s.timeline_loop;
  j["roadmaps_shown"] = s.roadmaps_shown;
  if (s.camera_saved)
    j["camera"] = {{"scenario", s.camera_scenario},
                   {"eye", {s.camera_eye[0], s.camera_eye[1], s.camera_eye[2]}},
                   {"target", {s.camera_target[0], s.camera_target[1], s.camera_target[2]}},
                   {"fov", s.camera_fov}};
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  return write_file_atomic(path, j.dump(2) + "\n", error);
}

void add_recent(Settings& s, const std::string& file) {
  std::error_code ec;
  std::string abs = std::filesystem::absolute(file, ec).lexically_normal().string();
  if (ec) abs = file;
  s.recent.erase(std::remove(s.recent.begin(), s.recent.end(), abs), s.recent.end());
  s.recent.insert(s.recent.begin(), abs);
  if (s.recent.size() > 10) s.recent.resize(10);
}

}  // namespace asymov::ui
