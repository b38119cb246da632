#pragma once
// Grayscale PNG reading and writing (libpng), for heightmaps and pictures.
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

// Colour images are converted to gray; throws InputError naming the file on failure.
GrayImage read_gray_png(const std::filesystem::path& file);
void write_gray_png(const std::filesystem::path& file, const GrayImage& image);

}  // namespace crossbench::sim
