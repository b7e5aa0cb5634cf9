#include "render/renderer.hpp"

#include <epoxy/gl.h>
#include <stb_easy_font.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "shaders.hpp"

namespace asymov::ui {

namespace {

constexpr float kPi = 3.14159265358979f;

// ------------------------------------------------------------------------------ programs

GLuint compile_stage(GLenum type, const std::string& text, const char* name) {
  const GLuint s = glCreateShader(type);
  const char* src = text.c_str();
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw std::runtime_error(std::string("shader ") + name + " does not compile: " + log);
  }
  return s;
}

std::string shader_text(const char* name, bool with_common, const char* defines = "") {
  const char* body = shaders::source(name);
  if (!body) throw std::runtime_error(std::string("shader ") + name + " is not embedded");
  std::string s = "#version 330 core\n";
  s += defines;
  if (with_common) s += shaders::source("common.glsl");
  s += "#line 1\n";
  s += body;
  return s;
}

class Program {
 public:
  Program() = default;
  Program(const char* vert, const char* frag, bool lit, const char* frag_defines = "") {
    const GLuint v = compile_stage(GL_VERTEX_SHADER, shader_text(vert, false), vert);
    const GLuint f = compile_stage(GL_FRAGMENT_SHADER, shader_text(frag, lit, frag_defines), frag);
    id_ = glCreateProgram();
    glAttachShader(id_, v);
    glAttachShader(id_, f);
    glLinkProgram(id_);
    glDeleteShader(v);
    glDeleteShader(f);
    GLint ok = 0;
    glGetProgramiv(id_, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[4096];
      glGetProgramInfoLog(id_, sizeof log, nullptr, log);
      throw std::runtime_error(std::string("shaders ") + vert + " + " + frag +
                               " do not link: " + log);
    }
  }
  void use() const { glUseProgram(id_); }
  GLint loc(const char* name) {
    auto it = locations_.find(name);
    if (it != locations_.end()) return it->second;
    const GLint l = glGetUniformLocation(id_, name);
    locations_.emplace(name, l);
    return l;
  }
  void set(const char* n, const Eigen::Matrix4f& m) {
    glUniformMatrix4fv(loc(n), 1, GL_FALSE, m.data());
  }
  void set(const char* n, const Eigen::Vector3f& v) { glUniform3f(loc(n), v.x(), v.y(), v.z()); }
  void set(const char* n, const Eigen::Vector2f& v) { glUniform2f(loc(n), v.x(), v.y()); }
  void set(const char* n, const Eigen::Vector4f& v) {
    glUniform4f(loc(n), v.x(), v.y(), v.z(), v.w());
  }
  void set(const char* n, float f) { glUniform1f(loc(n), f); }
  void set_int(const char* n, int i) { glUniform1i(loc(n), i); }
  GLuint id() const { return id_; }

 private:
  GLuint id_ = 0;
  std::map<std::string, GLint> locations_;
};

// ------------------------------------------------------------------------------ geometry

struct Vertex {
  float p[3];
  float n[3];
};

/// A shape's vertex data on the GPU: indexed (unit primitives) or a triangle soup (meshes).
struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei count = 0;  ///< indices (indexed) or vertices
  bool indexed = false;
  bool two_sided = false;  ///< meshes: winding unknown, drawn without culling
  long long triangles = 0;
};

void add_quad(std::vector<Vertex>& v, std::vector<std::uint32_t>& idx, const Eigen::Vector3f& c,
              const Eigen::Vector3f& du, const Eigen::Vector3f& dv) {
  const Eigen::Vector3f n = du.cross(dv).normalized();
  const auto base = static_cast<std::uint32_t>(v.size());
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3f p = c + ((i & 1) ? 0.5f : -0.5f) * du + ((i & 2) ? 0.5f : -0.5f) * dv;
    v.push_back({{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}});
  }
  for (std::uint32_t k : {0u, 1u, 3u, 0u, 3u, 2u}) idx.push_back(base + k);
}

void unit_box(std::vector<Vertex>& v, std::vector<std::uint32_t>& idx) {
  const Eigen::Vector3f x = Eigen::Vector3f::UnitX(), y = Eigen::Vector3f::UnitY(),
                        z = Eigen::Vector3f::UnitZ();
  add_quad(v, idx, 0.5f * x, y, z);
  add_quad(v, idx, -0.5f * x, z, y);
  add_quad(v, idx, 0.5f * y, z, x);
  add_quad(v, idx, -0.5f * y, x, z);
  add_quad(v, idx, 0.5f * z, x, y);
  add_quad(v, idx, -0.5f * z, y, x);
}

