// Golden-image tests (tests/golden/README.md): fixed scenes rendered headlessly on Mesa's
// llvmpipe, compared with the PNGs beside this file. `--update-goldens` (or
// ASYMOV_UPDATE_GOLDENS=1) rewrites them instead.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "golden_util.hpp"
#include "render/context.hpp"
#include "render/image.hpp"
#include "render/imgui_layer.hpp"
#include "render/renderer.hpp"
#include "scene/scene.hpp"
#include "trajectory/trajectory.hpp"
#include "world/scenario.hpp"

namespace {

using namespace asymov;

// --- thresholds (README.md "Comparison")
// A pixel differs when one of its channels differs by more than this: the few-LSB changes of
// pow / exp / fog math between Mesa and LLVM versions stay below it.
constexpr int kPixelTolerance = 8;
// At most this fraction of pixels may differ: edge pixels whose 4x MSAA coverage flips when a
// transform changes in its last float bit (a few hundred of the 230 400 pixels).
constexpr double kMaxDifferentFraction = 0.003;
// Mean channel difference over the image: catches a global shift (lighting, background colour)
// that stays under the per-pixel tolerance everywhere.
constexpr double kMaxMean = 0.6;
// Largest channel difference anywhere: one or two flipped samples of four change an edge pixel
// by at most half the contrast; a body missing or moved changes it by all of it.
constexpr int kMaxChannel = 128;

constexpr int kWidth = 640, kHeight = 360;

using golden::g_skip;
constexpr golden::Thresholds kThresholds{kPixelTolerance, kMaxDifferentFraction, kMaxMean,
                                         kMaxChannel};

std::string source_dir() {
  return ASYMOV_SOURCE_DIR;
}
std::string golden_dir() {
  return source_dir() + "/tests/golden";
}

/// One EGL context and renderer for the whole binary.
class Gl : public ::testing::Environment {
 public:
  void SetUp() override {
    golden::pin_mesa();
    std::string error;
    context_ = ui::create_context(ui::Backend::Egl, {}, error);
    if (!context_) {
      g_skip = "no EGL context (" + error + ")";
      return;
    }
    const std::string r = ui::gl_renderer();
    if (r.find("llvmpipe") == std::string::npos) {
      g_skip = "the renderer is '" + r + "', not llvmpipe: the goldens are llvmpipe's";
      return;
    }
    renderer_ = std::make_unique<ui::Renderer>();
    std::printf("golden tests on %s (%s)\n", ui::gl_description().c_str(),
                context_->description().c_str());
  }
  void TearDown() override {
    renderer_.reset();
    context_.reset();
  }
  static ui::Renderer& renderer() { return *renderer_; }

 private:
  static std::unique_ptr<ui::GlContext> context_;
  static std::unique_ptr<ui::Renderer> renderer_;
};
std::unique_ptr<ui::GlContext> Gl::context_;
std::unique_ptr<ui::Renderer> Gl::renderer_;

#define SKIP_WITHOUT_LLVMPIPE() ASYMOV_SKIP_WITHOUT_LLVMPIPE("golden")

world::Scenario load(const std::string& name) {
  static world::MeshCache meshes;
  auto r =
      world::load_scenario(source_dir() + "/assets/scenarios/" + name + "/scenario.yaml", meshes);
  if (auto* ds = std::get_if<world::Diagnostics>(&r)) {
    ADD_FAILURE() << name << ": " << (ds->empty() ? "?" : ds->front().str());
    return {};
  }
  return std::get<world::Scenario>(std::move(r));
}

/// Compares with (or, updating, writes) tests/golden/NAME.png.
void check_golden(const std::string& name, const ui::Image& actual) {
  golden::check_golden_image(name, actual, golden_dir() + "/" + name + ".png", ASYMOV_GOLDEN_OUT,
                             kThresholds);
}

ui::Image render(const scene::Scene& s, const ui::View& v, const ui::RenderOptions& o = {}) {
  ui::Renderer& r = Gl::renderer();
  r.set_options(o);
  r.render(s, v, kWidth, kHeight);
  ui::Image img;
  r.read(img);
  return img;
}

ui::Image render_initial(const world::Scenario& sc) {
  scene::MeshCache meshes;
  const scene::Scene s =
      scene::build_scene(sc.world, trajectory::initial_state(sc.world), sc.camera, meshes);
  return render(s, s.camera);
}

/// A roadmap whose every coordinate is a fixed function of its index (no RNG, no planner):
/// 24 x 14 nodes over forklift-1's bounds, a bent lattice of edges, three components.
scene::RoadmapGraph lattice(const world::World& w) {
  scene::RoadmapGraph g;
  g.robot = 0;
  const world::Robot& r = w.robots[0];
  const int nx = 24, ny = 14;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double fx = (i + 0.5 + 0.3 * std::sin(1.7 * i + 2.3 * j)) / nx;
      const double fy = (j + 0.5 + 0.3 * std::cos(2.1 * i - 1.3 * j)) / ny;
      world::Config q(static_cast<std::size_t>(r.dof()), 0.0);
      q[0] = r.position_min.x() + fx * (r.position_max.x() - r.position_min.x());
      q[1] = r.position_min.y() + fy * (r.position_max.y() - r.position_min.y());
      g.nodes.push_back(q);
      g.component.push_back(i < 11 ? 0 : (j < 5 ? 1 : 2));
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * nx + i;
      if (i + 1 < nx && i != 10) g.edges.emplace_back(a, a + 1);
      if (j + 1 < ny && !(i >= 11 && j == 4)) g.edges.emplace_back(a, a + nx);
      if (i + 1 < nx && j + 1 < ny && (i + j) % 3 == 0 && i != 10)
        g.edges.emplace_back(a, a + nx + 1);
    }
  return g;
}

