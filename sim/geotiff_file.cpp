#include "sim/geotiff_file.hpp"

#include <geotiff/geotiff.h>
#include <geotiff/geovalues.h>
#include <geotiff/xtiffio.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "robot/input_error.hpp"

namespace crossbench::sim {
namespace {

constexpr float kNoDataWritten = -9999.f;

// libtiff reports through global handlers; the last error is kept for the exception.
thread_local std::string t_tiff_error;

void keep_error(const char* module, const char* format, va_list args) {
  char text[512];
  std::vsnprintf(text, sizeof text, format, args);
  t_tiff_error = (module ? std::string(module) + ": " : std::string()) + text;
}
void ignore_warning(const char*, const char*, va_list) {}

struct TiffHandlers {
  TIFFErrorHandler error, warning;
  TiffHandlers()
      : error(TIFFSetErrorHandler(keep_error)), warning(TIFFSetWarningHandler(ignore_warning)) {
    t_tiff_error.clear();
  }
  ~TiffHandlers() {
    TIFFSetErrorHandler(error);
    TIFFSetWarningHandler(warning);
  }
};

struct TiffCloser {
  TIFF* tif;
  GTIF* gtif = nullptr;
  ~TiffCloser() {
    if (gtif) GTIFFree(gtif);
    if (tif) XTIFFClose(tif);
  }
};

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& message) {
  throw robot::InputError(robot::InputProblem{file.string(), 0, 0, "", message});
}

// One sample of the given format and width as a height.
float sample_value(const unsigned char* p, int format, int bits) {
  switch (format) {
    case SAMPLEFORMAT_IEEEFP:
      if (bits == 32) {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      } else {
        double v;
        std::memcpy(&v, p, 8);
        return static_cast<float>(v);
      }
    case SAMPLEFORMAT_INT:
      if (bits == 8) return static_cast<float>(*reinterpret_cast<const std::int8_t*>(p));
      if (bits == 16) {
        std::int16_t v;
        std::memcpy(&v, p, 2);
        return v;
      } else {
        std::int32_t v;
        std::memcpy(&v, p, 4);
        return static_cast<float>(v);
      }
    default:
      if (bits == 8) return *p;
      if (bits == 16) {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return v;
      } else {
        std::uint32_t v;
        std::memcpy(&v, p, 4);
        return static_cast<float>(v);
      }
  }
}

}  // namespace

