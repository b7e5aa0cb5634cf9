// The editor: state, frame loop, layout, viewport, timeline, loading and saving, scripts.
// editor.hpp describes the whole; README "The editor" is the user's reference.
#include "editor/editor.hpp"

#include <epoxy/gl.h>
// after epoxy (which replaces GL/gl.h)
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_stdlib.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "common/atomic_write.hpp"
#include "editor/script.hpp"
#include "editor/search_panels.hpp"
#include "editor/settings.hpp"
#include "editor/world_edit.hpp"
#include "render/camera.hpp"
#include "render/context.hpp"
#include "render/image.hpp"
#include "render/imgui_layer.hpp"
#include "render/renderer.hpp"
#include "scene/scene.hpp"
#include "session/session.hpp"
#include "trajectory/trajectory.hpp"
#include "video/video.hpp"

namespace asymov::ui {

namespace {

using Clock = std::chrono::steady_clock;
constexpr float kPi = 3.14159265358979f;

double now_s() {
  static const Clock::time_point t0 = Clock::now();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// Modification time of a file (ns), or -1 when it cannot be read.
long long mtime_ns(const std::string& path) {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0) return -1;
  return static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
}

std::string read_text(const std::string& path, bool& ok) {
  std::ifstream in(path, std::ios::binary);
  ok = static_cast<bool>(in);
  if (!ok) return {};
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string base_name(const std::string& p) {
  return std::filesystem::path(p).filename().string();
}

ImU32 action_color(const std::string& action) {
  // "(goto ...)": the first word decides.
  std::string w = action.substr(action.empty() || action[0] != '(' ? 0 : 1);
  w = w.substr(0, w.find(' '));
  if (w.find("goto") != std::string::npos || w.find("move") != std::string::npos)
    return IM_COL32(70, 120, 200, 255);
  if (w.find("pick") != std::string::npos || w.find("take") != std::string::npos)
    return IM_COL32(70, 160, 90, 255);
  if (w.find("place") != std::string::npos || w.find("put") != std::string::npos)
    return IM_COL32(210, 140, 50, 255);
  return IM_COL32(150, 100, 190, 255);
}

/// Ray parameter of the nearest hit of ray (o, d) with the box [lo, hi], or -1.
float ray_box(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Eigen::Vector3f& lo,
              const Eigen::Vector3f& hi) {
  float t0 = 0, t1 = 1e30f;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12f) {
      if (o[i] < lo[i] || o[i] > hi[i]) return -1;
      continue;
    }
    float a = (lo[i] - o[i]) / d[i], b = (hi[i] - o[i]) / d[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return -1;
  }
  return t0;
}

/// Ray parameter of the nearest hit with a body's shape (unit primitives, mesh bounds), or -1.
float ray_body(const scene::Body& b, const Eigen::Vector3f& o, const Eigen::Vector3f& d) {
  const Eigen::Affine3f inv = b.transform.inverse();
  const Eigen::Vector3f lo_o = inv * o;
  const Eigen::Vector3f ld = inv.linear() * d;
  switch (b.primitive) {
    case scene::Primitive::Box:
      return ray_box(lo_o, ld, Eigen::Vector3f::Constant(-0.5f), Eigen::Vector3f::Constant(0.5f));
    case scene::Primitive::Cylinder:
      return ray_box(lo_o, ld, Eigen::Vector3f(-1, -1, -0.5f), Eigen::Vector3f(1, 1, 0.5f));
    case scene::Primitive::Sphere: {
      const float a = ld.squaredNorm(), bb = 2 * lo_o.dot(ld), c = lo_o.squaredNorm() - 1;
      const float disc = bb * bb - 4 * a * c;
      if (disc < 0 || a <= 0) return -1;
      const float t = (-bb - std::sqrt(disc)) / (2 * a);
      return t >= 0 ? t : ((-bb + std::sqrt(disc)) / (2 * a) >= 0 ? 0 : -1);
    }
    case scene::Primitive::Mesh:
      return b.mesh ? ray_box(lo_o, ld, b.mesh->lo, b.mesh->hi) : -1;
  }
  return -1;
}

/// Draggable splitter; `size` is the panel on the side that grows with `sign` > 0.
void splitter(const char* id, bool vertical, float thickness, float length, float* size, float lo,
              float hi, float sign) {
  ImGui::InvisibleButton(id, vertical ? ImVec2(thickness, length) : ImVec2(length, thickness));
  const bool hot = ImGui::IsItemHovered() || ImGui::IsItemActive();
  if (hot) ImGui::SetMouseCursor(vertical ? ImGuiMouseCursor_ResizeEW : ImGuiMouseCursor_ResizeNS);
  if (ImGui::IsItemActive()) {
    const ImVec2 d = ImGui::GetIO().MouseDelta;
    *size = std::clamp(*size + sign * (vertical ? d.x : d.y), lo, std::max(lo, hi));
  }
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  ImGui::GetWindowDrawList()->AddRectFilled(
      a, b, ImGui::GetColorU32(hot ? ImGuiCol_SeparatorActive : ImGuiCol_Separator));
}

/// The diagnostics' own text view: a file's lines, numbered, one highlighted.
struct FileCache {
  std::string path;
  long long mtime = -2;
  std::vector<std::string> lines;
  bool ok = false;
  void refresh(const std::string& p) {
    const long long m = mtime_ns(p);
    if (p == path && m == mtime) return;
    path = p;
    mtime = m;
    bool r = false;
    const std::string text = read_text(p, r);
    ok = r;
    lines.clear();
    std::stringstream in(text);
    for (std::string l; std::getline(in, l);) {
      if (!l.empty() && l.back() == '\r') l.pop_back();
      lines.push_back(l);
    }
  }
};

}  // namespace

// ============================================================================== the editor

class Editor {
 public:
  Editor(const EditorOptions& o, GlContext& ctx);
  ~Editor();
  int run_window(const std::vector<ScriptCommand>& commands);
  int run_script(const std::vector<ScriptCommand>& commands);

 private:
  enum class Mode { Initial, State, Plan };
  enum class BottomTab { Timeline, Log, Plots };
  struct TextDoc {
    std::string path;
    std::string text, saved;
    bool open = true, select = false;
  };
  struct ExportJob {
    std::shared_ptr<const hybrid::Problem> problem;
    std::shared_ptr<const PlanView> plan;
    VideoWriter writer;
    View view;
    VideoOptions vo;
    double speed = 1;
    int frames = 0, next = 0;
    std::string path;
    double started = 0;
  };

  // ---- frame
  void frame(float dt, bool draw);
  std::shared_ptr<const Snapshot> current() const;
  void on_snapshot();
  void update_scene();
  void render_3d();
  void bind_target(int w, int h);
  void draw_ui();
  void shortcuts();
  void flush_output();

  // ---- panels
  void menu_bar();
  void left_column();
  void outliner();
  void body_editor();
  void centre();
  void viewport_tab();
  void errors_tab();
  void doc_tab(TextDoc& d);
  void right_column();
  void bottom();
  void planner_controls();
  void timeline();
  void status_bar();
  void modals();

  // ---- actions
  void load(const cmd::Load& l);
  void reload();
  void step(int n) { post(cmd::Step{n}); }
  /// Sends one command to the worker now (a replay has no worker: only loads go through). The
  /// Command is built in place from `c`: no std::variant is moved in this file (GCC 12 reports
  /// -Wmaybe-uninitialized false positives on inlined variant moves).
  template <class C>
  void post(C&& c) {
    if (replay_ && !std::is_same_v<std::decay_t<C>, cmd::Load>) return;
    session_->send(std::forward<C>(c));
  }
  void run_pause();
  void reset();
  void frame_selection();
  bool camera_named(const std::string& name);
  bool save_edits(std::string& error);
  bool save_doc(TextDoc& d, std::string& error);
  void open_doc(const std::string& path);
  void poll_files();
  void start_export(const std::string& path, int w, int h, int fps, double speed,
                    const std::string& encoder);
  void export_slice();
  bool unsaved() const;
  void pick(float x, float y, float w, float h);
  scene::BodyRef ref_of(const std::string& name) const;
  void select_body(const std::string& name);
  const world::World* world() const {
    return snap_ && snap_->problem ? &snap_->problem->scenario.world : nullptr;
  }
  bool timings() const { return !opt_.headless; }
  int exec(const ScriptCommand& c);
  int exec_all(const std::vector<ScriptCommand>& commands);
  void script_frame();
  bool screenshot(const std::string& path, std::string& error);
  void note(const std::string& s);

  EditorOptions opt_;
  GlContext& ctx_;
  bool glfw_ = false;
  float scale_ = 1;
  std::unique_ptr<Renderer> renderer_, export_renderer_;
  std::unique_ptr<ImGuiLayer> layer_;
  std::unique_ptr<PlannerSession> session_;
  std::optional<TraceReplay> replay_;
  int replay_step_ = 0;
  std::shared_ptr<const Snapshot> snap_;
  std::uint64_t seen_generation_ = ~0ull, seen_seq_ = ~0ull;
  Phase seen_phase_ = Phase::Empty;
  std::string loaded_source_;

  Settings settings_;
  std::string settings_file_;
  bool persist_ = false;

  Selection sel_;
  SearchOverlay overlay_;
  PanelOutput out_;
  scene::MeshCache meshes_;
  OrbitCamera camera_;
  bool camera_ready_ = false;

  Mode mode_ = Mode::Initial;
  int last_sel_state_ = -1;
  double t_ = 0;
  bool playing_ = false;
  BottomTab want_tab_ = BottomTab::Log;
  bool tab_request_ = true;  // the Log tab first; the Timeline once a plan exists
  bool plan_seen_ = false;

  std::string scene_key_;
  std::string rendered_key_;  ///< scene key + view + size of the picture the renderer holds
  long renders_ = 0;          ///< 3D frames drawn (the others reused the last picture)
  scene::Scene scene_;
  std::string shown_;  ///< what the viewport shows, in words
  int vp_w_ = 640, vp_h_ = 360;
  bool vp_dragged_ = false;

  WorldEdits edits_;
  RecoveryKeeper recovery_;  ///< crash recovery of unsaved work (world_edit.hpp)
  void keep_recovery();
  void recover(const world::World& w);
  std::vector<std::string> edit_warnings_;
  int warnings_version_ = -1;

  std::vector<TextDoc> docs_;
  FileCache error_file_;
  int error_selected_ = 0;
  bool error_scroll_ = false, select_errors_tab_ = false, select_viewport_tab_ = false;

  cmd::Load last_load_;
  std::map<std::string, long long> watched_;
  double last_poll_ = 0;
  std::vector<std::string> changed_files_;

  bool want_open_ = false, want_separate_ = false, want_export_ = false, want_reload_ = false,
       want_quit_ = false, show_help_ = false;
  std::string open_path_;
  hybrid::ProblemFiles separate_;
  std::string export_path_ = "plan.mp4", export_encoder_ = "libx264";
  int export_size_[2] = {1280, 720}, export_fps_ = 30;
  float export_speed_ = 1;
  std::unique_ptr<ExportJob> export_;
  std::string export_error_;

  hybrid::PlannerOptions options_edit_;
  std::uint64_t options_generation_ = ~0ull;

