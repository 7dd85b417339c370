#pragma once
// Reads back the pictures the simulator's renderers answer: the RGB8 PNGs io::encodePng writes
// (one IDAT stream, filter 0 rows), pixel by pixel. Fails the calling test on anything else.
#include <gtest/gtest.h>

#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace apm::app::test {

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // row by row, 3 bytes a pixel
  [[nodiscard]] Eigen::Vector3i at(int u, int v) const {
    const std::size_t i = (std::size_t(v) * std::size_t(width) + std::size_t(u)) * 3u;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

inline std::uint32_t bigEndian32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return (std::uint32_t(b[at]) << 24) | (std::uint32_t(b[at + 1]) << 16) | (std::uint32_t(b[at + 2]) << 8) |
         std::uint32_t(b[at + 3]);
}

inline RgbImage decodeRgbPng(const std::vector<std::uint8_t>& png) {
  RgbImage img;
  const std::uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (png.size() < 8 || std::memcmp(png.data(), signature, 8) != 0) {
    ADD_FAILURE() << "not a PNG";
    return img;
  }
  std::vector<std::uint8_t> idat;
  for (std::size_t pos = 8; pos + 12 <= png.size();) {
    const std::uint32_t len = bigEndian32(png, pos);
    const std::string type(png.begin() + std::ptrdiff_t(pos + 4), png.begin() + std::ptrdiff_t(pos + 8));
    const std::size_t data = pos + 8;
    if (type == "IHDR") {
      img.width = int(bigEndian32(png, data));
      img.height = int(bigEndian32(png, data + 4));
      EXPECT_EQ(png[data + 8], 8) << "bit depth";
      EXPECT_EQ(png[data + 9], 2) << "colour type RGB";
    } else if (type == "IDAT") {
      idat.insert(idat.end(), png.begin() + std::ptrdiff_t(data), png.begin() + std::ptrdiff_t(data + len));
    }
    pos = data + len + 4;
  }
  const std::size_t row = std::size_t(img.width) * 3u;
  std::vector<std::uint8_t> raw((row + 1) * std::size_t(img.height));
  uLongf raw_len = raw.size();
  EXPECT_EQ(uncompress(raw.data(), &raw_len, idat.data(), uLong(idat.size())), Z_OK);
  EXPECT_EQ(raw_len, raw.size());
  for (int y = 0; y < img.height; ++y)
    img.rgb.insert(img.rgb.end(), raw.begin() + std::ptrdiff_t(std::size_t(y) * (row + 1) + 1),
                   raw.begin() + std::ptrdiff_t(std::size_t(y + 1) * (row + 1)));
  return img;
}

}  // namespace apm::app::test
