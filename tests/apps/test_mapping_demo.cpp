#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "apm/app/mapping_demo.hpp"
#include "apm/io/tsdf_io.hpp"
#include "apm/sim/scene_json.hpp"

namespace apm::app {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("apm_demo_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  return dir;
}

TEST(MappingDemo, WritesEveryOutputAndMapsTheScene) {
  MappingDemoConfig config;  // complex scene, seed 1
  config.view_count = 4;
  const fs::path dir = freshDir("run");
  const MappingDemoResult r = runMappingDemo(config, dir);

  for (const auto& f : r.files) EXPECT_TRUE(fs::exists(dir / f)) << f;
  for (const char* f : {"scene.json", "depth_00.png", "depth_03_preview.png", "tsdf.npy",
                        "tsdf.json", "tsdf_mesh.ply", "tsdf_points.ply", "navmap.png",
                        "views.json", "summary.json", "config.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  ASSERT_EQ(r.views.size(), 4u);
  for (const auto& v : r.views) EXPECT_GT(v.valid_pixels, 10000u);

  // The saved scene is the generated one; the saved grid is the integrated one.
  EXPECT_EQ(sim::loadSceneJson((dir / "scene.json").string()), r.scene);
  EXPECT_EQ(io::loadTsdf((dir / "tsdf.npy").string()).observedCount(), r.tsdf_observed_voxels);

  // The reconstruction is close to the truth and the map found the table.
  EXPECT_GT(r.tsdf_observed_voxels, 5000u);
  EXPECT_GT(r.surface_points, 300u);
  EXPECT_LT(r.surface_error_mean_m, 0.005);
  EXPECT_GT(r.cells_occupied, 50u);  // the table's footprint is about 100 cells
  EXPECT_GT(r.obstacle_recall, 0.9);
  EXPECT_EQ(r.false_occupied_cells, 0u);
}

TEST(MappingDemo, SameSeedGivesIdenticalFiles) {
  MappingDemoConfig config;
  config.scene.kind = sim::SceneKind::Simple;
  config.scene.seed = 42;
  config.view_count = 3;
  config.noise.enabled = true;  // noise draws are seeded too
  const fs::path a = freshDir("a"), b = freshDir("b");
  (void)runMappingDemo(config, a);
  (void)runMappingDemo(config, b);
  for (const char* f : {"scene.json", "depth_01.png", "tsdf.npy", "tsdf_mesh.ply", "navmap.png",
                        "views.json"})
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f;
  config.scene.seed = 43;
  const fs::path c = freshDir("c");
  (void)runMappingDemo(config, c);
  EXPECT_NE(slurp(a / "scene.json"), slurp(c / "scene.json"));
}

TEST(MappingDemoConfig, JsonRoundTripAndErrorsNameTheField) {
  MappingDemoConfig config;
  config.view_count = 9;
  config.scene.kind = sim::SceneKind::ComplexOccluded;
  config.noise.enabled = true;
  const MappingDemoConfig back = mappingDemoConfigFromJson(toJson(config));
  EXPECT_EQ(toJson(back), toJson(config));

  const auto expectError = [](const nlohmann::json& j, const std::string& needle) {
    try {
      (void)mappingDemoConfigFromJson(j);
      ADD_FAILURE() << "accepted " << j.dump();
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectError({{"view_count", "six"}}, "demo.view_count");
  expectError({{"view_count", 0}}, "view_count must be in");
  expectError({{"veiw_count", 3}}, "demo.veiw_count: unknown field");
  expectError({{"scene", {{"kind", "messy"}}}}, "demo.scene.kind");
  expectError({{"scene", {{"seed", -1}}}}, "demo.scene.seed");
  expectError({{"noise", {{"dropout_probability", 2.0}}}}, "demo.noise.dropout_probability");
  expectError({{"tsdf", {{"resolution", -4}}}}, "resolution");
  expectError(nlohmann::json::array(), "demo: expected a JSON object");
}

TEST(MappingDemo, RejectsBadConfigBeforeWritingAnything) {
  MappingDemoConfig config;
  config.torso_m = 2.0;
  const fs::path dir = freshDir("bad");
  EXPECT_THROW((void)runMappingDemo(config, dir), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir));
}

}  // namespace
}  // namespace apm::app
