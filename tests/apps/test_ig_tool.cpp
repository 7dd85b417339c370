#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "apm/app/ig_tool.hpp"
#include "apm/core/information_gain.hpp"
#include "apm/core/look_at.hpp"
#include "apm/io/config_json.hpp"
#include "apm/io/tsdf_io.hpp"

namespace apm::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("apm_ig_tool_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
}

// An observed face across the grid seen from -x (far free, positive band, negative band,
// unknown behind), the grid placed off the origin.
core::TsdfVolume slabVolume() {
  core::TsdfVolume vol(core::TsdfVolume::Config{}, Eigen::Vector3d(1.0, -0.5, 0.7));
  std::vector<float> tsdf(vol.voxelCount(), 0.0f), weight(vol.voxelCount(), 0.0f);
  for (int i = 0; i < 13; ++i)
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 40; ++k) {
        tsdf[vol.index(i, j, k)] = i < 7 ? 1.0f : i < 10 ? 0.3f : -0.5f;
        weight[vol.index(i, j, k)] = 1.0f;
      }
  vol.setData(std::move(tsdf), std::move(weight));
  return vol;
}

const core::Aabb kBox{{1.05, -0.4, 0.8}, {1.25, -0.3, 0.9}};

std::vector<Eigen::Isometry3d> someViews() {
  const Eigen::Vector3d c = kBox.center();
  std::vector<Eigen::Isometry3d> v;
  for (int a = 0; a < 6; ++a) {
    const double phi = a * 1.0471975511965976;
    v.push_back(core::lookAtCameraPose(c + Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.4), c));
  }
  return v;
}

