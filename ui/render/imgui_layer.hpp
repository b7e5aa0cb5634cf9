// Dear ImGui (1.86) over either context: with a GLFW window it takes the window's input; headless
// (EGL) it gets a fixed display size and frame time, so screenshots and golden images can show
// the UI. ImGui's context is process-global state: this class is the one place that creates
// and destroys it (DESIGN.md "Determinism"), at most one at a time. No ini file is read or
// written (io.IniFilename = nullptr), so a UI frame is a pure function of what is drawn.
#pragma once

#include <string>
#include <utility>
#include <vector>

struct GLFWwindow;

namespace asymov::ui {

class ImGuiLayer {
 public:
  /// Needs a current GL 3.3 context; `window` is nullptr when headless.
  explicit ImGuiLayer(GLFWwindow* window = nullptr);
  ~ImGuiLayer();
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  /// Starts a frame of width x height pixels, `dt` seconds after the last.
  void begin_frame(int width, int height, float dt = 1.0f / 60.0f);
  /// Ends the frame and, with `draw`, renders it into the framebuffer bound now. A headless
  /// screenshot runs one frame without drawing first: auto-sized windows get their size in
  /// their first frame and are drawn from the second.
  void end_frame(bool draw = true);
};

/// A small translucent panel in the top-left corner: a title and (key, value) rows. What
/// `asymov render --ui` shows until the editor's panels exist (issue 7).
void status_panel(const std::string& title,
                  const std::vector<std::pair<std::string, std::string>>& rows);

}  // namespace asymov::ui