  unsigned fbo_ = 0, fbo_tex_ = 0;
  int fbo_w_ = 0, fbo_h_ = 0;
  int width_, height_;
  bool quit_ = false;
  std::string note_;
  double note_at_ = -1e9;
};

Editor::Editor(const EditorOptions& o, GlContext& ctx)
    : opt_(o), ctx_(ctx), overlay_(o.headless ? 0.0 : 0.25), width_(o.width), height_(o.height) {
  glfw_ = ctx.window() != nullptr;
  persist_ = !o.headless && o.measure_frames <= 0;
  if (persist_) {
    settings_file_ = o.settings_file.empty() ? settings_path() : o.settings_file;
    std::string err;
    settings_ = load_settings(settings_file_, err);
    if (!err.empty()) std::fprintf(stderr, "asymov edit: %s\n", err.c_str());
    if (!settings_file_.empty())
      recovery_ = RecoveryKeeper(
          (std::filesystem::path(settings_file_).parent_path() / "recovery").string());
  }
  sel_.roadmaps_shown = settings_.roadmaps_shown;
  if (glfw_) {
    float xs = 1, ys = 1;
    glfwGetWindowContentScale(ctx.window(), &xs, &ys);
    scale_ = std::clamp(std::max(xs, ys), 1.0f, 4.0f);
  }
  RenderOptions ro;
  ro.samples = software_renderer() ? 1 : 4;  // README "Rendering": MSAA costs 2.5x on llvmpipe
  renderer_ = std::make_unique<Renderer>(ro);
  layer_ = std::make_unique<ImGuiLayer>(ctx.window());
  ImGuiIO& io = ImGui::GetIO();
  if (scale_ > 1.01f) {  // HiDPI: a font rasterised at the scaled size, sizes scaled alike
    ImFontConfig cfg;
    cfg.SizePixels = std::round(13.0f * scale_);
    io.Fonts->Clear();
    io.Fonts->AddFontDefault(&cfg);
    ImGui::GetStyle().ScaleAllSizes(scale_);
  }
  ImGuiStyle& st = ImGui::GetStyle();
  st.WindowRounding = 0;
  st.ChildRounding = 0;
  st.FrameRounding = 2 * scale_;
  st.ScrollbarSize = 12 * scale_;
  session_ = std::make_unique<PlannerSession>();
  if (glfw_) session_->set_publish_callback([] { glfwPostEmptyEvent(); });
  snap_ = session_->snapshot();
  if (!o.trace.empty()) {
    auto r = TraceReplay::load(o.trace);
    if (auto* e = std::get_if<std::string>(&r)) {
      std::fprintf(stderr, "asymov edit: %s\n", e->c_str());
    } else {
      replay_ = std::move(std::get<TraceReplay>(r));
      replay_step_ = replay_->steps();
    }
  }
  if (!o.scenario.empty()) load(cmd::Load{o.scenario, std::nullopt});
}

Editor::~Editor() {
  recovery_.remove();  // a normal quit: unsaved work was saved or discarded
  if (persist_) {
    settings_.roadmaps_shown = sel_.roadmaps_shown;
    if (camera_ready_ && !loaded_source_.empty()) {
      const View v = camera_.view();
      settings_.camera_scenario = loaded_source_;
      for (int i = 0; i < 3; ++i) {
        settings_.camera_eye[i] = v.eye[i];
        settings_.camera_target[i] = v.target[i];
      }
      settings_.camera_fov = v.fov_deg;
      settings_.camera_saved = true;
    }
    std::string err;
    if (!save_settings(settings_file_, settings_, err))
      std::fprintf(stderr, "asymov edit: settings not saved: %s\n", err.c_str());
  }
  export_.reset();
  session_->set_publish_callback({});
  session_.reset();
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (fbo_tex_) glDeleteTextures(1, &fbo_tex_);
  layer_.reset();
  export_renderer_.reset();
  renderer_.reset();
}

void Editor::note(const std::string& s) {
  note_ = s;
  note_at_ = now_s();
  if (opt_.headless) std::fprintf(stderr, "asymov edit: %s\n", s.c_str());
}

std::shared_ptr<const Snapshot> Editor::current() const {
  if (replay_) {
    // The recorded search at the chosen step, with the selected state's detail as far as the
    // trace tells it; the world shown is the loaded scenario's (a trace records no geometry).
    auto r = replay_->at(std::clamp(replay_step_, 0, replay_->steps()), sel_.state);
    const auto live = session_->snapshot();
    if (!live->problem) return r;
    auto s = std::make_shared<Snapshot>(*r);  // its chunks are shared, not copied
    s->problem = live->problem;
    return s;
  }
  return session_->snapshot();
}

// ------------------------------------------------------------------------------ loading

void Editor::load(const cmd::Load& l) {
  last_load_ = l;
  replay_.reset();
  post(l);
  if (persist_) add_recent(settings_, l.scenario.empty() && l.files ? l.files->world : l.scenario);
  watched_.clear();
}

void Editor::reload() {
  if (last_load_.scenario.empty() && !last_load_.files) return;
  post(last_load_);
  note("reloading " +
       (last_load_.scenario.empty() ? last_load_.files->world : last_load_.scenario));
}

void Editor::on_snapshot() {
  const Snapshot& s = *snap_;
  if (s.generation != seen_generation_) {
    seen_generation_ = s.generation;
    scene_key_.clear();
    plan_seen_ = false;
    playing_ = false;
    t_ = 0;
    mode_ = Mode::Initial;
    sel_.state = -1;
    sel_.node = -1;
    sel_.roadmap = -1;
    last_sel_state_ = -1;
    // Edits survive a reload of the same world (same bodies); another world drops them.
    const world::World* w = world();
    const std::string src = s.source;
    if (src != loaded_source_ || !w) {
      if (!edits_.empty()) edits_.clear();
      camera_ready_ = false;
      sel_.body.clear();
    }
    if (w) {
      for (auto it = edits_.objects.begin(); it != edits_.objects.end();)
        it = it->first < static_cast<int>(w->objects.size()) ? std::next(it)
                                                             : edits_.objects.erase(it);
      for (auto it = edits_.robots.begin(); it != edits_.robots.end();)
        it = it->first < static_cast<int>(w->robots.size()) &&
                     static_cast<int>(it->second.size()) ==
                         w->robots[static_cast<std::size_t>(it->first)].dof()
                 ? std::next(it)
                 : edits_.robots.erase(it);
      ++edits_.version;
    }
    if (w) loaded_source_ = src;
    if (w && edits_.empty()) recover(*w);
    warnings_version_ = -1;
  }
  if (options_generation_ != s.generation && s.phase != Phase::Loading) {
    options_generation_ = s.generation;
    options_edit_ = s.options;
  }
  if (s.phase != seen_phase_) {
    if (s.phase == Phase::Error) {
      std::fprintf(stderr, "asymov edit: %s\n",
                   s.message.empty() ? "load failed" : s.message.c_str());
      for (const auto& d : s.diagnostics) std::fprintf(stderr, "  %s\n", d.str().c_str());
      error_selected_ = 0;
      error_scroll_ = true;
      select_errors_tab_ = true;
    } else if (seen_phase_ == Phase::Error || seen_phase_ == Phase::Loading) {
      select_viewport_tab_ = true;
    }
    seen_phase_ = s.phase;
  }
  if (s.plan && !plan_seen_) {
    plan_seen_ = true;
    want_tab_ = BottomTab::Timeline;
    tab_request_ = true;
  }
  if (sel_.state != last_sel_state_) {
    last_sel_state_ = sel_.state;
    if (sel_.state >= 0) mode_ = Mode::State;
  }
  // The files to watch: what was loaded, and the files the errors name.
  if (s.seq != seen_seq_ && (watched_.empty() || s.phase == Phase::Error)) {
    std::vector<std::string> files = {s.source,        s.files.world, s.files.domain,
                                      s.files.problem, s.files.links, last_load_.scenario};
    if (last_load_.files)
      for (const auto& f : {last_load_.files->world, last_load_.files->domain,
                            last_load_.files->problem, last_load_.files->links})
        files.push_back(f);
    for (const auto& d : s.diagnostics) files.push_back(d.file);
    for (const auto& f : files)
      if (!f.empty() && !watched_.count(f)) watched_[f] = mtime_ns(f);
  }
  seen_seq_ = s.seq;
  if (const world::World* w = world(); w && !camera_ready_) {
    View v = scene::view_of(snap_->problem->scenario.camera);
    if (settings_.camera_saved && settings_.camera_scenario == s.source) {
      v.eye = Eigen::Vector3f(settings_.camera_eye[0], settings_.camera_eye[1],
                              settings_.camera_eye[2]);
      v.target = Eigen::Vector3f(settings_.camera_target[0], settings_.camera_target[1],
                                 settings_.camera_target[2]);
      v.fov_deg = settings_.camera_fov;
    }
    camera_ = OrbitCamera(v);
    camera_ready_ = true;
  }
  if (const world::World* w = world(); w && warnings_version_ != edits_.version) {
    warnings_version_ = edits_.version;
    edit_warnings_ = edits_.empty() ? std::vector<std::string>{}
                                    : validate_edits(*snap_->problem->checker, edits_);
  }
}

void Editor::poll_files() {
  if (now_s() - last_poll_ < 1.0) return;
  last_poll_ = now_s();
  std::vector<std::string> changed;
  for (auto& [path, m] : watched_) {
    const long long now = mtime_ns(path);
    if (now != m) {
      m = now;
      changed.push_back(path);
    }
  }
  if (changed.empty()) return;
  // Edits of a changed file would be lost by a reload: ask.
  bool conflict = false;
  for (const auto& c : changed) {
    for (const auto& d : docs_)
      if (d.path == c && d.text != d.saved) conflict = true;
    if (!edits_.empty() && snap_->problem && c == snap_->problem->scenario.world_file)
      conflict = true;
  }
  if (conflict) {
    changed_files_ = changed;
    want_reload_ = true;
  } else {
    for (auto& d : docs_)
      for (const auto& c : changed)
        if (d.path == c) {
          bool ok = false;
          d.text = d.saved = read_text(c, ok);
        }
    reload();
  }
}

void Editor::keep_recovery() {
  const double now =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (!recovery_.due(now)) return;
  std::vector<std::pair<std::string, std::string>> dirty;
  for (const auto& d : docs_)
    if (d.text != d.saved) dirty.emplace_back(d.path, d.text);
  const world::World* w = world();
  recovery_.update(w, w ? snap_->problem->scenario.world_file : std::string(), edits_, dirty, now);
}

void Editor::recover(const world::World& w) {
  std::string err;
  const auto r = recovery_.take(snap_->problem->scenario.world_file, err);
  if (!err.empty()) note(err);
  if (!r) return;
  const int n = apply_recovery(*r, w, edits_);
  for (const auto& [path, text] : r->docs) {
    open_doc(path);
    for (auto& d : docs_)
      if (d.path == path) d.text = text;
  }
  note("recovered the unsaved work of a session that did not quit normally (" + std::to_string(n) +
       " edited bodies, " + std::to_string(r->docs.size()) +
       " files); Save keeps it, Revert edits discards it");
  // Also on stderr in the window (note() prints only headless): a log of what came back.
  if (!opt_.headless) std::fprintf(stderr, "asymov edit: %s\n", note_.c_str());
}

bool Editor::unsaved() const {
  if (!edits_.empty()) return true;
  for (const auto& d : docs_)
    if (d.text != d.saved) return true;
  return false;
}

void Editor::open_doc(const std::string& path) {
  for (auto& d : docs_)
    if (d.path == path) {
      d.open = true;
      d.select = true;
      return;
    }
  TextDoc d;
  d.path = path;
  bool ok = false;
  d.text = d.saved = read_text(path, ok);
  if (!ok) {
    note(path + ": cannot read");
    return;
  }
  d.select = true;
  docs_.push_back(std::move(d));
}

bool Editor::save_doc(TextDoc& d, std::string& error) {
  if (!write_file_atomic(d.path, d.text, error)) return false;
  d.saved = d.text;
  if (watched_.count(d.path)) watched_[d.path] = mtime_ns(d.path);
  reload();
  return true;
}

bool Editor::save_edits(std::string& error) {
  const world::World* w = world();
  if (!w || edits_.empty()) {
    error = "nothing to save";
    return false;
  }
  const std::string file = snap_->problem->scenario.world_file;
  bool ok = false;
  const std::string text = read_text(file, ok);
  if (!ok) {
    error = file + ": cannot read";
    return false;
  }
  std::string patched;
  if (!patch_world_yaml(text, file, *w, edits_, patched, error)) return false;
  // The previous version stays beside it as FILE.bak (one level of undo outside the editor).
  std::string bak_err;
  if (!write_file_atomic(file + ".bak", text, bak_err))
    std::fprintf(stderr, "asymov edit: %s\n", bak_err.c_str());
  if (!write_file_atomic(file, patched, error)) return false;
  for (auto& d : docs_)
    if (d.path == file) d.text = d.saved = patched;
  if (watched_.count(file)) watched_[file] = mtime_ns(file);
  edits_.clear();
  reload();
  note("saved " + file);
  return true;
}

// ------------------------------------------------------------------------------ planner

void Editor::run_pause() {
  if (snap_->phase == Phase::Running)
    post(cmd::Pause{});
  else
    post(cmd::Run{});
}

void Editor::reset() {
  post(cmd::SetOptions{options_edit_});
  post(cmd::Reset{});
}

void Editor::flush_output() {
  for (const Command& c : out_.commands) {
    if (replay_ && !std::holds_alternative<cmd::Load>(c)) continue;  // a replay has no worker
    session_->send(c);
  }
  out_.commands.clear();
  if (out_.frame_selection) frame_selection();
  out_.frame_selection = false;
}

// ------------------------------------------------------------------------------ scene

scene::BodyRef Editor::ref_of(const std::string& name) const {
  scene::BodyRef r;
  const world::World* w = world();
  if (!w || name.empty()) return r;
  if (int i = w->robot_index(name); i >= 0) return {scene::BodyRef::Kind::Link, i, -1};
  if (int i = w->object_index(name); i >= 0) return {scene::BodyRef::Kind::Object, i, -1};
  if (int i = w->static_index(name); i >= 0) return {scene::BodyRef::Kind::Static, i, -1};
  return r;
}

void Editor::select_body(const std::string& name) {
  sel_.body = name;
}

void Editor::update_scene() {
  const world::World* w = world();
  if (!w) return;
  // What is shown, and the cache key of its scene.
  std::string key = std::to_string(snap_->generation);
  trajectory::WorldState ws;
  const std::vector<bool>* absent = nullptr;
  const trajectory::Trajectory* traj = nullptr;
  Mode m = mode_;
  if (m == Mode::Plan && !snap_->plan) m = Mode::Initial;
  // A replayed state has no geometry: the initial world stands in for it.
  if (m == Mode::State && snap_->detail && snap_->detail->info.id == sel_.state &&
      snap_->detail->world.robots.size() != w->robots.size())
    m = Mode::Initial;
  if (m == Mode::State && !(snap_->detail && snap_->detail->info.id == sel_.state)) {
    if (!scene_key_.empty()) return;  // detail not published yet: keep the last picture
    m = Mode::Initial;
  }
  if (m == Mode::Plan) {
    traj = &snap_->plan->result.coordinated.trajectory;
    t_ = std::clamp(t_, 0.0, traj->duration());
    ws = trajectory::sample(*w, *traj, t_);
    key += "|plan " + fmt("%.4f", t_);
    shown_ = "plan at t = " + fmt("%.2f", t_) + " s";
  } else if (m == Mode::State) {
    ws = snap_->detail->world;
    absent = &snap_->detail->absent;
    // A state's geometry never changes once it exists (re-instantiation makes new states),
    // so its id is the key: a newer detail of the same state (pending actions) draws the same.
    key += "|state " + std::to_string(sel_.state);
    shown_ = "search state " + std::to_string(sel_.state);
  } else {
    ws = edited_initial_state(*w, edits_);
    key += "|initial " + std::to_string(edits_.version);
    shown_ = edits_.empty() ? "initial state" : "initial state (edited, not saved)";
  }
  key += "|" + sel_.body + "|" + std::to_string(sel_.roadmaps_shown) + "|" +
         std::to_string(sel_.roadmap) + ":" + std::to_string(sel_.node) + "|" +
         std::to_string(static_cast<int>(sel_.color_by));
  for (const auto& h : sel_.highlight) key += "," + h;
  for (char v : sel_.roadmap_visible) key += v ? '1' : '0';
  overlay_.update(*snap_, sel_, opt_.headless ? 1e9 + static_cast<double>(snap_->seq) : now_s());
  // The overlays' geometry changes only when a roadmap's is rebuilt (throttled while it grows).
  key += "|overlay " + std::to_string(overlay_.version());
  if (key == scene_key_) return;
  scene_key_ = key;
  scene_ = scene::build_scene(*w, ws, snap_->problem->scenario.camera, meshes_);
  if (absent) {
    std::erase_if(scene_.bodies, [&](const scene::Body& b) {
      return b.ref.kind == scene::BodyRef::Kind::Object && b.ref.index >= 0 &&
             static_cast<std::size_t>(b.ref.index) < absent->size() &&
             (*absent)[static_cast<std::size_t>(b.ref.index)];
    });
  }
  if (traj) scene::add_trajectory(scene_, *w, *traj, t_, meshes_);
  overlay_.append(scene_, *snap_, sel_, meshes_);
  if (!sel_.body.empty()) {
    const scene::BodyRef r = ref_of(sel_.body);
    if (r.index >= 0) scene::highlight(scene_, r);
  }
}

void Editor::render_3d() {
  update_scene();
  if (!world() || !camera_ready_) return;
  // The resolved image of the last render stays on screen while nothing it shows changed: the
  // same scene, camera and viewport size (on llvmpipe a 3D frame is most of a frame's cost).
  const View v = camera_.view();
  const int w = std::max(16, vp_w_), h = std::max(16, vp_h_);
  char view[160];
  std::snprintf(view, sizeof view, "|%.6g %.6g %.6g %.6g %.6g %.6g %.6g %.6g %.6g %.6g|%dx%d",
                v.eye.x(), v.eye.y(), v.eye.z(), v.target.x(), v.target.y(), v.target.z(), v.up.x(),
                v.up.y(), v.up.z(), v.fov_deg, w, h);
  const std::string key = scene_key_ + view;
  if (key == rendered_key_) return;
  rendered_key_ = key;
  renderer_->render(scene_, v, w, h);
  ++renders_;
}

void Editor::pick(float x, float y, float w, float h) {
  if (!world() || w <= 0 || h <= 0) return;
  const View v = camera_.view();
  const Eigen::Vector3f f = (v.target - v.eye).normalized();
  const Eigen::Vector3f r = f.cross(v.up).normalized();
  const Eigen::Vector3f u = r.cross(f);
  const float th = std::tan(v.fov_deg * kPi / 360.0f);
  const float nx = 2 * x / w - 1, ny = 1 - 2 * y / h;
  const Eigen::Vector3f d = (f + r * (nx * th * w / h) + u * (ny * th)).normalized();
  float best = 1e30f;
  const scene::Body* hit = nullptr;
  for (const auto& b : scene_.bodies) {
    if (b.flags & scene::kGhost) continue;
    const float t = ray_body(b, v.eye, d);
    if (t >= 0 && t < best) best = t, hit = &b;
  }
  const world::World& wd = *world();
  if (!hit) {
    sel_.body.clear();
    return;
  }
  const auto i = static_cast<std::size_t>(hit->ref.index);
  switch (hit->ref.kind) {
    case scene::BodyRef::Kind::Static:
      select_body(wd.statics[i].name);
      break;
    case scene::BodyRef::Kind::Link:
      select_body(wd.robots[i].name);
      break;
    case scene::BodyRef::Kind::Object:
      select_body(wd.objects[i].name);
      break;
  }
}

void Editor::frame_selection() {
  if (!world()) return;
  scene::Bounds b;
  const scene::BodyRef r = ref_of(sel_.body);
  for (const auto& body : scene_.bodies) {
    if (body.flags & scene::kGhost) continue;
    if (r.index >= 0 && !(body.ref.kind == r.kind && body.ref.index == r.index)) continue;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3f corner((c & 1) ? 0.5f : -0.5f, (c & 2) ? 0.5f : -0.5f,
                                   (c & 4) ? 0.5f : -0.5f);
      b.extend(body.transform * corner);
    }
  }
  if (b.empty()) return;
  View v = camera_.view();
  const Eigen::Vector3f centre = 0.5f * (b.min + b.max);
  const float radius = std::max(0.2f, 0.5f * (b.max - b.min).norm());
  const Eigen::Vector3f dir = (v.eye - v.target).normalized();
  v.target = centre;
  v.eye = centre + dir * (radius / std::sin(v.fov_deg * kPi / 360.0f)) * 1.1f;
  camera_ = OrbitCamera(v);
}

