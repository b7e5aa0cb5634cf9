// `asymov render` (a PNG of a scenario, at its initial state or at time t of a plan),
// `asymov export-video` (an MP4 of a plan) and `asymov bench render` (frame time and export
// throughput). All three draw through ui/render on a context chosen at run time: EGL headless
// when there is no display (or --backend egl), a hidden GLFW window otherwise.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "collision/collision.hpp"
#include "commands.hpp"
#include "common/atomic_write.hpp"
#include "common/budget.hpp"
#include "common/diagnostic.hpp"
#include "hybrid/planner.hpp"
#include "hybrid/problem.hpp"
#include "hybrid_cli.hpp"
#include "paths.hpp"
#include "render/context.hpp"
#include "render/imgui_layer.hpp"
#include "render/renderer.hpp"
#include "roadmap/roadmap.hpp"
#include "scene/scene.hpp"
#include "trajectory/trajectory.hpp"
#include "video/video.hpp"
#include "world/scenario.hpp"

namespace asymov::app {

/// Why a render or an export cannot go on: printed, and the exit code.
struct RenderFailure {
  std::string message;
  ExitCode code = ExitCode::Internal;
};

/// The trajectory a timed render or a video shows. With `plan_path` it is the plan file's
/// (asymov-plan/2 or /1, trajectory/trajectory.hpp). Without one the scenario is planned first by
/// the hybrid planner with seed `seed` (the scenario's other planner defaults), as `asymov plan`
/// would, and its coordinated trajectory is used.
std::variant<trajectory::Trajectory, RenderFailure> trajectory_for_video(
    const world::Scenario& sc, const std::string& plan_path, std::uint64_t seed) {
  if (!plan_path.empty()) {
    auto r = trajectory::read_plan(plan_path, sc.world);
    if (auto* d = std::get_if<Diagnostic>(&r)) return RenderFailure{d->str(), d->exit_code()};
    return std::move(std::get<trajectory::PlanFile>(r).trajectory);
  }
  auto loaded = hybrid::load_problem(sc.file);
  if (auto* ds = std::get_if<std::vector<Diagnostic>>(&loaded))
    return RenderFailure{ds->front().str(), ds->front().exit_code()};
  const hybrid::Problem& p = *std::get<std::unique_ptr<hybrid::Problem>>(loaded);
  HybridArgs args;
  args.seed = seed;
  args.seed_given = true;
  hybrid::PlannerOptions opt;
  std::string err;
  if (!parse_hybrid_options(args, p.scenario.planner, opt, err))
    return RenderFailure{err, ExitCode::Usage};
  hybrid::Planner planner(p.task, p.model, *p.checker, opt);
  Budget budget;
  budget.set_timeout(args.timeout);
  const hybrid::Status st = planner.run(args.max_steps, &budget);
  if (st != hybrid::Status::Solved)
    return RenderFailure{sc.file + ": planning (seed " + std::to_string(seed) + ") ended with " +
                             hybrid::to_string(st) + "; no trajectory to render",
                         st == hybrid::Status::NoPlan ? ExitCode::Exhausted : ExitCode::StepLimit};
  std::fprintf(stderr, "%s: planned in %d steps\n", sc.name.c_str(), planner.counters().steps);
  return std::move(planner.post_process().coordinated.trajectory);
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

int fail(const RenderFailure& f) {
  std::fprintf(stderr, "%s\n", f.message.c_str());
  return static_cast<int>(f.code);
}

struct ViewArgs {
  std::string scenario, out, size = "1280x720", plan, camera = "scenario", overlay,
                             backend = "auto";
  std::uint64_t seed = 1;
  std::optional<double> time;
  std::string samples = "auto";
  bool no_shadows = false, no_grid = false, ui = false;
  int roadmap_nodes = 300;
  // export-video
  int fps = 30;
  double speed = 1.0;
  std::string encoder = "libx264", preset = "veryfast";
  int crf = 20;
  bool progress = true;
};

struct Overlays {
  bool roadmaps = false, trajectories = false, labels = false;
};

std::optional<Overlays> parse_overlays(const std::string& s, std::string& error) {
  Overlays o;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    if (item == "roadmaps") {
      o.roadmaps = true;
    } else if (item == "trajectories") {
      o.trajectories = true;
    } else if (item == "labels") {
      o.labels = true;
    } else {
      error = "--overlay: unknown overlay '" + item + "'; expected roadmaps, trajectories, labels";
      return std::nullopt;
    }
  }
  return o;
}

bool parse_size(const std::string& s, int& w, int& h) {
  char x = 0;
  std::istringstream in(s);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || !in.eof()) return false;
  return w >= 16 && h >= 16 && w <= 8192 && h <= 8192;
}

