// Real elevation data: GeoTIFFs written by an independent tool (GDAL's gdal_translate, from a
// grid this test writes as text) read with the right heights, pixel size, origin and
// no-data; our own GeoTIFFs read back by GDAL; terrain cropped and resampled from them.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "robot/input_error.hpp"
#include "sim/geotiff_file.hpp"
#include "sim/terrain_builder.hpp"
#include "tests/test_support.hpp"

namespace crossbench::test {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / "elevation_file" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

int shell(const std::string& command) {
  const int status = std::system((command + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A 5 x 4 grid, 0.5 m pixels, lower-left corner at (1000, 2000): h = 10 + column + 0.1 row
// (rows counted from the top), with one no-data pixel at column 2, row 1.
constexpr int kColumns = 5, kRows = 4;
constexpr double kCell = 0.5, kWest = 1000.0, kSouth = 2000.0;
double grid_height(int column, int row) { return 10.0 + column + 0.1 * row; }

fs::path write_ascii_grid(const fs::path& dir) {
  const fs::path file = dir / "grid.asc";
  std::ofstream out(file);
  out << "ncols " << kColumns << "\nnrows " << kRows << "\nxllcorner " << kWest << "\nyllcorner "
      << kSouth << "\ncellsize " << kCell << "\nNODATA_value -9999\n";
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kColumns; ++c)
      out << (c == 2 && r == 1 ? -9999.0 : grid_height(c, r)) << (c + 1 < kColumns ? " " : "\n");
  }
  return file;
}

void expect_grid(const sim::ElevationRaster& raster, double height_step) {
  ASSERT_EQ(raster.width, kColumns);
  ASSERT_EQ(raster.height, kRows);
  EXPECT_DOUBLE_EQ(raster.dx, kCell);
  EXPECT_DOUBLE_EQ(raster.dy, -kCell);
  // Centre of the top-left pixel: half a pixel in from the north-west corner.
  EXPECT_DOUBLE_EQ(raster.x0, kWest + 0.5 * kCell);
  EXPECT_DOUBLE_EQ(raster.y0, kSouth + kRows * kCell - 0.5 * kCell);
  EXPECT_TRUE(std::isnan(raster.at(2, 1)));
  EXPECT_EQ(raster.no_data_count(), 1u);
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kColumns; ++c) {
      if (!(c == 2 && r == 1)) {
        EXPECT_NEAR(raster.at(c, r), grid_height(c, r), height_step) << c << "," << r;
      }
    }
  }
}

TEST(GeoTiff, FloatGridFromGdalReadsWithHeightsPixelSizeOriginAndNoData) {
  const fs::path dir = scratch("float");
  const fs::path asc = write_ascii_grid(dir);
  ASSERT_EQ(shell("gdal_translate -of GTiff -ot Float32 " + asc.string() + " " +
                  (dir / "grid.tif").string()),
            0)
      << "gdal_translate (Debian's gdal-bin) is needed";
  expect_grid(sim::read_geotiff(dir / "grid.tif"), 1e-5);
}

TEST(GeoTiff, IntegerTiledCompressedGridFromGdalReadsTheSame) {
  const fs::path dir = scratch("integer");
  const fs::path asc = write_ascii_grid(dir);
  // Integers: heights in decimetres, so 10.1 m is stored as 101.
  ASSERT_EQ(shell("gdal_translate -of GTiff -ot Int16 -scale 0 100 0 1000 -co TILED=YES "
                  "-co BLOCKXSIZE=16 -co BLOCKYSIZE=16 -co COMPRESS=DEFLATE -a_nodata -9999 " +
                  asc.string() + " " + (dir / "grid.tif").string()),
            0);
  sim::ElevationRaster raster = sim::read_geotiff(dir / "grid.tif");
  for (float& h : raster.heights) h /= 10.f;
  expect_grid(raster, 0.051);
}

TEST(GeoTiff, PixelIsPointTiesThePixelCentre) {
  const fs::path dir = scratch("point");
  const fs::path asc = write_ascii_grid(dir);
  ASSERT_EQ(shell("gdal_translate -of GTiff -mo AREA_OR_POINT=Point " + asc.string() + " " +
                  (dir / "grid.tif").string()),
            0);
  // GDAL moves the tie point to the pixel centre, so the georeferencing is unchanged.
  expect_grid(sim::read_geotiff(dir / "grid.tif"), 1e-5);
}

TEST(GeoTiff, OurFileIsReadByGdalWithItsGeoreferencingAndNoData) {
  const fs::path dir = scratch("write");
  sim::ElevationRaster raster;
  raster.width = 3;
  raster.height = 2;
  raster.x0 = -4.95;
  raster.y0 = 2.95;
  raster.dx = 0.1;
  raster.dy = -0.1;
  raster.heights = {1.f, 2.f, 3.f, 4.f, std::nanf(""), 6.f};
  sim::write_geotiff(dir / "out.tif", raster);
  ASSERT_EQ(shell("gdal_translate -of AAIGrid " + (dir / "out.tif").string() + " " +
                  (dir / "out.asc").string()),
            0);
  std::ifstream in(dir / "out.asc");
  std::string key;
  double ncols, nrows, xll, yll, cellsize, nodata;
  in >> key >> ncols >> key >> nrows >> key >> xll >> key >> yll >> key >> cellsize >> key >>
      nodata;
  EXPECT_EQ(ncols, 3);
  EXPECT_EQ(nrows, 2);
  EXPECT_NEAR(xll, -5.0, 1e-9);
  EXPECT_NEAR(yll, 2.8, 1e-9);
  EXPECT_NEAR(cellsize, 0.1, 1e-12);
  double v[6];
  for (double& x : v) in >> x;
  EXPECT_EQ(v[0], 1.0);
  EXPECT_EQ(v[2], 3.0);
  EXPECT_EQ(v[4], nodata) << "NaN is written as GDAL no-data";
  EXPECT_EQ(v[5], 6.0);
  // And we read our own file back.
  const auto back = sim::read_geotiff(dir / "out.tif");
  EXPECT_NEAR(back.x0, raster.x0, 1e-12);
  EXPECT_NEAR(back.y0, raster.y0, 1e-12);
  EXPECT_TRUE(std::isnan(back.at(1, 1)));
}