bool Editor::camera_named(const std::string& name) {
  if (name == "frame") {
    frame_selection();
    return true;
  }
  if (!world()) return false;
  const scene::Scene s = scene::build_scene(*world(), trajectory::initial_state(*world()),
                                            snap_->problem->scenario.camera, meshes_);
  const auto v = camera_preset(name, s);
  if (!v) return false;
  camera_ = OrbitCamera(*v);
  camera_ready_ = true;
  return true;
}

// ------------------------------------------------------------------------------ frame

void Editor::bind_target(int w, int h) {
  if (glfw_) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  } else {
    if (!fbo_ || fbo_w_ != w || fbo_h_ != h) {
      if (!fbo_) glGenFramebuffers(1, &fbo_);
      if (!fbo_tex_) glGenTextures(1, &fbo_tex_);
      glBindTexture(GL_TEXTURE_2D, fbo_tex_);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, fbo_tex_, 0);
      fbo_w_ = w;
      fbo_h_ = h;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  }
  glViewport(0, 0, w, h);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(0.1f, 0.1f, 0.11f, 1);
  glClear(GL_COLOR_BUFFER_BIT);
}

void Editor::frame(float dt, bool draw) {
  snap_ = current();
  on_snapshot();
  keep_recovery();
  if (glfw_) poll_files();
  if (playing_ && snap_->plan) {
    const double dur = snap_->plan->result.coordinated.trajectory.duration();
    mode_ = Mode::Plan;
    t_ += dt * settings_.timeline_speed;
    if (t_ >= dur) {
      if (settings_.timeline_loop) {
        t_ = dur > 0 ? std::fmod(t_, dur) : 0;
      } else {
        t_ = dur;
        playing_ = false;
      }
    }
  }
  export_slice();
  render_3d();
  int fw = width_, fh = height_;
  if (glfw_) glfwGetFramebufferSize(ctx_.window(), &fw, &fh);
  bind_target(fw, fh);
  layer_->begin_frame(fw, fh, dt);
  draw_ui();
  shortcuts();
  layer_->end_frame(draw);
  flush_output();
}

void Editor::shortcuts() {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput || ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId)) return;
  const bool ctrl = io.KeyCtrl, shift = io.KeyShift;
  if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) run_pause();
  if (ImGui::IsKeyPressed(GLFW_KEY_S, false)) {
    if (ctrl) {
      std::string err;
      if (!edits_.empty() && !save_edits(err)) note(err);
      for (auto& d : docs_)
        if (d.text != d.saved && !save_doc(d, err)) note(err);
    } else {
      step(shift ? settings_.step_n : 1);
    }
  }
  if (ImGui::IsKeyPressed(GLFW_KEY_R, false)) {
    if (ctrl)
      reload();
    else
      reset();
  }
  if (ImGui::IsKeyPressed(GLFW_KEY_O, false) && ctrl) want_open_ = true;
  if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) frame_selection();
  if (ImGui::IsKeyPressed(GLFW_KEY_P, false) && snap_->plan) {
    playing_ = !playing_;
    mode_ = Mode::Plan;
    if (playing_ && t_ >= snap_->plan->result.coordinated.trajectory.duration()) t_ = 0;
  }
  if (snap_->plan) {
    const double step_s = shift ? 5.0 : 0.5;
    if (ImGui::IsKeyPressed(GLFW_KEY_LEFT, true))
      t_ = std::max(0.0, t_ - step_s), mode_ = Mode::Plan;
    if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT, true)) t_ += step_s, mode_ = Mode::Plan;
  }
}

// ------------------------------------------------------------------------------ layout

void Editor::draw_ui() {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(io.DisplaySize);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(4 * scale_, 4 * scale_));
  ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(6 * scale_, 4 * scale_));
  const ImGuiWindowFlags host = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_MenuBar |
                                ImGuiWindowFlags_NoSavedSettings |
                                ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoMove;
  ImGui::Begin("##host", nullptr, host);
  ImGui::PopStyleVar();
  menu_bar();
  const float split = 5 * scale_;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float status_h = ImGui::GetFrameHeight();
  const float gap = ImGui::GetStyle().ItemSpacing.y;
  const float body_h = avail.y - status_h - gap;
  float& bottom_h = settings_.bottom_height;
  // Side panels and the bottom panel keep their persisted sizes but never squeeze the
  // viewport below about a third of the window each way.
  const float bh = settings_.show_bottom ? std::min(bottom_h * scale_, body_h * 0.34f) : 0;
  const float top_h = body_h - (settings_.show_bottom ? bh + split + gap : 0);
  float lw = settings_.show_left ? std::min(settings_.left_width * scale_, avail.x * 0.25f) : 0;
  float rw = settings_.show_right ? std::min(settings_.right_width * scale_, avail.x * 0.32f) : 0;
  ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(0, gap));
  if (settings_.show_left) {
    ImGui::BeginChild("##left", ImVec2(lw, top_h), true);
    ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(6 * scale_, 4 * scale_));
    left_column();
    ImGui::PopStyleVar();
    ImGui::EndChild();
    ImGui::SameLine();
    float v = lw;
    splitter("##split-left", true, split, top_h, &v, 120 * scale_, avail.x * 0.25f, 1);
    settings_.left_width = v / scale_;
    ImGui::SameLine();
  }
  const float cw =
      avail.x - lw - rw - (settings_.show_left ? split : 0) - (settings_.show_right ? split : 0);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::BeginChild("##centre", ImVec2(cw, top_h), true,
                    ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  ImGui::PopStyleVar();
  ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(6 * scale_, 4 * scale_));
  centre();
  ImGui::PopStyleVar();
  ImGui::EndChild();
  if (settings_.show_right) {
    ImGui::SameLine();
    float v = rw;
    splitter("##split-right", true, split, top_h, &v, 120 * scale_, avail.x * 0.32f, -1);
    settings_.right_width = v / scale_;
    ImGui::SameLine();
    ImGui::BeginChild("##right", ImVec2(rw, top_h), false);
    ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(6 * scale_, 4 * scale_));
    right_column();
    ImGui::PopStyleVar();
    ImGui::EndChild();
  }
  if (settings_.show_bottom) {
    float v = bh;
    splitter("##split-bottom", false, split, avail.x, &v, 80 * scale_, body_h * 0.34f, -1);
    bottom_h = v / scale_;
    ImGui::BeginChild("##bottom", ImVec2(avail.x, bh), true);
    ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(6 * scale_, 4 * scale_));
    bottom();
    ImGui::PopStyleVar();
    ImGui::EndChild();
  }
  ImGui::PopStyleVar();
  status_bar();
  ImGui::End();
  ImGui::PopStyleVar();
  modals();
}

