// The labelling run: shards depend on (seed, scene) alone, a resumed or extended run writes the
// same files as an uninterrupted one, and a directory of another run is refused.
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../experiments/temp_dir.hpp"
#include "apm/experiments/vgn_data_run.hpp"
#include "apm/experiments/vgn_shard.hpp"
#include "apm/io/npy.hpp"

namespace apm::experiments {
namespace {

VgnRunConfig smallRun(const std::filesystem::path& dir, std::uint64_t scenes, int threads) {
  VgnRunConfig c;
  c.out_dir = dir.string();
  c.scenes = scenes;
  c.seed = 11;
  c.threads = threads;
  c.data.grasps_per_scene = 8;
  return c;
}

std::string bytesOf(const std::filesystem::path& p) { return io::readFileBytes(p.string()); }

// Both files of every scene in [0, scenes), byte for byte.
void expectSameShards(const std::filesystem::path& a, const std::filesystem::path& b,
                      std::uint64_t scenes) {
  for (std::uint64_t k = 0; k < scenes; ++k)
    for (const char* ext : {".npz", ".json"}) {
      const std::string name = vgnShardStem(k) + ext;
      ASSERT_TRUE(std::filesystem::exists(a / "scenes" / name)) << name;
      ASSERT_TRUE(std::filesystem::exists(b / "scenes" / name)) << name;
      EXPECT_EQ(bytesOf(a / "scenes" / name), bytesOf(b / "scenes" / name)) << name;
    }
}

TEST(VgnDataRun, SmallRunWritesShardsAndManifest) {
  const test::TempDir dir;
  std::ostringstream log;
  const VgnRunTotals t = runVgnData(smallRun(dir.path(), 2, 2), log);
  EXPECT_EQ(t.scenes_finished, 2u);
  EXPECT_EQ(t.scenes_labelled, 2u);
  EXPECT_EQ(t.grasps, 16u);
  const nlohmann::json m = nlohmann::json::parse(bytesOf(dir / "manifest.json"));
  EXPECT_EQ(m["format"], "actpermoma-vgn-data/1");
  EXPECT_EQ(m["seed"], 11);
  EXPECT_EQ(m["kind"], "both");
  EXPECT_EQ(m["config"]["grasps_per_scene"], 8);
  EXPECT_EQ(m["counts"]["scenes_finished"], 2);
  EXPECT_EQ(m["counts"]["grasps"], 16);
  EXPECT_EQ(m["counts"]["positives"].get<std::uint64_t>(), t.positives);
  EXPECT_FALSE(m["commit"].get<std::string>().empty());
  EXPECT_NE(log.str().find("scene_000001 packed"), std::string::npos) << log.str();
  for (const auto& entry : std::filesystem::directory_iterator(dir / "scenes"))
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
}

TEST(VgnDataRun, ResumedAndExtendedRunsEqualAnUninterruptedOne) {
  const test::TempDir whole, resumed;
  std::ostringstream log;
  runVgnData(smallRun(whole.path(), 3, 2), log);

  runVgnData(smallRun(resumed.path(), 2, 1), log);
  // A run killed while writing scene 1: its .npz never got renamed into place.
  const std::filesystem::path npz = resumed / "scenes" / (vgnShardStem(1) + ".npz");
  std::filesystem::rename(npz, npz.string() + ".tmp");
  const VgnRunTotals t = runVgnData(smallRun(resumed.path(), 3, 2), log);
  EXPECT_EQ(t.scenes_skipped, 1u);
  EXPECT_EQ(t.scenes_labelled, 2u);
  EXPECT_EQ(t.scenes_finished, 3u);
  expectSameShards(whole.path(), resumed.path(), 3);

  const VgnRunTotals again = runVgnData(smallRun(resumed.path(), 3, 2), log);
  EXPECT_EQ(again.scenes_labelled, 0u);
  EXPECT_EQ(again.grasps, t.grasps);
}

TEST(VgnDataRun, RefusesADirectoryOfAnotherRun) {
  const test::TempDir dir;
  std::ostringstream log;
  VgnRunConfig c = smallRun(dir.path(), 0, 1);
  runVgnData(c, log);
  c.seed = 12;
  try {
    runVgnData(c, log);
    FAIL() << "a different seed was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'seed' differs"), std::string::npos) << e.what();
  }
  c.seed = 11;
  c.data.grasps_per_scene = 9;
  EXPECT_THROW(runVgnData(c, log), std::runtime_error);
}

TEST(VgnDataRun, RejectsABadConfig) {
  std::ostringstream log;
  VgnRunConfig c;
  c.threads = 0;
  try {
    runVgnData(c, log);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("out_dir"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("threads"), std::string::npos) << e.what();
  }
}

TEST(VgnDataRun, KindOfScene) {
  EXPECT_EQ(vgnKindOfScene(VgnKindChoice::Both, 0), VgnSceneKind::Pile);
  EXPECT_EQ(vgnKindOfScene(VgnKindChoice::Both, 7), VgnSceneKind::Packed);
  EXPECT_EQ(vgnKindOfScene(VgnKindChoice::Pile, 7), VgnSceneKind::Pile);
  EXPECT_EQ(vgnKindOfScene(VgnKindChoice::Packed, 0), VgnSceneKind::Packed);
  EXPECT_EQ(vgnKindChoiceFromName("both"), VgnKindChoice::Both);
  EXPECT_THROW((void)vgnKindChoiceFromName("heap"), std::invalid_argument);
}

}  // namespace
}  // namespace apm::experiments
