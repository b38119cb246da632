#pragma once
// How a terrain is made: a grid and a list of generators whose heights are summed.
// Angles are radians here; the scenario file gives degrees (`*_deg` keys).
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace crossbench::sim {

struct FlatTerrain {
  double height_m = 0.0;
};

// h = offset + tan(slope) * distance along the uphill direction.
struct PlaneTerrain {
  double slope = 0.0;             // [rad]
  double uphill_direction = 0.0;  // [rad] from +x, counter-clockwise
  double offset_m = 0.0;
};

// Band-limited fractal roughness: octaves of smooth value noise between the two wavelengths,
// each octave's amplitude proportional to wavelength^hurst, scaled to the given RMS height.
struct FractalTerrain {
  double rms_height_m = 0.1;
  double hurst = 0.8;  // 0..1: 1 is smooth at small scales, 0 is rough
  double min_wavelength_m = 0.4;
  double max_wavelength_m = 16.0;
};

// Bowl-shaped craters with a raised rim, placed at random outside the clear zones.
struct CraterTerrain {
  int count = 0;
  double min_radius_m = 1.0;
  double max_radius_m = 3.0;
  double depth_ratio = 0.2;  // depth / radius
  double rim_ratio = 0.05;   // rim height / radius
};

// Half-ellipsoid rocks placed at random outside the clear zones.
struct RockTerrain {
  int count = 0;
  double min_radius_m = 0.1;
  double max_radius_m = 0.3;
  double height_ratio = 0.6;  // height / radius
};

// A rectangle that limits a generator: outside it the generator adds nothing. Unbounded by
// default. Several limited generators build a platform with a ramp up to it.
struct Region {
  // Plain doubles: an Eigen member inside the generator variant trips GCC 12's
  // maybe-uninitialized warning.
  double min[2] = {-std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()};
  double max[2] = {std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::infinity()};
  bool contains(const Eigen::Vector2d& p) const {
    return p.x() >= min[0] && p.x() <= max[0] && p.y() >= min[1] && p.y() <= max[1];
  }
};

// A sharp rise of height_m where the distance along `direction` passes at_m.
struct StepTerrain {
  double direction = 0.0;  // [rad]
  double at_m = 0.0;
  double height_m = 0.2;
  Region region;
};

// A linear rise of height_m between distances from_m and to_m along `direction`; the height
// stays at height_m beyond to_m.
struct RampTerrain {
  double direction = 0.0;  // [rad]
  double from_m = 0.0;
  double to_m = 5.0;
  double height_m = 1.0;
  Region region;
};

// Heights from an 8- or 16-bit grayscale PNG, north up, in metres from the image centre.
// h = offset + pixel / max_pixel * height_scale. `origin` is the image point (metres east
// and north of its centre) placed at the world origin: with the terrain's size it crops.
struct HeightmapTerrain {
  std::filesystem::path file;
  double metres_per_pixel = 0.1;
  double height_scale_m = 1.0;
  double offset_m = 0.0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
};

// Heights from a GeoTIFF digital elevation model, in the file's own coordinates: `origin`
// (default the raster's centre) is the file coordinate placed at the world origin, so that the
// terrain's size crops the model around it; the terrain's resolution resamples it
// (bilinear). h = offset + value * height_scale. No-data pixels take `no_data_m` when given,
// else the height of the nearest valid pixel.
struct GeoTiffTerrain {
  std::filesystem::path file;
  std::optional<Eigen::Vector2d> origin;
  double offset_m = 0.0;
  double height_scale = 1.0;
  std::optional<double> no_data_m;
};

// Heights from a triangle mesh (STL, OBJ, ...; Z up): the highest surface over each node,
// after scaling and shifting the mesh by `offset`. Nodes the mesh does not cover take the
// height of the nearest covered node.
struct MeshTerrain {
  std::filesystem::path file;
  double scale[3] = {1.0, 1.0, 1.0};
  double offset[3] = {0.0, 0.0, 0.0};  // [m], applied after scaling
};

using TerrainGenerator =
    std::variant<FlatTerrain, PlaneTerrain, FractalTerrain, CraterTerrain, RockTerrain, StepTerrain,
                 RampTerrain, HeightmapTerrain, GeoTiffTerrain, MeshTerrain>;

// Random features keep out of these discs (the start pose, a goal that must stay reachable).
struct ClearZone {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius_m = 1.0;
};

struct TerrainConfig {
  double size_x_m = 40.0;  // centred on the world origin
  double size_y_m = 40.0;
  double resolution_m = 0.1;
  std::vector<TerrainGenerator> generators;
  std::vector<ClearZone> clear_zones;
  std::string material = "default";
};

}  // namespace crossbench::sim