std::variant<world::Scenario, RenderFailure> load(const std::string& path,
                                                  world::MeshCache& meshes) {
  auto loaded = world::load_scenario(path, meshes);
  if (auto* ds = std::get_if<world::Diagnostics>(&loaded)) {
    RenderFailure f;
    for (const auto& d : *ds) {
      f.message += (f.message.empty() ? "" : "\n") + d.str();
      if (f.code == ExitCode::Internal) f.code = d.exit_code();
    }
    return f;
  }
  return std::move(std::get<world::Scenario>(loaded));
}

/// A context and a renderer on it.
struct Gfx {
  std::unique_ptr<ui::GlContext> context;
  std::unique_ptr<ui::Renderer> renderer;
};

std::variant<Gfx, RenderFailure> make_gfx(const std::string& backend, int w, int h,
                                          const ui::RenderOptions& opts) {
  const auto b = ui::parse_backend(backend);
  if (!b)
    return RenderFailure{"--backend: unknown backend '" + backend + "'; expected auto, glfw, egl",
                         ExitCode::Usage};
  Gfx g;
  std::string error;
  ui::ContextOptions co;
  co.width = w;
  co.height = h;
  g.context = ui::create_context(*b, co, error);
  if (!g.context) return RenderFailure{"no OpenGL context: " + error, ExitCode::Internal};
  try {
    g.renderer = std::make_unique<ui::Renderer>(opts);
  } catch (const std::exception& e) {
    return RenderFailure{std::string("renderer: ") + e.what(), ExitCode::Internal};
  }
  return g;
}

/// Roadmap overlays of every robot: a transit PRM of `nodes` nodes each, grown with `seed` on
/// the static world — what the planner's learning steps would start from.
std::vector<scene::RoadmapGraph> build_roadmaps(const world::World& w, int nodes,
                                                std::uint64_t seed) {
  std::vector<scene::RoadmapGraph> out;
  if (w.robots.empty() || nodes <= 0) return out;
  const collision::CollisionModel model(w);
  const collision::Checker checker(model);
  for (std::size_t r = 0; r < w.robots.size(); ++r) {
    roadmap::Params p;
    p.seed = static_cast<std::uint32_t>(seed + r);
    world::Composition comp;
    comp.robot = static_cast<int>(r);
    roadmap::Roadmap rm(checker, comp, roadmap::RoadType::Transit, p);
    rm.extend(nodes);
    out.push_back(scene::graph_of(rm));
  }
  return out;
}

/// Everything one frame shows, but the bodies: built once, appended to every frame's scene.
struct FrameParts {
  const world::Scenario* sc = nullptr;
  Overlays overlays;
  std::vector<scene::RoadmapGraph> roadmaps;
  const trajectory::Trajectory* trajectory = nullptr;  // null: initial state
  std::string camera = "scenario";
};

scene::Scene frame_scene(const FrameParts& f, double t, scene::MeshCache& meshes) {
  const world::World& w = f.sc->world;
  const trajectory::WorldState s =
      f.trajectory ? trajectory::sample(w, *f.trajectory, t) : trajectory::initial_state(w);
  scene::Scene sc = scene::build_scene(w, s, f.sc->camera, meshes);
  for (const auto& g : f.roadmaps) scene::add_roadmap(sc, w, g, scene::ColorBy::Component);
  if (f.overlays.trajectories && f.trajectory)
    scene::add_trajectory(sc, w, *f.trajectory, t, meshes);
  if (f.overlays.labels) scene::add_labels(sc, w, s);
  return sc;
}

