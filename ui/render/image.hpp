// RGBA8 images: PNG in and out (stb_image / stb_image_write), and the per-channel comparison
// the golden-image tests use (max and mean difference, fraction of pixels over a tolerance, a
// diff image).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace asymov::ui {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  ///< rows top to bottom, 4 bytes a pixel
};

/// PNG file bytes of `img` (RGB when every alpha is 255, else RGBA).
std::string encode_png(const Image& img);
/// Reads a PNG (any channel count, converted to RGBA8); nullopt and `error` on failure.
std::optional<Image> read_png(const std::string& path, std::string& error);

struct ImageDiff {
  bool same_size = false;
  int max_diff = 0;          ///< largest |a - b| over every pixel and RGB channel (0..255)
  double mean_diff = 0;      ///< mean |a - b| over every pixel and RGB channel
  double over_fraction = 0;  ///< fraction of pixels whose largest channel diff > tolerance
  Image diff;                ///< per-pixel visualisation: |a - b| amplified, over-tolerance red
};
/// Compares the RGB channels of a and b; `tolerance` is the per-pixel channel difference above
/// which a pixel counts in over_fraction.
ImageDiff compare(const Image& a, const Image& b, int tolerance);

}  // namespace asymov::ui
