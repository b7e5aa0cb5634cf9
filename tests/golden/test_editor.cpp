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

bool g_update = false;
std::string g_skip;

std::string source_dir() {
  return ASYMOV_SOURCE_DIR;
}
std::string scenario() {
  return source_dir() + "/assets/scenarios/forklifts-blocked/scenario.yaml";
}

void pin_mesa() {
  const char* mesa_vendor = "/usr/share/glvnd/egl_vendor.d/50_mesa.json";
  if (std::filesystem::exists(mesa_vendor))
    setenv("__EGL_VENDOR_LIBRARY_FILENAMES", mesa_vendor, 0);
  setenv("EGL_PLATFORM", "surfaceless", 0);
  setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
  setenv("GALLIUM_DRIVER", "llvmpipe", 0);
}

/// Checks once that an EGL llvmpipe context exists (then releases it: the editor makes its own).
class Gl : public ::testing::Environment {
 public:
  void SetUp() override {
    pin_mesa();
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

#define SKIP_WITHOUT_LLVMPIPE()                                              \
  do {                                                                       \
    if (!g_skip.empty()) {                                                   \
      std::fprintf(stderr, "SKIPPED (editor golden): %s\n", g_skip.c_str()); \
      GTEST_SKIP() << "golden test NOT run: " << g_skip;                     \
    }                                                                        \
  } while (0)

void write(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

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
  const std::string golden = source_dir() + "/tests/golden/editor-" + name + ".png";
  if (g_update) {
    write(golden, ui::encode_png(*actual));
    std::printf("updated %s\n", golden.c_str());
    return;
  }
  const auto expected = ui::read_png(golden, error);
  ASSERT_TRUE(expected) << error << "; the actual image is " << shot
                        << " (regenerate: tests/golden/README.md)";
  const ui::ImageDiff d = ui::compare(*actual, *expected, kPixelTolerance);
  ASSERT_TRUE(d.same_size) << name << ": size " << actual->width << "x" << actual->height
                           << ", golden " << expected->width << "x" << expected->height;
  const bool ok = d.over_fraction <= kMaxDifferentFraction && d.mean_diff <= kMaxMean &&
                  d.max_diff <= kMaxChannel;
  if (!ok)
    write(out_dir + "/editor-" + name + ".diff.png", ui::encode_png(d.diff));
  else
    std::filesystem::remove(shot);
  EXPECT_TRUE(ok) << name << ": different pixels " << 100 * d.over_fraction << " % (limit "
                  << 100 * kMaxDifferentFraction << " %), mean " << d.mean_diff << " (limit "
                  << kMaxMean << "), max " << d.max_diff << "; actual and diff images in "
                  << out_dir;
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
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--update-goldens") g_update = true;
  if (const char* e = std::getenv("ASYMOV_UPDATE_GOLDENS"); e && *e && std::string(e) != "0")
    g_update = true;
  ::testing::AddGlobalTestEnvironment(new Gl);
  return RUN_ALL_TESTS();
}