ElevationRaster read_geotiff(const std::filesystem::path& file) {
  const TiffHandlers handlers;
  TiffCloser tiff{XTIFFOpen(file.c_str(), "r")};
  if (!tiff.tif)
    fail(file,
         "not a readable TIFF file" + (t_tiff_error.empty() ? "" : " (" + t_tiff_error + ")"));
  TIFF* tif = tiff.tif;

  std::uint32_t width = 0, height = 0;
  std::uint16_t samples = 1, bits = 0, format = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG;
  TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &width);
  TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &height);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &samples);
  TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &format);
  TIFFGetFieldDefaulted(tif, TIFFTAG_PLANARCONFIG, &planar);
  if (width < 2 || height < 2) fail(file, "an elevation raster must be at least 2x2 pixels");
  if (std::uint64_t{width} * height > 100'000'000ull)
    fail(file, "raster of " + std::to_string(width) + "x" + std::to_string(height) +
                   " pixels is larger than 100 million; crop it first (gdal_translate -srcwin)");
  const bool integer = format == SAMPLEFORMAT_INT || format == SAMPLEFORMAT_UINT;
  const bool supported = (format == SAMPLEFORMAT_IEEEFP && (bits == 32 || bits == 64)) ||
                         (integer && (bits == 8 || bits == 16 || bits == 32));
  if (!supported)
    fail(file, "unsupported samples: " + std::to_string(bits) + "-bit format " +
                   std::to_string(format) + " (expected 8/16/32-bit integers or 32/64-bit floats)");
  if (samples != 1 && planar != PLANARCONFIG_SEPARATE)
    fail(file,
         "has " + std::to_string(samples) + " samples per pixel; an elevation model has one band");

  ElevationRaster raster;
  raster.width = static_cast<int>(width);
  raster.height = static_cast<int>(height);

  // Georeferencing: pixel size and one tie point, as GDAL writes for north-up rasters.
  std::uint16_t count = 0;
  double* scale = nullptr;
  double* tie = nullptr;
  double* matrix = nullptr;
  const bool has_scale = TIFFGetField(tif, TIFFTAG_GEOPIXELSCALE, &count, &scale) && count >= 2;
  std::uint16_t tie_count = 0;
  const bool has_tie = TIFFGetField(tif, TIFFTAG_GEOTIEPOINTS, &tie_count, &tie) && tie_count >= 6;
  std::uint16_t matrix_count = 0;
  if (TIFFGetField(tif, TIFFTAG_GEOTRANSMATRIX, &matrix_count, &matrix) && matrix_count >= 16) {
    if (matrix[1] != 0.0 || matrix[4] != 0.0)
      fail(file, "is rotated (ModelTransformation with shear); warp it north-up first (gdalwarp)");
    raster.dx = matrix[0];
    raster.dy = matrix[5];
    raster.x0 = matrix[3];
    raster.y0 = matrix[7];
  } else if (has_scale && has_tie) {
    raster.dx = scale[0];
    raster.dy = -scale[1];
    // The tie point maps raster position (I, J) to model (X, Y).
    raster.x0 = tie[3] - tie[0] * raster.dx;
    raster.y0 = tie[4] - tie[1] * raster.dy;
  } else {
    fail(file, "has no georeferencing (ModelPixelScale and ModelTiepoint tags)");
  }
  if (!(std::abs(raster.dx) > 0.0) || !(std::abs(raster.dy) > 0.0) || !std::isfinite(raster.dx) ||
      !std::isfinite(raster.dy))
    fail(file, "has a zero or non-finite pixel size");
  // PixelIsArea (the default) ties the pixel's corner; move to its centre.
  tiff.gtif = GTIFNew(tif);
  short raster_type = RasterPixelIsArea;
  if (tiff.gtif) GTIFKeyGet(tiff.gtif, GTRasterTypeGeoKey, &raster_type, 0, 1);
  if (raster_type != RasterPixelIsPoint) {
    raster.x0 += 0.5 * raster.dx;
    raster.y0 += 0.5 * raster.dy;
  }

  bool has_no_data = false;
  double no_data = 0.0;
  char* no_data_text = nullptr;
  // libtiff 4.5 knows GDAL's tag with a count; older ones, and GDAL's own registration, without.
  const TIFFField* no_data_field = TIFFFindField(tif, TIFFTAG_GDAL_NODATA, TIFF_ANY);
  bool has_no_data_text = false;
  if (no_data_field && TIFFFieldPassCount(no_data_field)) {
    std::uint32_t length = 0;  // a 16-bit count unless the field's read count is TIFF_VARIABLE2
    if (TIFFFieldReadCount(no_data_field) == TIFF_VARIABLE2) {
      has_no_data_text = TIFFGetField(tif, TIFFTAG_GDAL_NODATA, &length, &no_data_text);
    } else {
      std::uint16_t short_length = 0;
      has_no_data_text = TIFFGetField(tif, TIFFTAG_GDAL_NODATA, &short_length, &no_data_text);
    }
  } else if (no_data_field) {
    has_no_data_text = TIFFGetField(tif, TIFFTAG_GDAL_NODATA, &no_data_text);
  }
  if (has_no_data_text && no_data_text) {
    char* end = nullptr;
    no_data = std::strtod(no_data_text, &end);
    has_no_data = end != no_data_text;
  }

  // Pixels, by strips or tiles (the first band only when bands are separate).
  raster.heights.assign(static_cast<std::size_t>(width) * height, 0.f);
  const int bytes = bits / 8;
  const int stride = planar == PLANARCONFIG_CONTIG ? samples : 1;
  if (TIFFIsTiled(tif)) {
    std::uint32_t tw = 0, th = 0;
    TIFFGetField(tif, TIFFTAG_TILEWIDTH, &tw);
    TIFFGetField(tif, TIFFTAG_TILELENGTH, &th);
    std::vector<unsigned char> tile(TIFFTileSize(tif));
    for (std::uint32_t ty = 0; ty < height; ty += th) {
      for (std::uint32_t tx = 0; tx < width; tx += tw) {
        if (TIFFReadTile(tif, tile.data(), tx, ty, 0, 0) < 0)
          fail(file, "unreadable tile: " + t_tiff_error);
        for (std::uint32_t y = ty; y < std::min(height, ty + th); ++y)
          for (std::uint32_t x = tx; x < std::min(width, tx + tw); ++x)
            raster.heights[std::size_t{y} * width + x] = sample_value(
                &tile[((std::size_t{y} - ty) * tw + (x - tx)) * stride * bytes], format, bits);
      }
    }
  } else {
    std::vector<unsigned char> line(TIFFScanlineSize(tif));
    for (std::uint32_t y = 0; y < height; ++y) {
      if (TIFFReadScanline(tif, line.data(), y, 0) < 0)
        fail(file, "unreadable row " + std::to_string(y) + ": " + t_tiff_error);
      for (std::uint32_t x = 0; x < width; ++x)
        raster.heights[std::size_t{y} * width + x] =
            sample_value(&line[std::size_t{x} * stride * bytes], format, bits);
    }
  }
  for (float& h : raster.heights)
    if ((has_no_data && h == static_cast<float>(no_data)) || !std::isfinite(h))
      h = std::numeric_limits<float>::quiet_NaN();
  return raster;
}