std::variant<ui::View, RenderFailure> camera_for(const FrameParts& f, scene::MeshCache& meshes) {
  // Presets fit the bounds of the world at its initial state (one camera for a whole video).
  const scene::Scene s =
      scene::build_scene(f.sc->world, trajectory::initial_state(f.sc->world), f.sc->camera, meshes);
  const auto v = ui::camera_preset(f.camera, s);
  if (!v)
    return RenderFailure{
        "--camera: unknown camera '" + f.camera + "'; expected " + ui::camera_preset_names(),
        ExitCode::Usage};
  return *v;
}

/// --samples: a count, or "auto" — 4, but 1 for a frame sequence (`sequence`: videos, the
/// bench's shipped row) on a software rasteriser, where 4x multisampling makes a frame about 2.5
/// times slower (README "Rendering"). 0 when `s` is neither.
int samples_for(const std::string& s, bool sequence) {
  if (s == "auto") return sequence && ui::software_renderer() ? 1 : 4;
  char* end = nullptr;
  const long n = std::strtol(s.c_str(), &end, 10);
  return end && *end == '\0' && n >= 1 && n <= 16 ? static_cast<int>(n) : 0;
}

ui::RenderOptions render_options(const ViewArgs& a) {
  ui::RenderOptions o;
  o.shadows = !a.no_shadows;
  o.grid = !a.no_grid;
  return o;
}