TEST(Golden, ForkliftsBlocked) {
  SKIP_WITHOUT_LLVMPIPE();
  check_golden("forklifts-blocked", render_initial(load("forklifts-blocked")));
}

TEST(Golden, ForkliftsDoor) {
  SKIP_WITHOUT_LLVMPIPE();
  check_golden("forklifts-door", render_initial(load("forklifts-door")));
}

TEST(Golden, HanoiP0) {
  SKIP_WITHOUT_LLVMPIPE();
  check_golden("hanoi-p0", render_initial(load("hanoi-p0")));
}

TEST(Golden, HanoiP0bis) {
  SKIP_WITHOUT_LLVMPIPE();
  check_golden("hanoi-p0bis", render_initial(load("hanoi-p0bis")));
}

TEST(Golden, RoadmapOverlayTopCamera) {
  SKIP_WITHOUT_LLVMPIPE();
  const world::Scenario sc = load("forklifts-blocked");
  scene::MeshCache meshes;
  scene::Scene s =
      scene::build_scene(sc.world, trajectory::initial_state(sc.world), sc.camera, meshes);
  scene::add_roadmap(s, sc.world, lattice(sc.world), scene::ColorBy::Component);
  const auto v = ui::camera_preset("top", s);
  ASSERT_TRUE(v);
  check_golden("forklifts-blocked-roadmap", render(s, *v));
}

TEST(Golden, MidPlanGhostsLabelsHighlight) {
  SKIP_WITHOUT_LLVMPIPE();
  const world::Scenario sc = load("forklifts-blocked");
  auto plan = trajectory::read_plan(golden_dir() + "/two-forklifts.plan.json", sc.world);
  ASSERT_TRUE(std::holds_alternative<trajectory::PlanFile>(plan))
      << std::get<Diagnostic>(plan).str();
  const trajectory::Trajectory& tr = std::get<trajectory::PlanFile>(plan).trajectory;
  const double t = 3.0;
  const trajectory::WorldState ws = trajectory::sample(sc.world, tr, t);
  scene::MeshCache meshes;
  scene::Scene s = scene::build_scene(sc.world, ws, sc.camera, meshes);
  scene::add_trajectory(s, sc.world, tr, t, meshes);
  scene::add_labels(s, sc.world, ws);
  scene::highlight(s, {scene::BodyRef::Kind::Object, sc.world.object_index("big-box"), -1});
  check_golden("forklifts-blocked-mid-plan", render(s, s.camera));
}

TEST(Golden, HanoiIsoCameraNoShadows) {
  SKIP_WITHOUT_LLVMPIPE();
  const world::Scenario sc = load("hanoi-p0");
  scene::MeshCache meshes;
  const scene::Scene s =
      scene::build_scene(sc.world, trajectory::initial_state(sc.world), sc.camera, meshes);
  const auto v = ui::camera_preset("iso", s);
  ASSERT_TRUE(v);
  ui::RenderOptions o;
  o.shadows = false;
  check_golden("hanoi-p0-iso", render(s, *v, o));
}

TEST(Golden, RoadmapNoMultisampling) {
  // The path videos and the editor take on llvmpipe (--samples auto): drawn straight into the
  // resolved image, no multisample resolve.
  SKIP_WITHOUT_LLVMPIPE();
  const world::Scenario sc = load("forklifts-blocked");
  scene::MeshCache meshes;
  scene::Scene s =
      scene::build_scene(sc.world, trajectory::initial_state(sc.world), sc.camera, meshes);
  scene::add_roadmap(s, sc.world, lattice(sc.world), scene::ColorBy::RoadType);
  ui::RenderOptions o;
  o.samples = 1;
  check_golden("forklifts-blocked-roadmap-1x", render(s, s.camera, o));
}

TEST(Golden, ImGuiStatusPanel) {
  SKIP_WITHOUT_LLVMPIPE();
  const world::Scenario sc = load("forklifts-blocked");
  scene::MeshCache meshes;
  const scene::Scene s =
      scene::build_scene(sc.world, trajectory::initial_state(sc.world), sc.camera, meshes);
  ui::Renderer& r = Gl::renderer();
  r.set_options({});
  r.render(s, s.camera, kWidth, kHeight);
  {
    ui::ImGuiLayer layer;
    for (bool draw : {false, true}) {  // ImGui sizes auto-resized windows in their first frame
      layer.begin_frame(kWidth, kHeight, 1.0f / 60.0f);
      ui::status_panel("aSyMov Studio - forklifts-blocked",
                       {{"time", "initial"}, {"robots", "2"}, {"objects", "2"}});
      layer.end_frame(draw);
    }
  }
  ui::Image img;
  r.read(img);
  check_golden("forklifts-blocked-ui", img);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  golden::parse_update_flag(argc, argv);
  ::testing::AddGlobalTestEnvironment(new Gl);
  return RUN_ALL_TESTS();
}