TEST(GeoTiff, TerrainIsPlacedCroppedResampledAndOffsetByTheScenarioKeys) {
  const fs::path dir = scratch("terrain");
  const fs::path asc = write_ascii_grid(dir);
  ASSERT_EQ(shell("gdal_translate -of GTiff -ot Float32 " + asc.string() + " " +
                  (dir / "grid.tif").string()),
            0);
  sim::TerrainConfig t;
  t.size_x_m = 1.0;  // a 1 m square of the 2.5 m x 2 m model
  t.size_y_m = 1.0;
  t.resolution_m = 0.25;  // resampled to half-pixel spacing
  sim::GeoTiffTerrain g;
  g.file = dir / "grid.tif";
  // World origin at the centre of pixel (column 1, row 2).
  g.origin = Eigen::Vector2d(kWest + 1.5 * kCell, kSouth + kRows * kCell - 2.5 * kCell);
  g.offset_m = -10.0;
  t.generators.push_back(g);
  const sim::Heightfield field = sim::build_heightfield(t, 1);
  ASSERT_EQ(field.nx(), 5);
  // At the origin: the pixel's own height; 0.5 m east: the next column; 0.25 m north:
  // halfway up to the row above.
  const auto h = [&](double x, double y) {
    return field.at(static_cast<int>(std::lround((x - field.origin().x()) / 0.25)),
                    static_cast<int>(std::lround((y - field.origin().y()) / 0.25)));
  };
  EXPECT_NEAR(h(0, 0), grid_height(1, 2) - 10.0, 1e-5);
  EXPECT_NEAR(h(0.5, 0), grid_height(2, 2) - 10.0, 1e-5);
  EXPECT_NEAR(h(0.25, 0), 0.5 * (grid_height(1, 2) + grid_height(2, 2)) - 10.0, 1e-5);
  EXPECT_NEAR(h(0, 0.25), 0.5 * (grid_height(1, 2) + grid_height(1, 1)) - 10.0, 1e-5);
  // The no-data pixel (2, 1) took a neighbour's height: no cliff to -10 m.
  EXPECT_GT(h(0.5, 0.5), 0.5);
  g.no_data_m = -3.0;
  t.generators = {g};
  EXPECT_NEAR(sim::build_heightfield(t, 1).at(4, 4), -3.0, 1e-5);
}

TEST(GeoTiff, ATextFileIsAnErrorNamingIt) {
  const fs::path dir = scratch("bad");
  std::ofstream(dir / "fake.tif") << "not a tiff";
  try {
    sim::read_geotiff(dir / "fake.tif");
    FAIL() << "no error";
  } catch (const robot::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fake.tif"), std::string::npos) << e.what();
  }
}

TEST(MeshTerrain, TheHighestSurfaceOfAnObjMeshBecomesTheTerrain) {
  const fs::path dir = scratch("mesh");
  // A 4 m square tilted as z = 0.1 x, and above its east half a 0.5 m high roof (1 m square
  // at x in [0.5, 1.5], y in [-0.5, 0.5]); shifted 1 m up by the scenario's offset.
  std::ofstream(dir / "ground.obj") << "v -2 -2 -0.2\nv 2 -2 0.2\nv 2 2 0.2\nv -2 2 -0.2\n"
                                       "v 0.5 -0.5 0.5\nv 1.5 -0.5 0.5\nv 1.5 0.5 0.5\n"
                                       "v 0.5 0.5 0.5\nf 1 2 3\nf 1 3 4\nf 5 6 7\nf 5 7 8\n";
  sim::TerrainConfig t;
  t.size_x_m = 6.0;  // wider than the mesh: the edge continues
  t.size_y_m = 6.0;
  t.resolution_m = 0.25;
  sim::MeshTerrain m;
  m.file = dir / "ground.obj";
  m.offset[2] = 1.0;
  t.generators.push_back(m);
  const sim::Heightfield field = sim::build_heightfield(t, 1);
  EXPECT_NEAR(field.height(-1.0, 0.0), 1.0 - 0.1, 1e-5);
  EXPECT_NEAR(field.height(0.0, 1.5), 1.0, 1e-5);
  EXPECT_NEAR(field.height(1.0, 0.0), 1.5, 1e-5) << "the roof over the ground";
  EXPECT_NEAR(field.height(-3.0, 0.0), 1.0 - 0.2, 1e-5) << "beyond the mesh: its edge";
  m.file = dir / "missing.obj";
  t.generators = {m};
  EXPECT_THROW(sim::build_heightfield(t, 1), robot::InputError);
}

}  // namespace
}  // namespace crossbench::test
