#include "tools/map_pictures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include "sim/elevation_raster.hpp"
#include "sim/geotiff_file.hpp"
#include "sim/png_image.hpp"
#include "tools/picture_drawing.hpp"

namespace crossbench::tools {

namespace {

using mapping::CellIndex;
using sim::RgbImage;

// The crop: cells [x0, x0 + width) x [y0, y0 + height), image row 0 at the top (max y).
struct Crop {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  CellIndex cell(int px, int py) const { return {x0 + px, y0 + height - 1 - py}; }
  bool pixel(const Eigen::Vector2d& p, double res, int& px, int& py) const {
    px = static_cast<int>(std::floor(p.x() / res)) - x0;
    py = height - 1 - (static_cast<int>(std::floor(p.y() / res)) - y0);
    return px >= 0 && py >= 0 && px < width && py < height;
  }
};

Crop seen_area(const mapping::HeightGrid& heights, const mapping::OccupancyGrid& occupancy) {
  const mapping::GridWindow& w = heights.window;
  int lo_x = std::numeric_limits<int>::max(), lo_y = lo_x;
  int hi_x = std::numeric_limits<int>::min(), hi_y = hi_x;
  for (int j = 0; j < w.cells(); ++j) {
    for (int i = 0; i < w.cells(); ++i) {
      const CellIndex c = w.at(i, j);
      const std::size_t k = w.index(c);
      if (heights.state[k] == mapping::HeightState::kUnknown && occupancy.flags()[k] == 0) continue;
      lo_x = std::min(lo_x, c.x), hi_x = std::max(hi_x, c.x);
      lo_y = std::min(lo_y, c.y), hi_y = std::max(hi_y, c.y);
    }
  }
  Crop crop;
  if (lo_x > hi_x) return crop;
  const int margin = static_cast<int>(std::lround(1.0 / w.resolution()));
  crop.x0 = std::max(lo_x - margin, w.origin().x);
  crop.y0 = std::max(lo_y - margin, w.origin().y);
  crop.width = std::min(hi_x + margin, w.origin().x + w.cells() - 1) - crop.x0 + 1;
  crop.height = std::min(hi_y + margin, w.origin().y + w.cells() - 1) - crop.y0 + 1;
  return crop;
}

// Robust height range of the known cells: 1st to 99th percentile.
std::pair<double, double> height_range(const mapping::HeightGrid& g, const Crop& crop) {
  std::vector<float> h;
  for (int py = 0; py < crop.height; ++py) {
    for (int px = 0; px < crop.width; ++px) {
      const CellIndex c = crop.cell(px, py);
      if (g.state_at(c) != mapping::HeightState::kUnknown) h.push_back(g.height[g.window.index(c)]);
    }
  }
  if (h.empty()) return {0.0, 1.0};
  std::sort(h.begin(), h.end());
  const double lo = h[h.size() / 100], hi = h[h.size() - 1 - h.size() / 100];
  return {lo, std::max(hi, lo + 0.1)};
}

// Lambert shading from the north-west, 45 deg up, on the cell's height gradient.
double cell_shade(const mapping::HeightGrid& g, CellIndex c) {
  const auto h = [&](int dx, int dy) {
    const CellIndex q{c.x + dx, c.y + dy};
    return g.state_at(q) != mapping::HeightState::kUnknown ? double(g.height[g.window.index(q)])
                                                           : double(g.height[g.window.index(c)]);
  };
  const double res = g.window.resolution();
  const double gx = (h(1, 0) - h(-1, 0)) / (2 * res), gy = (h(0, 1) - h(0, -1)) / (2 * res);
  return tools::hill_shade(gx, gy);
}

void draw_path(RgbImage& image, const Crop& crop, double res,
               const std::vector<Eigen::Vector2d>& path) {
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double length = (path[k] - path[k - 1]).norm();
    const int steps = std::max(1, static_cast<int>(length / (0.5 * res)));
    for (int s = 0; s <= steps; ++s) {
      const Eigen::Vector2d p = path[k - 1] + (path[k] - path[k - 1]) * (double(s) / steps);
      int px, py;
      if (crop.pixel(p, res, px, py)) image.set(px, py, 230, 30, 30);
    }
  }
}

void write_map_server(const std::filesystem::path& dir, const mapping::OccupancyGrid& grid,
                      const mapping::OccupancyConfig& config, const Crop& crop) {
  // map_server's trinary convention: 0 occupied, 254 free, 205 unknown (occluded included),
  // with negate 0 and the thresholds that separate them.
  std::ofstream pgm(dir / "occupancy.pgm", std::ios::binary);
  pgm << "P5\n" << crop.width << " " << crop.height << "\n255\n";
  std::string pixels;  // written at once: a put() per pixel went through the stream's checks
  pixels.reserve(static_cast<std::size_t>(crop.width) * crop.height);
  for (int py = 0; py < crop.height; ++py) {
    for (int px = 0; px < crop.width; ++px) {
      const mapping::CellState s = grid.state(crop.cell(px, py), config);
      const unsigned char v = s == mapping::CellState::kOccupied ? 0
                              : s == mapping::CellState::kFree   ? 254
                                                                 : 205;
      pixels.push_back(static_cast<char>(v));
    }
  }
  pgm.write(pixels.data(), static_cast<std::streamsize>(pixels.size()));
  const double res = grid.window().resolution();
  std::ofstream yaml(dir / "occupancy.yaml");
  yaml << "image: occupancy.pgm\nresolution: " << res << "\norigin: [" << crop.x0 * res << ", "
       << crop.y0 * res << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

// Axonometric view from the south-west, 35 deg above the horizon: every known cell is a
// splat of its shaded colour, drawn with a depth buffer so nearer cells hide farther ones.
RgbImage axonometric(const mapping::HeightGrid& g, const Crop& crop, double lo, double hi) {
  const double res = g.window.resolution();
  const double azimuth = -0.25 * M_PI - M_PI / 2, elevation = 35.0 * M_PI / 180.0;
  // Camera axes: right, up, and towards the viewer.
  const Eigen::Vector3d forward(std::cos(elevation) * std::cos(azimuth + M_PI),
                                std::cos(elevation) * std::sin(azimuth + M_PI),
                                -std::sin(elevation));
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  const double exaggeration = 1.0;
  const int width = 1200, height = 900;
  // Fit the crop's corners.
  double u0 = 1e18, u1 = -1e18, v0 = 1e18, v1 = -1e18;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d p((crop.x0 + ((k & 1) ? crop.width : 0)) * res,
                            (crop.y0 + ((k & 2) ? crop.height : 0)) * res, (k & 4) ? hi : lo);
    u0 = std::min(u0, p.dot(right)), u1 = std::max(u1, p.dot(right));
    v0 = std::min(v0, p.dot(up)), v1 = std::max(v1, p.dot(up));
  }
  const double scale = 0.95 * std::min(width / (u1 - u0), height / (v1 - v0));
  RgbImage image(width, height, 255);
  std::vector<float> depth(static_cast<std::size_t>(width) * height,
                           std::numeric_limits<float>::max());
  const int splat = std::max(1, static_cast<int>(std::ceil(scale * res * 0.8)));
  for (int py = 0; py < crop.height; ++py) {
    for (int px = 0; px < crop.width; ++px) {
      const CellIndex c = crop.cell(px, py);
      if (g.state_at(c) == mapping::HeightState::kUnknown) continue;
      const Eigen::Vector2d xy = g.window.centre_of(c);
      const double z = g.height[g.window.index(c)] * exaggeration;
      const Eigen::Vector3d p(xy.x(), xy.y(), z);
      const int u = static_cast<int>((p.dot(right) - u0) * scale + 0.025 * width);
      const int v = static_cast<int>(height - ((p.dot(up) - v0) * scale + 0.025 * height));
      const float d = static_cast<float>(p.dot(forward));
      Rgb colour = terrain_palette((z - lo) / (hi - lo));
      double shade = cell_shade(g, c);
      if (g.state_at(c) == mapping::HeightState::kOccluded) shade *= 0.55;
      for (int dy = 0; dy < splat; ++dy) {
        for (int dx = -splat / 2; dx <= splat / 2; ++dx) {
          const int x = u + dx, y = v + dy;
          if (x < 0 || y < 0 || x >= width || y >= height) continue;
          float& dd = depth[static_cast<std::size_t>(y) * width + x];
          if (d >= dd) continue;
          dd = d;
          image.set(x, y, to_byte(colour.r * shade), to_byte(colour.g * shade),
                    to_byte(colour.b * shade));
        }
      }
    }
  }
  return image;
}

}  // namespace

