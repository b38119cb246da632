#pragma once
// What the pictures of maps, previews and plots share: the terrain palette, Lambert hill
// shading, and discs and lines drawn on an RGB image.
#include <Eigen/Core>
#include <cstdint>

#include "sim/png_image.hpp"

namespace crossbench::tools {

struct Rgb {
  double r, g, b;  // 0..1
};

// Low (blue-green) through green and ochre to high (white), u in 0..1.
Rgb terrain_palette(double u);

std::uint8_t to_byte(double v);

// Lambert shading from the north-west, 45 deg up, of a surface with height gradient (gx, gy);
// 0.35 (in shadow) to 1.
double hill_shade(double gx, double gy);

// Pixels within `radius` of (cx, cy), with `alpha` 0..1 of the colour blended over the image.
void draw_disc(sim::RgbImage& image, double cx, double cy, double radius, Rgb colour,
               double alpha = 1.0);
// A line of the given width between two pixel positions.
void draw_line(sim::RgbImage& image, Eigen::Vector2d a, Eigen::Vector2d b, double width,
               Rgb colour);

}  // namespace crossbench::tools
