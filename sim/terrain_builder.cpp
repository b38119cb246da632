#include "sim/terrain_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "robot/input_error.hpp"
#include "robot/mesh_file.hpp"
#include "sim/elevation_raster.hpp"
#include "sim/geotiff_file.hpp"
#include "sim/png_image.hpp"
#include "sim/random_stream.hpp"

namespace crossbench::sim {
namespace {

using robot::InputError;
using robot::InputProblem;

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};

class Builder {
 public:
  Builder(const TerrainConfig& config, std::uint64_t seed) : config_(config), seed_(seed) {
    const double res = config.resolution_m;
    const int nx = static_cast<int>(std::lround(config.size_x_m / res)) + 1;
    const int ny = static_cast<int>(std::lround(config.size_y_m / res)) + 1;
    const Eigen::Vector2d origin(-(nx - 1) * res / 2.0, -(ny - 1) * res / 2.0);
    field_ = Heightfield(origin, res, nx, ny, 0.f);
  }

  Heightfield build() {
    for (std::size_t i = 0; i < config_.generators.size(); ++i) {
      const RandomStream random(seed_, "terrain[" + std::to_string(i) + "]");
      std::visit(Overloaded{
                     [&](const FlatTerrain& g) { add_flat(g); },
                     [&](const PlaneTerrain& g) { add_plane(g); },
                     [&](const FractalTerrain& g) { add_fractal(g, random); },
                     [&](const CraterTerrain& g) { add_craters(g, random); },
                     [&](const RockTerrain& g) { add_rocks(g, random); },
                     [&](const StepTerrain& g) { add_step(g); },
                     [&](const RampTerrain& g) { add_ramp(g); },
                     [&](const HeightmapTerrain& g) { add_heightmap(g); },
                     [&](const GeoTiffTerrain& g) { add_geotiff(g); },
                     [&](const MeshTerrain& g) { add_mesh(g); },
                 },
                 config_.generators[i]);
    }
    for (int iy = 0; iy < field_.ny(); ++iy) {
      for (int ix = 0; ix < field_.nx(); ++ix) {
        if (!std::isfinite(field_.at(ix, iy))) {
          throw InputError(
              InputProblem{"", 0, 0, "terrain", "generators gave a non-finite height"});
        }
      }
    }
    return std::move(field_);
  }

 private:
  template <class F>
  void for_each_node(F&& f) {
    for (int iy = 0; iy < field_.ny(); ++iy) {
      for (int ix = 0; ix < field_.nx(); ++ix) {
        field_.at(ix, iy) += static_cast<float>(f(field_.node(ix, iy)));
      }
    }
  }

  // Adds `f(r / radius)` to the nodes within `reach` radii of `centre`.
  template <class F>
  void add_radial(const Eigen::Vector2d& centre, double radius, double reach, F&& f) {
    const double res = field_.resolution();
    const Eigen::Vector2d o = field_.origin();
    const int x0 =
        std::max(0, static_cast<int>(std::floor((centre.x() - reach * radius - o.x()) / res)));
    const int x1 = std::min(
        field_.nx() - 1, static_cast<int>(std::ceil((centre.x() + reach * radius - o.x()) / res)));
    const int y0 =
        std::max(0, static_cast<int>(std::floor((centre.y() - reach * radius - o.y()) / res)));
    const int y1 = std::min(
        field_.ny() - 1, static_cast<int>(std::ceil((centre.y() + reach * radius - o.y()) / res)));
    for (int iy = y0; iy <= y1; ++iy) {
      for (int ix = x0; ix <= x1; ++ix) {
        const double r = (field_.node(ix, iy) - centre).norm() / radius;
        if (r < reach) field_.at(ix, iy) += static_cast<float>(f(r));
      }
    }
  }

  static double along(const Eigen::Vector2d& p, double direction) {
    return p.x() * std::cos(direction) + p.y() * std::sin(direction);
  }

  void add_flat(const FlatTerrain& g) {
    for_each_node([&](const Eigen::Vector2d&) { return g.height_m; });
  }

  void add_plane(const PlaneTerrain& g) {
    const double t = std::tan(g.slope);
    for_each_node(
        [&](const Eigen::Vector2d& p) { return g.offset_m + t * along(p, g.uphill_direction); });
  }

  void add_step(const StepTerrain& g) {
    for_each_node([&](const Eigen::Vector2d& p) {
      return g.region.contains(p) && along(p, g.direction) >= g.at_m ? g.height_m : 0.0;
    });
  }

  void add_ramp(const RampTerrain& g) {
    for_each_node([&](const Eigen::Vector2d& p) {
      if (!g.region.contains(p)) return 0.0;
      const double s = (along(p, g.direction) - g.from_m) / (g.to_m - g.from_m);
      return g.height_m * std::clamp(s, 0.0, 1.0);
    });
  }

