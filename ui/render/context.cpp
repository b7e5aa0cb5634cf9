#include "render/context.hpp"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <cstring>
#include <vector>

namespace asymov::ui {

namespace {

const char* egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    default:
      return "EGL error";
  }
}

bool has_extension(const char* list, const char* ext) {
  if (!list) return false;
  const std::size_t n = std::strlen(ext);
  for (const char* p = list; (p = std::strstr(p, ext)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

class EglContext final : public GlContext {
 public:
  ~EglContext() override {
    if (display_ != EGL_NO_DISPLAY) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
      eglTerminate(display_);
    }
    eglReleaseThread();  // the thread's EGL state (glvnd / Mesa), else leaked at exit
  }
  Backend backend() const override { return Backend::Egl; }
  std::string description() const override { return description_; }
  void make_current() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
  }

  /// Tries one display; true with a current context.
  bool init(EGLDisplay d, const std::string& what, std::string& error) {
    EGLint major = 0, minor = 0;
    if (d == EGL_NO_DISPLAY || !eglInitialize(d, &major, &minor)) {
      error += what + ": eglInitialize failed (" + egl_error_name(eglGetError()) + "); ";
      return false;
    }
    display_ = d;
    if (!has_extension(eglQueryString(d, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
      error += what + ": no EGL_KHR_surfaceless_context; ";
      return false;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      error += what + ": no desktop OpenGL API; ";
      return false;
    }
    // No surface is drawn to (the renderer has its own framebuffers), but eglChooseConfig's
    // default surface type is a window, which surfaceless and device displays have none of.
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                     EGL_PBUFFER_BIT,
                                     EGL_RENDERABLE_TYPE,
                                     EGL_OPENGL_BIT,
                                     EGL_RED_SIZE,
                                     8,
                                     EGL_GREEN_SIZE,
                                     8,
                                     EGL_BLUE_SIZE,
                                     8,
                                     EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n = 0;
    if (!eglChooseConfig(d, config_attribs, &config, 1, &n) || n < 1) {
      error += what + ": no OpenGL-renderable EGL config; ";
      return false;
    }
    const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                  3,
                                  EGL_CONTEXT_MINOR_VERSION,
                                  3,
                                  EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                  EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                  EGL_NONE};
    context_ = eglCreateContext(d, config, EGL_NO_CONTEXT, ctx_attribs);
    if (context_ == EGL_NO_CONTEXT) {
      error += what + ": no OpenGL 3.3 core context (" + egl_error_name(eglGetError()) + "); ";
      return false;
    }
    if (!eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      error += what + ": eglMakeCurrent failed (" + egl_error_name(eglGetError()) + "); ";
      return false;
    }
    const char* vendor = eglQueryString(d, EGL_VENDOR);
    description_ = what + " (EGL " + std::to_string(major) + "." + std::to_string(minor) + ", " +
                   (vendor ? vendor : "?") + ")";
    return true;
  }

  void release() {
    if (display_ != EGL_NO_DISPLAY) {
      if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
      eglTerminate(display_);
    }
    display_ = EGL_NO_DISPLAY;
    context_ = EGL_NO_CONTEXT;
  }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  std::string description_;
};

std::unique_ptr<GlContext> create_egl(std::string& error) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto ctx = std::make_unique<EglContext>();
  std::string tried;
  if (has_extension(client, "EGL_MESA_platform_surfaceless")) {
    if (ctx->init(
            eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
            "EGL surfaceless", tried))
      return ctx;
    ctx->release();
  }
  if (has_extension(client, "EGL_EXT_platform_device") &&
      has_extension(client, "EGL_EXT_device_enumeration")) {
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (eglQueryDevicesEXT(16, devices, &count)) {
      for (EGLint i = 0; i < count; ++i) {
        if (ctx->init(eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr),
                      "EGL device " + std::to_string(i), tried))
          return ctx;
        ctx->release();
      }
    }
  }
  if (ctx->init(eglGetDisplay(EGL_DEFAULT_DISPLAY), "EGL default display", tried)) return ctx;
  error = "no headless OpenGL 3.3 context: " + tried +
          "(install Mesa's EGL: libegl1 libegl-mesa0 libgl1-mesa-dri)";
  return nullptr;
}

class GlfwContext final : public GlContext {
 public:
  ~GlfwContext() override {
    if (window_) glfwDestroyWindow(window_);
    glfwTerminate();
  }
  Backend backend() const override { return Backend::Glfw; }
  std::string description() const override {
    int major = 0, minor = 0, rev = 0;
    glfwGetVersion(&major, &minor, &rev);
    return "GLFW " + std::to_string(major) + "." + std::to_string(minor) + "." +
           std::to_string(rev) + (visible_ ? " window" : " hidden window");
  }
  void make_current() override { glfwMakeContextCurrent(window_); }
  GLFWwindow* window() override { return window_; }
  void swap() override { glfwSwapBuffers(window_); }

  bool init(const ContextOptions& o, std::string& error) {
    if (!glfwInit()) {
      const char* why = nullptr;
      glfwGetError(&why);
      error = std::string("glfwInit failed: ") + (why ? why : "no display?") +
              " (use --backend egl for headless rendering)";
      return false;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    // Not forward-compatible: Mesa and NVIDIA then keep wide lines (overlays) in the core profile.
    glfwWindowHint(GLFW_VISIBLE, o.visible ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_SAMPLES, 0);  // the renderer multisamples its own framebuffer
    visible_ = o.visible;
    window_ = glfwCreateWindow(o.width, o.height, o.title.c_str(), nullptr, nullptr);
    if (!window_) {
      const char* why = nullptr;
      glfwGetError(&why);
      error = std::string("cannot open an OpenGL 3.3 core window: ") + (why ? why : "?");
      return false;
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(1);
    return true;
  }

 private:
  GLFWwindow* window_ = nullptr;
  bool visible_ = false;
};

}  // namespace

std::optional<Backend> parse_backend(const std::string& s) {
  if (s == "auto") return Backend::Auto;
  if (s == "glfw") return Backend::Glfw;
  if (s == "egl") return Backend::Egl;
  return std::nullopt;
}

const char* to_string(Backend b) {
  switch (b) {
    case Backend::Auto:
      return "auto";
    case Backend::Glfw:
      return "glfw";
    case Backend::Egl:
      return "egl";
  }
  return "?";
}

bool display_available() {
  for (const char* v : {"DISPLAY", "WAYLAND_DISPLAY"}) {
    const char* s = std::getenv(v);
    if (s && *s) return true;
  }
  return false;
}

Backend resolve(Backend b) {
  if (b != Backend::Auto) return b;
  return display_available() ? Backend::Glfw : Backend::Egl;
}

std::unique_ptr<GlContext> create_context(Backend b, const ContextOptions& opts,
                                          std::string& error) {
  b = resolve(b);
  if (b == Backend::Egl) return create_egl(error);
  auto ctx = std::make_unique<GlfwContext>();
  if (!ctx->init(opts, error)) return nullptr;
  return ctx;
}

std::string gl_renderer() {
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return r ? r : "";
}

bool software_renderer() {
  const std::string r = gl_renderer();
  for (const char* s : {"llvmpipe", "softpipe", "swrast", "Software Rasterizer"})
    if (r.find(s) != std::string::npos) return true;
  return false;
}

std::string gl_description() {
  const auto str = [](GLenum e) {
    const auto* s = reinterpret_cast<const char*>(glGetString(e));
    return std::string(s ? s : "?");
  };
  return str(GL_VENDOR) + " / " + str(GL_RENDERER) + " / " + str(GL_VERSION);
}

}  // namespace asymov::ui
