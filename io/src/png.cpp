#include "apm/io/png.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <zlib.h>

#include "apm/io/npy.hpp"  // writeFileBytes

namespace apm::io {

namespace {

void putU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 24));
  out.push_back(static_cast<std::uint8_t>(v >> 16));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}

void chunk(std::vector<std::uint8_t>& out, const char type[5], const std::vector<std::uint8_t>& data) {
  putU32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  const uLong crc = crc32(0L, out.data() + start, static_cast<uInt>(out.size() - start));
  putU32(out, static_cast<std::uint32_t>(crc));
}

void writeBytes(const std::string& path, const std::vector<std::uint8_t>& png) {
  writeFileBytes(path, std::string(png.begin(), png.end()));
}

}  // namespace

std::vector<std::uint8_t> encodePng(int width, int height, PngColor color,
                                    const std::vector<std::uint8_t>& bytes) {
  if (width <= 0 || height <= 0 || width > (1 << 20) || height > (1 << 20))
    throw std::runtime_error("encodePng: bad image size");
  const std::size_t bpp = color == PngColor::Gray8 ? 1 : color == PngColor::Gray16 ? 2 : 3;
  const std::size_t row = static_cast<std::size_t>(width) * bpp;
  if (bytes.size() != row * static_cast<std::size_t>(height))
    throw std::runtime_error("encodePng: pixel buffer size does not match width * height");
  // Raw scanlines: filter byte 0, then the row (16-bit samples big endian).
  std::vector<std::uint8_t> raw;
  raw.reserve((row + 1) * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);
    const std::uint8_t* src = bytes.data() + static_cast<std::size_t>(y) * row;
    if (color == PngColor::Gray16) {
      for (std::size_t x = 0; x < row; x += 2) {
        std::uint16_t v;
        std::memcpy(&v, src + x, 2);
        raw.push_back(static_cast<std::uint8_t>(v >> 8));
        raw.push_back(static_cast<std::uint8_t>(v & 0xff));
      }
    } else {
      raw.insert(raw.end(), src, src + row);
    }
  }
  uLongf zlen = compressBound(static_cast<uLong>(raw.size()));
  std::vector<std::uint8_t> z(zlen);
  if (compress2(z.data(), &zlen, raw.data(), static_cast<uLong>(raw.size()), 6) != Z_OK)
    throw std::runtime_error("encodePng: zlib compression failed");
  z.resize(zlen);

  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<std::uint8_t> ihdr;
  putU32(ihdr, static_cast<std::uint32_t>(width));
  putU32(ihdr, static_cast<std::uint32_t>(height));
  ihdr.push_back(color == PngColor::Gray16 ? 16 : 8);  // bit depth
  ihdr.push_back(color == PngColor::Rgb8 ? 2 : 0);     // colour type: 0 gray, 2 RGB
  ihdr.push_back(0);                                   // deflate
  ihdr.push_back(0);                                   // adaptive filtering (we use None)
  ihdr.push_back(0);                                   // no interlace
  chunk(out, "IHDR", ihdr);
  chunk(out, "IDAT", z);
  chunk(out, "IEND", {});
  return out;
}

void writePngGray8(const std::string& path, int width, int height,
                   const std::vector<std::uint8_t>& pixels) {
  writeBytes(path, encodePng(width, height, PngColor::Gray8, pixels));
}

void writePngGray16(const std::string& path, int width, int height,
                    const std::vector<std::uint16_t>& pixels) {
  std::vector<std::uint8_t> bytes(pixels.size() * 2);
  if (!pixels.empty()) std::memcpy(bytes.data(), pixels.data(), bytes.size());
  writeBytes(path, encodePng(width, height, PngColor::Gray16, bytes));
}

void writePngRgb8(const std::string& path, int width, int height,
                  const std::vector<std::uint8_t>& rgb) {
  writeBytes(path, encodePng(width, height, PngColor::Rgb8, rgb));
}

void writeDepthPng16(const std::string& path, const core::DepthImage& depth) {
  std::vector<std::uint16_t> mm(depth.depth_m.size());
  for (std::size_t n = 0; n < mm.size(); ++n) {
    const double d = depth.depth_m[n];
    mm[n] = (d > 0.0 && std::isfinite(d))
                ? static_cast<std::uint16_t>(std::min(65535.0, std::round(d * 1000.0)))
                : std::uint16_t{0};
  }
  writePngGray16(path, depth.width_px, depth.height_px, mm);
}

void writeDepthPreviewPng(const std::string& path, const core::DepthImage& depth, double near_m,
                          double far_m) {
  if (!(far_m > near_m)) throw std::runtime_error("writeDepthPreviewPng: far_m must exceed near_m");
  std::vector<std::uint8_t> px(depth.depth_m.size(), 0);
  for (std::size_t n = 0; n < px.size(); ++n) {
    const double d = depth.depth_m[n];
    if (!(d > 0.0) || !std::isfinite(d)) continue;
    const double t = std::clamp((d - near_m) / (far_m - near_m), 0.0, 1.0);
    px[n] = static_cast<std::uint8_t>(std::lround(255.0 - 254.0 * t));
  }
  writePngGray8(path, depth.width_px, depth.height_px, px);
}

std::vector<std::uint8_t> occupancyImage(const core::OccupancyGrid& grid, int scale, int& width,
                                         int& height) {
  if (scale < 1 || scale > 64) throw std::runtime_error("occupancyImage: scale must be in [1, 64]");
  width = grid.width() * scale;
  height = grid.height() * scale;
  std::vector<std::uint8_t> px(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    const int iy = grid.height() - 1 - y / scale;
    for (int x = 0; x < width; ++x) {
      const core::CellState s = grid.at(x / scale, iy);
      px[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)] =
          s == core::CellState::Free ? 255 : s == core::CellState::Occupied ? 0 : 128;
    }
  }
  return px;
}

void writeOccupancyPng(const std::string& path, const core::OccupancyGrid& grid, int scale) {
  int w = 0, h = 0;
  const auto px = occupancyImage(grid, scale, w, h);
  writePngGray8(path, w, h, px);
}

}  // namespace apm::io