void unit_cylinder(std::vector<Vertex>& v, std::vector<std::uint32_t>& idx, int segments) {
  // Sides, smooth.
  for (int i = 0; i <= segments; ++i) {
    const float a = 2 * kPi * static_cast<float>(i) / static_cast<float>(segments);
    const float c = std::cos(a), s = std::sin(a);
    v.push_back({{c, s, -0.5f}, {c, s, 0}});
    v.push_back({{c, s, 0.5f}, {c, s, 0}});
  }
  for (int i = 0; i < segments; ++i) {
    const auto b = static_cast<std::uint32_t>(2 * i);
    for (std::uint32_t k : {0u, 2u, 3u, 0u, 3u, 1u}) idx.push_back(b + k);
  }
  // Caps, flat.
  for (float z : {-0.5f, 0.5f}) {
    const auto centre = static_cast<std::uint32_t>(v.size());
    v.push_back({{0, 0, z}, {0, 0, z > 0 ? 1.0f : -1.0f}});
    for (int i = 0; i <= segments; ++i) {
      const float a = 2 * kPi * static_cast<float>(i) / static_cast<float>(segments);
      v.push_back({{std::cos(a), std::sin(a), z}, {0, 0, z > 0 ? 1.0f : -1.0f}});
    }
    for (int i = 0; i < segments; ++i) {
      const auto a = centre + 1 + static_cast<std::uint32_t>(i);
      if (z > 0) {
        idx.insert(idx.end(), {centre, a, a + 1});
      } else {
        idx.insert(idx.end(), {centre, a + 1, a});
      }
    }
  }
}

void unit_sphere(std::vector<Vertex>& v, std::vector<std::uint32_t>& idx, int slices, int stacks) {
  for (int j = 0; j <= stacks; ++j) {
    const float phi = kPi * static_cast<float>(j) / static_cast<float>(stacks) - kPi / 2;
    for (int i = 0; i <= slices; ++i) {
      const float th = 2 * kPi * static_cast<float>(i) / static_cast<float>(slices);
      const Eigen::Vector3f p(std::cos(phi) * std::cos(th), std::cos(phi) * std::sin(th),
                              std::sin(phi));
      v.push_back({{p.x(), p.y(), p.z()}, {p.x(), p.y(), p.z()}});
    }
  }
  const auto row = static_cast<std::uint32_t>(slices + 1);
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const auto a = static_cast<std::uint32_t>(j) * row + static_cast<std::uint32_t>(i);
      idx.insert(idx.end(), {a, a + 1, a + row + 1, a, a + row + 1, a + row});
    }
}

constexpr int kInstanceFloats = 26;  // model rows 12, normal matrix 9, colour 4, flags 1

GpuMesh upload(const std::vector<Vertex>& v, const std::vector<std::uint32_t>* idx) {
  GpuMesh m;
  glGenVertexArrays(1, &m.vao);
  glBindVertexArray(m.vao);
  glGenBuffers(1, &m.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(Vertex)), v.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<const void*>(offsetof(Vertex, n)));
  for (GLuint a = 2; a <= 9; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribDivisor(a, 1);
  }
  if (idx) {
    glGenBuffers(1, &m.ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(idx->size() * sizeof(std::uint32_t)), idx->data(),
                 GL_STATIC_DRAW);
    m.count = static_cast<GLsizei>(idx->size());
    m.indexed = true;
    m.triangles = static_cast<long long>(idx->size() / 3);
  } else {
    m.count = static_cast<GLsizei>(v.size());
    m.triangles = static_cast<long long>(v.size() / 3);
  }
  glBindVertexArray(0);
  return m;
}

void destroy(GpuMesh& m) {
  if (m.ebo) glDeleteBuffers(1, &m.ebo);
  if (m.vbo) glDeleteBuffers(1, &m.vbo);
  if (m.vao) glDeleteVertexArrays(1, &m.vao);
  m = {};
}

/// The instance attributes of one body.
void pack_instance(const scene::Body& b, const scene::Color& c, float* out) {
  const Eigen::Matrix4f& m = b.transform.matrix();
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 4; ++k) out[r * 4 + k] = m(r, k);
  const Eigen::Matrix3f lin = b.transform.linear();
  Eigen::Matrix3f nm = lin.inverse().transpose();
  if (!nm.allFinite()) nm = Eigen::Matrix3f::Identity();
  for (int col = 0; col < 3; ++col)
    for (int r = 0; r < 3; ++r) out[12 + col * 3 + r] = nm(r, col);
  out[21] = c.r, out[22] = c.g, out[23] = c.b, out[24] = c.a;
  out[25] = static_cast<float>(b.flags);
}

/// A framebuffer: colour + depth/stencil renderbuffers, multisampled (the target drawn into), or
/// a colour texture (the resolved image), with a depth/stencil renderbuffer too when drawn into
/// directly (no multisampling: no resolve blit, which costs llvmpipe a full-screen pass).
struct Target {
  GLuint fbo = 0, color = 0, depth = 0;
  int width = 0, height = 0, samples = 0;
  bool texture = false;
};

void destroy(Target& t) {
  if (t.fbo) glDeleteFramebuffers(1, &t.fbo);
  if (t.texture) {
    if (t.color) glDeleteTextures(1, &t.color);
  } else if (t.color) {
    glDeleteRenderbuffers(1, &t.color);
  }
  if (t.depth) glDeleteRenderbuffers(1, &t.depth);
  t = {};
}