/// Applies --samples once the context exists (auto depends on the renderer).
std::optional<RenderFailure> apply_samples(Gfx& g, const std::string& samples, bool sequence) {
  const int n = samples_for(samples, sequence);
  if (n == 0)
    return RenderFailure{"--samples: '" + samples + "' is not auto or a count from 1 to 16",
                         ExitCode::Usage};
  ui::RenderOptions o = g.renderer->options();
  o.samples = n;
  g.renderer->set_options(o);
  return std::nullopt;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// ------------------------------------------------------------------------------ render

int run_render(const ViewArgs& a) {
  const auto t0 = Clock::now();
  int w = 0, h = 0;
  if (!parse_size(a.size, w, h))
    return fail(
        {"--size: '" + a.size + "' is not WIDTHxHEIGHT (16 to 8192 each)", ExitCode::Usage});
  std::string error;
  const auto overlays = parse_overlays(a.overlay, error);
  if (!overlays) return fail({error, ExitCode::Usage});
  world::MeshCache wmeshes;
  auto loaded = load(a.scenario, wmeshes);
  if (auto* f = std::get_if<RenderFailure>(&loaded)) return fail(*f);
  const world::Scenario& sc = std::get<world::Scenario>(loaded);

  FrameParts parts;
  parts.sc = &sc;
  parts.overlays = *overlays;
  parts.camera = a.camera;
  // A plan is needed for a time, for the trajectory overlay, or when one is given.
  std::optional<trajectory::Trajectory> traj;
  if (!a.plan.empty() || a.time || overlays->trajectories) {
    auto r = trajectory_for_video(sc, a.plan, a.seed);
    if (auto* f = std::get_if<RenderFailure>(&r)) return fail(*f);
    traj = std::move(std::get<trajectory::Trajectory>(r));
    parts.trajectory = &*traj;
  }
  if (overlays->roadmaps) parts.roadmaps = build_roadmaps(sc.world, a.roadmap_nodes, a.seed);
  const double t = traj ? std::clamp(a.time.value_or(0.0), 0.0, traj->duration()) : 0.0;

  scene::MeshCache meshes;
  const auto view = camera_for(parts, meshes);
  if (auto* f = std::get_if<RenderFailure>(&view)) return fail(*f);
  const scene::Scene s = frame_scene(parts, t, meshes);

  auto gfx_or = make_gfx(a.backend, w, h, render_options(a));
  if (auto* f = std::get_if<RenderFailure>(&gfx_or)) return fail(*f);
  Gfx& gfx = std::get<Gfx>(gfx_or);
  if (auto f = apply_samples(gfx, a.samples, false)) return fail(*f);
  gfx.renderer->render(s, std::get<ui::View>(view), w, h);
  if (a.ui) {
    try {
      ui::ImGuiLayer layer(gfx.context->window());
      for (bool draw : {false, true}) {  // auto-sized windows get their size in frame 1
        layer.begin_frame(w, h);
        ui::status_panel("aSyMov Studio - " + sc.name,
                         {{"scenario", sc.file},
                          {"time", traj ? fmt("%.2f s", t) + " / " + fmt("%.2f s", traj->duration())
                                        : "initial"},
                          {"robots", std::to_string(sc.world.robots.size())},
                          {"objects", std::to_string(sc.world.objects.size())},
                          {"bodies drawn", std::to_string(gfx.renderer->stats().bodies)},
                          {"camera", a.camera}});
        layer.end_frame(draw);
      }
    } catch (const std::exception& e) {
      return fail({std::string("--ui: ") + e.what(), ExitCode::Internal});
    }
  }
  ui::Image img;
  gfx.renderer->read(img);
  const std::string png = ui::encode_png(img);
  if (png.empty()) return fail({a.out + ": PNG encoding failed", ExitCode::Internal});
  if (!write_file_atomic(a.out, png, error)) return fail({error, ExitCode::MissingFile});
  std::printf("%s: %dx%d, %s at t = %.3f s, %d bodies\n", a.out.c_str(), w, h, sc.name.c_str(), t,
              gfx.renderer->stats().bodies);
  std::fprintf(stderr, "renderer: %s on %s; %.3f s\n", ui::gl_renderer().c_str(),
               gfx.context->description().c_str(), seconds_since(t0));
  return 0;
}

// ------------------------------------------------------------------------------ export

void progress_bar(int done, int total, double secs) {
  const int width = 30;
  const int filled = total ? done * width / total : width;
  const double fps = secs > 0 ? done / secs : 0;
  const double eta = fps > 0 ? (total - done) / fps : 0;
  std::fprintf(stderr, "\r[%.*s%.*s] %3d%% %d/%d frames, %.1f fps, ETA %.0f s ", filled,
               "##############################", width - filled, "------------------------------",
               total ? done * 100 / total : 100, done, total, fps, eta);
  std::fflush(stderr);
}

struct ExportResult {
  int frames = 0;
  double seconds = 0;
  double render_seconds = 0;  // scene build + render + readback, summed
};

/// Renders `tr` over its duration into an MP4 at `path` (the command's and the bench's code).
std::variant<ExportResult, RenderFailure> export_video(const FrameParts& parts, Gfx& gfx,
                                                       const ui::View& view,
                                                       const ui::VideoOptions& vo, double speed,
                                                       const std::string& path, bool progress) {
  const auto t0 = Clock::now();
  const double duration = parts.trajectory ? parts.trajectory->duration() : 0;
  // Frames at t = i * speed / fps up to the end, the final pose included; at most 1 000 000
  // (README "Limits": over 9 hours at 30 fps), checked before the count is cast to int.
  const double frame_count = std::floor(duration / speed * vo.fps + 1e-9);
  if (!(frame_count < 1e6))
    return RenderFailure{
        "the video would have more than 1000000 frames (the limit); expected a "
        "larger --speed or a lower --fps",
        ExitCode::InputTooLarge};
  const int frames = 1 + static_cast<int>(frame_count);
  ui::VideoWriter writer;
  std::string error;
  if (!writer.open(path, vo, error)) return RenderFailure{error, ExitCode::Usage};
  scene::MeshCache meshes;
  ExportResult r;
  const bool bar = progress && ::isatty(STDERR_FILENO);
  for (int i = 0; i < frames; ++i) {
    const auto f0 = Clock::now();
    const double t = std::min(duration, i * speed / vo.fps);
    const scene::Scene s = frame_scene(parts, t, meshes);
    gfx.renderer->render(s, view, vo.width, vo.height);
    ui::Image img;
    gfx.renderer->read(img);
    r.render_seconds += seconds_since(f0);
    if (!writer.push(std::move(img))) return RenderFailure{writer.error(), ExitCode::Internal};
    if (bar && (i % 5 == 0 || i + 1 == frames)) progress_bar(i + 1, frames, seconds_since(t0));
  }
  if (bar) std::fputc('\n', stderr);
  if (!writer.finish(error)) return RenderFailure{error, ExitCode::MissingFile};
  r.frames = frames;
  r.seconds = seconds_since(t0);
  return r;
}

int run_export(const ViewArgs& a) {
  int w = 0, h = 0;
  if (!parse_size(a.size, w, h))
    return fail(
        {"--size: '" + a.size + "' is not WIDTHxHEIGHT (16 to 8192 each)", ExitCode::Usage});
  if (w % 2 || h % 2)
    return fail({"--size: " + a.size + " must have an even width and height (yuv420p video)",
                 ExitCode::Usage});
  if (!(a.speed > 0) || !std::isfinite(a.speed))
    return fail({"--speed must be a positive number", ExitCode::Usage});
  std::string error;
  const auto overlays = parse_overlays(a.overlay, error);
  if (!overlays) return fail({error, ExitCode::Usage});
  world::MeshCache wmeshes;
  auto loaded = load(a.scenario, wmeshes);
  if (auto* f = std::get_if<RenderFailure>(&loaded)) return fail(*f);
  const world::Scenario& sc = std::get<world::Scenario>(loaded);
  auto r = trajectory_for_video(sc, a.plan, a.seed);
  if (auto* f = std::get_if<RenderFailure>(&r)) return fail(*f);
  const trajectory::Trajectory traj = std::move(std::get<trajectory::Trajectory>(r));

  FrameParts parts;
  parts.sc = &sc;
  parts.overlays = *overlays;
  parts.camera = a.camera;
  parts.trajectory = &traj;
  if (overlays->roadmaps) parts.roadmaps = build_roadmaps(sc.world, a.roadmap_nodes, a.seed);
  scene::MeshCache meshes;
  const auto view = camera_for(parts, meshes);
  if (auto* f = std::get_if<RenderFailure>(&view)) return fail(*f);
  auto gfx_or = make_gfx(a.backend, w, h, render_options(a));
  if (auto* f = std::get_if<RenderFailure>(&gfx_or)) return fail(*f);
  Gfx& gfx = std::get<Gfx>(gfx_or);
  if (auto f = apply_samples(gfx, a.samples, true)) return fail(*f);

  ui::VideoOptions vo;
  vo.width = w;
  vo.height = h;
  vo.fps = a.fps;
  vo.encoder = a.encoder;
  vo.preset = a.preset;
  vo.crf = a.crf;
  auto done = export_video(parts, gfx, std::get<ui::View>(view), vo, a.speed, a.out, a.progress);
  if (auto* f = std::get_if<RenderFailure>(&done)) return fail(*f);
  const ExportResult& e = std::get<ExportResult>(done);
  std::printf("%s: %d frames, %dx%d at %d fps (%.2f s of plan at speed %g), %s\n", a.out.c_str(),
              e.frames, w, h, a.fps, traj.duration(), a.speed, a.encoder.c_str());
  std::fprintf(stderr, "renderer: %s on %s; %.2f s (%.1f frames/s)\n", ui::gl_renderer().c_str(),
               gfx.context->description().c_str(), e.seconds,
               e.seconds > 0 ? e.frames / e.seconds : 0.0);
  return 0;
}

void add_view_options(CLI::App& app, const std::shared_ptr<ViewArgs>& a) {
  app.add_option("scenario", a->scenario, "Scenario YAML (or a world YAML)")->required();
  app.add_option("--size", a->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  app.add_option("--plan", a->plan,
                 "Plan file (asymov-plan/2 or /1 JSON) whose trajectory to show");
  app.add_option("--seed", a->seed,
                 "Seed of the planning run when no --plan is given (and of the roadmaps overlay)");
  app.add_option("--camera", a->camera, "Camera: scenario, top, iso, front")->capture_default_str();
  app.add_option("--overlay", a->overlay,
                 "Comma-separated overlays: roadmaps, trajectories, labels");
  app.add_option("--roadmap-nodes", a->roadmap_nodes,
                 "Nodes of each robot's roadmap in the roadmaps overlay")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--backend", a->backend, "OpenGL context: auto (EGL without a display), glfw, egl")
      ->capture_default_str();
  app.add_option("--samples", a->samples,
                 "Multisampling: auto (4; 1 for videos on a software renderer) or 1-16")
      ->capture_default_str();
  app.add_flag("--no-shadows", a->no_shadows, "Draw without the shadow map");
  app.add_flag("--no-grid", a->no_grid, "Draw the ground without its grid");
}

// ------------------------------------------------------------------------------ bench

/// A synthetic roadmap of forklift-1 with exactly `edges` edges: a jittered lattice of nodes
/// over its bounds (x, y, θ), each linked to its right, upper and diagonal neighbours, in three
/// components. Drawing cost depends on counts, not on validity, so no collision check is spent.
scene::RoadmapGraph lattice_roadmap(const world::World& w, int robot, int edges) {
  scene::RoadmapGraph g;
  g.robot = robot;
  const world::Robot& r = w.robots[static_cast<std::size_t>(robot)];
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3), angle(-3.14159, 3.14159);
  const int nx = 100, ny = static_cast<int>(std::ceil(edges / 3.0 / nx)) + 1;
  const double x0 = r.position_min.x(), x1 = r.position_max.x(), y0 = r.position_min.y(),
               y1 = r.position_max.y();
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      world::Config q(static_cast<std::size_t>(r.dof()), 0.0);
      q[0] = std::clamp(x0 + (x1 - x0) * (i + 0.5 + jitter(rng)) / nx, x0, x1);
      q[1] = std::clamp(y0 + (y1 - y0) * (j + 0.5 + jitter(rng)) / ny, y0, y1);
      q[2] = angle(rng);
      g.nodes.push_back(q);
      g.component.push_back(i * 3 / nx);
    }
  const auto id = [&](int i, int j) { return j * nx + i; };
  for (int j = 0; j + 1 < ny && static_cast<int>(g.edges.size()) < edges; ++j)
    for (int i = 0; i + 1 < nx && static_cast<int>(g.edges.size()) < edges; ++i)
      for (const auto& e : {std::pair{id(i, j), id(i + 1, j)}, std::pair{id(i, j), id(i, j + 1)},
                            std::pair{id(i, j), id(i + 1, j + 1)}})
        if (static_cast<int>(g.edges.size()) < edges) g.edges.push_back(e);
  return g;
}

