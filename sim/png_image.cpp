#include "sim/png_image.hpp"

#include <png.h>

#include <cstdio>
#include <cstring>
#include <memory>

#include "robot/input_error.hpp"

namespace crossbench::sim {
namespace {

using robot::InputError;
using robot::InputProblem;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

GrayImage read_gray_png(const std::filesystem::path& file) {
  auto fail = [&](const std::string& what) {
    return InputError(InputProblem{file.string(), 0, 0, "", what});
  };
  std::unique_ptr<std::FILE, FileCloser> fp(std::fopen(file.c_str(), "rb"));
  if (!fp) throw fail("cannot open PNG file");
  png_byte signature[8];
  if (std::fread(signature, 1, 8, fp.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    throw fail("not a PNG file");
  }
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw fail("out of memory reading PNG");
  }
  GrayImage image;
  std::vector<png_bytep> rows;
  // libpng reports errors by longjmp; nothing with a destructor is created below this point
  // until the jump target is gone.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw fail("corrupt PNG file");
  }
  png_init_io(png, fp.get());
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const int color = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (color & PNG_COLOR_MASK_ALPHA) png_set_strip_alpha(png);
  if (color == PNG_COLOR_TYPE_RGB || color == PNG_COLOR_TYPE_RGB_ALPHA ||
      color == PNG_COLOR_TYPE_PALETTE) {
    png_set_rgb_to_gray_fixed(png, 1, -1, -1);
  }
  if (depth == 16) png_set_swap(png);  // host order on little-endian machines
  png_read_update_info(png, info);
  image.width = static_cast<int>(png_get_image_width(png, info));
  image.height = static_cast<int>(png_get_image_height(png, info));
  image.bit_depth = png_get_bit_depth(png, info) == 16 ? 16 : 8;
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  std::vector<png_byte> data(row_bytes * image.height);
  rows.resize(image.height);
  for (int r = 0; r < image.height; ++r) rows[r] = data.data() + r * row_bytes;
  png_read_image(png, rows.data());
  png_destroy_read_struct(&png, &info, nullptr);

  image.pixels.resize(static_cast<std::size_t>(image.width) * image.height);
  for (int r = 0; r < image.height; ++r) {
    for (int c = 0; c < image.width; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * image.width + c;
      if (image.bit_depth == 16) {
        std::uint16_t v;
        std::memcpy(&v, data.data() + r * row_bytes + 2 * c, 2);
        image.pixels[i] = v;
      } else {
        image.pixels[i] = data[r * row_bytes + c];
      }
    }
  }
  return image;
}

namespace {
// Writes rows of `bytes_per_row` bytes, already in PNG byte order.
void write_png(const std::filesystem::path& file, int width, int height, int bit_depth,
               int color_type, const std::vector<png_byte>& data, std::size_t bytes_per_row) {
  std::unique_ptr<std::FILE, FileCloser> fp(std::fopen(file.c_str(), "wb"));
  if (!fp) throw std::runtime_error("cannot write " + file.string());
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("out of memory writing " + file.string());
  }
  std::vector<png_bytep> rows(height);
  for (int r = 0; r < height; ++r) rows[r] = const_cast<png_byte*>(data.data()) + r * bytes_per_row;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("cannot write " + file.string());
  }
  png_init_io(png, fp.get());
  png_set_IHDR(png, info, width, height, bit_depth, color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Pictures of run records: zlib's fastest level writes them several times faster than its
  // default, for files a little larger. No row filter: libpng's adaptive choice among the
  // five was half of the writing, and on these pictures of flat colours the unfiltered rows
  // compress better at that level (the flagship's five: 795 -> 661 kB).
  png_set_compression_level(png, 1);
  png_set_filter(png, 0, PNG_FILTER_NONE);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}
}  // namespace

void write_gray_png(const std::filesystem::path& file, const GrayImage& image) {
  const int bytes = image.bit_depth == 16 ? 2 : 1;
  std::vector<png_byte> data(static_cast<std::size_t>(image.width) * image.height * bytes);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    if (bytes == 2) {
      data[2 * i] = static_cast<png_byte>(image.pixels[i] >> 8);  // PNG is big-endian
      data[2 * i + 1] = static_cast<png_byte>(image.pixels[i] & 0xFF);
    } else {
      data[i] = static_cast<png_byte>(image.pixels[i]);
    }
  }
  write_png(file, image.width, image.height, image.bit_depth, PNG_COLOR_TYPE_GRAY, data,
            static_cast<std::size_t>(image.width) * bytes);
}

void write_rgb_png(const std::filesystem::path& file, const RgbImage& image) {
  const std::vector<png_byte> data(image.rgb.begin(), image.rgb.end());
  write_png(file, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, data,
            static_cast<std::size_t>(image.width) * 3);
}

}  // namespace crossbench::sim

namespace crossbench::sim {

RgbImage read_rgb_png(const std::filesystem::path& file) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, file.c_str()))
    throw InputError(
        InputProblem{file.string(), 0, 0, "", std::string("cannot read PNG: ") + png.message});
  png.format = PNG_FORMAT_RGB;
  RgbImage image(static_cast<int>(png.width), static_cast<int>(png.height));
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr)) {
    png_image_free(&png);
    throw InputError(
        InputProblem{file.string(), 0, 0, "", std::string("corrupt PNG: ") + png.message});
  }
  return image;
}

}  // namespace crossbench::sim
