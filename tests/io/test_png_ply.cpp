#include <cstdint>
#include <cstring>
#include <filesystem>

#include <unistd.h>

#include <gtest/gtest.h>
#include <zlib.h>

#include "apm/io/npy.hpp"
#include "apm/io/ply.hpp"
#include "apm/io/png.hpp"

namespace apm::io {
namespace {

// Tiny PNG decoder for what encodePng produces: IHDR, one or more IDAT, IEND; filter 0 rows.
struct Decoded {
  int width = 0, height = 0, bit_depth = 0, color_type = -1;
  std::vector<std::uint8_t> rows;  // unfiltered samples, filter bytes removed
};

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
}

Decoded decodePng(const std::vector<std::uint8_t>& png) {
  Decoded out;
  const std::uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_EQ(std::memcmp(png.data(), sig, 8), 0);
  std::vector<std::uint8_t> idat;
  std::size_t pos = 8;
  bool ended = false;
  while (pos + 12 <= png.size()) {
    const std::uint32_t len = be32(&png[pos]);
    const std::string type(reinterpret_cast<const char*>(&png[pos + 4]), 4);
    const std::uint8_t* data = &png[pos + 8];
    const uLong crc = crc32(0L, &png[pos + 4], len + 4);
    EXPECT_EQ(crc, be32(data + len)) << "bad CRC in " << type;
    if (type == "IHDR") {
      out.width = int(be32(data));
      out.height = int(be32(data + 4));
      out.bit_depth = data[8];
      out.color_type = data[9];
      EXPECT_EQ(data[12], 0);  // no interlace
    } else if (type == "IDAT") {
      idat.insert(idat.end(), data, data + len);
    } else if (type == "IEND") {
      ended = true;
    }
    pos += 12 + len;
  }
  EXPECT_TRUE(ended);
  EXPECT_EQ(pos, png.size());
  const int channels = out.color_type == 2 ? 3 : 1;
  const std::size_t row = std::size_t(out.width) * std::size_t(channels) * std::size_t(out.bit_depth / 8);
  std::vector<std::uint8_t> raw((row + 1) * std::size_t(out.height));
  uLongf raw_len = raw.size();
  EXPECT_EQ(uncompress(raw.data(), &raw_len, idat.data(), uLong(idat.size())), Z_OK);
  EXPECT_EQ(raw_len, raw.size());
  for (int y = 0; y < out.height; ++y) {
    EXPECT_EQ(raw[std::size_t(y) * (row + 1)], 0) << "row filter";
    out.rows.insert(out.rows.end(), raw.begin() + std::ptrdiff_t(std::size_t(y) * (row + 1) + 1),
                    raw.begin() + std::ptrdiff_t(std::size_t(y + 1) * (row + 1)));
  }
  return out;
}

std::vector<std::uint8_t> readBytes(const std::string& path) {
  const std::string s = readFileBytes(path);
  return {s.begin(), s.end()};
}

std::string tmpPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("apm_png_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(Png, Gray8AndRgb8DecodeToTheSamePixels) {
  std::vector<std::uint8_t> g(7 * 5);
  for (std::size_t n = 0; n < g.size(); ++n) g[n] = std::uint8_t(n * 7);
  const Decoded d = decodePng(encodePng(7, 5, PngColor::Gray8, g));
  EXPECT_EQ(d.width, 7);
  EXPECT_EQ(d.height, 5);
  EXPECT_EQ(d.bit_depth, 8);
  EXPECT_EQ(d.color_type, 0);
  EXPECT_EQ(d.rows, g);
  std::vector<std::uint8_t> rgb(3 * 4 * 3);
  for (std::size_t n = 0; n < rgb.size(); ++n) rgb[n] = std::uint8_t(255 - n);
  const Decoded c = decodePng(encodePng(4, 3, PngColor::Rgb8, rgb));
  EXPECT_EQ(c.color_type, 2);
  EXPECT_EQ(c.rows, rgb);
  EXPECT_THROW((void)encodePng(4, 3, PngColor::Rgb8, g), std::runtime_error);
}

TEST(Png, Depth16IsBigEndianMillimetres) {
  core::DepthImage depth(3, 2);
  depth.at(0, 0) = 1.2345f;
  depth.at(1, 0) = 0.0f;
  depth.at(2, 0) = 70.0f;  // clamps to 65535
  depth.at(0, 1) = 0.0004f;
  depth.at(1, 1) = 2.0f;
  depth.at(2, 1) = 0.001f;
  const std::string path = tmpPath("depth.png");
  writeDepthPng16(path, depth);
  const Decoded d = decodePng(readBytes(path));
  EXPECT_EQ(d.bit_depth, 16);
  ASSERT_EQ(d.rows.size(), 12u);
  const auto px = [&](int n) { return (int(d.rows[std::size_t(2 * n)]) << 8) | d.rows[std::size_t(2 * n + 1)]; };
  EXPECT_EQ(px(0), 1235);
  EXPECT_EQ(px(1), 0);
  EXPECT_EQ(px(2), 65535);
  EXPECT_EQ(px(3), 0);
  EXPECT_EQ(px(4), 2000);
  EXPECT_EQ(px(5), 1);
  // Preview: near white, far dark, no return black.
  writeDepthPreviewPng(path, depth, 0.5, 2.0);
  const Decoded p = decodePng(readBytes(path));
  EXPECT_EQ(p.rows[1], 0);
  EXPECT_EQ(p.rows[4], 1);
  EXPECT_EQ(p.rows[3], 255);
  EXPECT_GT(p.rows[0], 100);
  std::filesystem::remove(path);
}

TEST(Png, OccupancyColoursAndOrientation) {
  core::OccupancyGrid g(3, 2, 0.1, {0, 0}, core::CellState::Unknown);
  g.set(0, 0, core::CellState::Free);
  g.set(2, 1, core::CellState::Occupied);
  int w = 0, h = 0;
  const auto img = occupancyImage(g, 2, w, h);
  EXPECT_EQ(w, 6);
  EXPECT_EQ(h, 4);
  EXPECT_EQ(img[0], 128);             // top-left = (0, iy = 1): unknown
  EXPECT_EQ(img[5], 0);               // top-right = (2, 1): occupied
  EXPECT_EQ(img[std::size_t(3 * w)], 255);  // bottom-left = (0, 0): free
  const std::string path = tmpPath("occ.png");
  writeOccupancyPng(path, g, 2);
  EXPECT_EQ(decodePng(readBytes(path)).rows, img);
  std::filesystem::remove(path);
}

TEST(Ply, MeshHeaderAndBinaryBody) {
  core::TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  const std::string b = encodePly(m, PlyFormat::BinaryLittleEndian);
  const std::string expected_header =
      "ply\nformat binary_little_endian 1.0\ncomment apm (actpermoma)\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  ASSERT_EQ(b.substr(0, expected_header.size()), expected_header);
  ASSERT_EQ(b.size(), expected_header.size() + 3 * 12 + 13);
  float x1;
  std::memcpy(&x1, b.data() + expected_header.size() + 12, 4);
  EXPECT_EQ(x1, 1.0f);
  EXPECT_EQ(b[expected_header.size() + 36], 3);
  std::int32_t idx[3];
  std::memcpy(idx, b.data() + expected_header.size() + 37, 12);
  EXPECT_EQ(idx[2], 2);
  const std::string a = encodePly(m, PlyFormat::Ascii);
  EXPECT_NE(a.find("format ascii 1.0"), std::string::npos);
  EXPECT_NE(a.find("end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), std::string::npos);
  m.triangles.push_back({0, 1, 5});
  EXPECT_THROW((void)encodePly(m, PlyFormat::Ascii), std::runtime_error);
}

TEST(Ply, PointCloudWithNormals) {
  core::PointCloud c;
  c.points = {{1, 2, 3}, {4, 5, 6}};
  c.normals = {{0, 0, 1}, {1, 0, 0}};
  const std::string b = encodePly(c, PlyFormat::BinaryLittleEndian);
  const std::size_t end = b.find("end_header\n") + 11;
  EXPECT_NE(b.find("element vertex 2\n"), std::string::npos);
  EXPECT_NE(b.find("property float nz\n"), std::string::npos);
  EXPECT_EQ(b.find("element face"), std::string::npos);
  EXPECT_EQ(b.size(), end + 2 * 24);
  float v[6];
  std::memcpy(v, b.data() + end + 24, 24);
  EXPECT_EQ(v[0], 4.0f);
  EXPECT_EQ(v[3], 1.0f);
  const std::string path = tmpPath("cloud.ply");
  writePly(path, c, PlyFormat::Ascii);
  EXPECT_NE(readFileBytes(path).find("end_header\n1 2 3 0 0 1\n4 5 6 1 0 0\n"), std::string::npos);
  std::filesystem::remove(path);
  c.normals.pop_back();
  EXPECT_THROW((void)encodePly(c, PlyFormat::Ascii), std::runtime_error);
}

}  // namespace
}  // namespace apm::io
