#include <cstdio>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "apm/io/config_json.hpp"
#include "apm/io/npy.hpp"
#include "apm/io/tsdf_io.hpp"

namespace apm::io {
namespace {

std::string tmpPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("apm_io_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(Npy, HeaderIsVersion1AlignedAndExact) {
  NpyArray a;
  a.shape = {40, 40, 40};
  a.data.assign(64000, 0.5f);
  const std::string b = encodeNpy(a);
  ASSERT_GE(b.size(), 10u);
  EXPECT_EQ(b.substr(0, 6), std::string("\x93NUMPY", 6));
  EXPECT_EQ(b[6], 1);
  EXPECT_EQ(b[7], 0);
  const std::size_t hlen = static_cast<unsigned char>(b[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(b[9])) << 8);
  EXPECT_EQ((10 + hlen) % 64, 0u);
  const std::string header = b.substr(10, hlen);
  EXPECT_NE(header.find("'descr': '<f4'"), std::string::npos);
  EXPECT_NE(header.find("'fortran_order': False"), std::string::npos);
  EXPECT_NE(header.find("'shape': (40, 40, 40)"), std::string::npos);
  EXPECT_EQ(header.back(), '\n');
  EXPECT_EQ(b.size(), 10 + hlen + 64000 * 4);
}

TEST(Npy, RoundTripIsExact) {
  NpyArray a;
  a.shape = {3, 4, 5};
  for (int n = 0; n < 60; ++n) a.data.push_back(static_cast<float>(n) * 0.37f - 9.0f);
  const std::string path = tmpPath("rt.npy");
  writeNpy(path, a);
  const NpyArray b = readNpy(path);
  EXPECT_EQ(b.shape, a.shape);
  EXPECT_EQ(b.data, a.data);
  NpyArray one;
  one.shape = {7};
  one.data.assign(7, 1.0f);
  EXPECT_NE(encodeNpy(one).find("(7,)"), std::string::npos);
  EXPECT_EQ(decodeNpy(encodeNpy(one)).shape, one.shape);
  std::filesystem::remove(path);
}

TEST(Npy, MalformedInputIsRejectedClearly) {
  NpyArray a;
  a.shape = {4, 4, 4};
  a.data.assign(64, 1.0f);
  const std::string good = encodeNpy(a);
  const auto expectError = [](const std::string& bytes, const std::string& needle) {
    try {
      (void)decodeNpy(bytes);
      ADD_FAILURE() << "accepted malformed input (" << needle << ")";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectError(good.substr(0, good.size() - 3), "truncated");
  expectError(good.substr(0, 20), "truncated");
  expectError(good.substr(0, 5), "magic");
  expectError("", "magic");
  std::string f8 = good;
  f8.replace(f8.find("<f4"), 3, "<f8");
  expectError(f8, "dtype");
  std::string fortran = good;
  fortran.replace(fortran.find("False"), 5, "True ");
  expectError(fortran, "fortran_order");
  std::string shape = good;
  shape.replace(shape.find("(4, 4, 4)"), 9, "(4, 4, x)");
  expectError(shape, "shape");
  std::string extra = good + "abcd";
  expectError(extra, "bytes");
  NpyArray bad;
  bad.shape = {2, 2};
  bad.data.assign(3, 0.0f);
  EXPECT_THROW((void)encodeNpy(bad), std::runtime_error);
  EXPECT_THROW((void)readNpy(tmpPath("does_not_exist.npy")), std::runtime_error);
}

TEST(TsdfIo, SaveLoadRoundTripWithSidecar) {
  core::TsdfVolume::Config cfg;
  core::TsdfVolume vol(cfg, {0.85, 1.85, 0.76});
  std::vector<float> t(vol.voxelCount()), w(vol.voxelCount());
  for (std::size_t n = 0; n < t.size(); ++n) {
    w[n] = (n % 3 == 0) ? 0.0f : float(n % 5 + 1);
    t[n] = w[n] > 0 ? std::sin(float(n)) * 0.99f : 0.0f;
  }
  vol.setData(t, w);
  const std::string path = tmpPath("grid.npy");
  saveTsdf(vol, path);
  EXPECT_EQ(tsdfSidecarPath(path), path.substr(0, path.size() - 4) + ".json");
  const NpyArray raw = readNpy(path);
  EXPECT_EQ(raw.shape, (std::vector<std::size_t>{40, 40, 40}));
  EXPECT_EQ(raw.data[0], -1.0f);                 // unobserved
  EXPECT_EQ(raw.data[vol.index(0, 0, 1)], t[1]);  // C order [x][y][z]
  const nlohmann::json side = readJsonFile(tsdfSidecarPath(path));
  EXPECT_EQ(side.at("resolution"), 40);
  EXPECT_DOUBLE_EQ(side.at("voxel_size_m").get<double>(), 0.0075);
  EXPECT_DOUBLE_EQ(side.at("truncation_m").get<double>(), 0.03);
  EXPECT_EQ(side.at("layout"), "C order [x][y][z]");
  EXPECT_DOUBLE_EQ(side.at("origin_m")[2].get<double>(), 0.76);

  const core::TsdfVolume back = loadTsdf(path);
  EXPECT_EQ(back.resolution(), 40);
  EXPECT_TRUE(back.origin_W().isApprox(vol.origin_W()));
  EXPECT_DOUBLE_EQ(back.truncation_m(), 0.03);
  EXPECT_NEAR(back.voxelSize_m(), 0.0075, 1e-15);
  for (std::size_t n = 0; n < t.size(); ++n) {
    ASSERT_EQ(back.weightData()[n] > 0, w[n] > 0) << n;
    if (w[n] > 0) {
      ASSERT_EQ(back.tsdfData()[n], t[n]);
    }
  }
  std::filesystem::remove(path);
  std::filesystem::remove(tsdfSidecarPath(path));
}

TEST(TsdfIo, LoaderRejectsBadFiles) {
  core::TsdfVolume vol({}, {0, 0, 0});
  const std::string path = tmpPath("bad.npy");
  saveTsdf(vol, path);
  const std::string side = tsdfSidecarPath(path);
  const auto expectError = [&](const std::string& needle) {
    try {
      (void)loadTsdf(path);
      ADD_FAILURE() << "accepted a bad grid (" << needle << ")";
    } catch (const std::exception& e) {  // runtime_error for the files, JsonError for the sidecar
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  // Truncated npy.
  {
    std::string bytes = readFileBytes(path);
    writeFileBytes(path, bytes.substr(0, bytes.size() - 100));
    expectError("truncated");
    writeFileBytes(path, bytes);
  }
  // Sidecar: wrong resolution, missing field, not JSON.
  nlohmann::json j = readJsonFile(side);
  j["resolution"] = 32;
  writeJsonFile(side, j);
  expectError("resolution");
  j["resolution"] = 40;
  j.erase("truncation_m");
  writeJsonFile(side, j);
  expectError("truncation_m");
  writeFileBytes(side, "{ not json");
  expectError("invalid JSON");
  std::filesystem::remove(side);
  expectError("cannot open");
  // Values outside [-1, 1].
  NpyArray a;
  a.shape = {40, 40, 40};
  a.data.assign(64000, 3.0f);
  writeNpy(path, a);
  saveTsdf(vol, tmpPath("tmp2.npy"));
  std::filesystem::rename(tsdfSidecarPath(tmpPath("tmp2.npy")), side);
  expectError("outside [-1, 1]");
  std::filesystem::remove(path);
  std::filesystem::remove(side);
  std::filesystem::remove(tmpPath("tmp2.npy"));
}

}  // namespace
}  // namespace apm::io
