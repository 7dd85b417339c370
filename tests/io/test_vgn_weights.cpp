// The VGN weights file: round trip, and refusal (with the key named) of files that do not hold
// exactly VGN's ConvNet. The bad files are made here by editing a good one's header or data.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "apm/io/npy.hpp"
#include "apm/io/vgn_weights.hpp"

namespace {

using apm::core::VgnWeights;

VgnWeights seededWeights(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, 0.1f);
  VgnWeights w;
  for (const auto& layer : apm::core::vgnLayers()) {
    auto& c = w.*layer.member;
    for (std::size_t i = 0; i < layer.weightCount(); ++i) c.weight.push_back(n(rng));
    for (int i = 0; i < layer.out_channels; ++i) c.bias.push_back(n(rng));
  }
  return w;
}

// Splits a file into its JSON header and data, and joins them back (header re-padded).
struct Parts {
  nlohmann::json header;
  std::string data;
};
Parts split(const std::string& bytes) {
  std::uint64_t length = 0;
  std::memcpy(&length, bytes.data(), 8);
  return {nlohmann::json::parse(bytes.substr(8, length)), bytes.substr(8 + length)};
}
std::string join(const Parts& p) {
  std::string text = p.header.dump();
  text.append((8 - text.size() % 8) % 8, ' ');
  const std::uint64_t length = text.size();
  std::string out(8, '\0');
  std::memcpy(out.data(), &length, 8);
  return out + text + p.data;
}

void expectRefused(const std::string& bytes, const std::string& needle) {
  try {
    (void)apm::io::decodeVgnWeights(bytes);
    ADD_FAILURE() << "accepted a file that should fail with '" << needle << "'";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(VgnWeights, RoundTripsEveryTensor) {
  const VgnWeights w = seededWeights(1);
  const std::string path = (std::filesystem::temp_directory_path() / "apm_test_vgn_roundtrip.vgnw").string();
  apm::io::writeVgnWeights(path, w);
  const VgnWeights back = apm::io::readVgnWeights(path);
  std::filesystem::remove(path);
  for (const auto& layer : apm::core::vgnLayers()) {
    EXPECT_EQ((back.*layer.member).weight, (w.*layer.member).weight) << layer.key;
    EXPECT_EQ((back.*layer.member).bias, (w.*layer.member).bias) << layer.key;
  }
}

TEST(VgnWeights, RefusesMissingKey) {
  Parts p = split(apm::io::encodeVgnWeights(seededWeights(2)));
  p.header.erase("decoder.conv3.weight");
  expectRefused(join(p), "missing tensor 'decoder.conv3.weight'");
}

TEST(VgnWeights, RefusesExtraKey) {
  Parts p = split(apm::io::encodeVgnWeights(seededWeights(2)));
  p.header["encoder.conv4.weight"] = p.header["conv_qual.bias"];
  expectRefused(join(p), "unexpected tensor 'encoder.conv4.weight'");
}

TEST(VgnWeights, RefusesWrongShape) {
  Parts p = split(apm::io::encodeVgnWeights(seededWeights(2)));
  p.header["encoder.conv1.weight"]["shape"] = {16, 1, 3, 3, 3};
  expectRefused(join(p), "encoder.conv1.weight: shape [16,1,3,3,3], expected [16,1,5,5,5]");
  p = split(apm::io::encodeVgnWeights(seededWeights(2)));
  p.header["conv_rot.bias"]["shape"] = {4, 1};
  expectRefused(join(p), "conv_rot.bias: shape");
}

TEST(VgnWeights, RefusesWrongDtype) {
  Parts p = split(apm::io::encodeVgnWeights(seededWeights(2)));
  p.header["conv_width.weight"]["dtype"] = "F64";
  expectRefused(join(p), "conv_width.weight: dtype F64, expected F32");
}

TEST(VgnWeights, RefusesTruncatedTensorNamingIt) {
  const std::string good = apm::io::encodeVgnWeights(seededWeights(2));
  const Parts p = split(good);
  // The tensor stored last loses its final float.
  std::string last;
  std::uint64_t last_end = 0;
  for (const auto& [key, entry] : p.header.items())
    if (key != "__metadata__" && entry["data_offsets"][1].get<std::uint64_t>() > last_end) {
      last = key;
      last_end = entry["data_offsets"][1].get<std::uint64_t>();
    }
  expectRefused(good.substr(0, good.size() - 4), last + ": truncated");
  expectRefused(good.substr(0, 5), "truncated");
  expectRefused(good.substr(0, 40), "truncated: header");
}

TEST(VgnWeights, RefusesOffsetsThatDoNotFitTheShape) {
  Parts p = split(apm::io::encodeVgnWeights(seededWeights(2)));
  p.header["decoder.conv1.bias"]["data_offsets"][1] = p.header["decoder.conv1.bias"]["data_offsets"][0];
  expectRefused(join(p), "decoder.conv1.bias: data_offsets");
}

TEST(VgnWeights, RefusesNonFiniteValues) {
  VgnWeights w = seededWeights(2);
  std::string bytes = apm::io::encodeVgnWeights(w);
  const Parts p = split(bytes);
  const auto begin = p.header["encoder.conv2.bias"]["data_offsets"][0].get<std::size_t>();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(bytes.data() + (bytes.size() - p.data.size()) + begin, &nan, 4);
  expectRefused(bytes, "encoder.conv2.bias: non-finite");
}

TEST(VgnWeights, ReaderNamesThePath) {
  try {
    (void)apm::io::readVgnWeights("/nonexistent/vgn_conv.vgnw");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/vgn_conv.vgnw"), std::string::npos);
  }
}

}  // namespace