void Editor::menu_bar() {
  if (!ImGui::BeginMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open scenario...", "Ctrl+O")) want_open_ = true;
    if (ImGui::MenuItem("Open files separately...")) want_separate_ = true;
    if (ImGui::BeginMenu("Recent files", !settings_.recent.empty())) {
      for (const auto& r : settings_.recent)
        if (ImGui::MenuItem(r.c_str())) load(cmd::Load{r, std::nullopt});
      ImGui::EndMenu();
    }
    if (ImGui::MenuItem("Reload", "Ctrl+R", false,
                        !last_load_.scenario.empty() || last_load_.files))
      reload();
    if (ImGui::MenuItem("Save scenario", "Ctrl+S", false, unsaved())) {
      std::string err;
      if (!edits_.empty() && !save_edits(err)) note(err);
      for (auto& d : docs_)
        if (d.text != d.saved && !save_doc(d, err)) note(err);
    }
    if (ImGui::MenuItem("Revert edits", nullptr, false, !edits_.empty())) edits_.clear();
    ImGui::Separator();
    if (ImGui::MenuItem("Export video...", nullptr, false, snap_->plan != nullptr && !export_))
      want_export_ = true;
    ImGui::Separator();
    if (ImGui::MenuItem("Quit")) {
      if (unsaved())
        want_quit_ = true;
      else
        quit_ = true;
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    if (ImGui::MenuItem("Clear selection", nullptr, false, !sel_.body.empty())) sel_.body.clear();
    if (ImGui::MenuItem("Revert edits", nullptr, false, !edits_.empty())) edits_.clear();
    const auto open_file = [&](const char* label, const std::string& f) {
      if (ImGui::MenuItem(label, nullptr, false, !f.empty())) open_doc(f);
    };
    ImGui::Separator();
    open_file("Edit world file", snap_->files.world);
    open_file("Edit domain", snap_->files.domain);
    open_file("Edit problem (goal)", snap_->files.problem);
    open_file("Edit links", snap_->files.links);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    ImGui::MenuItem("Left column", nullptr, &settings_.show_left);
    ImGui::MenuItem("Right column", nullptr, &settings_.show_right);
    ImGui::MenuItem("Search tree", nullptr, &settings_.show_tree);
    ImGui::MenuItem("Inspector", nullptr, &settings_.show_inspector);
    ImGui::MenuItem("Bottom panel", nullptr, &settings_.show_bottom);
    ImGui::Separator();
    ImGui::MenuItem("Roadmaps", nullptr, &sel_.roadmaps_shown);
    if (ImGui::MenuItem("Roadmaps by component", nullptr,
                        sel_.color_by == scene::ColorBy::Component))
      sel_.color_by = sel_.color_by == scene::ColorBy::Component ? scene::ColorBy::RoadType
                                                                 : scene::ColorBy::Component;
    ImGui::Separator();
    for (const char* c : {"scenario", "top", "iso", "front"})
      if (ImGui::MenuItem((std::string("Camera: ") + c).c_str())) camera_named(c);
    if (ImGui::MenuItem("Frame the selection", "F")) frame_selection();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Planner")) {
    const bool loaded = snap_->problem != nullptr && !replay_;
    if (ImGui::MenuItem("Step", "S", false, loaded)) step(1);
    if (ImGui::MenuItem(("Step x" + std::to_string(settings_.step_n)).c_str(), "Shift+S", false,
                        loaded))
      step(settings_.step_n);
    if (ImGui::MenuItem(snap_->phase == Phase::Running ? "Pause" : "Run", "Space", false, loaded))
      run_pause();
    if (ImGui::MenuItem("Reset", "R", false, loaded)) reset();
    ImGui::Separator();
    ImGui::SetNextItemWidth(120 * scale_);
    ImGui::InputScalar("seed", ImGuiDataType_U64, &options_edit_.seed);
    int h = static_cast<int>(options_edit_.heuristic);
    ImGui::SetNextItemWidth(120 * scale_);
    if (ImGui::Combo("heuristic", &h, "hybrid\0symbolic\0relaxed\0none\0"))
      options_edit_.heuristic = static_cast<hybrid::Heuristic>(h);
    int s = static_cast<int>(options_edit_.strategy);
    ImGui::SetNextItemWidth(120 * scale_);
    if (ImGui::Combo("strategy", &s, "plan-guided\0uniform\0"))
      options_edit_.strategy = static_cast<hybrid::Strategy>(s);
    float rnd = static_cast<float>(options_edit_.randomness);
    ImGui::SetNextItemWidth(120 * scale_);
    if (ImGui::SliderFloat("randomness", &rnd, 0, 1, "%.2f")) options_edit_.randomness = rnd;
    ImGui::Checkbox("learning", &options_edit_.learning);
    if (ImGui::MenuItem("Apply and reset", nullptr, false, loaded)) reset();
    if (replay_ && ImGui::MenuItem("Back to the live search")) {
      replay_.reset();
      seen_generation_ = ~0ull;
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem("Shortcuts")) show_help_ = true;
    ImGui::EndMenu();
  }
  // Right-aligned: what is loaded.
  const std::string title =
      snap_->problem ? snap_->problem->scenario.name
                     : (snap_->source.empty() ? "nothing loaded" : base_name(snap_->source));
  const float tw = ImGui::CalcTextSize(title.c_str()).x;
  ImGui::SameLine(ImGui::GetWindowWidth() - tw - 12 * scale_);
  ImGui::TextDisabled("%s", title.c_str());
  ImGui::EndMenuBar();
}

void Editor::left_column() {
  if (ImGui::CollapsingHeader("Scenario", ImGuiTreeNodeFlags_DefaultOpen)) {
    const auto row = [&](const char* what, const std::string& f) {
      ImGui::TextDisabled("%-8s", what);
      ImGui::SameLine();
      if (f.empty()) {
        ImGui::TextDisabled("-");
        return;
      }
      ImGui::PushID(what);
      if (ImGui::Selectable(base_name(f).c_str(), false)) open_doc(f);
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s\n(click: open in the text view)", f.c_str());
      ImGui::PopID();
    };
    if (replay_) {
      ImGui::TextWrapped("Replaying %s: step %d of %d", base_name(replay_->path()).c_str(),
                         replay_step_, replay_->steps());
      ImGui::SetNextItemWidth(-1);
      ImGui::SliderInt("##trace-step", &replay_step_, 0, replay_->steps());
    }
    row("scenario", last_load_.files ? std::string() : snap_->source);
    row("world", snap_->files.world);
    row("domain", snap_->files.domain);
    row("problem", snap_->files.problem);
    row("links", snap_->files.links);
  }
  if (ImGui::CollapsingHeader("Outliner", ImGuiTreeNodeFlags_DefaultOpen)) outliner();
  if (ImGui::CollapsingHeader("Roadmaps", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (snap_->roadmaps.empty())
      ImGui::TextDisabled("no roadmaps yet");
    else
      roadmap_panel(*snap_, sel_, out_);
  }
}

void Editor::outliner() {
  const world::World* w = world();
  if (!w) {
    ImGui::TextDisabled("nothing loaded");
    return;
  }
  const auto item = [&](const std::string& name, const char* suffix) {
    const bool selected = sel_.body == name;
    ImGui::PushID(name.c_str());
    if (ImGui::Selectable((name + suffix).c_str(), selected)) select_body(selected ? "" : name);
    ImGui::PopID();
  };
  if (ImGui::TreeNodeEx("Robots", ImGuiTreeNodeFlags_DefaultOpen)) {
    for (std::size_t r = 0; r < w->robots.size(); ++r) {
      const world::Robot& rb = w->robots[r];
      const bool selected = sel_.body == rb.name;
      const ImGuiTreeNodeFlags f = ImGuiTreeNodeFlags_OpenOnArrow |
                                   ImGuiTreeNodeFlags_SpanAvailWidth |
                                   (selected ? ImGuiTreeNodeFlags_Selected : 0);
      const bool open = ImGui::TreeNodeEx(rb.name.c_str(), f, "%s%s", rb.name.c_str(),
                                          edits_.robots.count(static_cast<int>(r)) ? " *" : "");
      if (ImGui::IsItemClicked() && !ImGui::IsItemToggledOpen())
        select_body(selected ? "" : rb.name);
      if (open) {
        for (const auto& l : rb.links) ImGui::BulletText("%s", l.name.c_str());
        ImGui::TreePop();
      }
    }
    ImGui::TreePop();
  }
  if (ImGui::TreeNodeEx("Objects", ImGuiTreeNodeFlags_DefaultOpen)) {
    for (std::size_t o = 0; o < w->objects.size(); ++o)
      item(w->objects[o].name, edits_.objects.count(static_cast<int>(o)) ? " *" : "");
    ImGui::TreePop();
  }
  if (ImGui::TreeNodeEx("Static bodies", 0)) {
    for (const auto& s : w->statics) item(s.name, "");
    ImGui::TreePop();
  }
  body_editor();
}

void Editor::body_editor() {
  const world::World* w = world();
  if (!w || sel_.body.empty()) return;
  ImGui::Separator();
  ImGui::Text("Selected: %s", sel_.body.c_str());
  if (const int o = w->object_index(sel_.body); o >= 0) {
    const world::Pose cur = edits_.objects.count(o)
                                ? edits_.objects[o]
                                : w->objects[static_cast<std::size_t>(o)].initial;
    double xyz[3], yaw = 0;
    pose_xyz_yaw(cur, xyz, yaw);
    float v[4] = {static_cast<float>(xyz[0]), static_cast<float>(xyz[1]),
                  static_cast<float>(xyz[2]), static_cast<float>(yaw * 180 / kPi)};
    bool changed = false;
    ImGui::TextDisabled("initial pose (drag, or Ctrl+click to type)");
    changed |= ImGui::DragFloat3("x y z", v, 0.01f, -100, 100, "%.3f");
    changed |= ImGui::DragFloat("yaw deg", &v[3], 0.5f, -360, 360, "%.1f");
    if (changed) {
      const double nxyz[3] = {v[0], v[1], v[2]};
      edits_.objects[o] =
          with_xyz_yaw(w->objects[static_cast<std::size_t>(o)].initial, nxyz, v[3] * kPi / 180);
      ++edits_.version;
      mode_ = Mode::Initial;
    }
  } else if (const int r = w->robot_index(sel_.body); r >= 0) {
    const world::Robot& rb = w->robots[static_cast<std::size_t>(r)];
    world::Config q = edits_.robots.count(r) ? edits_.robots[r] : rb.initial;
    q.resize(static_cast<std::size_t>(rb.dof()), 0.0);
    std::vector<std::string> names;
    if (rb.base == world::BaseType::Planar) names = {"base x", "base y", "base yaw"};
    if (rb.base == world::BaseType::Free)
      names = {"base x", "base y", "base z", "qx", "qy", "qz", "qw"};
    for (int j : rb.movable_joints()) names.push_back(rb.joints[static_cast<std::size_t>(j)].name);
    ImGui::TextDisabled("initial configuration");
    bool changed = false;
    const auto movable = rb.movable_joints();
    for (std::size_t i = 0; i < q.size() && i < names.size(); ++i) {
      float f = static_cast<float>(q[i]);
      float lo = -100, hi = 100;
      const std::size_t base = static_cast<std::size_t>(world::base_coords(rb.base));
      if (i >= base) {
        const auto& jt = rb.joints[static_cast<std::size_t>(movable[i - base])];
        lo = static_cast<float>(jt.lower);
        hi = static_cast<float>(jt.upper);
      } else if (i < 2 || (rb.base == world::BaseType::Free && i < 3)) {
        lo = static_cast<float>(rb.position_min[static_cast<Eigen::Index>(i)]);
        hi = static_cast<float>(rb.position_max[static_cast<Eigen::Index>(i)]);
      } else if (rb.base == world::BaseType::Planar) {
        lo = -kPi;
        hi = kPi;
      }
      if (ImGui::DragFloat(names[i].c_str(), &f, 0.01f, lo, hi, "%.3f")) {
        q[i] = f;
        changed = true;
      }
    }
    if (changed) {
      edits_.robots[r] = q;
      ++edits_.version;
      mode_ = Mode::Initial;
    }
  } else {
    ImGui::TextDisabled("static body (not editable here)");
  }
  for (const auto& wn : edit_warnings_)
    ImGui::TextColored(ImVec4(1, 0.55f, 0.3f, 1), "warning: %s", wn.c_str());
  if (!edits_.empty()) {
    if (ImGui::Button("Save scenario")) {
      std::string err;
      if (!save_edits(err)) note(err);
    }
    ImGui::SameLine();
    if (ImGui::Button("Revert")) edits_.clear();
    ImGui::TextDisabled("edits reach the planner when saved");
  }
}

void Editor::centre() {
  if (!ImGui::BeginTabBar("##centre-tabs")) return;
  const ImGuiTabItemFlags vf = select_viewport_tab_ ? ImGuiTabItemFlags_SetSelected : 0;
  select_viewport_tab_ = false;
  if (ImGui::BeginTabItem("Viewport", nullptr, vf)) {
    viewport_tab();
    ImGui::EndTabItem();
  }
  if (snap_->phase == Phase::Error) {
    const ImGuiTabItemFlags ef = select_errors_tab_ ? ImGuiTabItemFlags_SetSelected : 0;
    select_errors_tab_ = false;
    if (ImGui::BeginTabItem("Load errors", nullptr, ef)) {
      errors_tab();
      ImGui::EndTabItem();
    }
  }
  for (auto& d : docs_) {
    if (!d.open) continue;
    const bool dirty = d.text != d.saved;
    const std::string label = base_name(d.path) + (dirty ? " *" : "") + "###" + d.path;
    ImGuiTabItemFlags f = d.select ? ImGuiTabItemFlags_SetSelected : 0;
    if (dirty) f |= ImGuiTabItemFlags_UnsavedDocument;
    d.select = false;
    if (ImGui::BeginTabItem(label.c_str(), dirty ? nullptr : &d.open, f)) {
      doc_tab(d);
      ImGui::EndTabItem();
    }
  }
  std::erase_if(docs_, [](const TextDoc& d) { return !d.open && d.text == d.saved; });
  ImGui::EndTabBar();
}

void Editor::viewport_tab() {
  const ImVec2 size = ImGui::GetContentRegionAvail();
  const ImVec2 fbs = ImGui::GetIO().DisplayFramebufferScale;
  vp_w_ = std::max(16, static_cast<int>(size.x * fbs.x));
  vp_h_ = std::max(16, static_cast<int>(size.y * fbs.y));
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  if (!world() || !camera_ready_) {
    ImGui::Dummy(size);
    const char* msg = snap_->phase == Phase::Loading ? "loading..."
                      : snap_->phase == Phase::Error
                          ? "the load failed: see the Load errors tab"
                          : "File > Open scenario... (Ctrl+O), or drop a scenario .yaml here";
    const ImVec2 ts = ImGui::CalcTextSize(msg);
    ImGui::GetWindowDrawList()->AddText(
        ImVec2(p0.x + (size.x - ts.x) / 2, p0.y + (size.y - ts.y) / 2),
        ImGui::GetColorU32(ImGuiCol_TextDisabled), msg);
    return;
  }
  // The 3D picture is opaque and drawn 1:1: without blending and with nearest sampling (the
  // same picture at a fraction of the fill cost on llvmpipe), then the backend's state is
  // restored.
  ImDrawList* vp_dl = ImGui::GetWindowDrawList();
  vp_dl->AddCallback(
      [](const ImDrawList*, const ImDrawCmd* c) {
        glDisable(GL_BLEND);
        glBindTexture(GL_TEXTURE_2D,
                      static_cast<GLuint>(reinterpret_cast<std::uintptr_t>(c->UserCallbackData)));
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      },
      reinterpret_cast<void*>(static_cast<std::uintptr_t>(renderer_->resolved_texture())));
  ImGui::Image(
      reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(renderer_->resolved_texture())),
      size, ImVec2(0, 1), ImVec2(1, 0));
  vp_dl->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
  // Mouse: left drag orbits, right or middle drag pans, wheel zooms, a click picks.
  const ImGuiIO& io = ImGui::GetIO();
  const bool hovered = ImGui::IsItemHovered();
  if (hovered && io.MouseWheel != 0) camera_.zoom(std::pow(1.12f, -io.MouseWheel));
  if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 3)) {
    camera_.orbit(-io.MouseDelta.x * 0.008f, io.MouseDelta.y * 0.008f);
    vp_dragged_ = true;
  }
  if (hovered && (ImGui::IsMouseDragging(ImGuiMouseButton_Right, 2) ||
                  ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 2)))
    camera_.pan(io.MouseDelta.x / size.y, io.MouseDelta.y / size.y);
  if (hovered && ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
    if (!vp_dragged_) pick(io.MousePos.x - p0.x, io.MousePos.y - p0.y, size.x, size.y);
    vp_dragged_ = false;
  }
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) vp_dragged_ = false;
  // Overlay: what is shown.
  ImDrawList* dl = ImGui::GetWindowDrawList();
  std::string line = shown_;
  if (!sel_.body.empty()) line += "  |  selected: " + sel_.body;
  const ImVec2 ts = ImGui::CalcTextSize(line.c_str());
  const ImVec2 a(p0.x + 6 * scale_, p0.y + 6 * scale_);
  dl->AddRectFilled(ImVec2(a.x - 4 * scale_, a.y - 2 * scale_),
                    ImVec2(a.x + ts.x + 4 * scale_, a.y + ts.y + 2 * scale_),
                    IM_COL32(20, 20, 24, 170), 3 * scale_);
  dl->AddText(a, IM_COL32(235, 235, 235, 255), line.c_str());
  if (!edit_warnings_.empty()) {
    const std::string w = "warning: " + edit_warnings_.front();
    const ImVec2 b(a.x, a.y + ts.y + 8 * scale_);
    const ImVec2 ws = ImGui::CalcTextSize(w.c_str());
    dl->AddRectFilled(ImVec2(b.x - 4 * scale_, b.y - 2 * scale_),
                      ImVec2(b.x + ws.x + 4 * scale_, b.y + ws.y + 2 * scale_),
                      IM_COL32(60, 20, 10, 200), 3 * scale_);
    dl->AddText(b, IM_COL32(255, 170, 110, 255), w.c_str());
  }
}

