// The shard reader: clear errors for damaged files.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "../experiments/temp_dir.hpp"
#include "apm/experiments/vgn_data_cli.hpp"
#include "apm/experiments/vgn_shard.hpp"
#include "apm/io/npy.hpp"
#include "apm/io/npz.hpp"

namespace apm::experiments {
namespace {

TEST(VgnShard, ReaderNamesTheFileAndTheMissingKey) {
  const test::TempDir dir;
  const std::string path = (dir / "scene_000000.npz").string();
  const std::string grid = io::encodeNpy({{1, 2, 2, 2}, std::vector<float>(8)});
  writeFileAtomically(path, io::encodeNpzMembers({{"grid.npy", grid}}, io::NpzMethod::Deflated));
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
