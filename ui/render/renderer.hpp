// The OpenGL 3.3 core renderer of a scene::Scene (DESIGN.md "Rendering"). One code path for
// the editor window, screenshots, videos and golden images: it always draws into its own
// multisampled offscreen framebuffer, resolves it into a single-sampled texture, and then the
// caller reads that back (headless) or blits it to the window.
//
// A frame: the opaque bodies (unit primitives and meshes, instanced, one draw per shape), their
// planar shadows marked in the stencil, the ground with its grid (lit, or shadowed where
// marked), the translucent bodies back to front (ghosts, glass), line and point overlays, the
// always-on-top lines, and labels; then the multisampled image is resolved. Everything is
// sized for llvmpipe on two cores (README "Rendering"): no texture lookup in any full-screen
// pass, no blending unless a colour is translucent. The header has no GL type: the state lives
// behind a pimpl.
//
// Needs a current GL context (context.hpp) for its whole life; not thread-safe.
#pragma once

#include <memory>
#include <string>

#include "render/camera.hpp"
#include "render/image.hpp"
#include "scene/scene.hpp"

namespace asymov::ui {

struct RenderOptions {
  int samples = 4;      ///< MSAA samples (clamped to what the driver offers; 1 = off)
  bool shadows = true;  ///< planar shadows of the bodies on the ground (key light)
  bool grid = true;     ///< ground grid lines
  bool labels = true;   ///< draw the scene's labels
  scene::Color background{0.84f, 0.86f, 0.89f, 1};  ///< sRGB
};

struct FrameStats {
  int bodies = 0;
  int draw_calls = 0;
  long long triangles = 0;
  long long line_vertices = 0;
  long long points = 0;
};

class Renderer {
 public:
  /// Compiles the embedded shaders; throws std::runtime_error (with the GLSL log) on failure.
  explicit Renderer(const RenderOptions& opts = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  const RenderOptions& options() const;
  void set_options(const RenderOptions& opts);

  /// Draws `s` seen from `v` at width x height (the offscreen target follows the size) and
  /// resolves it. Returns with the resolved framebuffer bound for drawing, so an ImGui frame
  /// may be drawn over it.
  void render(const scene::Scene& s, const View& v, int width, int height);

  /// Binds the resolved framebuffer for drawing (after render()).
  void bind_resolved() const;
  /// Copies the resolved image to framebuffer `fbo` (0: the window's), scaled to its size.
  void blit_to(unsigned fbo, int width, int height) const;
  /// Reads the resolved image, top row first.
  void read(Image& out) const;
  /// Waits until the GPU has finished every command (glFinish): for timing.
  void finish() const;
  /// The resolved colour texture (GL name), e.g. for an ImGui image.
  unsigned resolved_texture() const;

  const FrameStats& stats() const;
  /// MSAA samples actually used.
  int samples() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace asymov::ui
