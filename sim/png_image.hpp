#pragma once
// PNG reading (grayscale) and writing (grayscale and colour) with libpng, for heightmaps
// and pictures.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace crossbench::sim {

struct GrayImage {
  int width = 0;
  int height = 0;
  int bit_depth = 8;                  // 8 or 16
  std::vector<std::uint16_t> pixels;  // row-major, top row first
  double max_value() const { return bit_depth == 16 ? 65535.0 : 255.0; }
};

// 8-bit RGB, row-major, top row first.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // 3 bytes per pixel
  RgbImage() = default;
  RgbImage(int w, int h, std::uint8_t fill = 0)
      : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, fill) {}
  void set(int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    std::uint8_t* p = &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
    p[0] = r;
    p[1] = g;
    p[2] = b;
  }
};

// Colour images are converted to gray; throws InputError naming the file on failure.
GrayImage read_gray_png(const std::filesystem::path& file);
// Any PNG as 8-bit RGB (composited on black if it has alpha).
RgbImage read_rgb_png(const std::filesystem::path& file);
void write_gray_png(const std::filesystem::path& file, const GrayImage& image);
void write_rgb_png(const std::filesystem::path& file, const RgbImage& image);

}  // namespace crossbench::sim