Target make_target(int w, int h, int samples, bool texture, bool depth) {
  Target t;
  t.width = w;
  t.height = h;
  t.samples = samples;
  t.texture = texture;
  glGenFramebuffers(1, &t.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
  if (texture) {
    glGenTextures(1, &t.color);
    glBindTexture(GL_TEXTURE_2D, t.color);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.color, 0);
  } else {
    glGenRenderbuffers(1, &t.color);
    glBindRenderbuffer(GL_RENDERBUFFER, t.color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.color);
  }
  if (depth) {
    glGenRenderbuffers(1, &t.depth);
    glBindRenderbuffer(GL_RENDERBUFFER, t.depth);
    if (texture) {
      glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, w, h);
    } else {
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, w, h);
    }
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                              t.depth);
  }
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("offscreen framebuffer " + std::to_string(w) + "x" +
                             std::to_string(h) + " (" + std::to_string(samples) +
                             " samples) is incomplete");
  return t;
}

/// Projects along `l` (towards the light, l.z > 0) onto the plane z = h.
Eigen::Matrix4f flatten(const Eigen::Vector3f& l, float h) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m(0, 2) = -l.x() / l.z();
  m(0, 3) = l.x() / l.z() * h;
  m(1, 2) = -l.y() / l.z();
  m(1, 3) = l.y() / l.z() * h;
  m(2, 2) = 0;
  m(2, 3) = h;
  return m;
}

bool any_translucent(const std::vector<scene::Rgba8>& c) {
  for (const auto& x : c)
    if (x.a < 255) return true;
  return false;
}

/// Display colour -> the shaders' linear colour (gamma 2, shaders/common.glsl).
Eigen::Vector3f linear(const scene::Color& c) {
  return {c.r * c.r, c.g * c.g, c.b * c.b};
}

}  // namespace

// ---------------------------------------------------------------------------------- Impl

struct Renderer::Impl {
  RenderOptions opts;
  FrameStats stats;
  int max_samples = 1;
  float line_width_max = 1;
  Program body, shadow, ground, lines, points, text;
  GpuMesh box, cylinder, sphere;
  std::unordered_map<std::uint64_t, GpuMesh> meshes;  // by MeshData::id
  std::unordered_map<std::uint64_t, std::weak_ptr<const scene::MeshData>> mesh_owners;
  GLuint instance_vbo = 0;
  GLuint ground_vao = 0, ground_vbo = 0;
  GLuint overlay_vao = 0, overlay_vbo = 0, overlay_ebo = 0;
  GLuint text_vao = 0, text_vbo = 0;
  Target msaa, resolved;  // msaa unused (fbo 0) when drawing straight into resolved
  // The floor texture: on-floor overlays drawn once per change (key: a hash of their data).
  GLuint floor_fbo = 0, floor_tex = 0;
  int floor_size = 0;
  std::uint64_t floor_key = 0;
  Eigen::Vector4f floor_rect = Eigen::Vector4f::Zero();
  bool floor_on = false;
  // Per-frame scratch, kept to avoid reallocating.
  std::vector<float> instances;
  std::vector<char> overlay_bytes;
  std::vector<float> text_vertices;

  struct Batch {
    const GpuMesh* mesh;
    int first;  // instance index
    int count;
  };
  std::vector<Batch> opaque, translucent;

  Impl() {
    GLint v = 1;
    glGetIntegerv(GL_MAX_SAMPLES, &v);
    max_samples = std::max(1, static_cast<int>(v));
    GLfloat range[2] = {1, 1};
    glGetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, range);
    line_width_max = std::max(1.0f, range[1]);
    while (glGetError() != GL_NO_ERROR) {
    }
    body = Program("body.vert", "body.frag", true);
    shadow = Program("shadow.vert", "shadow.frag", false);
    ground = Program("ground.vert", "ground.frag", true);
    lines = Program("lines.vert", "lines.frag", false);
    points = Program("lines.vert", "lines.frag", false, "#define POINTS 1\n");
    text = Program("text.vert", "text.frag", false);
    std::vector<Vertex> vs;
    std::vector<std::uint32_t> idx;
    unit_box(vs, idx);
    box = upload(vs, &idx);
    vs.clear(), idx.clear();
    unit_cylinder(vs, idx, 48);
    cylinder = upload(vs, &idx);
    vs.clear(), idx.clear();
    unit_sphere(vs, idx, 32, 16);
    sphere = upload(vs, &idx);
    glGenBuffers(1, &instance_vbo);

    const float corners[] = {0, 0, 1, 0, 0, 1, 1, 1};
    glGenVertexArrays(1, &ground_vao);
    glBindVertexArray(ground_vao);
    glGenBuffers(1, &ground_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, ground_vbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);

