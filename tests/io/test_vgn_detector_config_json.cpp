// The learnt detector's configuration as JSON: every field round trips; the reader is strict and
// names the field at fault, with the full path when the struct is embedded.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "apm/io/vgn_detector_config_json.hpp"

namespace apm::io {
namespace {

using nlohmann::json;

std::string readError(const json& j) {
  core::VgnGraspDetectorConfig c;
  try {
    fromJson(j, c, "params.vgn_detector");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(VgnDetectorConfigJson, EveryFieldRoundTrips) {
  core::VgnGraspDetectorConfig c;
  c.gripper.max_opening_m = 0.07;
  c.postprocess = {0.5, 3, 1.0, 8.0, 0.7, 3};
  c.min_height_above_origin_m = 0.02;
  c.max_approach_up_z = 0.1;
  c.reject_top_grasps = true;
  c.top_grasp_min_down_z = 0.5;
  c.filter_before_selection = false;
  c.table_check = true;
  c.table_clearance_m = 0.004;
  core::VgnGraspDetectorConfig back;
  fromJson(toJson(c), back);
  EXPECT_EQ(back, c);
  EXPECT_EQ(toJson(back), toJson(c));
  EXPECT_EQ(back.postprocess.nms_window_voxels, 3);
  EXPECT_EQ(back.postprocess.quality_sigma_voxels, 0.5);
  EXPECT_TRUE(back.reject_top_grasps);
  EXPECT_EQ(back.gripper.max_opening_m, 0.07);

  core::VgnNetworkConfig n;
  n.num_threads = 2;
  n.kernel = core::VgnGemmKernel::Eigen;
  EXPECT_EQ(toJson(n), (json{{"num_threads", 2}, {"kernel", "eigen"}}));
  core::VgnNetworkConfig n_back;
  fromJson(toJson(n), n_back);
  EXPECT_EQ(n_back.num_threads, 2);
  EXPECT_EQ(n_back.kernel, core::VgnGemmKernel::Eigen);
}

TEST(VgnDetectorConfigJson, FieldsLeftOutKeepTheirValue) {
  core::VgnGraspDetectorConfig c;
  c.reject_top_grasps = true;
  fromJson(json{{"postprocess", {{"quality_threshold", 0.6}}}}, c, "x");
  EXPECT_TRUE(c.reject_top_grasps);
  EXPECT_EQ(c.postprocess.quality_threshold, 0.6);
  EXPECT_EQ(c.postprocess.nms_window_voxels, core::VgnPostprocessConfig{}.nms_window_voxels);
}

TEST(VgnDetectorConfigJson, ErrorsNameTheFieldAndLeaveTheConfigAsItWas) {
  EXPECT_NE(readError({{"colour", 1}}).find("params.vgn_detector.colour"), std::string::npos);
  EXPECT_NE(readError({{"reject_top_grasps", 1}}).find("params.vgn_detector.reject_top_grasps"),
            std::string::npos);
  EXPECT_NE(readError({{"postprocess", {{"nms_window_voxels", 0}}}})
                .find("params.vgn_detector.postprocess.nms_window_voxels"),
            std::string::npos)
      << readError({{"postprocess", {{"nms_window_voxels", 0}}}});
  EXPECT_NE(readError({{"gripper", {{"finger_depth_m", "deep"}}}})
                .find("params.vgn_detector.gripper.finger_depth_m"),
            std::string::npos);
  EXPECT_NE(readError({{"max_approach_up_z", 2.0}}).find("max_approach_up_z"), std::string::npos);

  core::VgnNetworkConfig n;
  try {
    fromJson(json{{"kernel", "gpu"}}, n);
    FAIL() << "accepted kernel gpu";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("VgnNetworkConfig.kernel"), std::string::npos) << e.what();
  }
  core::VgnGraspDetectorConfig c;
  c.min_height_above_origin_m = 0.5;
  EXPECT_THROW(fromJson(json{{"min_height_above_origin_m", 0.1}, {"x", 1}}, c, "p"),
               std::invalid_argument);
  EXPECT_EQ(c.min_height_above_origin_m, 0.5);
}

}  // namespace
}  // namespace apm::io
