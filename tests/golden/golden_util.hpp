// What the golden-image binaries share (tests/golden/README.md): pinning Mesa's llvmpipe, the
// loud skip without it, the --update-goldens switch, and the comparison of an image with its
// PNG under a binary's thresholds (actual and diff images written on failure).
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "render/image.hpp"

namespace asymov::golden {

/// Set by parse_update_flag: the tests rewrite their goldens instead of comparing.
inline bool g_update = false;
/// Why every test skips (no EGL, not llvmpipe), or "".
inline std::string g_skip;

/// Pins Mesa's software renderer, unless the caller already chose (README.md).
inline void pin_mesa() {
  const char* mesa_vendor = "/usr/share/glvnd/egl_vendor.d/50_mesa.json";
  if (std::filesystem::exists(mesa_vendor))
    setenv("__EGL_VENDOR_LIBRARY_FILENAMES", mesa_vendor, 0);
  setenv("EGL_PLATFORM", "surfaceless", 0);
  setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
  setenv("GALLIUM_DRIVER", "llvmpipe", 0);
}

/// `--update-goldens` among the arguments, or ASYMOV_UPDATE_GOLDENS set (and not "0").
inline void parse_update_flag(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--update-goldens") g_update = true;
  if (const char* e = std::getenv("ASYMOV_UPDATE_GOLDENS"); e && *e && std::string(e) != "0")
    g_update = true;
}

#define ASYMOV_SKIP_WITHOUT_LLVMPIPE(what)                                                \
  do {                                                                                    \
    if (!::asymov::golden::g_skip.empty()) {                                              \
      std::fprintf(stderr, "SKIPPED (%s): %s\n", what, ::asymov::golden::g_skip.c_str()); \
      GTEST_SKIP() << "golden test NOT run: " << ::asymov::golden::g_skip;                \
    }                                                                                     \
  } while (0)

inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

/// A binary's comparison limits (each commented where it is defined).
struct Thresholds {
  int pixel_tolerance = 8;
  double max_different_fraction = 0.003;
  double max_mean = 0.6;
  int max_channel = 128;
};

/// Compares `actual` with `golden` (or, updating, writes it); on failure writes
/// OUT_DIR/NAME.actual.png and OUT_DIR/NAME.diff.png.
inline void check_golden_image(const std::string& name, const ui::Image& actual,
                               const std::string& golden, const std::string& out_dir,
                               const Thresholds& t) {
  if (g_update) {
    write_bytes(golden, ui::encode_png(actual));
    std::printf("updated %s\n", golden.c_str());
    return;
  }
  std::string error;
  const auto expected = ui::read_png(golden, error);
  const auto dump = [&](const ui::Image* diff) {
    std::filesystem::create_directories(out_dir);
    write_bytes(out_dir + "/" + name + ".actual.png", ui::encode_png(actual));
    if (diff) write_bytes(out_dir + "/" + name + ".diff.png", ui::encode_png(*diff));
  };
  if (!expected) {
    dump(nullptr);
    FAIL() << error << "; the actual image is in " << out_dir
           << " (regenerate: tests/golden/README.md)";
  }
  const ui::ImageDiff d = ui::compare(actual, *expected, t.pixel_tolerance);
  if (!d.same_size) {
    dump(nullptr);
    FAIL() << name << ": size " << actual.width << "x" << actual.height << ", golden "
           << expected->width << "x" << expected->height;
  }
  const bool ok = d.over_fraction <= t.max_different_fraction && d.mean_diff <= t.max_mean &&
                  d.max_diff <= t.max_channel;
  if (!ok) dump(&d.diff);
  EXPECT_TRUE(ok) << name << ": different pixels " << 100 * d.over_fraction << " % (limit "
                  << 100 * t.max_different_fraction << " %), mean " << d.mean_diff << " (limit "
                  << t.max_mean << "), max " << d.max_diff << " (limit " << t.max_channel
                  << "); actual and diff images in " << out_dir;
}

}  // namespace asymov::golden
