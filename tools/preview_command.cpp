#include "tools/preview_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "sim/png_image.hpp"
#include "sim/world.hpp"
#include "tools/picture_drawing.hpp"
#include "tools/scenario/scenario.hpp"
#include "tools/scenario_world.hpp"
#include "tools/start_scan.hpp"

namespace crossbench::tools {
namespace {

// Distinct, light-independent colours for the materials of objects, by material index.
Rgb material_colour(int material) {
  static const Rgb colours[] = {{0.62, 0.6, 0.58}, {0.85, 0.35, 0.2}, {0.3, 0.45, 0.8},
                                {0.75, 0.65, 0.3}, {0.5, 0.3, 0.6},   {0.3, 0.65, 0.6},
                                {0.8, 0.5, 0.6},   {0.45, 0.55, 0.3}};
  return colours[material % 8];
}

Rgb rgb(const unsigned char (&c)[3]) { return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0}; }

// World <-> pixel: the image covers the heightfield's extent, row 0 at its north edge.
struct PixelFrame {
  double x_min, y_max, px_per_m;
  Eigen::Vector2d pixel(const Eigen::Vector2d& p) const {
    return {(p.x() - x_min) * px_per_m, (y_max - p.y()) * px_per_m};
  }
  Eigen::Vector2d world(double px, double py) const {
    return {x_min + px / px_per_m, y_max - py / px_per_m};
  }
};

// The highest static surface and its colour per pixel: the terrain sampled at the pixel
// centre, objects' triangles rasterized over it with a depth test.
void draw_ground_and_objects(const sim::World& world, const PixelFrame& frame,
                             sim::RgbImage& image) {
  const int w = image.width, h = image.height;
  std::vector<float> top(static_cast<std::size_t>(w) * h);
  std::vector<int> material(top.size(), -1);  // -1: terrain
  for (int py = 0; py < h; ++py) {
    for (int px = 0; px < w; ++px) {
      const Eigen::Vector2d p = frame.world(px + 0.5, py + 0.5);
      top[static_cast<std::size_t>(py) * w + px] =
          static_cast<float>(world.terrain().height(p.x(), p.y()));
    }
  }
  const auto rasterize = [&](const robot::TriangleMesh& mesh, const Eigen::Isometry3d& T,
                             const auto& material_of) {
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const int m = material_of(t);
      if (m == -2) continue;
      Eigen::Vector3d v[3];
      Eigen::Vector2d q[3];
      for (int k = 0; k < 3; ++k) {
        v[k] = T * mesh.vertices[mesh.triangles[t][k]].cast<double>();
        q[k] = frame.pixel(v[k].head<2>());
      }
      const double area =
          (q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x();
      if (std::abs(area) < 1e-12) continue;  // vertical faces show as their neighbours' edges
      const int x0 =
          std::max(0, static_cast<int>(std::floor(std::min({q[0].x(), q[1].x(), q[2].x()}))));
      const int x1 =
          std::min(w - 1, static_cast<int>(std::ceil(std::max({q[0].x(), q[1].x(), q[2].x()}))));
      const int y0 =
          std::max(0, static_cast<int>(std::floor(std::min({q[0].y(), q[1].y(), q[2].y()}))));
      const int y1 =
          std::min(h - 1, static_cast<int>(std::ceil(std::max({q[0].y(), q[1].y(), q[2].y()}))));
      for (int py = y0; py <= y1; ++py) {
        for (int px = x0; px <= x1; ++px) {
          const Eigen::Vector2d c(px + 0.5, py + 0.5);
          const auto edge = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
            return ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x()) / area;
          };
          const double b0 = edge(q[1], q[2]), b1 = edge(q[2], q[0]), b2 = edge(q[0], q[1]);
          if (b0 < 0 || b1 < 0 || b2 < 0) continue;
          const double z = b0 * v[0].z() + b1 * v[1].z() + b2 * v[2].z();
          const std::size_t i = static_cast<std::size_t>(py) * w + px;
          if (z > top[i]) {
            top[i] = static_cast<float>(z);
            material[i] = m;
          }
        }
      }
    }
  };
  const auto& objects = world.triangle_object();
  const auto& materials = world.triangle_material();
  rasterize(world.static_mesh(), Eigen::Isometry3d::Identity(),
            [&](std::size_t t) { return objects[t] < 0 ? -2 : static_cast<int>(materials[t]); });
  for (const auto& moving : world.moving_objects()) {
    rasterize(moving.mesh, moving.T_world_object(0, world.terrain()),
              [&](std::size_t) { return moving.material; });
  }

  // Height colours over the terrain's robust range; shading from the surface's gradient.
  std::vector<float> ground(world.terrain().data());
  std::sort(ground.begin(), ground.end());
  double lo = ground[ground.size() / 100], hi = ground[ground.size() - 1 - ground.size() / 100];
  if (hi < lo + 0.1) {  // flat: the palette's middle, not its lowest colour
    lo -= 0.5;
    hi += 0.5;
  }
  const double m_per_px = 1.0 / frame.px_per_m;
  for (int py = 0; py < h; ++py) {
    for (int px = 0; px < w; ++px) {
      const std::size_t i = static_cast<std::size_t>(py) * w + px;
      const auto at = [&](int x, int y) {
        return top[static_cast<std::size_t>(std::clamp(y, 0, h - 1)) * w + std::clamp(x, 0, w - 1)];
      };
      const double gx = (at(px + 1, py) - at(px - 1, py)) / (2 * m_per_px);
      const double gy = (at(px, py - 1) - at(px, py + 1)) / (2 * m_per_px);  // rows run south
      const double shade = hill_shade(gx, gy);
      const Rgb c = material[i] < 0 ? terrain_palette((top[i] - lo) / (hi - lo))
                                    : material_colour(material[i]);
      image.set(px, py, to_byte(c.r * shade), to_byte(c.g * shade), to_byte(c.b * shade));
    }
  }
}

}  // namespace