json poseJson(const Eigen::Isometry3d& T, bool as_matrix) {
  if (as_matrix) {
    json rows = json::array();
    for (int i = 0; i < 4; ++i)
      rows.push_back({T.matrix()(i, 0), T.matrix()(i, 1), T.matrix()(i, 2), T.matrix()(i, 3)});
    return {{"T_W_C", rows}};
  }
  const Eigen::Quaterniond q(T.linear());
  return {{"position_m", {T.translation().x(), T.translation().y(), T.translation().z()}},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

json requestJson(const std::string& grid) {
  json views = json::array();
  const auto v = someViews();
  for (std::size_t n = 0; n < v.size(); ++n) views.push_back(poseJson(v[n], n % 2 == 1));
  return {{"grid", grid},
          {"target_box", {{"min_m", {1.05, -0.4, 0.8}}, {"max_m", {1.25, -0.3, 0.9}}}},
          {"config", {{"num_threads", 2}}},
          {"views", views}};
}

int run(const std::vector<std::string>& args, std::string& out, std::string& err) {
  std::ostringstream o, e;
  const int rc = igToolMain(args, o, e);
  out = o.str();
  err = e.str();
  return rc;
}

TEST(IgTool, CountsEqualTheLibraryOnTheSavedGrid) {
  const fs::path dir = freshDir("counts");
  io::saveTsdf(slabVolume(), (dir / "grid.npy").string());
  // Relative grid path: resolved against the request's folder.
  io::writeJsonFile((dir / "request.json").string(), requestJson("grid.npy"));

  std::string out, err;
  ASSERT_EQ(run({(dir / "request.json").string()}, out, err), 0) << err;
  const json result = json::parse(out);

  const core::TsdfVolume loaded = io::loadTsdf((dir / "grid.npy").string());
  const core::RearSideInformationGain ig(loaded, kBox);
  std::vector<Eigen::Isometry3d> views = someViews();
  const auto expected = ig.gains(views, core::CameraIntrinsics{});
  ASSERT_EQ(result.at("ig").size(), expected.size());
  for (std::size_t n = 0; n < expected.size(); ++n) {
    EXPECT_EQ(result["ig"][n].get<std::int64_t>(), expected[n]) << "view " << n;
    EXPECT_EQ(result["views"][n]["ig"].get<std::int64_t>(), expected[n]);
  }
  EXPECT_GT(expected[0], 0);   // from +x: the unknown side
  EXPECT_EQ(expected[3], 0);   // from -x: the seen face
  EXPECT_EQ(result["countable_voxels"].get<std::int64_t>(), ig.countableVoxels());
  EXPECT_EQ(result["config"]["num_threads"].get<int>(), 2);

  // --out writes the same JSON to a file.
  ASSERT_EQ(run({(dir / "request.json").string(), "--out", (dir / "out.json").string(), "--threads", "1"},
                out, err),
            0)
      << err;
  EXPECT_EQ(io::readJsonFile((dir / "out.json").string())["ig"], result["ig"]);
}

TEST(IgTool, ConfigAndIntrinsicsFromTheRequestAreUsed) {
  const fs::path dir = freshDir("config");
  io::saveTsdf(slabVolume(), (dir / "grid.npy").string());
  json req = requestJson((dir / "grid.npy").string());
  core::CameraIntrinsics in;
  in.fx_px = in.fy_px = 150.0;
  req["intrinsics"] = io::toJson(in);
  req["config"] = {{"pixel_step_px", 0.5}, {"march_step_voxels", 0.5}, {"box_margin_m", {0.0, 0.0, 0.05}}};
  io::writeJsonFile((dir / "request.json").string(), req);
  std::string out, err;
  ASSERT_EQ(run({(dir / "request.json").string()}, out, err), 0) << err;
  core::InformationGainConfig c;
  c.pixel_step_px = 0.5;
  c.march_step_voxels = 0.5;
  c.box_margin_m = {0.0, 0.0, 0.05};
  const auto expected = core::rearSideInformationGains(io::loadTsdf((dir / "grid.npy").string()), kBox,
                                                       someViews(), in, c);
  EXPECT_EQ(json::parse(out)["ig"].get<std::vector<std::int64_t>>(), expected);
}

TEST(IgTool, BadInputGivesAClearErrorAndNonZeroExit) {
  const fs::path dir = freshDir("errors");
  io::saveTsdf(slabVolume(), (dir / "grid.npy").string());
  const std::string grid = (dir / "grid.npy").string();
  struct Case {
    std::string name, text, message;
  };
  json bad_quat = requestJson(grid);
  bad_quat["views"][0]["quaternion_wxyz"] = {0.0, 0.0, 0.0, 0.0};
  json nan_pos = requestJson(grid);
  nan_pos["views"][0]["position_m"] = {1.0, "x", 2.0};
  json shear = requestJson(grid);
  shear["views"][1]["T_W_C"][0][1] = 0.5;
  json short_row = requestJson(grid);
  short_row["views"][1]["T_W_C"][2] = {1.0, 2.0};
  json both = requestJson(grid);
  both["views"][1]["position_m"] = {0.0, 0.0, 0.0};
  json typo = requestJson(grid);
  typo["target_bx"] = typo["target_box"];
  json no_views = requestJson(grid);
  no_views.erase("views");
  json views_obj = requestJson(grid);
  views_obj["views"] = {{"a", 1}};
  json inverted = requestJson(grid);
  inverted["target_box"]["min_m"] = {2.0, 0.0, 0.0};
  json bad_cfg = requestJson(grid);
  bad_cfg["config"] = {{"march_step_voxels", -1.0}};
  json bad_intr = requestJson(grid);
  bad_intr["intrinsics"] = {{"fx_px", 0.0}};
  json missing_grid = requestJson((dir / "nothing.npy").string());
  const std::vector<Case> cases{
      {"truncated", R"({"grid": "grid.npy", "views": [)", "request.json"},
      {"not_object", "[1, 2, 3]", "expected a JSON object"},
      {"bad_quat", bad_quat.dump(), "views[0].quaternion_wxyz"},
      {"nan_pos", nan_pos.dump(), "views[0].position_m"},
      {"shear", shear.dump(), "views[1].T_W_C: not a rigid transform"},
      {"short_row", short_row.dump(), "views[1].T_W_C"},
      {"both", both.dump(), "views[1]"},
      {"typo", typo.dump(), "request.target_bx: unknown field"},
      {"no_views", no_views.dump(), "request.views: missing"},
      {"views_obj", views_obj.dump(), "request.views: expected an array"},
      {"inverted", inverted.dump(), "request.target_box"},
      {"bad_cfg", bad_cfg.dump(), "march_step_voxels"},
      {"bad_intr", bad_intr.dump(), "fx_px"},
      {"missing_grid", missing_grid.dump(), "nothing"},
  };
  for (const Case& c : cases) {
    writeText(dir / "request.json", c.text);
    std::string out, err;
    EXPECT_EQ(run({(dir / "request.json").string()}, out, err), 1) << c.name;
    EXPECT_NE(err.find(c.message), std::string::npos) << c.name << ": " << err;
    EXPECT_TRUE(out.empty()) << c.name;
  }
  std::string out, err;
  EXPECT_EQ(run({(dir / "absent.json").string()}, out, err), 1);
  EXPECT_NE(err.find("absent.json"), std::string::npos) << err;
  EXPECT_EQ(run({}, out, err), 2);
  EXPECT_EQ(run({"a.json", "--bogus", "1"}, out, err), 2);
  EXPECT_EQ(run({"a.json", "--threads", "0"}, out, err), 1);
  EXPECT_EQ(run({"--help"}, out, err), 0);
  EXPECT_NE(out.find("usage"), std::string::npos);
}

// The installed binary next to this test binary (build/apps/actpermoma-ig), run via the shell.
TEST(IgTool, BinaryPrintsTheSameJson) {
  const fs::path exe = fs::read_symlink("/proc/self/exe").parent_path().parent_path() / "apps" /
                       "actpermoma-ig";
  if (!fs::exists(exe)) GTEST_SKIP() << exe << " not built";
  const fs::path dir = freshDir("binary");
  io::saveTsdf(slabVolume(), (dir / "grid.npy").string());
  io::writeJsonFile((dir / "request.json").string(), requestJson("grid.npy"));
  // Built with += (GCC 12 warns falsely, -Wrestrict, on a chain of operator+ here).
  std::string cmd;
  for (const std::string& part : {exe.string(), (dir / "request.json").string()}) cmd += "'" + part + "' ";
  cmd += "> '";
  cmd += (dir / "stdout.json").string();
  cmd += "' 2> '";
  cmd += (dir / "stderr.txt").string();
  cmd += "'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  std::string out, err;
  ASSERT_EQ(run({(dir / "request.json").string()}, out, err), 0);
  EXPECT_EQ(io::readJsonFile((dir / "stdout.json").string())["ig"], json::parse(out)["ig"]);

  writeText(dir / "request.json", "{ not json");
  const int bad = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(bad));
  EXPECT_EQ(WEXITSTATUS(bad), 1);
  std::ifstream e(dir / "stderr.txt");
  const std::string msg((std::istreambuf_iterator<char>(e)), std::istreambuf_iterator<char>());
  EXPECT_NE(msg.find("actpermoma-ig:"), std::string::npos) << msg;
}

}  // namespace
}  // namespace apm::app