  void add_fractal(const FractalTerrain& g, const RandomStream& random) {
    std::vector<double> sum(static_cast<std::size_t>(field_.nx()) * field_.ny(), 0.0);
    int octave = 0;
    for (double wavelength = g.max_wavelength_m; wavelength >= g.min_wavelength_m * 0.999;
         wavelength /= 2.0, ++octave) {
      const RandomStream lattice = random.child(static_cast<std::uint64_t>(octave));
      const double amplitude = std::pow(wavelength, g.hurst);
      // A random shift per octave keeps the lattices of the octaves from lining up.
      const Eigen::Vector2d shift(random.uniform(2 * octave) * wavelength * 16.0,
                                  random.uniform(2 * octave + 1) * wavelength * 16.0);
      for (int iy = 0; iy < field_.ny(); ++iy) {
        for (int ix = 0; ix < field_.nx(); ++ix) {
          const Eigen::Vector2d q = (field_.node(ix, iy) + shift) / wavelength;
          sum[static_cast<std::size_t>(iy) * field_.nx() + ix] +=
              amplitude * value_noise(lattice, q);
        }
      }
    }
    double mean = 0.0;
    for (double v : sum) mean += v;
    mean /= static_cast<double>(sum.size());
    double variance = 0.0;
    for (double v : sum) variance += (v - mean) * (v - mean);
    const double rms = std::sqrt(variance / static_cast<double>(sum.size()));
    const double scale = rms > 0.0 ? g.rms_height_m / rms : 0.0;
    for (int iy = 0; iy < field_.ny(); ++iy) {
      for (int ix = 0; ix < field_.nx(); ++ix) {
        field_.at(ix, iy) += static_cast<float>(
            (sum[static_cast<std::size_t>(iy) * field_.nx() + ix] - mean) * scale);
      }
    }
  }

  // Smooth value noise in [-1, 1] on the unit lattice, quintic fade for C2 continuity.
  static double value_noise(const RandomStream& lattice, const Eigen::Vector2d& q) {
    const double fx = std::floor(q.x()), fy = std::floor(q.y());
    const auto key = [](std::int64_t x, std::int64_t y) {
      return static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(y);
    };
    const auto v = [&](std::int64_t x, std::int64_t y) {
      return 2.0 * lattice.uniform(key(x, y)) - 1.0;
    };
    const auto fade = [](double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); };
    const auto x = static_cast<std::int64_t>(fx), y = static_cast<std::int64_t>(fy);
    const double u = fade(q.x() - fx), w = fade(q.y() - fy);
    const double a = v(x, y) + u * (v(x + 1, y) - v(x, y));
    const double b = v(x, y + 1) + u * (v(x + 1, y + 1) - v(x, y + 1));
    return a + w * (b - a);
  }

  // A uniform position on the terrain outside every clear zone of `margin` plus the zone.
  bool place(const RandomStream& random, std::uint64_t feature, double margin,
             Eigen::Vector2d& out) const {
    const Eigen::Vector2d lo = field_.origin(), hi = field_.max_corner();
    constexpr int kTries = 64;
    for (int t = 0; t < kTries; ++t) {
      const std::uint64_t i = (feature * kTries + t) * 4;
      const Eigen::Vector2d p(random.uniform(i, lo.x(), hi.x()),
                              random.uniform(i + 1, lo.y(), hi.y()));
      bool clear = true;
      for (const auto& z : config_.clear_zones)
        clear = clear && (p - z.centre).norm() > z.radius_m + margin;
      if (clear) {
        out = p;
        return true;
      }
    }
    return false;
  }

  void add_craters(const CraterTerrain& g, const RandomStream& random) {
    for (int k = 0; k < g.count; ++k) {
      const double radius = random.uniform(4ull * k + 2, g.min_radius_m, g.max_radius_m);
      Eigen::Vector2d centre;
      const double reach = 2.0;  // the rim's flank has faded to under 1 % at two radii
      if (!place(random.child(1), k, reach * radius, centre)) continue;
      const double depth = g.depth_ratio * radius, rim = g.rim_ratio * radius;
      add_radial(centre, radius, reach, [&](double r) {
        if (r < 1.0) return depth * (r * r - 1.0) + rim;
        return rim * std::exp(-(r - 1.0) * (r - 1.0) / 0.1);
      });
    }
  }

  void add_rocks(const RockTerrain& g, const RandomStream& random) {
    for (int k = 0; k < g.count; ++k) {
      const double radius = random.uniform(4ull * k + 2, g.min_radius_m, g.max_radius_m);
      Eigen::Vector2d centre;
      if (!place(random.child(1), k, radius, centre)) continue;
      const double height = g.height_ratio * radius;
      add_radial(centre, radius, 1.0,
                 [&](double r) { return height * std::sqrt(std::max(0.0, 1.0 - r * r)); });
    }
  }