int preview_command(const PreviewOptions& options) {
  std::optional<ScenarioWorld> loaded = load_scenario_world(options.scenario, options.overrides);
  if (!loaded) return 2;
  const Scenario& scenario = loaded->scenario;
  const std::optional<sim::World>& world = loaded->world;
  const sim::Heightfield& terrain = world->terrain();
  const Eigen::Vector2d extent = terrain.max_corner() - terrain.origin();
  const double px_per_m =
      options.px_per_m.value_or(std::clamp(1000.0 / extent.maxCoeff(), 1.0, 100.0));
  const PixelFrame frame{terrain.origin().x(), terrain.max_corner().y(), px_per_m};
  const int width = std::max(1, static_cast<int>(std::lround(extent.x() * px_per_m)));
  const int height = std::max(1, static_cast<int>(std::lround(extent.y() * px_per_m)));
  if (static_cast<double>(width) * height > 64e6) {
    std::fprintf(stderr, "crossbench: preview of %dx%d pixels is too large; lower --px-per-m\n",
                 width, height);
    return 2;
  }
  sim::RgbImage image(width, height);
  draw_ground_and_objects(*world, frame, image);

  // Where one scan of each scanner lands: a translucent cyan dot per return.
  const double dot = std::max(0.7, 0.03 * px_per_m);
  for (const StartScan& scan : scan_from_start(scenario, *world)) {
    for (const auto& point : scan.measured) {
      const Eigen::Vector2d q = frame.pixel(point.position.head<2>().cast<double>());
      draw_disc(image, q.x(), q.y(), dot, {0.1, 0.9, 0.95}, 0.45);
    }
  }
  for (const auto& moving : world->moving_objects()) {
    for (std::size_t k = 0; k + 1 < moving.path.size() + (moving.loop ? 1 : 0); ++k) {
      draw_line(image, frame.pixel(moving.path[k]),
                frame.pixel(moving.path[(k + 1) % moving.path.size()]), 2.0, {0.95, 0.85, 0.1});
    }
  }

  // The route: start, waypoints in order, the goal last and on top.
  const double marker = std::max(6.0, 0.25 * px_per_m);
  const Eigen::Vector2d start = scenario.simulation.start_xy_yaw.head<2>();
  const double yaw = scenario.simulation.start_xy_yaw.z();
  const auto& waypoints = scenario.simulation.mission.waypoints;
  Eigen::Vector2d from = start;
  for (const auto& w : waypoints) {
    draw_line(image, frame.pixel(from), frame.pixel(w), 2.0, {1, 1, 1});
    from = w;
  }
  const Eigen::Vector2d s = frame.pixel(start);
  draw_disc(image, s.x(), s.y(), marker + 2, {0, 0, 0});
  draw_disc(image, s.x(), s.y(), marker, rgb(PreviewColours::kStart));
  draw_line(image, s, s + 2.2 * marker * Eigen::Vector2d(std::cos(yaw), -std::sin(yaw)), 3.0,
            {0, 0, 0});
  for (std::size_t k = 0; k < waypoints.size(); ++k) {
    const Eigen::Vector2d q = frame.pixel(waypoints[k]);
    const bool goal = k + 1 == waypoints.size();
    draw_disc(image, q.x(), q.y(), marker + 2, {0, 0, 0});
    draw_disc(image, q.x(), q.y(), marker,
              rgb(goal ? PreviewColours::kGoal : PreviewColours::kWaypoint));
  }
  if (options.out.has_parent_path()) std::filesystem::create_directories(options.out.parent_path());
  sim::write_rgb_png(options.out, image);
  std::printf("%s: %dx%d pixels, %.3g px/m, north up; terrain x %.1f..%.1f m, y %.1f..%.1f m\n",
              options.out.string().c_str(), width, height, px_per_m, terrain.origin().x(),
              terrain.max_corner().x(), terrain.origin().y(), terrain.max_corner().y());
  std::printf(
      "legend: white disc start (black line: heading), orange waypoints, magenta goal, "
      "cyan one scan from the start, yellow paths of moving objects\n");
  return 0;
}

}  // namespace crossbench::tools
