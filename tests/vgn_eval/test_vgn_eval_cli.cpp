// The evaluation's command line: defaults, lists, and errors that name the flag at fault.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apm/experiments/vgn_eval_cli.hpp"

namespace apm::experiments {
namespace {

using Args = std::vector<std::string>;

// The message of the std::invalid_argument args raise ("" when they parse).
std::string errorOf(const Args& args) {
  try {
    (void)parseVgnEvalArgs(args);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(VgnEvalCli, DefaultsAreTheProtocols) {
  const auto c = parseVgnEvalArgs({"--weights", "w.vgnw", "--out", "o.json"});
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->weights_path, "w.vgnw");
  EXPECT_EQ(c->out_path, "o.json");
  EXPECT_EQ(c->scenes, 200u);
  EXPECT_EQ(c->seed, 1000000u);
  EXPECT_EQ(c->kind, VgnKindChoice::Both);
  EXPECT_EQ(c->threads, 2);
  EXPECT_DOUBLE_EQ(c->quality_threshold, 0.8);
  EXPECT_EQ(c->view_counts, (std::vector<int>{1, 6}));
  EXPECT_EQ(c->detectors,
            (std::vector<VgnEvalDetector>{VgnEvalDetector::Geometric, VgnEvalDetector::Vgn}));
  EXPECT_EQ(c->validate(), "");
  EXPECT_FALSE(parseVgnEvalArgs({"--help"}).has_value());
}

TEST(VgnEvalCli, EveryOptionIsRead) {
  const auto c = parseVgnEvalArgs({"--out", "o.json", "--scenes", "7", "--seed", "42", "--kind",
                                   "packed", "--threads", "3", "--quality", "0.65", "--views",
                                   "6,2,1", "--detectors", "geometric"});
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->scenes, 7u);
  EXPECT_EQ(c->seed, 42u);
  EXPECT_EQ(c->kind, VgnKindChoice::Packed);
  EXPECT_EQ(c->threads, 3);
  EXPECT_DOUBLE_EQ(c->quality_threshold, 0.65);
  EXPECT_EQ(c->view_counts, (std::vector<int>{6, 2, 1}));
  EXPECT_EQ(c->detectors, std::vector<VgnEvalDetector>{VgnEvalDetector::Geometric});
  EXPECT_EQ(c->maxViewCount(), 6);
  EXPECT_EQ(c->validate(), "");  // the geometric detector alone needs no weights
  EXPECT_EQ(c->data.view_mode, VgnViewMode::Vgn);
}

TEST(VgnEvalCli, ViewModeRobotTakesTheEpisodesCamera) {
  const auto c = parseVgnEvalArgs({"--out", "o.json", "--detectors", "geometric", "--view-mode",
                                   "robot"});
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->data.view_mode, VgnViewMode::Robot);
  EXPECT_EQ(c->data.camera, core::CameraConfig{});
  EXPECT_NE(errorOf({"--out", "o.json", "--view-mode", "top"}).find("--view-mode"),
            std::string::npos);
}

TEST(VgnEvalCli, BadFlagsAreNamed) {
  const Args base{"--weights", "w.vgnw", "--out", "o.json"};
  const auto with = [&](const Args& extra) {
    Args a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return errorOf(a);
  };
  const std::vector<std::pair<Args, std::string>> cases = {
      {{"--scenes", "0"}, "--scenes"},         {{"--scenes", "ten"}, "--scenes"},
      {{"--seed", "-1"}, "--seed"},            {{"--threads", "0"}, "--threads"},
      {{"--quality", "1.5"}, "--quality"},     {{"--quality", "high"}, "--quality"},
      {{"--views", "0"}, "--views"},           {{"--views", "1,,6"}, "--views"},
      {{"--views", "1,1"}, "--views"},         {{"--views", "65"}, "--views"},
      {{"--detectors", "gqcnn"}, "--detectors"}, {{"--detectors", "vgn,vgn"}, "--detectors"},
      {{"--kind", "heap"}, "--kind"},          {{"--frobnicate", "1"}, "--frobnicate"},
      {{"--scenes"}, "--scenes"}};
  for (const auto& [extra, flag] : cases) {
    const std::string e = with(extra);
    EXPECT_NE(e.find(flag), std::string::npos) << extra.front() << " gave '" << e << "'";
  }
  EXPECT_NE(errorOf({"--weights", "w.vgnw"}).find("--out"), std::string::npos);
  EXPECT_NE(errorOf({"--out", "o.json"}).find("--weights"), std::string::npos);
  EXPECT_EQ(errorOf({"--out", "o.json", "--detectors", "geometric"}), "");
}

TEST(VgnEvalCli, ConfigValidationNamesTheField) {
  VgnEvalConfig c;
  c.weights_path = "w.vgnw";
  EXPECT_EQ(c.validate(), "");
  c.view_counts = {};
  EXPECT_NE(c.validate().find("view_counts"), std::string::npos);
  c = VgnEvalConfig{};
  EXPECT_NE(c.validate().find("weights_path"), std::string::npos);
  c.detectors = {VgnEvalDetector::Geometric, VgnEvalDetector::Geometric};
  EXPECT_NE(c.validate().find("detectors"), std::string::npos);
  c = VgnEvalConfig{};
  c.weights_path = "w.vgnw";
  c.data.grid_resolution = 60;
  EXPECT_NE(c.validate().find("grid_resolution"), std::string::npos);
}

}  // namespace
}  // namespace apm::experiments
