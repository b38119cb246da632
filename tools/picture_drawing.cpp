#include "tools/picture_drawing.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace crossbench::tools {

Rgb terrain_palette(double u) {
  static const Rgb stops[] = {{0.15, 0.35, 0.55},
                              {0.25, 0.6, 0.35},
                              {0.75, 0.75, 0.35},
                              {0.6, 0.4, 0.25},
                              {0.95, 0.95, 0.95}};
  u = std::clamp(u, 0.0, 1.0) * 4.0;
  const int k = std::min(3, static_cast<int>(u));
  const double f = u - k;
  return {stops[k].r + f * (stops[k + 1].r - stops[k].r),
          stops[k].g + f * (stops[k + 1].g - stops[k].g),
          stops[k].b + f * (stops[k + 1].b - stops[k].b)};
}

std::uint8_t to_byte(double v) {
  return static_cast<std::uint8_t>(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5);
}

double hill_shade(double gx, double gy) {
  const Eigen::Vector3d n = Eigen::Vector3d(-gx, -gy, 1.0).normalized();
  const Eigen::Vector3d light = Eigen::Vector3d(-1.0, 1.0, std::sqrt(2.0)).normalized();
  return 0.35 + 0.65 * std::max(0.0, n.dot(light));
}

void draw_disc(sim::RgbImage& image, double cx, double cy, double radius, Rgb colour,
               double alpha) {
  const int x0 = std::max(0, static_cast<int>(std::floor(cx - radius)));
  const int x1 = std::min(image.width - 1, static_cast<int>(std::ceil(cx + radius)));
  const int y0 = std::max(0, static_cast<int>(std::floor(cy - radius)));
  const int y1 = std::min(image.height - 1, static_cast<int>(std::ceil(cy + radius)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      // Pixel centres at +0.5.
      const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
      if (dx * dx + dy * dy > radius * radius) continue;
      std::uint8_t* p = &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
      p[0] = to_byte((1 - alpha) * p[0] / 255.0 + alpha * colour.r);
      p[1] = to_byte((1 - alpha) * p[1] / 255.0 + alpha * colour.g);
      p[2] = to_byte((1 - alpha) * p[2] / 255.0 + alpha * colour.b);
    }
  }
}

void draw_line(sim::RgbImage& image, Eigen::Vector2d a, Eigen::Vector2d b, double width,
               Rgb colour) {
  const double length = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / 0.5)));
  for (int s = 0; s <= steps; ++s) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(s) / steps);
    draw_disc(image, p.x(), p.y(), 0.5 * width, colour);
  }
}

}  // namespace crossbench::tools