void Editor::errors_tab() {
  const auto& ds = snap_->diagnostics;
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.45f, 0.4f, 1));
  ImGui::TextWrapped("%s", snap_->message.empty() ? "The load failed." : snap_->message.c_str());
  ImGui::PopStyleColor();
  const float list_h =
      std::min(static_cast<float>(ds.size()) + 0.5f, 6.0f) * ImGui::GetTextLineHeightWithSpacing();
  if (!ds.empty()) {
    ImGui::BeginChild("##diags", ImVec2(0, list_h), false);
    for (std::size_t i = 0; i < ds.size(); ++i) {
      ImGui::PushID(static_cast<int>(i));
      if (ImGui::Selectable(ds[i].str().c_str(), static_cast<int>(i) == error_selected_)) {
        error_selected_ = static_cast<int>(i);
        error_scroll_ = true;
      }
      ImGui::PopID();
    }
    ImGui::EndChild();
  }
  if (ds.empty()) return;
  error_selected_ = std::clamp(error_selected_, 0, static_cast<int>(ds.size()) - 1);
  const Diagnostic& d = ds[static_cast<std::size_t>(error_selected_)];
  ImGui::Separator();
  ImGui::TextDisabled("%s", d.file.c_str());
  if (!d.file.empty()) {
    ImGui::SameLine();
    if (ImGui::SmallButton("Edit this file")) open_doc(d.file);
  }
  error_file_.refresh(d.file);
  ImGui::BeginChild("##error-text", ImVec2(0, 0), true, ImGuiWindowFlags_HorizontalScrollbar);
  if (!error_file_.ok) {
    ImGui::TextDisabled("(cannot read %s)", d.file.c_str());
  } else {
    const float lh = ImGui::GetTextLineHeightWithSpacing();
    if (error_scroll_ && d.line > 0) {
      ImGui::SetScrollY(std::max(0.0f, (d.line - 1) * lh - ImGui::GetWindowHeight() * 0.4f));
      error_scroll_ = false;
    }
    ImGuiListClipper clip;
    clip.Begin(static_cast<int>(error_file_.lines.size()), lh);
    while (clip.Step())
      for (int i = clip.DisplayStart; i < clip.DisplayEnd; ++i) {
        const bool bad = i + 1 == d.line;
        if (bad) {
          const ImVec2 p = ImGui::GetCursorScreenPos();
          ImGui::GetWindowDrawList()->AddRectFilled(
              p, ImVec2(p.x + ImGui::GetWindowWidth() + ImGui::GetScrollX(), p.y + lh),
              IM_COL32(150, 40, 40, 200));
        }
        ImGui::TextDisabled("%4d", i + 1);
        ImGui::SameLine();
        ImGui::TextUnformatted(error_file_.lines[static_cast<std::size_t>(i)].c_str());
        if (bad && d.col > 0) {
          ImGui::SameLine();
          ImGui::TextColored(ImVec4(1, 0.6f, 0.5f, 1), "  <- col %d: %s", d.col, d.message.c_str());
        } else if (bad) {
          ImGui::SameLine();
          ImGui::TextColored(ImVec4(1, 0.6f, 0.5f, 1), "  <- %s", d.message.c_str());
        }
      }
  }
  ImGui::EndChild();
}

void Editor::doc_tab(TextDoc& d) {
  const bool dirty = d.text != d.saved;
  if (ImGui::Button("Save") && dirty) {
    std::string err;
    if (!save_doc(d, err)) note(err);
  }
  ImGui::SameLine();
  if (ImGui::Button("Revert") && dirty) d.text = d.saved;
  ImGui::SameLine();
  ImGui::TextDisabled("%s%s", d.path.c_str(), dirty ? "  (modified; saving reloads it)" : "");
  ImGui::InputTextMultiline("##text", &d.text, ImVec2(-1, -1), ImGuiInputTextFlags_AllowTabInput);
}

void Editor::right_column() {
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float split = 5 * scale_;
  const bool both = settings_.show_tree && settings_.show_inspector;
  float tree_h = both ? avail.y * settings_.tree_fraction : avail.y;
  if (settings_.show_tree) {
    ImGui::BeginChild("##tree", ImVec2(0, tree_h), true);
    ImGui::TextUnformatted("Search tree");
    ImGui::Separator();
    search_tree_panel(*snap_, sel_, out_);
    ImGui::EndChild();
  }
  if (both) {
    splitter("##split-tree", false, split, avail.x, &tree_h, 60 * scale_, avail.y - 60 * scale_, 1);
    settings_.tree_fraction = std::clamp(tree_h / std::max(1.0f, avail.y), 0.1f, 0.9f);
  }
  if (settings_.show_inspector) {
    ImGui::BeginChild("##inspector", ImVec2(0, 0), true);
    ImGui::TextUnformatted("Inspector");
    ImGui::Separator();
    inspector_panel(*snap_, sel_, out_);
    ImGui::EndChild();
  }
}

void Editor::bottom() {
  planner_controls();
  if (!ImGui::BeginTabBar("##bottom-tabs")) return;
  const auto flag = [&](BottomTab t) {
    return tab_request_ && want_tab_ == t ? ImGuiTabItemFlags_SetSelected : 0;
  };
  if (ImGui::BeginTabItem("Timeline", nullptr, flag(BottomTab::Timeline))) {
    timeline();
    ImGui::EndTabItem();
  }
  if (ImGui::BeginTabItem("Log", nullptr, flag(BottomTab::Log))) {
    log_panel(*snap_);
    ImGui::EndTabItem();
  }
  if (ImGui::BeginTabItem("Plots", nullptr, flag(BottomTab::Plots))) {
    plots_panel(*snap_);
    ImGui::EndTabItem();
  }
  tab_request_ = false;
  ImGui::EndTabBar();
}

