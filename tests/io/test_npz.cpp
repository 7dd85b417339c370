// The .npz container: round trips of stored and deflated members, determinism, clear errors for
// damaged archives. (NumPy reading our archives is checked in test_vgn_grid_npz.cpp.)
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apm/io/npz.hpp"

namespace apm::io {
namespace {

std::vector<NpzMember> sampleMembers() {
  std::string zeros(5000, '\0');
  return {{"a.npy", encodeNpy({{2, 3}, {1, 2, 3, 4, 5, 6}})}, {"zeros.bin", zeros},
          {"empty.npy", encodeNpy({{0, 3}, {}})}};
}

TEST(Npz, MembersRoundTripStoredAndDeflatedAndAreDeterministic) {
  const std::vector<NpzMember> in = sampleMembers();
  for (const NpzMethod method : {NpzMethod::Stored, NpzMethod::Deflated}) {
    const std::string archive = encodeNpzMembers(in, method);
    EXPECT_EQ(archive.substr(0, 4), std::string("PK\x03\x04", 4));
    if (method == NpzMethod::Deflated) EXPECT_LT(archive.size(), 2000u);  // the zeros deflate
    else EXPECT_GT(archive.size(), 5000u);
    EXPECT_EQ(encodeNpzMembers(in, method), archive);
    const std::vector<NpzMember> out = decodeNpz(archive);
    ASSERT_EQ(out.size(), in.size());
    for (std::size_t i = 0; i < in.size(); ++i) {
      EXPECT_EQ(out[i].name, in[i].name);
      EXPECT_EQ(out[i].bytes, in[i].bytes);
    }
    EXPECT_EQ(decodeNpy(out[0].bytes).data, (std::vector<float>{1, 2, 3, 4, 5, 6}));
  }
}

TEST(Npz, ArraysRoundTripByKey) {
  const std::map<std::string, NpyArray> in{{"grid", {{1, 2, 2, 2}, std::vector<float>(8, 0.5f)}},
                                           {"label", {{3}, {1.0f, 0.0f, 1.0f}}}};
  for (const NpzMethod method : {NpzMethod::Stored, NpzMethod::Deflated}) {
    const auto out = decodeNpzArrays(encodeNpz(in, method));
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out.at("grid").shape, in.at("grid").shape);
    EXPECT_EQ(out.at("label").data, in.at("label").data);
  }
  EXPECT_THROW((void)decodeNpzArrays(encodeNpzMembers(sampleMembers(), NpzMethod::Stored)),
               std::runtime_error);  // "zeros.bin" is not an array
}

TEST(Npz, RejectsDamagedArchives) {
  const std::string archive = encodeNpzMembers(sampleMembers(), NpzMethod::Deflated);
  EXPECT_THROW((void)decodeNpz(""), std::runtime_error);
  EXPECT_THROW((void)decodeNpz(archive.substr(0, archive.size() - 30)), std::runtime_error);
  std::string flipped = archive;
  flipped[40] = static_cast<char>(flipped[40] ^ 0x55);  // inside the first member's data
  EXPECT_THROW((void)decodeNpz(flipped), std::runtime_error);
  std::string stored = encodeNpzMembers(sampleMembers(), NpzMethod::Stored);
  stored[40] = static_cast<char>(stored[40] ^ 0x55);
  EXPECT_THROW((void)decodeNpz(stored), std::runtime_error);  // the CRC catches it
}

}  // namespace
}  // namespace apm::io