/// A 20 s two-forklift trajectory: each drives a loop in its room, lifting its forks.
trajectory::Trajectory bench_trajectory(const world::World& w, double duration) {
  trajectory::Trajectory tr = trajectory::standing(w);
  for (auto& track : tr.robots) {
    const world::Robot& r = w.robots[static_cast<std::size_t>(track.robot)];
    if (r.base != world::BaseType::Planar || r.initial.size() < 3) continue;
    track.t.clear();
    track.q.clear();
    const int n = 200;
    for (int i = 0; i <= n; ++i) {
      const double s = double(i) / n, a = 2 * 3.14159265358979 * s;
      world::Config q = r.initial;
      q[0] = std::clamp(r.initial[0] + 1.2 * std::sin(a), r.position_min.x(), r.position_max.x());
      q[1] = std::clamp(r.initial[1] + 1.2 * (1 - std::cos(a)) - 1.2, r.position_min.y(),
                        r.position_max.y());
      q[2] = a;
      world::normalize(r, q);
      if (q.size() > 3) q[3] = 0.6 * (1 - std::cos(a));
      track.t.push_back(duration * s);
      track.q.push_back(q);
    }
  }
  return tr;
}

/// CPU seconds of the whole process (every thread: llvmpipe's rasterisers, the encoder).
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Timing {
  double mean = 0, median = 0, p95 = 0;
};
Timing summarise(std::vector<double> ms) {
  Timing t;
  if (ms.empty()) return t;
  for (double v : ms) t.mean += v;
  t.mean /= static_cast<double>(ms.size());
  std::sort(ms.begin(), ms.end());
  t.median = ms[ms.size() / 2];
  t.p95 = ms[std::min(ms.size() - 1, ms.size() * 95 / 100)];
  return t;
}

}  // namespace