void Editor::planner_controls() {
  const bool live = snap_->problem != nullptr && !replay_;
  ImGui::BeginDisabled(!live);
  if (ImGui::Button("Step")) step(1);
  ImGui::SameLine();
  if (ImGui::Button(("Step x" + std::to_string(settings_.step_n)).c_str())) step(settings_.step_n);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(70 * scale_);
  ImGui::InputInt("##n", &settings_.step_n, 0, 0);
  settings_.step_n = std::clamp(settings_.step_n, 1, 100000);
  ImGui::SameLine();
  if (ImGui::Button(snap_->phase == Phase::Running ? "Pause" : "Run", ImVec2(60 * scale_, 0)))
    run_pause();
  ImGui::SameLine();
  if (ImGui::Button("Reset")) reset();
  ImGui::SameLine();
  ImGui::TextDisabled("|");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(70 * scale_);
  ImGui::InputScalar("seed", ImGuiDataType_U64, &options_edit_.seed);
  ImGui::SameLine();
  int h = static_cast<int>(options_edit_.heuristic);
  ImGui::SetNextItemWidth(90 * scale_);
  if (ImGui::Combo("heuristic", &h, "hybrid\0symbolic\0relaxed\0none\0"))
    options_edit_.heuristic = static_cast<hybrid::Heuristic>(h);
  ImGui::SameLine();
  int s = static_cast<int>(options_edit_.strategy);
  ImGui::SetNextItemWidth(100 * scale_);
  if (ImGui::Combo("strategy", &s, "plan-guided\0uniform\0"))
    options_edit_.strategy = static_cast<hybrid::Strategy>(s);
  ImGui::SameLine();
  float rnd = static_cast<float>(options_edit_.randomness);
  ImGui::SetNextItemWidth(70 * scale_);
  if (ImGui::SliderFloat("random", &rnd, 0, 1, "%.2f")) options_edit_.randomness = rnd;
  const bool changed = options_edit_.seed != snap_->options.seed ||
                       options_edit_.heuristic != snap_->options.heuristic ||
                       options_edit_.strategy != snap_->options.strategy ||
                       options_edit_.randomness != snap_->options.randomness ||
                       options_edit_.learning != snap_->options.learning;
  if (changed) {
    ImGui::SameLine();
    if (ImGui::Button("Apply (reset)")) reset();
  }
  ImGui::EndDisabled();
}

void Editor::timeline() {
  if (!snap_->plan) {
    ImGui::TextDisabled(
        "No plan yet: the timeline appears once the search finds one (Run, Space).");
    return;
  }
  const world::World& w = *world();
  const hybrid::PlanResult& res = snap_->plan->result;
  const double dur = res.coordinated.trajectory.duration();
  // Controls.
  if (ImGui::Button(playing_ ? "Pause##tl" : "Play##tl", ImVec2(60 * scale_, 0))) {
    playing_ = !playing_;
    mode_ = Mode::Plan;
    if (playing_ && t_ >= dur) t_ = 0;
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(80 * scale_);
  static const float speeds[] = {0.25f, 0.5f, 1, 2, 4, 8};
  int si = 2;
  for (int i = 0; i < 6; ++i)
    if (std::abs(speeds[i] - settings_.timeline_speed) < 1e-3f) si = i;
  if (ImGui::Combo("speed", &si, "0.25x\0000.5x\0001x\0002x\0004x\0008x\0"))
    settings_.timeline_speed = speeds[si];
  ImGui::SameLine();
  ImGui::Checkbox("loop", &settings_.timeline_loop);
  ImGui::SameLine();
  ImGui::Text("t = %.2f / %.2f s   %zu actions", t_, dur, res.coordinated.schedule.size());
  // Tracks: one per robot and per object.
  struct Track {
    std::string name;
    bool robot;
    int index;
  };
  std::vector<Track> tracks;
  for (std::size_t r = 0; r < w.robots.size(); ++r)
    tracks.push_back({w.robots[r].name, true, static_cast<int>(r)});
  for (std::size_t o = 0; o < w.objects.size(); ++o)
    tracks.push_back({w.objects[o].name, false, static_cast<int>(o)});
  const float row_h = ImGui::GetTextLineHeight() + 6 * scale_;
  const float label_w = 130 * scale_;
  ImGui::BeginChild("##tracks", ImVec2(0, 0), false);
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x;
  const float bar_w = std::max(10.0f, width - label_w - 8 * scale_);
  const float axis_h = ImGui::GetTextLineHeight() + 2 * scale_;
  const float total_h = axis_h + row_h * static_cast<float>(tracks.size());
  ImGui::InvisibleButton("##scrub", ImVec2(width, total_h));
  const bool scrub = ImGui::IsItemActive();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float x0 = p0.x + label_w;
  const auto tx = [&](double t) { return x0 + static_cast<float>(dur > 0 ? t / dur : 0) * bar_w; };
  if (scrub) {
    const float mx = ImGui::GetIO().MousePos.x;
    t_ = std::clamp((mx - x0) / bar_w * dur, 0.0, dur);
    mode_ = Mode::Plan;
    playing_ = false;
  }
  // Axis ticks.
  const double tick = dur > 120 ? 20 : dur > 60 ? 10 : dur > 20 ? 5 : dur > 5 ? 1 : 0.5;
  for (double t = 0; t <= dur + 1e-9; t += tick) {
    dl->AddLine(ImVec2(tx(t), p0.y + axis_h - 3 * scale_), ImVec2(tx(t), p0.y + total_h),
                IM_COL32(255, 255, 255, 25));
    const std::string s = fmt("%.0f", t);
    dl->AddText(ImVec2(tx(t) + 2, p0.y), ImGui::GetColorU32(ImGuiCol_TextDisabled), s.c_str());
  }
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    const float y = p0.y + axis_h + row_h * static_cast<float>(k);
    dl->AddRectFilled(ImVec2(x0, y + 1), ImVec2(x0 + bar_w, y + row_h - 1),
                      IM_COL32(255, 255, 255, k % 2 ? 10 : 18));
    dl->AddText(ImVec2(p0.x + 2 * scale_, y + 3 * scale_), ImGui::GetColorU32(ImGuiCol_Text),
                tracks[k].name.c_str());
    for (std::size_t i = 0; i < res.steps.size() && i < res.coordinated.schedule.size(); ++i) {
      const trajectory::PlanStep& st = res.steps[i];
      bool on = false;
      for (const auto& m : st.motions) {
        if (tracks[k].robot && m.robot == tracks[k].index) on = true;
        if (!tracks[k].robot && m.composition.carries(tracks[k].index)) on = true;
      }
      for (const auto& c : st.changes) {
        if (tracks[k].robot && c.robot == tracks[k].index) on = true;
        if (!tracks[k].robot && c.object == tracks[k].index) on = true;
      }
      if (!on) continue;
      const auto& sch = res.coordinated.schedule[i];
      const float a = tx(sch.start), b = std::max(tx(sch.end), a + 2);
      dl->AddRectFilled(ImVec2(a, y + 2), ImVec2(b, y + row_h - 2), action_color(sch.action),
                        2 * scale_);
      std::string label = sch.action;
      if (label.size() > 2 && label.front() == '(') label = label.substr(1, label.size() - 2);
      dl->PushClipRect(ImVec2(a + 2, y), ImVec2(b - 2, y + row_h), true);
      dl->AddText(ImVec2(a + 3 * scale_, y + 3 * scale_), IM_COL32(255, 255, 255, 235),
                  label.c_str());
      dl->PopClipRect();
    }
  }
  // Playhead.
  const float px = tx(t_);
  dl->AddLine(ImVec2(px, p0.y), ImVec2(px, p0.y + total_h), IM_COL32(255, 80, 60, 255), 2 * scale_);
  if (ImGui::IsItemHovered()) {
    for (std::size_t i = 0; i < res.coordinated.schedule.size(); ++i) {
      const auto& sch = res.coordinated.schedule[i];
      const float mx = ImGui::GetIO().MousePos.x;
      if (mx >= tx(sch.start) && mx <= tx(sch.end)) {
        ImGui::SetTooltip("%s  [%.2f, %.2f] s", sch.action.c_str(), sch.start, sch.end);
        break;
      }
    }
  }
  ImGui::EndChild();
}

void Editor::status_bar() {
  const Snapshot& s = *snap_;
  ImGui::PushStyleColor(ImGuiCol_ChildBg, ImGui::GetStyleColorVec4(ImGuiCol_MenuBarBg));
  ImGui::BeginChild("##status", ImVec2(0, ImGui::GetFrameHeight()), false,
                    ImGuiWindowFlags_NoScrollbar);
  ImGui::SetCursorPosY(ImGui::GetCursorPosY() + ImGui::GetStyle().FramePadding.y);
  const ImVec4 col = s.phase == Phase::Error     ? ImVec4(1, 0.45f, 0.4f, 1)
                     : s.phase == Phase::Solved  ? ImVec4(0.45f, 0.9f, 0.5f, 1)
                     : s.phase == Phase::Running ? ImVec4(0.5f, 0.75f, 1, 1)
                                                 : ImVec4(0.85f, 0.85f, 0.85f, 1);
  ImGui::SetCursorPosX(ImGui::GetCursorPosX() + 4 * scale_);
  ImGui::TextColored(col, "%s", replay_ ? "replay" : to_string(s.phase));
  // The roadmaps' own sizes (the counter counts only what the search added); a replayed
  // trace has no roadmaps, only the counter.
  std::uint64_t nodes = 0;
  for (const RoadmapView& r : s.roadmaps) nodes += static_cast<std::uint64_t>(r.node_count());
  if (s.roadmaps.empty()) nodes = s.counters.nodes;
  std::string rest = "  |  step " + std::to_string(s.counters.steps) + "  |  " +
                     std::to_string(s.states.size()) + " states  |  " + std::to_string(nodes) +
                     " roadmap nodes";
  if (timings())
    rest +=
        "  |  " + fmt("%.2f s", s.elapsed_s) + "  |  " + fmt("%.0f", s.checks_per_s) + " checks/s";
  else
    rest += "  |  " + std::to_string(s.collision_checks) + " checks";
  if (s.plan) rest += "  |  plan: " + std::to_string(s.plan->actions.size()) + " actions";
  if (export_) rest += "  |  exporting video";
  ImGui::SameLine();
  ImGui::TextUnformatted(rest.c_str());
  // The worker's message carries timings ("loaded in 10 ms"): not in headless pictures.
  std::string msg = now_s() - note_at_ < 6 ? note_ : (timings() ? s.message : std::string());
  if (s.phase == Phase::Error) msg.clear();  // the error tab shows it
  if (!msg.empty()) {
    ImGui::SameLine();
    ImGui::TextDisabled("  |  %s", msg.c_str());
  }
  ImGui::EndChild();
  ImGui::PopStyleColor();
}

