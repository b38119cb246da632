#pragma once
// Elevation rasters as GeoTIFF (libtiff with libgeotiff's tags), the format of most digital
// elevation models and the one GDAL, QGIS and ROS's grid_map tools read and write.
#include <filesystem>

#include "sim/elevation_raster.hpp"

namespace crossbench::sim {

// One band of 8, 16, 32 bit integers or 32, 64 bit floats, striped or tiled, any codec
// libtiff has. Pixel size and origin from ModelPixelScale and ModelTiepoint (PixelIsArea or
// PixelIsPoint), no-data from GDAL's tag; a rotated ModelTransformation is refused. Throws
// robot::InputError naming the file.
ElevationRaster read_geotiff(const std::filesystem::path& file);

// As 32-bit floats, PixelIsArea, in a local projected frame (metres), NaN as GDAL no-data
// (-9999). Throws std::runtime_error when the file cannot be written.
void write_geotiff(const std::filesystem::path& file, const ElevationRaster& raster);

}  // namespace crossbench::sim