int run_bench_render() {
  const std::string root = project_root();
  if (root.empty()) {
    std::fprintf(stderr, "asymov bench render: cannot find the assets folder\n");
    return static_cast<int>(ExitCode::MissingFile);
  }
  world::MeshCache wmeshes;
  auto loaded = load(root + "/assets/scenarios/forklifts-blocked/scenario.yaml", wmeshes);
  if (auto* f = std::get_if<RenderFailure>(&loaded)) return fail(*f);
  const world::Scenario& sc = std::get<world::Scenario>(loaded);
  // ASYMOV_BENCH_FRAMES (default 120) frames are timed per row; ASYMOV_BENCH_EXPORT=0 skips the
  // export rows.
  const char* env_frames = std::getenv("ASYMOV_BENCH_FRAMES");
  const char* env_export = std::getenv("ASYMOV_BENCH_EXPORT");
  const int w = 1280, h = 720, edges = 20000, warmup = 10,
            frames = env_frames ? std::max(1, std::atoi(env_frames)) : 120;
  const bool run_export = !(env_export && std::string(env_export) == "0");

  FrameParts parts;
  parts.sc = &sc;
  parts.roadmaps.push_back(lattice_roadmap(sc.world, 0, edges));
  scene::MeshCache meshes;
  const ui::View view = std::get<ui::View>(camera_for(parts, meshes));
  auto gfx_or = make_gfx("auto", w, h, ui::RenderOptions{});
  if (auto* f = std::get_if<RenderFailure>(&gfx_or)) return fail(*f);
  Gfx& gfx = std::get<Gfx>(gfx_or);
  std::printf(
      "asymov bench render: forklifts-blocked at %dx%d, roadmap overlay of %d edges "
      "(%zu nodes, synthetic lattice)\n",
      w, h, edges, parts.roadmaps[0].nodes.size());
  std::printf("renderer: %s on %s\n", ui::gl_description().c_str(),
              gfx.context->description().c_str());
  std::printf("\n%-34s %9s %9s %9s %9s\n", "frame (render to glFinish), ms", "mean", "median",
              "p95", "cpu");

  const scene::Scene s = frame_scene(parts, 0, meshes);
  FrameParts bare = parts;
  bare.roadmaps.clear();
  const scene::Scene s_bare = frame_scene(bare, 0, meshes);
  struct Variant {
    const char* name;
    int samples;
    bool shadows;
    bool overlay;
  };
  // As shipped: what the editor and export-video draw with by default here (--samples auto:
  // no multisampling on a software renderer, 4x on a GPU), shadows and lighting on.
  ui::RenderOptions shipped;
  shipped.samples = samples_for("auto", true);
  const std::string shipped_name =
      "as shipped (MSAA " + (shipped.samples > 1 ? std::to_string(shipped.samples) + "x" : "off") +
      ", shadows)";
  for (const Variant& v : {Variant{shipped_name.c_str(), shipped.samples, true, true},
                           Variant{"  without the roadmap overlay", shipped.samples, true, false},
                           Variant{"  without shadows", shipped.samples, false, true},
                           Variant{"MSAA 4x, shadows", 4, true, true},
                           Variant{"MSAA 4x, without the overlay", 4, true, false}}) {
    ui::RenderOptions o = shipped;
    o.samples = v.samples;
    o.shadows = v.shadows;
    gfx.renderer->set_options(o);
    std::vector<double> ms;
    double cpu0 = 0;
    for (int i = 0; i < warmup + frames; ++i) {
      if (i == warmup) cpu0 = cpu_seconds();
      const auto f0 = Clock::now();
      gfx.renderer->render(v.overlay ? s : s_bare, view, w, h);
      gfx.renderer->finish();
      if (i >= warmup) ms.push_back(1000 * seconds_since(f0));
    }
    const double cpu_ms = 1000 * (cpu_seconds() - cpu0) / frames;
    const Timing t = summarise(ms);
    std::printf("%-34s %9.2f %9.2f %9.2f %9.2f\n", v.name, t.mean, t.median, t.p95, cpu_ms);
  }
  gfx.renderer->set_options(shipped);
  {
    std::vector<double> build, readback;
    ui::Image img;
    for (int i = 0; i < warmup + frames; ++i) {
      auto f0 = Clock::now();
      const scene::Scene s2 = frame_scene(parts, 0, meshes);
      const double b = 1000 * seconds_since(f0);
      gfx.renderer->render(s2, view, w, h);
      gfx.renderer->finish();
      f0 = Clock::now();
      gfx.renderer->read(img);
      if (i >= warmup) build.push_back(b), readback.push_back(1000 * seconds_since(f0));
    }
    const Timing tb = summarise(build), tr = summarise(readback);
    std::printf("%-34s %9.2f %9.2f %9.2f\n", "scene build (CPU)", tb.mean, tb.median, tb.p95);
    std::printf("%-34s %9.2f %9.2f %9.2f\n", "readback (glReadPixels + flip)", tr.mean, tr.median,
                tr.p95);
  }

  // Video export: a 20 s plan at 30 fps, through export_video (the command's own code).
  if (!run_export) return 0;
  const trajectory::Trajectory tr = bench_trajectory(sc.world, 20.0);
  FrameParts vparts;
  vparts.sc = &sc;
  vparts.trajectory = &tr;
  std::printf("\n%-34s %9s %9s %9s\n", "export of a 20 s plan, 30 fps", "wall s", "frames/s", "MB");
  const std::string dir = std::filesystem::temp_directory_path().string();
  for (const std::string& enc : ui::available_encoders()) {
    if (enc == "libopenh264") continue;
    ui::VideoOptions vo;
    vo.width = w;
    vo.height = h;
    vo.encoder = enc;
    const std::string path = dir + "/asymov-bench-" + std::to_string(::getpid()) + ".mp4";
    auto r = export_video(vparts, gfx, view, vo, 1.0, path, false);
    if (auto* f = std::get_if<RenderFailure>(&r)) return fail(*f);
    const ExportResult& e = std::get<ExportResult>(r);
    std::error_code ec;
    const double mb = static_cast<double>(std::filesystem::file_size(path, ec)) / 1e6;
    std::filesystem::remove(path, ec);
    const std::string name = enc + (enc == "libx264" ? " (veryfast, crf 20)" : "");
    std::printf("%-34s %9.2f %9.1f %9.2f   (render+readback %.2f s)\n", name.c_str(), e.seconds,
                e.frames / e.seconds, mb, e.render_seconds);
  }
  std::printf("\ntargets: <= 16 ms a frame as shipped; export <= 20 s wall\n");
  return 0;
}