void Editor::modals() {
  const ImVec2 centre(ImGui::GetIO().DisplaySize.x / 2, ImGui::GetIO().DisplaySize.y / 2);
  const auto open = [](bool& want, const char* id) {
    if (want) ImGui::OpenPopup(id);
    want = false;
  };
  open(want_open_, "Open scenario");
  open(want_separate_, "Open files separately");
  open(want_export_, "Export video");
  open(want_reload_, "Files changed on disk");
  open(want_quit_, "Quit with unsaved edits?");
  const ImGuiWindowFlags mf = ImGuiWindowFlags_AlwaysAutoResize;
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Open scenario", nullptr, mf)) {
    ImGui::SetNextItemWidth(420 * scale_);
    const bool enter =
        ImGui::InputText("scenario file", &open_path_, ImGuiInputTextFlags_EnterReturnsTrue);
    for (const auto& r : settings_.recent)
      if (ImGui::Selectable(r.c_str())) open_path_ = r;
    if (ImGui::Button("Open") || enter) {
      if (!open_path_.empty()) load(cmd::Load{open_path_, std::nullopt});
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Open files separately", nullptr, mf)) {
    for (auto [label, f] : {std::pair{"world (YAML)", &separate_.world},
                            std::pair{"domain (PDDL)", &separate_.domain},
                            std::pair{"problem (PDDL)", &separate_.problem},
                            std::pair{"links (YAML)", &separate_.links}}) {
      ImGui::SetNextItemWidth(420 * scale_);
      ImGui::InputText(label, f);
    }
    const bool ok = !separate_.world.empty() && !separate_.domain.empty() &&
                    !separate_.problem.empty() && !separate_.links.empty();
    ImGui::BeginDisabled(!ok);
    if (ImGui::Button("Open")) {
      load(cmd::Load{{}, separate_});
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Export video", nullptr, mf)) {
    if (!export_) {
      ImGui::SetNextItemWidth(320 * scale_);
      ImGui::InputText("MP4 file", &export_path_);
      ImGui::SetNextItemWidth(160 * scale_);
      ImGui::InputInt2("size", export_size_);
      ImGui::SetNextItemWidth(160 * scale_);
      ImGui::InputInt("fps", &export_fps_);
      ImGui::SetNextItemWidth(160 * scale_);
      ImGui::SliderFloat("speed", &export_speed_, 0.25f, 8, "%.2fx");
      ImGui::SetNextItemWidth(160 * scale_);
      ImGui::InputText("encoder", &export_encoder_);
      if (!export_error_.empty())
        ImGui::TextColored(ImVec4(1, 0.45f, 0.4f, 1), "%s", export_error_.c_str());
      if (ImGui::Button("Export"))
        start_export(export_path_, export_size_[0], export_size_[1], export_fps_, export_speed_,
                     export_encoder_);
      ImGui::SameLine();
      if (ImGui::Button("Close")) ImGui::CloseCurrentPopup();
    } else {
      const float frac = export_->frames ? static_cast<float>(export_->next) / export_->frames : 1;
      ImGui::Text("Writing %s", export_->path.c_str());
      ImGui::ProgressBar(
          frac, ImVec2(320 * scale_, 0),
          (std::to_string(export_->next) + " / " + std::to_string(export_->frames) + " frames")
              .c_str());
      if (ImGui::Button("Cancel")) {
        export_.reset();  // the writer destroyed without finish(): no file is left
        note("video export cancelled");
      }
    }
    ImGui::EndPopup();
  }
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Files changed on disk", nullptr, mf)) {
    ImGui::TextUnformatted("These files changed on disk while you have unsaved edits:");
    for (const auto& f : changed_files_) ImGui::BulletText("%s", f.c_str());
    if (ImGui::Button("Reload (discard my edits)")) {
      edits_.clear();
      for (auto& d : docs_) {
        bool ok = false;
        d.text = d.saved = read_text(d.path, ok);
      }
      reload();
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Keep my edits")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Quit with unsaved edits?", nullptr, mf)) {
    ImGui::TextUnformatted("You have unsaved edits (poses, configurations or files).");
    if (ImGui::Button("Save and quit")) {
      std::string err;
      bool ok = edits_.empty() || save_edits(err);
      for (auto& d : docs_)
        if (d.text != d.saved) ok = save_doc(d, err) && ok;
      if (ok)
        quit_ = true;
      else
        note(err);
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Quit without saving")) quit_ = true;
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  if (show_help_) {
    ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::Begin("Shortcuts", &show_help_,
                     ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings)) {
      for (auto [k, v] :
           {std::pair{"Space", "run / pause the search"},
            {"S", "step"},
            {"Shift+S", "step x N"},
            {"R", "reset the search"},
            {"Ctrl+R", "reload the files"},
            {"F", "frame the selection"},
            {"P", "play / pause the timeline"},
            {"Left / Right", "scrub 0.5 s (Shift: 5 s)"},
            {"Ctrl+O", "open a scenario"},
            {"Ctrl+S", "save edits"},
            {"mouse", "left drag: orbit; right / middle drag: pan; wheel: zoom; click: select"}}) {
        ImGui::TextUnformatted(k);
        ImGui::SameLine(120 * scale_);
        ImGui::TextDisabled("%s", v);
      }
    }
    ImGui::End();
  }
}

// ------------------------------------------------------------------------------ video export

void Editor::start_export(const std::string& path, int w, int h, int fps, double speed,
                          const std::string& encoder) {
  export_error_.clear();
  if (!snap_->plan || !snap_->problem) {
    export_error_ = "no plan to export";
    return;
  }
  if (w < 16 || h < 16 || w % 2 || h % 2) {
    export_error_ = "the size must be even, at least 16x16 (yuv420p video)";
    return;
  }
  auto job = std::make_unique<ExportJob>();
  job->problem = snap_->problem;
  job->plan = snap_->plan;
  job->vo.width = w;
  job->vo.height = h;
  job->vo.fps = std::clamp(fps, 1, 240);
  job->vo.encoder = encoder;
  job->speed = std::max(0.01, speed);
  job->path = path;
  job->started = now_s();
  // The scene camera of the whole video: the viewport's camera now.
  job->view = camera_.view();
  const double dur = job->plan->result.coordinated.trajectory.duration();
  job->frames = 1 + static_cast<int>(std::floor(dur / job->speed * job->vo.fps + 1e-9));
  std::string err;
  if (!job->writer.open(path, job->vo, err)) {
    export_error_ = err;
    return;
  }
  if (!export_renderer_) {
    RenderOptions ro;
    ro.samples = software_renderer() ? 1 : 4;
    export_renderer_ = std::make_unique<Renderer>(ro);
  }
  export_ = std::move(job);
}

void Editor::export_slice() {
  if (!export_) return;
  // Frames on the UI thread in slices of ~25 ms, so the window stays responsive.
  const double t0 = now_s();
  ExportJob& j = *export_;
  const world::World& w = j.problem->scenario.world;
  const trajectory::Trajectory& tr = j.plan->result.coordinated.trajectory;
  while (j.next < j.frames && now_s() - t0 < 0.025) {
    const double t = std::min(tr.duration(), j.next * j.speed / j.vo.fps);
    const scene::Scene s =
        scene::build_scene(w, trajectory::sample(w, tr, t), j.problem->scenario.camera, meshes_);
    export_renderer_->render(s, j.view, j.vo.width, j.vo.height);
    Image img;
    export_renderer_->read(img);
    if (!j.writer.push(std::move(img))) {
      note("video export failed: " + j.writer.error());
      export_.reset();
      return;
    }
    ++j.next;
  }
  if (j.next >= j.frames) {
    std::string err;
    if (j.writer.finish(err))
      note("wrote " + j.path + " (" + std::to_string(j.frames) + " frames, " +
           fmt("%.1f s", now_s() - j.started) + ")");
    else
      note("video export failed: " + err);
    export_.reset();
  }
}

// ------------------------------------------------------------------------------ window loop

namespace {

/// For the frame-time measurements: keeps the worker searching flat out (the same search again
/// from the start once it ends) and counts the steps it made.
struct BusyPlanner {
  std::uint64_t restarted = ~0ull;  ///< generation of the run last restarted
  int done = 0, start = 0;
  void begin(const Snapshot& s, PlannerSession& ps) {
    start = s.counters.steps;
    ps.send(cmd::Run{});
  }
  void poll(const Snapshot& s, PlannerSession& ps) {
    if ((s.phase == Phase::Solved || s.phase == Phase::NoPlan) && s.generation != restarted) {
      restarted = s.generation;
      done += s.counters.steps;
      ps.send(cmd::Reset{});
      ps.send(cmd::Run{});
    }
  }
  int steps(const Snapshot& s) const {
    return done + (s.generation != restarted ? s.counters.steps : 0) - start;
  }
};

}  // namespace

int Editor::run_window(const std::vector<ScriptCommand>& commands) {
  GLFWwindow* win = ctx_.window();
  glfwSetWindowUserPointer(win, this);
  glfwSetDropCallback(win, [](GLFWwindow* wnd, int n, const char** paths) {
    auto* ed = static_cast<Editor*>(glfwGetWindowUserPointer(wnd));
    for (int i = 0; i < n; ++i) {
      const std::string p = paths[i];
      const std::string ext = std::filesystem::path(p).extension().string();
      if (ext == ".yaml" || ext == ".yml" || ext == ".cfg") {
        ed->load(cmd::Load{p, std::nullopt});
        return;
      }
      if (ext == ".jsonl") {
        auto r = TraceReplay::load(p);
        if (auto* e = std::get_if<std::string>(&r)) {
          ed->note(*e);
        } else {
          ed->replay_ = std::move(std::get<TraceReplay>(r));
          ed->replay_step_ = ed->replay_->steps();
        }
        return;
      }
      ed->note(p + ": not a scenario (.yaml) or a trace (.jsonl)");
    }
  });
  // --do in the window: the script runs once the scenario is loaded, each command followed by
  // a drawn frame; then the window stays open for the user (or the script's `quit` ends it).
  if (!commands.empty())
    if (const int rc = exec_all(commands); rc != 0) return rc;
  double last = glfwGetTime();
  // --measure-frames: frame times to buffer swap while the worker runs the search flat out.
  std::vector<double> measured;
  int measured_running = 0;
  bool measuring = false;
  BusyPlanner busy_planner;
  long renders0 = 0;
  while (!quit_) {
    const bool busy = snap_->phase == Phase::Running || snap_->phase == Phase::Loading ||
                      playing_ || export_ != nullptr || opt_.measure_frames > 0;
    const double t_frame = glfwGetTime();
    // Idle: wake at least twice a second (file watching); the worker's publications and any
    // input wake the loop at once (glfwPostEmptyEvent from the publish callback).
    if (busy)
      glfwPollEvents();
    else
      glfwWaitEventsTimeout(0.5);
    if (glfwWindowShouldClose(win)) {
      glfwSetWindowShouldClose(win, GLFW_FALSE);
      if (unsaved())
        want_quit_ = true;
      else
        quit_ = true;
    }
    const double now = glfwGetTime();
    const float dt = static_cast<float>(std::clamp(now - last, 1e-4, 0.25));
    last = now;
    frame(dt, true);
    ctx_.swap();
    if (opt_.measure_frames > 0) {
      if (!measuring && snap_->phase == Phase::Ready) {
        measuring = true;
        renders0 = renders_;
        busy_planner.begin(*snap_, *session_);
      } else if (measuring) {
        measured.push_back((glfwGetTime() - t_frame) * 1000);
        measured_running += snap_->phase == Phase::Running;
        busy_planner.poll(*snap_, *session_);
        if (static_cast<int>(measured.size()) >= opt_.measure_frames) quit_ = true;
      } else if (snap_->phase == Phase::Error || glfwGetTime() > 120) {
        std::fprintf(stderr, "asymov edit: --measure-frames: nothing to run (%s)\n",
                     snap_->message.c_str());
        return 30;
      }
    }
  }
  if (!measured.empty()) {
    session_->send(cmd::Pause{});
    std::vector<double> s = measured;
    std::sort(s.begin(), s.end());
    const auto pct = [&](double p) {
      return s[std::min(s.size() - 1, static_cast<std::size_t>(p * static_cast<double>(s.size())))];
    };
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(win, &fw, &fh);
    std::printf(
        "measure-frames: %zu frames at %dx%d in the window, to buffer swap (%d while the planner "
        "ran, %d steps, %ld with a new 3D view): median %.2f ms, p99 %.2f ms, max %.2f ms\n",
        s.size(), fw, fh, measured_running, busy_planner.steps(*current()), renders_ - renders0,
        pct(0.5), pct(0.99), s.back());
  }
  return 0;
}

// ------------------------------------------------------------------------------ scripts

bool Editor::screenshot(const std::string& path, std::string& error) {
  Image img;
  img.width = fbo_w_;
  img.height = fbo_h_;
  img.rgba.resize(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, img.width, img.height, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
  // GL rows are bottom first: flip to top first.
  const std::size_t row = static_cast<std::size_t>(img.width) * 4;
  std::vector<std::uint8_t> tmp(row);
  for (int y = 0; y < img.height / 2; ++y) {
    auto* a = img.rgba.data() + static_cast<std::size_t>(y) * row;
    auto* b = img.rgba.data() + static_cast<std::size_t>(img.height - 1 - y) * row;
    std::copy(a, a + row, tmp.data());
    std::copy(b, b + row, a);
    std::copy(tmp.data(), tmp.data() + row, b);
  }
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
  const std::string png = encode_png(img);
  if (png.empty()) {
    error = path + ": PNG encoding failed";
    return false;
  }
  return write_file_atomic(path, png, error);
}

int Editor::exec(const ScriptCommand& c) {
  const auto fail = [&](const std::string& why, int code = 30) {
    std::fprintf(stderr, "asymov edit: --do: command %d '%s': %s\n", c.position, c.text.c_str(),
                 why.c_str());
    return code;
  };
  const auto wait = [&](double timeout) {
    flush_output();
    const bool ok = session_->wait_idle(timeout);
    snap_ = current();
    on_snapshot();
    return ok;
  };
  const auto arg_i = [&](std::size_t k) { return std::atoll(c.args[k].c_str()); };
  const auto arg_d = [&](std::size_t k) { return std::atof(c.args[k].c_str()); };
  const auto need_problem = [&]() { return snap_->problem != nullptr && !replay_; };
  const std::string& n = c.name;
  if (n == "run-steps" || n == "step") {
    if (!need_problem()) return fail("nothing is loaded (or the load failed)");
    const long long k = c.args.empty() ? 1 : arg_i(0);
    if (k < 1) return fail("the step count must be at least 1");
    post(cmd::Step{static_cast<int>(k)});
    if (n == "run-steps" && !wait(3600)) return fail("the worker did not finish", 20);
    if (n == "step") flush_output();
  } else if (n == "run") {
    if (!need_problem()) return fail("nothing is loaded (or the load failed)");
    const double timeout = c.args.empty() ? 300 : arg_d(0);
    post(cmd::Run{});
    if (!wait(timeout)) {
      session_->send(cmd::Pause{});
      session_->wait_idle(10);
      snap_ = current();
      return fail("not solved within " + fmt("%g", timeout) + " s (" +
                      std::to_string(snap_->counters.steps) + " steps)",
                  20);
    }
    std::fprintf(stderr, "asymov edit: run: %s after %d steps\n", to_string(snap_->phase),
                 snap_->counters.steps);
  } else if (n == "pause") {
    post(cmd::Pause{});
    wait(30);
  } else if (n == "reset") {
    reset();
    wait(60);
  } else if (n == "seed") {
    options_edit_.seed = static_cast<std::uint64_t>(arg_i(0));
    reset();
    wait(60);
  } else if (n == "select-state") {
    const long long k = arg_i(0);
    if (k < 0 || k >= static_cast<long long>(snap_->states.size()))
      return fail("no state " + std::to_string(k) + " (the tree has " +
                  std::to_string(snap_->states.size()) + ")");
    sel_.state = static_cast<int>(k);
    sel_.follow_newest = false;
    mode_ = Mode::State;
    last_sel_state_ = sel_.state;
    post(cmd::Select{sel_.state});
    wait(30);
  } else if (n == "select-body") {
    if (!world() || ref_of(c.args[0]).index < 0) return fail("no body named '" + c.args[0] + "'");
    select_body(c.args[0]);
  } else if (n == "select-node") {
    const long long r = arg_i(0), k = arg_i(1);
    if (r < 0 || r >= static_cast<long long>(snap_->roadmaps.size()))
      return fail("no roadmap " + std::to_string(r));
    if (k < 0 || k >= snap_->roadmaps[static_cast<std::size_t>(r)].node_count())
      return fail("roadmap " + std::to_string(r) + " has no node " + std::to_string(k));
    sel_.roadmap = static_cast<int>(r);
    sel_.node = static_cast<int>(k);
  } else if (n == "scrub") {
    if (!snap_->plan) return fail("no plan yet (run the search first)");
    t_ = std::clamp(arg_d(0), 0.0, snap_->plan->result.coordinated.trajectory.duration());
    mode_ = Mode::Plan;
    want_tab_ = BottomTab::Timeline;
    tab_request_ = true;
  } else if (n == "toggle-roadmaps") {
    sel_.roadmaps_shown = !sel_.roadmaps_shown;
  } else if (n == "roadmaps") {
    if (c.args[0] != "on" && c.args[0] != "off") return fail("expected on or off");
    sel_.roadmaps_shown = c.args[0] == "on";
  } else if (n == "camera") {
    if (!camera_named(c.args[0]))
      return fail("unknown camera '" + c.args[0] + "'; expected " + camera_preset_names() +
                  ", frame");
  } else if (n == "panel") {
    const std::string& p = c.args[0];
    if (c.args[1] != "on" && c.args[1] != "off") return fail("expected on or off");
    const bool on = c.args[1] == "on";
    bool* f = p == "left"        ? &settings_.show_left
              : p == "right"     ? &settings_.show_right
              : p == "bottom"    ? &settings_.show_bottom
              : p == "tree"      ? &settings_.show_tree
              : p == "inspector" ? &settings_.show_inspector
                                 : nullptr;
    if (!f) return fail("unknown panel '" + p + "'; expected left, right, bottom, tree, inspector");
    *f = on;
  } else if (n == "tab") {
    const std::string& t = c.args[0];
    if (t == "timeline")
      want_tab_ = BottomTab::Timeline;
    else if (t == "log")
      want_tab_ = BottomTab::Log;
    else if (t == "plots")
      want_tab_ = BottomTab::Plots;
    else
      return fail("unknown tab '" + t + "'; expected timeline, log, plots");
    tab_request_ = true;
  } else if (n == "frames") {
    const long long k = std::clamp(arg_i(0), 0LL, 1000LL);
    for (long long i = 0; i < k; ++i) script_frame();
  } else if (n == "measure-frames") {
    // The frame-time target (issue 7): whole frames (scene, 3D view, UI), each finished on the
    // GPU (glFinish: headless there is no buffer swap), while the worker runs the search flat
    // out on the other core. Printed; the screenshot is unaffected by the timing.
    if (!need_problem()) return fail("nothing is loaded (or the load failed)");
    const long long k = std::clamp(arg_i(0), 1LL, 100000LL);
    BusyPlanner busy_planner;
    busy_planner.begin(*current(), *session_);
    const long renders0 = renders_;
    std::vector<double> ms;
    int running = 0;
    for (long long i = 0; i < k; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      frame(1.0f / 60.0f, true);
      glFinish();
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      running += snap_->phase == Phase::Running;
      busy_planner.poll(*snap_, *session_);
    }
    session_->send(cmd::Pause{});
    wait(60);
    snap_ = current();
    std::vector<double> sorted = ms;
    std::sort(sorted.begin(), sorted.end());
    const auto pct = [&](double p) {
      return sorted[std::min(sorted.size() - 1,
                             static_cast<std::size_t>(p * static_cast<double>(sorted.size())))];
    };
    std::printf(
        "measure-frames: %lld frames at %dx%d (%d while the planner ran, %d steps, %ld with a "
        "new 3D view): median %.2f ms, p99 %.2f ms, max %.2f ms\n",
        k, width_, height_, running, busy_planner.steps(*current()), renders_ - renders0, pct(0.5),
        pct(0.99), sorted.back());
  } else if (n == "load") {
    load(cmd::Load{c.args[0], std::nullopt});
    wait(opt_.load_timeout_s);
    if (opt_.seed && snap_->problem) {
      options_edit_ = snap_->options;
      options_edit_.seed = *opt_.seed;
      post(cmd::SetOptions{options_edit_});
      wait(30);
    }
  } else if (n == "load-trace") {
    auto r = TraceReplay::load(c.args[0]);
    if (auto* e = std::get_if<std::string>(&r)) return fail(*e, 30);
    replay_ = std::move(std::get<TraceReplay>(r));
    replay_step_ = replay_->steps();
    seen_generation_ = ~0ull;
  } else if (n == "trace-step") {
    if (!replay_) return fail("no trace loaded (load-trace FILE first)");
    const long long k = arg_i(0);
    if (k < 0 || k > replay_->steps())
      return fail("the trace has steps 0 to " + std::to_string(replay_->steps()));
    replay_step_ = static_cast<int>(k);
  } else if (n == "move-object") {
    const world::World* w = world();
    const int o = w ? w->object_index(c.args[0]) : -1;
    if (o < 0) return fail("no object named '" + c.args[0] + "'");
    const double xyz[3] = {arg_d(1), arg_d(2), arg_d(3)};
    double old[3], yaw = 0;
    pose_xyz_yaw(w->objects[static_cast<std::size_t>(o)].initial, old, yaw);
    if (c.args.size() > 4) yaw = arg_d(4);
    edits_.objects[o] = with_xyz_yaw(w->objects[static_cast<std::size_t>(o)].initial, xyz, yaw);
    ++edits_.version;
    mode_ = Mode::Initial;
    select_body(c.args[0]);
    on_snapshot();
    for (const auto& wn : edit_warnings_)
      std::fprintf(stderr, "asymov edit: warning: %s\n", wn.c_str());
  } else if (n == "open-file") {
    const std::string& which = c.args[0];
    const std::string f = which == "world"     ? snap_->files.world
                          : which == "domain"  ? snap_->files.domain
                          : which == "problem" ? snap_->files.problem
                          : which == "links"   ? snap_->files.links
                                               : std::string();
    if (f.empty()) return fail("no " + which + " file (expected world, domain, problem, links)");
    open_doc(f);
  } else if (n == "save") {
    std::string err;
    if (!save_edits(err)) return fail(err, 32);
    wait(opt_.load_timeout_s);
  } else if (n == "quit") {
    quit_ = true;
  }
  return 0;
}

void Editor::script_frame() {
  frame(1.0f / 60.0f, true);
  if (glfw_) ctx_.swap();
}

int Editor::exec_all(const std::vector<ScriptCommand>& commands) {
  // The initial load (and --seed) before the first command.
  flush_output();
  session_->wait_idle(opt_.load_timeout_s);
  snap_ = current();
  on_snapshot();
  if (opt_.seed && snap_->problem && !replay_) {
    options_edit_ = snap_->options;
    options_edit_.seed = *opt_.seed;
    session_->send(cmd::SetOptions{options_edit_});
    session_->wait_idle(30);
  }
  // One frame first: the layout (viewport size) exists before the commands run.
  script_frame();
  for (const auto& c : commands) {
    if (const int rc = exec(c); rc != 0) return rc;
    script_frame();
    if (quit_) break;
  }
  return 0;
}

int Editor::run_script(const std::vector<ScriptCommand>& commands) {
  if (const int rc = exec_all(commands); rc != 0) return rc;
  // Auto-sized windows get their size in their first frame; selections scroll in the next.
  for (int i = 0; i < 3; ++i) frame(1.0f / 60.0f, true);
  const bool load_failed = snap_->phase == Phase::Error;
  if (!opt_.screenshot.empty()) {
    std::string err;
    if (!screenshot(opt_.screenshot, err)) {
      std::fprintf(stderr, "asymov edit: %s\n", err.c_str());
      return 32;
    }
    std::printf("%s: %dx%d, %s, %s\n", opt_.screenshot.c_str(), fbo_w_, fbo_h_,
                snap_->problem ? snap_->problem->scenario.name.c_str() : "nothing loaded",
                shown_.empty() ? to_string(snap_->phase) : shown_.c_str());
  }
  if (load_failed) {
    for (const auto& d : snap_->diagnostics) std::printf("error: %s\n", d.str().c_str());
    return snap_->diagnostics.empty() ? 30
                                      : static_cast<int>(snap_->diagnostics.front().exit_code());
  }
  return 0;
}

// ------------------------------------------------------------------------------ entry

int run_editor(const EditorOptions& o) {
  auto parsed = parse_script(o.script);
  if (auto* e = std::get_if<std::string>(&parsed)) {
    std::fprintf(stderr, "asymov edit: %s\n", e->c_str());
    return 35;
  }
  // The backend is chosen before GLFW is touched: glfwInit fails without a display.
  if (!o.headless && !display_available()) {
    std::fprintf(stderr,
                 "asymov edit: no display (neither DISPLAY nor WAYLAND_DISPLAY is set): the editor "
                 "window cannot open.\n"
                 "  Headless, the editor runs on EGL with a script and a screenshot:\n"
                 "  asymov edit SCENARIO --headless --do \"run-steps 40\" --screenshot out.png\n");
    return kExitNoDisplay;
  }
  ContextOptions co;
  co.width = o.width;
  co.height = o.height;
  co.visible = !o.headless;
  co.title = "aSyMov Studio";
  std::string error;
  auto ctx = create_context(o.headless ? Backend::Egl : Backend::Glfw, co, error);
  if (!ctx) {
    std::fprintf(stderr, "asymov edit: no OpenGL context: %s\n", error.c_str());
    return o.headless ? 40 : kExitNoDisplay;
  }
  try {
    Editor ed(o, *ctx);
    const auto& commands = std::get<std::vector<ScriptCommand>>(parsed);
    return o.headless ? ed.run_script(commands) : ed.run_window(commands);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "asymov edit: internal error: %s (please report it)\n", e.what());
    return 40;
  }
}

}  // namespace asymov::ui
