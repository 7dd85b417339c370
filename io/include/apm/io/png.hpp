#pragma once
// Minimal PNG writer over zlib: 8-bit gray, 16-bit gray (big endian, as PNG requires) and 8-bit
// RGB, non-interlaced, every row with filter type 0 (None). Throws std::runtime_error on failure.
#include <cstdint>
#include <string>
#include <vector>

#include "apm/core/camera.hpp"
#include "apm/core/occupancy_grid.hpp"

namespace apm::io {

enum class PngColor { Gray8, Gray16, Rgb8 };

// pixels: row-major, top row first; Gray16 values are host integers (written big endian);
// Rgb8 has 3 bytes per pixel. bytes.size() must be width * height * bytes-per-pixel.
[[nodiscard]] std::vector<std::uint8_t> encodePng(int width, int height, PngColor color,
                                                  const std::vector<std::uint8_t>& bytes);
void writePngGray8(const std::string& path, int width, int height,
                   const std::vector<std::uint8_t>& pixels);
void writePngGray16(const std::string& path, int width, int height,
                    const std::vector<std::uint16_t>& pixels);
void writePngRgb8(const std::string& path, int width, int height,
                  const std::vector<std::uint8_t>& rgb);

// Depth as 16-bit millimetres (rounded, clamped to 65535; 0 = no return).
void writeDepthPng16(const std::string& path, const core::DepthImage& depth);
// 8-bit preview: near_m -> 255 (white), far_m -> 1, no return -> 0 (black); linear in between.
void writeDepthPreviewPng(const std::string& path, const core::DepthImage& depth, double near_m,
                          double far_m);
// Occupancy grid: free white, occupied black, unknown grey (128); +y up (top row = last iy),
// +x right; each cell drawn as scale x scale pixels.
void writeOccupancyPng(const std::string& path, const core::OccupancyGrid& grid, int scale = 1);
// The 8-bit image writeOccupancyPng draws (for previews and tests).
[[nodiscard]] std::vector<std::uint8_t> occupancyImage(const core::OccupancyGrid& grid, int scale,
                                                       int& width, int& height);

}  // namespace apm::io