    glGenVertexArrays(1, &overlay_vao);
    glBindVertexArray(overlay_vao);
    glGenBuffers(1, &overlay_vbo);
    glGenBuffers(1, &overlay_ebo);
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);

    glGenVertexArrays(1, &text_vao);
    glBindVertexArray(text_vao);
    glGenBuffers(1, &text_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, text_vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<const void*>(2 * sizeof(float)));
    glBindVertexArray(0);
  }

  ~Impl() {
    destroy(box);
    destroy(cylinder);
    destroy(sphere);
    for (auto& [id, m] : meshes) destroy(m);
    for (GLuint b : {instance_vbo, ground_vbo, overlay_vbo, overlay_ebo, text_vbo})
      if (b) glDeleteBuffers(1, &b);
    for (GLuint a : {ground_vao, overlay_vao, text_vao})
      if (a) glDeleteVertexArrays(1, &a);
    destroy(msaa);
    destroy(resolved);
    if (floor_fbo) glDeleteFramebuffers(1, &floor_fbo);
    if (floor_tex) glDeleteTextures(1, &floor_tex);
    for (GLuint p : {body.id(), shadow.id(), ground.id(), lines.id(), points.id(), text.id()})
      if (p) glDeleteProgram(p);
  }

  int samples() const { return std::clamp(opts.samples, 1, max_samples); }

  void ensure_targets(int w, int h) {
    const int n = samples();
    if (resolved.fbo && resolved.width == w && resolved.height == h &&
        (n == 1 ? msaa.fbo == 0 : msaa.samples == n))
      return;
    destroy(msaa);
    destroy(resolved);
    if (n > 1) msaa = make_target(w, h, n, false, true);
    resolved = make_target(w, h, 0, true, n == 1);
  }

  const GpuMesh* mesh_for(const scene::Body& b) {
    switch (b.primitive) {
      case scene::Primitive::Box:
        return &box;
      case scene::Primitive::Cylinder:
        return &cylinder;
      case scene::Primitive::Sphere:
        return &sphere;
      case scene::Primitive::Mesh:
        break;
    }
    if (!b.mesh || b.mesh->positions.empty()) return nullptr;
    auto it = meshes.find(b.mesh->id);
    if (it != meshes.end()) return &it->second;
    std::vector<Vertex> vs(b.mesh->positions.size());
    for (std::size_t i = 0; i < vs.size(); ++i) {
      const auto& p = b.mesh->positions[i];
      const auto& n = b.mesh->normals[i];
      vs[i] = {{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}};
    }
    GpuMesh m = upload(vs, nullptr);
    m.two_sided = true;
    mesh_owners[b.mesh->id] = b.mesh;
    return &meshes.emplace(b.mesh->id, m).first->second;
  }

  /// Frees GPU copies of meshes no scene holds any more.
  void collect_meshes() {
    for (auto it = mesh_owners.begin(); it != mesh_owners.end();) {
      if (it->second.expired()) {
        auto m = meshes.find(it->first);
        if (m != meshes.end()) {
          destroy(m->second);
          meshes.erase(m);
        }
        it = mesh_owners.erase(it);
      } else {
        ++it;
      }
    }
  }

  /// Fills `instances` and the two batch lists: opaque bodies grouped by shape, translucent
  /// ones (alpha < 1 or ghost) back to front from the eye, consecutive equal shapes merged.
  void batch(const scene::Scene& s, const Eigen::Vector3f& eye) {
    instances.clear();
    opaque.clear();
    translucent.clear();
    std::vector<std::pair<const GpuMesh*, const scene::Body*>> solid;
    std::vector<std::tuple<float, const GpuMesh*, const scene::Body*>> glass;
    for (const scene::Body& b : s.bodies) {
      const GpuMesh* m = mesh_for(b);
      if (!m) continue;
      if (b.color.a < 0.999f || (b.flags & scene::kGhost)) {
        glass.emplace_back((b.transform.translation() - eye).squaredNorm(), m, &b);
      } else {
        solid.emplace_back(m, &b);
      }
    }
    std::stable_sort(solid.begin(), solid.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::stable_sort(glass.begin(), glass.end(),
                     [](const auto& a, const auto& b) { return std::get<0>(a) > std::get<0>(b); });
    instances.resize((solid.size() + glass.size()) * kInstanceFloats);
    int k = 0;
    for (const auto& [m, b] : solid) {
      pack_instance(*b, b->color, &instances[static_cast<std::size_t>(k) * kInstanceFloats]);
      if (!opaque.empty() && opaque.back().mesh == m) {
        ++opaque.back().count;
      } else {
        opaque.push_back({m, k, 1});
      }
      ++k;
    }
    for (const auto& [d, m, b] : glass) {
      pack_instance(*b, b->color, &instances[static_cast<std::size_t>(k) * kInstanceFloats]);
      if (!translucent.empty() && translucent.back().mesh == m) {
        ++translucent.back().count;
      } else {
        translucent.push_back({m, k, 1});
      }
      ++k;
    }
    glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(instances.size() * sizeof(float)),
                 instances.data(), GL_STREAM_DRAW);
    stats.bodies = k;
  }

  void draw_batch(const Batch& b, bool cull) {
    glBindVertexArray(b.mesh->vao);
    glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
    const auto stride = static_cast<GLsizei>(kInstanceFloats * sizeof(float));
    const auto base = static_cast<std::size_t>(b.first) * kInstanceFloats * sizeof(float);
    const auto at = [&](std::size_t floats) {
      return reinterpret_cast<const void*>(base + floats * sizeof(float));
    };
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride, at(0));
    glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, stride, at(4));
    glVertexAttribPointer(4, 4, GL_FLOAT, GL_FALSE, stride, at(8));
    glVertexAttribPointer(5, 3, GL_FLOAT, GL_FALSE, stride, at(12));
    glVertexAttribPointer(6, 3, GL_FLOAT, GL_FALSE, stride, at(15));
    glVertexAttribPointer(7, 3, GL_FLOAT, GL_FALSE, stride, at(18));
    glVertexAttribPointer(8, 4, GL_FLOAT, GL_FALSE, stride, at(21));
    glVertexAttribPointer(9, 1, GL_FLOAT, GL_FALSE, stride, at(25));
    if (cull && !b.mesh->two_sided) {
      glEnable(GL_CULL_FACE);
    } else {
      glDisable(GL_CULL_FACE);
    }
    if (b.mesh->indexed) {
      glDrawElementsInstanced(GL_TRIANGLES, b.mesh->count, GL_UNSIGNED_INT, nullptr, b.count);
    } else {
      glDrawArraysInstanced(GL_TRIANGLES, 0, b.mesh->count, b.count);
    }
    ++stats.draw_calls;
    stats.triangles += b.mesh->triangles * b.count;
  }

  void draw_overlay(const std::vector<Eigen::Vector3f>& pos, const std::vector<scene::Rgba8>& col,
                    GLenum mode, const std::vector<std::uint32_t>* indices = nullptr) {
    if (pos.empty()) return;
    const std::size_t n = pos.size();
    const std::size_t pbytes = n * sizeof(float) * 3, cbytes = n * 4;
    glBindVertexArray(overlay_vao);
    glBindBuffer(GL_ARRAY_BUFFER, overlay_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(pbytes + cbytes), nullptr,
                 GL_STREAM_DRAW);
    static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(pbytes), pos.data());
    if (col.size() == n) {
      glBufferSubData(GL_ARRAY_BUFFER, static_cast<GLintptr>(pbytes),
                      static_cast<GLsizeiptr>(cbytes), col.data());
      glEnableVertexAttribArray(1);
      glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, 0,
                            reinterpret_cast<const void*>(pbytes));
    } else {
      glDisableVertexAttribArray(1);
      glVertexAttrib4f(1, 1, 1, 1, 1);
    }
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    if (indices && !indices->empty()) {
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, overlay_ebo);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                   static_cast<GLsizeiptr>(indices->size() * sizeof(std::uint32_t)),
                   indices->data(), GL_STREAM_DRAW);
      glDrawElements(mode, static_cast<GLsizei>(indices->size()), GL_UNSIGNED_INT, nullptr);
    } else {
      glDrawArrays(mode, 0, static_cast<GLsizei>(n));
    }
    ++stats.draw_calls;
  }

  void draw_labels(const scene::Scene& s, const Eigen::Matrix4f& view_proj, int w, int h) {
    if (s.labels.empty()) return;
    text_vertices.clear();
    const float scale = std::max(1.0f, std::round(static_cast<float>(h) / 400.0f));
    std::vector<char> buf(1 << 16);
    const auto quad = [&](float x0, float y0, float x1, float y1, const float c[4]) {
      const float q[6][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y0}, {x1, y1}, {x0, y1}};
      for (const auto& p : q)
        text_vertices.insert(text_vertices.end(), {p[0], p[1], c[0], c[1], c[2], c[3]});
    };
    for (const scene::Label& l : s.labels) {
      const Eigen::Vector4f clip =
          view_proj * Eigen::Vector4f(l.position.x(), l.position.y(), l.position.z(), 1.0f);
      if (clip.w() <= 1e-4f) continue;
      const float sx = (clip.x() / clip.w() * 0.5f + 0.5f) * static_cast<float>(w);
      const float sy = (0.5f - clip.y() / clip.w() * 0.5f) * static_cast<float>(h);
      std::vector<char> str(l.text.begin(), l.text.end());
      str.push_back('\0');
      const float tw = static_cast<float>(stb_easy_font_width(str.data())) * scale;
      const float th = 7.0f * scale;
      const float x0 = std::round(sx - tw / 2), y0 = std::round(sy - th);
      const float bg[4] = {0.08f, 0.09f, 0.11f, 0.72f};
      quad(x0 - 3 * scale, y0 - 2 * scale, x0 + tw + 2 * scale, y0 + th + 1 * scale, bg);
      const int quads =
          stb_easy_font_print(0, 0, str.data(), nullptr, buf.data(), static_cast<int>(buf.size()));
      const float fg[4] = {l.color.r, l.color.g, l.color.b, l.color.a};
      for (int q = 0; q < quads; ++q) {
        float v[4][2];
        for (int k = 0; k < 4; ++k) {
          float xy[2];
          std::memcpy(xy, buf.data() + (q * 4 + k) * 16, sizeof xy);
          v[k][0] = x0 + xy[0] * scale;
          v[k][1] = y0 + xy[1] * scale;
        }
        quad(v[0][0], v[0][1], v[2][0], v[2][1], fg);
      }
    }
    if (text_vertices.empty()) return;
    text.use();
    text.set("u_viewport", Eigen::Vector2f(static_cast<float>(w), static_cast<float>(h)));
    glBindVertexArray(text_vao);
    glBindBuffer(GL_ARRAY_BUFFER, text_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(text_vertices.size() * sizeof(float)),
                 text_vertices.data(), GL_STREAM_DRAW);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glEnable(GL_BLEND);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(text_vertices.size() / 6));
    ++stats.draw_calls;
  }

  /// Draws the on-floor line and point sets into the floor texture when they changed since the
  /// last frame (a roadmap changes when the planner grows it, not every frame), or the output
  /// height asks for another texture size: the power of two at or above it (1024 at 720p),
  /// about a texel per pixel of a view of the whole world; sampled bilinearly.
  void update_floor(const scene::Scene& s, int out_height) {
    int size = 256;
    while (size < out_height && size < 4096) size *= 2;
    std::uint64_t key = 1469598103934665603ull;  // FNV-1a over the sets' data
    const auto mix = [&](const void* data, std::size_t bytes) {
      const auto* p = static_cast<const unsigned char*>(data);
      for (std::size_t i = 0; i < bytes; ++i) key = (key ^ p[i]) * 1099511628211ull;
    };
    scene::Bounds rect;
    bool any = false;
    for (const auto& l : s.lines)
      if (l.on_floor && !l.vertices.empty()) {
        any = true;
        mix(l.vertices.data(), l.vertices.size() * sizeof(Eigen::Vector3f));
        mix(l.colors.data(), l.colors.size() * sizeof(scene::Rgba8));
        mix(l.indices.data(), l.indices.size() * sizeof(std::uint32_t));
        for (const auto& p : l.vertices) rect.extend(p);
      }
    for (const auto& pt : s.points)
      if (pt.on_floor && !pt.positions.empty()) {
        any = true;
        mix(pt.positions.data(), pt.positions.size() * sizeof(Eigen::Vector3f));
        mix(pt.colors.data(), pt.colors.size() * sizeof(scene::Rgba8));
        for (const auto& p : pt.positions) rect.extend(p);
      }
    mix(&size, sizeof size);
    floor_on = any;
    if (!any || key == floor_key) return;
    floor_key = key;
    const int kSize = size;
    if (floor_size != size) {
      if (floor_fbo) glDeleteFramebuffers(1, &floor_fbo);
      if (floor_tex) glDeleteTextures(1, &floor_tex);
      floor_size = size;
      glGenTextures(1, &floor_tex);
      glBindTexture(GL_TEXTURE_2D, floor_tex);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, kSize, kSize, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      glGenFramebuffers(1, &floor_fbo);
      glBindFramebuffer(GL_FRAMEBUFFER, floor_fbo);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, floor_tex, 0);
    }
    const float pad =
        0.02f * std::max(rect.max.x() - rect.min.x(), rect.max.y() - rect.min.y()) + 0.05f;
    floor_rect = Eigen::Vector4f(rect.min.x() - pad, rect.min.y() - pad, rect.max.x() + pad,
                                 rect.max.y() + pad);
    glBindFramebuffer(GL_FRAMEBUFFER, floor_fbo);
    glViewport(0, 0, kSize, kSize);
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glEnable(GL_PROGRAM_POINT_SIZE);
    lines.use();
    lines.set("u_view_proj", orthographic(floor_rect.x(), floor_rect.z(), floor_rect.y(),
                                          floor_rect.w(), -1000, 1000));
    lines.set("u_point_size", 1.0f);
    glLineWidth(std::min(2.0f, line_width_max));
    for (const auto& l : s.lines)
      if (l.on_floor) draw_overlay(l.vertices, l.colors, GL_LINES, &l.indices);
    glLineWidth(1.0f);
    for (const auto& pt : s.points)
      if (pt.on_floor) {
        lines.set("u_point_size", pt.round ? 4.0f : 3.0f);
        draw_overlay(pt.positions, pt.colors, GL_POINTS);
      }
    glEnable(GL_DEPTH_TEST);
  }

  void render(const scene::Scene& s, const View& v, int w, int h) {
    stats = {};
    update_floor(s, h);
    ensure_targets(w, h);
    collect_meshes();

    // --- frame geometry: bounds, ground extent, clip planes, lights
    Eigen::Vector3f lo(-5, -5, 0), hi(5, 5, 1);
    if (!s.bounds.empty()) lo = s.bounds.min, hi = s.bounds.max;
    lo.z() = std::min(lo.z(), 0.0f);
    const Eigen::Vector3f centre = 0.5f * (lo + hi);
    const float radius_xy = std::max(0.5f * (hi.head<2>() - lo.head<2>()).norm(), 1.0f);
    const float ground_half = radius_xy + 40.0f;
    const Eigen::Vector4f extent(centre.x() - ground_half, centre.y() - ground_half,
                                 centre.x() + ground_half, centre.y() + ground_half);
    float near_z = 1e30f, far_z = 0;
    const Eigen::Vector3f f = (v.target - v.eye).normalized();
    for (int i = 0; i < 12; ++i) {
      Eigen::Vector3f p;
      if (i < 8) {
        p = Eigen::Vector3f((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                            (i & 4) ? hi.z() : lo.z());
      } else {
        const int k = i - 8;
        p = Eigen::Vector3f((k & 1) ? extent.z() : extent.x(), (k & 2) ? extent.w() : extent.y(),
                            0);
      }
      const float d = (p - v.eye).dot(f);
      if (i < 8) near_z = std::min(near_z, d);
      far_z = std::max(far_z, d);
    }
    const float dist = (v.target - v.eye).norm();
    near_z = std::clamp(near_z * 0.5f, std::max(0.02f, dist * 0.002f), std::max(dist, 0.05f));
    far_z = std::max(far_z * 1.02f, near_z * 10);
    const float aspect = static_cast<float>(w) / static_cast<float>(std::max(h, 1));
    const Eigen::Matrix4f view_proj = perspective(v.fov_deg * kPi / 180.0f, aspect, near_z, far_z) *
                                      look_at(v.eye, v.target, v.up);

    // The key light comes from the front left, high; the fill from the opposite side.
    const Eigen::Vector3f light_dir = Eigen::Vector3f(-0.45f, -0.55f, 0.85f).normalized();
    const Eigen::Vector3f fill_dir = Eigen::Vector3f(0.6f, 0.5f, 0.35f).normalized();

    batch(s, v.eye);

    // --- main pass
    glBindFramebuffer(GL_FRAMEBUFFER, msaa.fbo ? msaa.fbo : resolved.fbo);
    glViewport(0, 0, w, h);
    glClearColor(opts.background.r, opts.background.g, opts.background.b, 1);
    glClearStencil(0);
    glStencilMask(0xFF);
    glDepthMask(GL_TRUE);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_BLEND);
    glDisable(GL_STENCIL_TEST);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);

    const Eigen::Vector3f bg = linear(opts.background);
    const Eigen::Vector2f fog(radius_xy + 3.0f, radius_xy + 36.0f);
    const auto common = [&](Program& p) {
      p.use();
      p.set("u_view_proj", view_proj);
      p.set("u_light_dir", light_dir);
      p.set("u_background", bg);
      p.set("u_fog_center", centre);
      p.set("u_fog_range", fog);
    };

    common(body);
    body.set("u_eye", v.eye);
    body.set("u_fill_dir", fill_dir);
    for (const Batch& b : opaque) {
      body.set("u_two_sided", b.mesh->two_sided ? 1.0f : 0.0f);
      draw_batch(b, true);
    }

    // Planar shadows: the opaque bodies flattened onto the floor along the key light mark the
    // stencil where the floor is visible (depth-tested against the bodies, nothing written to
    // colour or depth); the ground is then drawn lit where unmarked and shadowed where marked.
    // No shadow map: on llvmpipe its lookups over the full-screen floor cost more than the
    // rest of the frame. Bodies do not receive shadows; their own shading shows their form.
    const bool shadows = opts.shadows && !opaque.empty();
    if (shadows) {
      glEnable(GL_STENCIL_TEST);
      glStencilFunc(GL_ALWAYS, 1, 0xFF);
      glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
      glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
      glDepthMask(GL_FALSE);
      shadow.use();
      shadow.set("u_matrix", Eigen::Matrix4f(view_proj * flatten(light_dir, 0.002f)));
      for (const Batch& b : opaque) draw_batch(b, false);
      glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      glDepthMask(GL_TRUE);
      glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    }

    // The ground after the opaque bodies: what they hide fails the early depth test.
    common(ground);
    ground.set("u_extent", extent);
    ground.set("u_grid", opts.grid ? 1.0f : 0.0f);
    ground.set("u_floor_on", floor_on ? 1.0f : 0.0f);
    ground.set("u_floor_rect", floor_rect);
    ground.set_int("u_floor", 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, floor_on ? floor_tex : 0);
    glDisable(GL_CULL_FACE);
    glBindVertexArray(ground_vao);
    for (int shadowed = 0; shadowed <= (shadows ? 1 : 0); ++shadowed) {
      if (shadows) glStencilFunc(GL_EQUAL, shadowed, 0xFF);
      ground.set("u_shadowed", static_cast<float>(shadowed));
      glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
      ++stats.draw_calls;
    }
    glDisable(GL_STENCIL_TEST);

    // Translucent bodies (ghosts, glass), back to front, depth-tested but not written: the
    // overlays drawn next show through them.
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    if (!translucent.empty()) {
      glEnable(GL_BLEND);
      glDepthMask(GL_FALSE);
      common(body);
      body.set("u_eye", v.eye);
      body.set("u_fill_dir", fill_dir);
      for (const Batch& b : translucent) {
        body.set("u_two_sided", b.mesh->two_sided ? 1.0f : 0.0f);
        draw_batch(b, true);
      }
    }

    // Overlays: depth-tested, not written; blended only when a colour is translucent (blending
    // 20 000 roadmap edges costs llvmpipe several times their drawing).
    const float px = static_cast<float>(h) / 720.0f;
    glDepthMask(GL_FALSE);
    glDisable(GL_CULL_FACE);
    glEnable(GL_PROGRAM_POINT_SIZE);
    lines.use();
    lines.set("u_view_proj", view_proj);
    lines.set("u_point_size", 1.0f);
    const auto blend_if = [](bool on) {
      if (on) {
        glEnable(GL_BLEND);
      } else {
        glDisable(GL_BLEND);
      }
    };
    const auto draw_lines = [&](bool on_top) {
      for (const scene::LineSet& l : s.lines) {
        if (l.on_top != on_top || l.vertices.empty() || l.on_floor) continue;
        blend_if(any_translucent(l.colors));
        glLineWidth(std::clamp(l.width_px * px, 1.0f, line_width_max));
        draw_overlay(l.vertices, l.colors, GL_LINES, &l.indices);
        stats.line_vertices +=
            static_cast<long long>(l.indices.empty() ? l.vertices.size() : l.indices.size());
      }
    };
    draw_lines(false);
    points.use();
    points.set("u_view_proj", view_proj);
    points.set("u_points", 1.0f);
    for (const scene::PointSet& p : s.points) {
      if (p.positions.empty() || p.on_floor) continue;
      blend_if(any_translucent(p.colors));
      // Square points go through the line program: no discard, so the early depth test holds.
      Program& prog = p.round ? points : lines;
      prog.use();
      prog.set("u_point_size", std::max(1.0f, p.size_px * px));
      draw_overlay(p.positions, p.colors, GL_POINTS);
      stats.points += static_cast<long long>(p.positions.size());
    }
    glLineWidth(1.0f);

    glDisable(GL_DEPTH_TEST);
    lines.use();
    lines.set("u_point_size", 1.0f);
    draw_lines(true);
    glEnable(GL_BLEND);
    if (opts.labels) draw_labels(s, view_proj, w, h);
    glDepthMask(GL_TRUE);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glBindVertexArray(0);

    // --- resolve the multisampled image (none to resolve when drawn into `resolved` directly)
    if (msaa.fbo) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa.fbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolved.fbo);
      glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, resolved.fbo);
  }
};

