// OpenGL 3.3 core contexts the renderer draws in, chosen at run time (DESIGN.md "Rendering"):
// a GLFW window (the editor; hidden for screenshots when a display exists), or EGL headless —
// Mesa's surfaceless platform first, then an EGL device (NVIDIA), then the default display.
// Both draw into the renderer's offscreen framebuffer; a window then shows it.
//
// GL entry points come from libepoxy, which resolves them for whichever context is current.
#pragma once

#include <memory>
#include <optional>
#include <string>

struct GLFWwindow;

namespace asymov::ui {

enum class Backend { Auto, Glfw, Egl };

/// "auto" | "glfw" | "egl".
std::optional<Backend> parse_backend(const std::string& s);
const char* to_string(Backend b);

/// Whether an X11 or Wayland display is named in the environment (GLFW needs one).
bool display_available();

/// Auto -> Glfw when a display is available, else Egl.
Backend resolve(Backend b);

struct ContextOptions {
  int width = 1280, height = 720;  ///< window size (GLFW); EGL has no surface
  bool visible = false;            ///< GLFW: show the window (the editor) or keep it hidden
  std::string title = "aSyMov Studio";
  bool debug = false;
};

class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual Backend backend() const = 0;
  /// "EGL surfaceless (Mesa)", "EGL device", "GLFW window", ...
  virtual std::string description() const = 0;
  virtual void make_current() = 0;
  /// GLFW only; nullptr for EGL.
  virtual GLFWwindow* window() { return nullptr; }
  /// Shows the default framebuffer (GLFW); nothing for EGL.
  virtual void swap() {}
};

/// A current 3.3 core context of the backend (Auto resolved), or nullptr and `error` says why.
std::unique_ptr<GlContext> create_context(Backend b, const ContextOptions& opts,
                                          std::string& error);

/// GL_VENDOR, GL_RENDERER, GL_VERSION of the current context, as one line.
std::string gl_description();
/// GL_RENDERER of the current context.
std::string gl_renderer();
/// Whether the current context renders on the CPU (Mesa's llvmpipe, softpipe, swrast): there
/// multisampling costs about 2.5 times the frame (README "Rendering"), so videos and the editor
/// draw without it by default.
bool software_renderer();

}  // namespace asymov::ui