void write_geotiff(const std::filesystem::path& file, const ElevationRaster& raster) {
  const TiffHandlers handlers;
  TiffCloser tiff{XTIFFOpen(file.c_str(), "w")};
  if (!tiff.tif) throw std::runtime_error("cannot write " + file.string() + ": " + t_tiff_error);
  TIFF* tif = tiff.tif;
  TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(raster.width));
  TIFFSetField(tif, TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(raster.height));
  TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
  TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 32);
  TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_IEEEFP);
  TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
  TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(tif, TIFFTAG_COMPRESSION, COMPRESSION_ADOBE_DEFLATE);
  TIFFSetField(tif, TIFFTAG_ZIPQUALITY, 1);  // zlib's fastest level, as for the PNG pictures
  TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, TIFFDefaultStripSize(tif, 0));
  const double scale[3] = {raster.dx, -raster.dy, 0.0};
  TIFFSetField(tif, TIFFTAG_GEOPIXELSCALE, 3, scale);
  const double tie[6] = {0.0, 0.0, 0.0, raster.x0 - 0.5 * raster.dx, raster.y0 - 0.5 * raster.dy,
                         0.0};
  TIFFSetField(tif, TIFFTAG_GEOTIEPOINTS, 6, tie);
  char no_data[32];
  std::snprintf(no_data, sizeof no_data, "%g", static_cast<double>(kNoDataWritten));
  // This libtiff does not know GDAL's tag: register it as GDAL does, a plain string.
  if (!TIFFFindField(tif, TIFFTAG_GDAL_NODATA, TIFF_ANY)) {
    static const TIFFFieldInfo kNoDataInfo[] = {{TIFFTAG_GDAL_NODATA, -1, -1, TIFF_ASCII,
                                                 FIELD_CUSTOM, 1, 0,
                                                 const_cast<char*>("GDALNoDataValue")}};
    TIFFMergeFieldInfo(tif, kNoDataInfo, 1);
  }
  const TIFFField* no_data_field = TIFFFindField(tif, TIFFTAG_GDAL_NODATA, TIFF_ANY);
  if (no_data_field && TIFFFieldPassCount(no_data_field)) {
    // The count includes the terminating NUL, as for every TIFF ASCII field.
    const auto length = static_cast<std::uint32_t>(std::strlen(no_data) + 1);
    if (TIFFFieldReadCount(no_data_field) == TIFF_VARIABLE2)
      TIFFSetField(tif, TIFFTAG_GDAL_NODATA, length, no_data);
    else
      TIFFSetField(tif, TIFFTAG_GDAL_NODATA, static_cast<std::uint16_t>(length), no_data);
  } else {
    TIFFSetField(tif, TIFFTAG_GDAL_NODATA, no_data);
  }
  tiff.gtif = GTIFNew(tif);
  if (tiff.gtif) {
    GTIFKeySet(tiff.gtif, GTModelTypeGeoKey, TYPE_SHORT, 1, ModelTypeProjected);
    GTIFKeySet(tiff.gtif, GTRasterTypeGeoKey, TYPE_SHORT, 1, RasterPixelIsArea);
    GTIFKeySet(tiff.gtif, ProjectedCSTypeGeoKey, TYPE_SHORT, 1, KvUserDefined);
    GTIFKeySet(tiff.gtif, ProjLinearUnitsGeoKey, TYPE_SHORT, 1, Linear_Meter);
    GTIFKeySet(tiff.gtif, GTCitationGeoKey, TYPE_ASCII, 0, "crossbench local frame");
    GTIFWriteKeys(tiff.gtif);
  }
  std::vector<float> row(raster.width);
  for (int y = 0; y < raster.height; ++y) {
    for (int x = 0; x < raster.width; ++x) {
      const float h = raster.at(x, y);
      row[x] = std::isnan(h) ? kNoDataWritten : h;
    }
    if (TIFFWriteScanline(tif, row.data(), y, 0) < 0)
      throw std::runtime_error("cannot write " + file.string() + ": " + t_tiff_error);
  }
}

}  // namespace crossbench::sim
