// Golden images of the editor (tests/golden/README.md): the real editor (ui::run_editor), headless
// on Mesa's llvmpipe over EGL, driven by a script, its whole window (3D view and UI) compared with
// tests/golden/editor-*.png. `--update-goldens` (or ASYMOV_UPDATE_GOLDENS=1) rewrites them.
// Fixed seeds; headless mode shows no wall-clock figure and reads no user settings.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "editor/editor.hpp"
#include "golden_util.hpp"
#include "render/context.hpp"
#include "render/image.hpp"

namespace {

using namespace asymov;

// --- thresholds (README.md "Comparison")
// A pixel differs when one of its channels differs by more than this: the few-LSB changes of
// lighting math between Mesa and LLVM versions stay below it.
constexpr int kPixelTolerance = 8;
// At most this fraction of pixels may differ: text and the 3D view are drawn without
// multisampling (the editor's default on llvmpipe), so only a rare edge pixel flips; a changed
// label or a moved panel changes several thousand of the 518 400 pixels.
constexpr double kMaxDifferentFraction = 0.002;
// Mean channel difference: catches a global shift (theme, lighting) under the tolerance.
constexpr double kMaxMean = 0.5;
// Largest channel difference anywhere: no limit below full contrast — a flipped edge pixel of a
// glyph or of a body is a full-contrast change; the fraction above bounds how many there are.
constexpr int kMaxChannel = 255;

constexpr const char* kSize = "960x540";

using golden::g_skip;
constexpr golden::Thresholds kThresholds{kPixelTolerance, kMaxDifferentFraction, kMaxMean,
                                         kMaxChannel};

std::string source_dir() {
  return ASYMOV_SOURCE_DIR;
}
std::string scenario() {
  return source_dir() + "/assets/scenarios/forklifts-blocked/scenario.yaml";
}

/// Checks once that an EGL llvmpipe context exists (then releases it: the editor makes its own).
class Gl : public ::testing::Environment {
 public:
  void SetUp() override {
    golden::pin_mesa();
    std::string error;
    auto ctx = ui::create_context(ui::Backend::Egl, {}, error);
    if (!ctx) {
      g_skip = "no EGL context (" + error + ")";
      return;
    }
    const std::string r = ui::gl_renderer();
    if (r.find("llvmpipe") == std::string::npos)
      g_skip = "the renderer is '" + r + "', not llvmpipe: the goldens are llvmpipe's";
  }
};

#define SKIP_WITHOUT_LLVMPIPE() ASYMOV_SKIP_WITHOUT_LLVMPIPE("editor golden")

/// Runs the editor headless with `script` and compares its screenshot with editor-NAME.png.
void check_editor(const std::string& name, const std::string& script) {
  const std::string out_dir = ASYMOV_GOLDEN_OUT;
  std::filesystem::create_directories(out_dir);
  const std::string shot = out_dir + "/editor-" + name + ".actual.png";
  ui::EditorOptions o;
  o.scenario = scenario();
  o.headless = true;
  o.width = 960;
  o.height = 540;
  o.script = script;
  o.screenshot = shot;
  o.seed = 1;
  ASSERT_EQ(ui::run_editor(o), 0) << "asymov edit --headless --size " << kSize << " --do \""
                                  << script << "\" failed";
  std::string error;
  const auto actual = ui::read_png(shot, error);
  ASSERT_TRUE(actual) << error;
  std::filesystem::remove(shot);  // written again, beside its diff, when the comparison fails
  golden::check_golden_image("editor-" + name, *actual,
                             source_dir() + "/tests/golden/editor-" + name + ".png", out_dir,
                             kThresholds);
}

TEST(EditorGolden, ScenarioLoaded) {
  SKIP_WITHOUT_LLVMPIPE();
  check_editor("loaded", "");
}

TEST(EditorGolden, MidSearchTreeAndInspector) {
  SKIP_WITHOUT_LLVMPIPE();
  check_editor("mid-search", "run-steps 40; select-state 5");
}

TEST(EditorGolden, SolvedPlanScrubbed) {
  SKIP_WITHOUT_LLVMPIPE();
  check_editor("scrubbed", "run 120; scrub 30; select-body big-box");
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  golden::parse_update_flag(argc, argv);
  ::testing::AddGlobalTestEnvironment(new Gl);
  return RUN_ALL_TESTS();
}