// ------------------------------------------------------------------------------ Renderer

Renderer::Renderer(const RenderOptions& opts) : impl_(std::make_unique<Impl>()) {
  impl_->opts = opts;
}
Renderer::~Renderer() = default;

const RenderOptions& Renderer::options() const {
  return impl_->opts;
}
void Renderer::set_options(const RenderOptions& opts) {
  impl_->opts = opts;
}

void Renderer::render(const scene::Scene& s, const View& v, int width, int height) {
  impl_->render(s, v, std::max(width, 1), std::max(height, 1));
}

void Renderer::bind_resolved() const {
  glBindFramebuffer(GL_FRAMEBUFFER, impl_->resolved.fbo);
}

void Renderer::blit_to(unsigned fbo, int width, int height) const {
  const Target& r = impl_->resolved;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, r.fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo);
  glBlitFramebuffer(0, 0, r.width, r.height, 0, 0, width, height, GL_COLOR_BUFFER_BIT,
                    r.width == width && r.height == height ? GL_NEAREST : GL_LINEAR);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
}

void Renderer::read(Image& out) const {
  const Target& r = impl_->resolved;
  out.width = r.width;
  out.height = r.height;
  const std::size_t row = static_cast<std::size_t>(r.width) * 4;
  out.rgba.resize(row * static_cast<std::size_t>(r.height));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, r.fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, r.width, r.height, GL_RGBA, GL_UNSIGNED_BYTE, out.rgba.data());
  // GL's rows run bottom to top.
  std::vector<std::uint8_t> tmp(row);
  for (int y = 0; y < r.height / 2; ++y) {
    std::uint8_t* a = out.rgba.data() + static_cast<std::size_t>(y) * row;
    std::uint8_t* b = out.rgba.data() + static_cast<std::size_t>(r.height - 1 - y) * row;
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
}

void Renderer::finish() const {
  glFinish();
}

unsigned Renderer::resolved_texture() const {
  return impl_->resolved.color;
}
const FrameStats& Renderer::stats() const {
  return impl_->stats;
}
int Renderer::samples() const {
  return impl_->samples();
}

}  // namespace asymov::ui
