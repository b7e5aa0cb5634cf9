#include "render/image.hpp"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cstdlib>
#include <string>

namespace asymov::ui {

std::string encode_png(const Image& img) {
  bool opaque = true;
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) opaque = opaque && img.rgba[i] == 255;
  std::vector<std::uint8_t> rgb;
  const std::uint8_t* data = img.rgba.data();
  int comp = 4;
  if (opaque) {
    rgb.resize(static_cast<std::size_t>(img.width) * img.height * 3);
    for (std::size_t p = 0, n = rgb.size() / 3; p < n; ++p)
      for (int c = 0; c < 3; ++c) rgb[p * 3 + c] = img.rgba[p * 4 + c];
    data = rgb.data();
    comp = 3;
  }
  std::string out;
  const auto append = [](void* ctx, void* bytes, int size) {
    static_cast<std::string*>(ctx)->append(static_cast<const char*>(bytes),
                                           static_cast<std::size_t>(size));
  };
  if (!stbi_write_png_to_func(append, &out, img.width, img.height, comp, data, img.width * comp))
    return {};
  return out;
}

std::optional<Image> read_png(const std::string& path, std::string& error) {
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 4);
  if (!data) {
    const char* why = stbi_failure_reason();
    error = path + ": cannot read image (" + (why ? why : "?") + ")";
    return std::nullopt;
  }
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(data, data + static_cast<std::size_t>(w) * h * 4);
  stbi_image_free(data);
  return img;
}

ImageDiff compare(const Image& a, const Image& b, int tolerance) {
  ImageDiff d;
  d.same_size = a.width == b.width && a.height == b.height && a.rgba.size() == b.rgba.size();
  if (!d.same_size) return d;
  d.diff.width = a.width;
  d.diff.height = a.height;
  d.diff.rgba.resize(a.rgba.size());
  std::uint64_t sum = 0, over = 0;
  const std::size_t pixels = a.rgba.size() / 4;
  for (std::size_t p = 0; p < pixels; ++p) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int v = std::abs(int(a.rgba[p * 4 + c]) - int(b.rgba[p * 4 + c]));
      sum += static_cast<std::uint64_t>(v);
      worst = std::max(worst, v);
    }
    d.max_diff = std::max(d.max_diff, worst);
    const bool is_over = worst > tolerance;
    over += is_over;
    // Grey = the expected image, faint; differences amplified 4x; over tolerance in red.
    const std::uint8_t g = static_cast<std::uint8_t>(b.rgba[p * 4 + 1] / 4);
    const std::uint8_t amp = static_cast<std::uint8_t>(std::min(255, worst * 4));
    d.diff.rgba[p * 4 + 0] = is_over ? 255 : std::max(g, amp);
    d.diff.rgba[p * 4 + 1] = is_over ? 0 : std::max(g, amp);
    d.diff.rgba[p * 4 + 2] = is_over ? 0 : std::max(g, amp);
    d.diff.rgba[p * 4 + 3] = 255;
  }
  d.mean_diff = pixels ? double(sum) / double(pixels * 3) : 0;
  d.over_fraction = pixels ? double(over) / double(pixels) : 0;
  return d;
}

}  // namespace asymov::ui
