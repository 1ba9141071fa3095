// RGBA8 images: PNG in and out (stb, libstb-dev) and the tolerant comparison the golden-image
// tests use.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sightline::gui {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // top row first

  const std::uint8_t* at(int x, int y) const { return &rgba[(std::size_t(y) * width + x) * 4]; }
};

// Writes a PNG (deterministic bytes for the same pixels); false on I/O failure.
bool write_png(const std::string& path, const Image& img);
std::optional<Image> read_png(const std::string& path);

struct ImageDiff {
  bool same_size = false;
  std::size_t pixels = 0;
  std::size_t differing = 0;  // pixels whose largest channel difference exceeds the tolerance
  int max_channel_diff = 0;
  double fraction() const { return same_size && pixels ? double(differing) / double(pixels) : 1.0; }
};
ImageDiff compare_images(const Image& a, const Image& b, int tolerance);

}  // namespace sightline::gui