navigation::CostMap composite_cost_map(mapping::MapBuilder& maps,
                                       const navigation::PlanningGridConfig& grid,
                                       const navigation::CostMapConfig& cost) {
  // As the navigator plans: pooled to the planning grid, crossability there, the cost map.
  const mapping::HeightGrid planning =
      navigation::planning_grid(maps.composite_elevation().grid(), grid);
  mapping::CrossabilityMap crossability(planning.window, maps.config().limits);
  crossability.update_all(planning);
  return navigation::build_cost_map(planning, crossability, cost);
}

MapPictures write_map_pictures(const std::filesystem::path& dir, mapping::MapBuilder& maps,
                               const std::vector<Eigen::Vector2d>& path,
                               const navigation::CostMap& cost_map) {
  const mapping::HeightGrid& heights = maps.composite_elevation().grid();
  const mapping::OccupancyGrid& occupancy = maps.composite_occupancy().grid();
  const mapping::CrossabilityMap& crossability = maps.composite_crossability();
  const auto& config = maps.config();
  const Crop crop = seen_area(heights, occupancy);
  if (crop.width <= 0 || crop.height <= 0) return {};
  const double res = heights.window.resolution();
  RgbImage cost(crop.width, crop.height);
  sim::ElevationRaster raster;
  raster.width = crop.width;
  raster.height = crop.height;
  raster.dx = res;
  raster.dy = -res;
  raster.x0 = (crop.x0 + 0.5) * res;
  raster.y0 = (crop.y0 + crop.height - 0.5) * res;
  raster.heights.assign(static_cast<std::size_t>(crop.width) * crop.height,
                        std::numeric_limits<float>::quiet_NaN());

  RgbImage occ(crop.width, crop.height);
  RgbImage elev(crop.width, crop.height);
  RgbImage cross(crop.width, crop.height);
  const auto [lo, hi] = height_range(heights, crop);
  for (int py = 0; py < crop.height; ++py) {
    for (int px = 0; px < crop.width; ++px) {
      const CellIndex c = crop.cell(px, py);
      switch (occupancy.state(c, config.occupancy)) {
        case mapping::CellState::kFree:
          occ.set(px, py, 235, 235, 230);
          break;
        case mapping::CellState::kOccupied:
          occ.set(px, py, 25, 25, 30);
          break;
        case mapping::CellState::kOccluded:
          occ.set(px, py, 235, 140, 40);
          break;
        case mapping::CellState::kUnknown:
          occ.set(px, py, 95, 110, 140);
          break;
      }
      const mapping::HeightState hs = heights.state_at(c);
      if (hs != mapping::HeightState::kUnknown)
        raster.heights[static_cast<std::size_t>(py) * crop.width + px] =
            heights.height[heights.window.index(c)];
      const Eigen::Vector2d centre = heights.window.centre_of(c);
      const float k = cost_map.cost(cost_map.window().cell_of(centre.x(), centre.y()));
      if (std::isinf(k)) {
        cost.set(px, py, 110, 20, 35);
      } else {
        // Green (free) through yellow to red (the drivability cost's top, 1, and beyond).
        const double u = std::clamp(k / 1.5, 0.0, 1.0);
        Rgb c2 = u < 0.5 ? Rgb{0.25 + 1.3 * u, 0.7, 0.3}
                         : Rgb{0.9, 0.7 - 1.1 * (u - 0.5), 0.3 - 0.4 * (u - 0.5)};
        if (hs == mapping::HeightState::kUnknown) c2 = {0.37 + 0.1 * u, 0.43, 0.55};
        cost.set(px, py, to_byte(c2.r), to_byte(c2.g), to_byte(c2.b));
      }
      if (hs == mapping::HeightState::kUnknown) {
        elev.set(px, py, 40, 40, 48);
      } else {
        const Rgb colour =
            terrain_palette((heights.height[heights.window.index(c)] - lo) / (hi - lo));
        double shade = cell_shade(heights, c);
        if (hs == mapping::HeightState::kOccluded) shade *= 0.55;  // estimated, not seen
        elev.set(px, py, to_byte(colour.r * shade), to_byte(colour.g * shade),
                 to_byte(colour.b * shade));
      }
      switch (crossability.summary(c)) {
        case mapping::CrossingSummary::kAllHeadings:
          cross.set(px, py, 60, 170, 75);
          break;
        case mapping::CrossingSummary::kSomeHeadings:
          cross.set(px, py, 235, 200, 60);
          break;
        case mapping::CrossingSummary::kNoHeading:
          cross.set(px, py, 200, 50, 45);
          break;
        case mapping::CrossingSummary::kUnknown:
          cross.set(px, py, 95, 110, 140);
          break;
      }
    }
  }
  draw_path(occ, crop, res, path);
  draw_path(elev, crop, res, path);
  draw_path(cross, crop, res, path);
  sim::write_rgb_png(dir / "occupancy.png", occ);
  sim::write_rgb_png(dir / "elevation.png", elev);
  sim::write_rgb_png(dir / "crossability.png", cross);
  sim::write_rgb_png(dir / "elevation_3d.png", axonometric(heights, crop, lo, hi));
  draw_path(cost, crop, res, path);
  sim::write_rgb_png(dir / "cost.png", cost);
  write_map_server(dir, occupancy, config.occupancy, crop);
  sim::write_geotiff(dir / "elevation.tif", raster);
  MapPictures pictures;
  pictures.files = {"occupancy.png",    "elevation.png", "crossability.png", "cost.png",
                    "elevation_3d.png", "occupancy.pgm", "occupancy.yaml",   "elevation.tif"};
  pictures.min = Eigen::Vector2d(crop.x0, crop.y0) * res;
  pictures.max = Eigen::Vector2d(crop.x0 + crop.width, crop.y0 + crop.height) * res;
  return pictures;
}

}  // namespace crossbench::tools