  void add_heightmap(const HeightmapTerrain& g) {
    const GrayImage image = read_gray_png(g.file);
    if (image.width < 2 || image.height < 2) {
      throw InputError(
          InputProblem{g.file.string(), 0, 0, "", "heightmap must be at least 2x2 pixels"});
    }
    // Metres from the image centre, top row north.
    ElevationRaster raster;
    raster.width = image.width;
    raster.height = image.height;
    raster.dx = g.metres_per_pixel;
    raster.dy = -g.metres_per_pixel;
    raster.x0 = -0.5 * (image.width - 1) * raster.dx;
    raster.y0 = -0.5 * (image.height - 1) * raster.dy;
    raster.heights.resize(image.pixels.size());
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
      raster.heights[i] = static_cast<float>(image.pixels[i] / image.max_value());
    add_raster(raster, g.origin, g.offset_m, g.height_scale_m);
  }

  void add_geotiff(const GeoTiffTerrain& g) {
    ElevationRaster raster = read_geotiff(g.file);
    if (g.no_data_m) {
      const float fill = static_cast<float>((*g.no_data_m - g.offset_m) / g.height_scale);
      for (float& h : raster.heights)
        if (std::isnan(h)) h = fill;
    } else if (!raster.fill_no_data()) {
      throw InputError(InputProblem{g.file.string(), 0, 0, "", "every pixel is no-data"});
    }
    add_raster(raster, g.origin.value_or(raster.centre()), g.offset_m, g.height_scale);
  }

  // The mesh rasterized onto the nodes with a depth test (highest surface wins).
  void add_mesh(const MeshTerrain& g) {
    const robot::TriangleMesh mesh =
        robot::load_mesh_file(g.file, Eigen::Vector3d(g.scale[0], g.scale[1], g.scale[2]));
    const Eigen::Vector3d offset(g.offset[0], g.offset[1], g.offset[2]);
    ElevationRaster top;  // on the nodes: column ix, row iy from the south
    top.width = field_.nx();
    top.height = field_.ny();
    top.x0 = field_.origin().x();
    top.y0 = field_.origin().y();
    top.dx = top.dy = field_.resolution();
    top.heights.assign(static_cast<std::size_t>(top.width) * top.height,
                       std::numeric_limits<float>::quiet_NaN());
    const double res = field_.resolution();
    for (const Eigen::Vector3i& t : mesh.triangles) {
      Eigen::Vector3d v[3];
      for (int k = 0; k < 3; ++k) v[k] = mesh.vertices[t[k]].cast<double>() + offset;
      const double area =
          (v[1] - v[0]).x() * (v[2] - v[0]).y() - (v[1] - v[0]).y() * (v[2] - v[0]).x();
      if (std::abs(area) < 1e-12) continue;  // vertical: its top edge is its neighbours'
      const auto node_range = [&](int axis, double origin, int n, int& lo, int& hi) {
        const double a = std::min({v[0][axis], v[1][axis], v[2][axis]});
        const double b = std::max({v[0][axis], v[1][axis], v[2][axis]});
        lo = std::max(0, static_cast<int>(std::ceil((a - origin) / res - 1e-9)));
        hi = std::min(n - 1, static_cast<int>(std::floor((b - origin) / res + 1e-9)));
      };
      int ix0, ix1, iy0, iy1;
      node_range(0, top.x0, top.width, ix0, ix1);
      node_range(1, top.y0, top.height, iy0, iy1);
      for (int iy = iy0; iy <= iy1; ++iy) {
        for (int ix = ix0; ix <= ix1; ++ix) {
          const Eigen::Vector2d p = field_.node(ix, iy);
          const auto edge = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
            return ((b - a).x() * (p.y() - a.y()) - (b - a).y() * (p.x() - a.x())) / area;
          };
          const double b0 = edge(v[1], v[2]), b1 = edge(v[2], v[0]), b2 = edge(v[0], v[1]);
          if (b0 < -1e-9 || b1 < -1e-9 || b2 < -1e-9) continue;
          const float z = static_cast<float>(b0 * v[0].z() + b1 * v[1].z() + b2 * v[2].z());
          float& h = top.heights[static_cast<std::size_t>(iy) * top.width + ix];
          if (std::isnan(h) || z > h) h = z;
        }
      }
    }
    if (!top.fill_no_data()) {
      throw InputError(
          InputProblem{g.file.string(), 0, 0, "", "the mesh covers no node of the terrain grid"});
    }
    for (int iy = 0; iy < field_.ny(); ++iy)
      for (int ix = 0; ix < field_.nx(); ++ix)
        field_.at(ix, iy) += top.heights[static_cast<std::size_t>(iy) * top.width + ix];
  }

  // World point p samples the raster at origin + p.
  void add_raster(const ElevationRaster& raster, const Eigen::Vector2d& origin, double offset,
                  double scale) {
    for_each_node(
        [&](const Eigen::Vector2d& p) { return offset + scale * raster.sample(origin + p); });
  }

  const TerrainConfig& config_;
  std::uint64_t seed_;
  Heightfield field_;
};

}  // namespace

Heightfield build_heightfield(const TerrainConfig& config, std::uint64_t seed) {
  return Builder(config, seed).build();
}

}  // namespace crossbench::sim