Runner add_render(CLI::App& app) {
  auto a = std::make_shared<ViewArgs>();
  add_view_options(app, a);
  app.add_option("-o,--output", a->out, "PNG file to write")->required();
  app.add_option("--time", a->time, "Time in the plan, seconds (needs a plan)");
  app.add_flag("--ui", a->ui, "Draw the editor's UI (ImGui) over the view");
  return [a] { return run_render(*a); };
}

Runner add_export_video(CLI::App& app) {
  auto a = std::make_shared<ViewArgs>();
  add_view_options(app, a);
  app.add_option("-o,--output", a->out, "MP4 file to write")->required();
  app.add_option("--fps", a->fps, "Frames per second")
      ->check(CLI::Range(1, 240))
      ->capture_default_str();
  app.add_option("--speed", a->speed, "Plan seconds per video second")->capture_default_str();
  app.add_option("--encoder", a->encoder,
                 "Video encoder: libx264 (H.264, GPL) or mpeg4 (MPEG-4 part 2, LGPL)")
      ->capture_default_str();
  app.add_option("--preset", a->preset, "x264 preset (ultrafast ... veryslow)")
      ->capture_default_str();
  app.add_option("--crf", a->crf, "x264 quality, 0-51 (lower: better)")
      ->check(CLI::Range(0, 51))
      ->capture_default_str();
  app.add_flag("!--no-progress", a->progress, "No progress bar (shown only on a terminal)");
  return [a] { return run_export(*a); };
}

}  // namespace asymov::app
