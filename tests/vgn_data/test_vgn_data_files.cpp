// The .npz container and the shard reader: round trips, and clear errors for damaged files.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "../experiments/temp_dir.hpp"
#include "apm/experiments/npz_archive.hpp"
#include "apm/experiments/vgn_data_cli.hpp"
#include "apm/experiments/vgn_shard.hpp"
#include "apm/io/npy.hpp"

namespace apm::experiments {
namespace {

std::vector<NpzMember> sampleMembers() {
  std::string zeros(5000, '\0');
  return {{"a.npy", io::encodeNpy({{2, 3}, {1, 2, 3, 4, 5, 6}})}, {"zeros.bin", zeros},
          {"empty.npy", io::encodeNpy({{0, 3}, {}})}};
}

TEST(NpzArchive, RoundTripsAndIsDeterministic) {
  const std::vector<NpzMember> in = sampleMembers();
  const std::string archive = encodeNpz(in);
  EXPECT_EQ(archive.substr(0, 4), std::string("PK\x03\x04", 4));
  EXPECT_LT(archive.size(), 2000u);  // the zeros deflate
  EXPECT_EQ(encodeNpz(in), archive);
  const std::vector<NpzMember> out = decodeNpz(archive);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].name, in[i].name);
    EXPECT_EQ(out[i].bytes, in[i].bytes);
  }
  EXPECT_EQ(io::decodeNpy(out[0].bytes).data, (std::vector<float>{1, 2, 3, 4, 5, 6}));
}

TEST(NpzArchive, RejectsDamagedArchives) {
  const std::string archive = encodeNpz(sampleMembers());
  EXPECT_THROW((void)decodeNpz(""), std::runtime_error);
  EXPECT_THROW((void)decodeNpz(archive.substr(0, archive.size() - 30)), std::runtime_error);
  std::string flipped = archive;
  flipped[40] = static_cast<char>(flipped[40] ^ 0x55);  // inside the first member's data
  EXPECT_THROW((void)decodeNpz(flipped), std::runtime_error);
}

TEST(VgnShard, ReaderNamesTheFileAndTheMissingKey) {
  const test::TempDir dir;
  const std::string path = (dir / "scene_000000.npz").string();
  const std::string grid = io::encodeNpy({{1, 2, 2, 2}, std::vector<float>(8)});
  writeFileAtomically(path, encodeNpz({{"grid.npy", grid}}));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  try {
    (void)readVgnShard(path);
    FAIL() << "accepted a shard without labels";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'label'"), std::string::npos) << e.what();
  }
  io::writeFileBytes(path, "not a zip");
  EXPECT_THROW((void)readVgnShard(path), std::runtime_error);
}

TEST(VgnDataCli, ParsesOptionsAndNamesBadOnes) {
  const auto c = parseVgnDataArgs({"--out", "/tmp/x", "--scenes", "12", "--grasps-per-scene", "40",
                                   "--seed", "7", "--threads", "3", "--kind", "packed"});
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->out_dir, "/tmp/x");
  EXPECT_EQ(c->scenes, 12u);
  EXPECT_EQ(c->data.grasps_per_scene, 40);
  EXPECT_EQ(c->seed, 7u);
  EXPECT_EQ(c->threads, 3);
  EXPECT_EQ(c->kind, VgnKindChoice::Packed);
  EXPECT_FALSE(parseVgnDataArgs({"--help"}).has_value());
  EXPECT_NE(vgnDataUsage().find("--grasps-per-scene"), std::string::npos);
  const auto fails = [](const std::vector<std::string>& args, const std::string& name) {
    try {
      (void)parseVgnDataArgs(args);
      ADD_FAILURE() << "accepted: " << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  fails({"--scenes", "3"}, "--out");
  fails({"--out", "d"}, "--scenes");
  fails({"--out", "d", "--scenes", "-3"}, "--scenes");
  fails({"--out", "d", "--scenes", "3", "--threads", "0"}, "--threads");
  fails({"--out", "d", "--scenes", "3", "--kind", "heap"}, "kind");
  fails({"--out", "d", "--scenes", "3", "--frobnicate", "1"}, "--frobnicate");
}

}  // namespace
}  // namespace apm::experiments
