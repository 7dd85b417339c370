#include <functional>

#include <gtest/gtest.h>

#include "apm/io/config_json.hpp"
#include "apm/json/json_error.hpp"

namespace apm::io {
namespace {

using nlohmann::json;

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const apm::json::JsonError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigJson, RoundTrips) {
  core::CameraConfig cam;
  cam.intrinsics.width_px = 640;
  cam.intrinsics.fx_px = 461.25;
  cam.far_m = 4.0;
  EXPECT_EQ(fromJson<core::CameraConfig>(toJson(cam)), cam);
  EXPECT_EQ(fromJson<core::CameraIntrinsics>(toJson(cam.intrinsics)), cam.intrinsics);
  core::TsdfVolume::Config t;
  t.resolution = 64;
  t.num_threads = 2;
  EXPECT_EQ(fromJson<core::TsdfVolume::Config>(toJson(t)), t);
  core::NavigationMap::Config n;
  n.centre_W = {1.5, -2.0};
  n.log_odds_hit = 1.25f;
  n.pixel_stride = 4;
  EXPECT_EQ(fromJson<core::NavigationMap::Config>(toJson(n)), n);
  // Through text as well.
  EXPECT_EQ(fromJson<core::NavigationMap::Config>(json::parse(toJson(n).dump())), n);
}

TEST(ConfigJson, MissingFieldsKeepDefaults) {
  const auto t = fromJson<core::TsdfVolume::Config>(json{{"resolution", 32}});
  EXPECT_EQ(t.resolution, 32);
  EXPECT_DOUBLE_EQ(t.size_m, 0.3);
  const auto c = fromJson<core::CameraConfig>(json::object());
  EXPECT_EQ(c, core::CameraConfig{});
}

TEST(ConfigJson, ErrorsNameTheField) {
  EXPECT_EQ(errorOf([] { (void)fromJson<core::TsdfVolume::Config>(json{{"size_m", "big"}}); }),
            "TsdfVolume::Config.size_m: expected a number");
  EXPECT_EQ(errorOf([] { (void)fromJson<core::TsdfVolume::Config>(json{{"resolution", 4.5}}); }),
            "TsdfVolume::Config.resolution: expected an integer");
  EXPECT_EQ(errorOf([] { (void)fromJson<core::TsdfVolume::Config>(json{{"resolutoin", 4}}); }),
            "TsdfVolume::Config.resolutoin: unknown field");
  EXPECT_NE(errorOf([] { (void)fromJson<core::TsdfVolume::Config>(json{{"truncation_m", -1.0}}); })
                .find("truncation_m must be positive"),
            std::string::npos);
  EXPECT_EQ(errorOf([] { (void)fromJson<core::CameraConfig>(json{{"intrinsics", {{"fx_px", true}}}}); }),
            "CameraConfig.intrinsics.fx_px: expected a number");
  EXPECT_NE(errorOf([] { (void)fromJson<core::CameraIntrinsics>(json{{"width_px", -3}}); }).find("width_px"),
            std::string::npos);
  EXPECT_EQ(errorOf([] { (void)fromJson<core::NavigationMap::Config>(json{{"centre_W", {1.0}}}); }),
            "NavigationMap::Config.centre_W: expected an array of 2 numbers");
  EXPECT_NE(errorOf([] { (void)fromJson<core::NavigationMap::Config>(json{{"pixel_stride", 0}}); })
                .find("pixel_stride"),
            std::string::npos);
  EXPECT_EQ(errorOf([] { (void)fromJson<core::CameraConfig>(json::array()); }),
            "CameraConfig: expected a JSON object");
}

}  // namespace
}  // namespace apm::io
