// The policy config chooses the grasp detector: the learnt VGN network (weights from a file,
// resolved under the models folder, stored with its digest) or the geometric default, whose
// stored config keeps its content. Refusals name the params field; an episode with the learnt
// detector runs to its end and reruns bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "apm/core/antipodal_grasp_detector.hpp"
#include "apm/io/planner_config_json.hpp"
#include "apm/io/vgn_weights.hpp"
#include "apm/sim/scene_generator.hpp"
#include "../episode/episode_test_util.hpp"
#include "../experiments/temp_dir.hpp"

namespace apm::experiments {
namespace {

using nlohmann::json;

// Small seeded weights with the heads' biases set so that the network finds grasps: quality
// sigmoid(3) = 0.95 (above q_th 0.8), width 4 voxels (3 cm), approach straight down.
core::VgnWeights graspingWeights(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, 0.01f);
  core::VgnWeights w;
  for (const auto& layer : core::vgnLayers()) {
    auto& c = w.*layer.member;
    for (std::size_t i = 0; i < layer.weightCount(); ++i) c.weight.push_back(n(rng));
    for (int i = 0; i < layer.out_channels; ++i) c.bias.push_back(n(rng));
  }
  w.quality.bias = {3.0f};
  w.width.bias = {4.0f};
  w.rotation.bias = {1.0f, 0.0f, 0.0f, 0.0f};  // (x, y, z, w): 180 deg about x, z pointing down
  return w;
}

// What sha256sum prints for the file (the digest a stored config must carry).
std::string sha256sum(const std::filesystem::path& p) {
  const std::filesystem::path out = p.string() + ".sha256";
  const std::string cmd = "sha256sum '" + p.string() + "' > '" + out.string() + "'";
  if (std::system(cmd.c_str()) != 0) return "sha256sum failed";
  std::ifstream in(out);
  std::string digest;
  in >> digest;
  return digest;
}

// A models folder holding the shipped file's name, and a runner that looks there.
struct VgnFixture {
  ::apm::test::TempDir dir;
  std::filesystem::path weights = dir / "vgn" / "actpermoma_vgn.vgnw";
  EpisodeRunner runner;
  VgnFixture() : runner(test::model(), test::quickMap(), configWith(dir.path())) {
    std::filesystem::create_directories(weights.parent_path());
    io::writeVgnWeights(weights.string(), graspingWeights(5));
  }
  static EpisodeRunnerConfig configWith(const std::filesystem::path& models) {
    EpisodeRunnerConfig c;
    c.models_dir = models;
    return c;
  }
};

EpisodeSpec naiveSpec(GraspDetectorKind detector) {
  EpisodeSpec spec;
  spec.policy = "naive";
  spec.seed = 1;
  spec.detector = detector;
  return spec;
}

sim::Scene sceneFor(const EpisodeRunner& runner, const EpisodeSpec& spec) {
  sim::SceneGenConfig c = runner.config().scene;
  c.kind = spec.scene_kind;
  c.seed = spec.seed;
  return sim::generateScene(c);
}

json policyConfigOf(const EpisodeSession& session) {
  return json::parse(session.result().config_json).at("policy");
}

// The field an override is refused for ("" when the episode opens).
std::string refusedField(const EpisodeRunner& runner, const EpisodeSpec& spec, const json& params) {
  try {
    (void)runner.open(sceneFor(runner, spec), spec, std::nullopt, {params, json::object()});
  } catch (const OverrideError& e) {
    return e.field();
  }
  return "";
}

TEST(VgnDetectorChoice, TheSpecsDetectorLoadsTheShippedWeightsAndStoresPathAndDigest) {
  const VgnFixture f;
  const EpisodeSpec spec = naiveSpec(GraspDetectorKind::Vgn);
  const auto session = f.runner.open(sceneFor(f.runner, spec), spec);
  const json policy = policyConfigOf(*session);
  EXPECT_EQ(policy["detector"], "vgn");
  const json& vgn = policy.at("vgn_detector");
  EXPECT_EQ(vgn["weights"], f.weights.lexically_normal().string());
  EXPECT_EQ(vgn["weights_digest"], sha256sum(f.weights));
  EXPECT_EQ(vgn["network"]["num_threads"], 1);
  EXPECT_NE(vgn["network"]["kernel"], "best");  // the kernel it runs
  // Gripper, q_th and filters are the geometric config's.
  const json& geometric = policy.at("grasp_detector");
  EXPECT_EQ(vgn["gripper"], geometric["gripper"]);
  EXPECT_EQ(vgn["postprocess"]["quality_threshold"], geometric["quality_threshold"]);
  EXPECT_EQ(vgn["min_height_above_origin_m"], geometric["min_height_above_origin_m"]);
  EXPECT_EQ(vgn["reject_top_grasps"], geometric["reject_top_grasps"]);
  EXPECT_EQ(session->result().spec.detector, GraspDetectorKind::Vgn);
}

TEST(VgnDetectorChoice, ParamsChooseItWithAnyWeightsFileAndTheQualityOverrideReachesIt) {
  const VgnFixture f;
  const auto other = f.dir / "converted.vgnw";
  io::writeVgnWeights(other.string(), graspingWeights(6));
  EpisodeSpec spec = naiveSpec(GraspDetectorKind::Geometric);
  spec.overrides.quality_threshold = 0.6;
  // Relative to the models folder; the spec says geometric, params.detector wins.
  const json params{{"detector", "vgn"},
                    {"grasp_detector", {{"reject_top_grasps", true}}},
                    {"vgn_detector", {{"weights", "converted.vgnw"}}}};
  const auto session =
      f.runner.open(sceneFor(f.runner, spec), spec, std::nullopt, {params, json::object()});
  const json policy = policyConfigOf(*session);
  EXPECT_EQ(policy["vgn_detector"]["weights"], other.lexically_normal().string());
  EXPECT_EQ(policy["vgn_detector"]["weights_digest"], sha256sum(other));
  EXPECT_NE(policy["vgn_detector"]["weights_digest"], sha256sum(f.weights));
  EXPECT_EQ(policy["vgn_detector"]["postprocess"]["quality_threshold"], 0.6);
  EXPECT_EQ(policy["vgn_detector"]["reject_top_grasps"], true);
  EXPECT_EQ(session->result().spec.detector, GraspDetectorKind::Vgn);
  EXPECT_EQ(cellLabel(session->result().spec), "naive q=0.6 vgn");

  // The stored config, sent back as params, is accepted and gives the same config.
  const auto again = f.runner.open(sceneFor(f.runner, spec), spec, std::nullopt, {policy, json::object()});
  EXPECT_EQ(policyConfigOf(*again), policy);
}

TEST(VgnDetectorChoice, RefusalsNameTheField) {
  const VgnFixture f;
  const EpisodeSpec geometric = naiveSpec(GraspDetectorKind::Geometric);
  const EpisodeSpec vgn = naiveSpec(GraspDetectorKind::Vgn);
  EXPECT_EQ(refusedField(f.runner, geometric, {{"detector", "learnt"}}), "params.detector");
  EXPECT_EQ(refusedField(f.runner, geometric, {{"detector", 1}}), "params.detector");
  EXPECT_EQ(refusedField(f.runner, vgn, {{"vgn_detector", {{"weights", "absent.vgnw"}}}}),
            "params.vgn_detector.weights");
  const auto broken = f.dir / "broken.vgnw";
  std::ofstream(broken) << "not a weights file";
  const json broken_weights{{"vgn_detector", {{"weights", broken.string()}}}};
  EXPECT_EQ(refusedField(f.runner, vgn, broken_weights),
            "params.vgn_detector.weights");
  EXPECT_EQ(refusedField(f.runner, vgn, {{"vgn_detector", {{"weights_digest", std::string(64, '0')}}}}),
            "params.vgn_detector.weights_digest");
  EXPECT_EQ(refusedField(f.runner, vgn, {{"vgn_detector", {{"network", {{"num_threads", 2}}}}}}),
            "params.vgn_detector.network.num_threads");
  EXPECT_EQ(refusedField(f.runner, vgn, {{"vgn_detector", {{"network", {{"kernel", "gpu"}}}}}}),
            "params.vgn_detector.network.kernel");
  EXPECT_EQ(refusedField(f.runner, vgn, {{"vgn_detector", {{"postprocess", {{"nms_window_voxels", 0}}}}}}),
            "params.vgn_detector.postprocess.nms_window_voxels");
  EXPECT_EQ(refusedField(f.runner, vgn, {{"vgn_detector", {{"colour", 1}}}}),
            "params.vgn_detector.colour");
  EXPECT_EQ(refusedField(f.runner, vgn, {{"perception", {{"tsdf", {{"resolution", 32}}}}}}),
            "params.perception.tsdf.resolution");
  EXPECT_EQ(refusedField(f.runner, geometric, {{"vgn_detector", {{"weights", "x.vgnw"}}}}),
            "params.vgn_detector");

  // Without a models folder the shipped file is not found: the same field.
  EXPECT_EQ(refusedField(test::runner(), vgn, json::object()), "params.vgn_detector.weights");
}

TEST(VgnDetectorChoice, TheGeometricDefaultKeepsItsConfig) {
  const json policy = defaultPolicyConfig("naive");
  EXPECT_EQ(policy["detector"], "geometric");
  EXPECT_FALSE(policy.contains("vgn_detector"));
  EXPECT_EQ(policy["grasp_detector"], io::toJson(core::AntipodalGraspDetectorConfig{}));
  json without = policy;
  without.erase("detector");
  json expected = io::toJson(core::NaivePolicyConfig{});
  expected["astar"]["max_time_per_goal_s"] = 0.0;
  expected["grasp_detector"] = io::toJson(core::AntipodalGraspDetectorConfig{});
  EXPECT_EQ(without, expected);
}

TEST(VgnDetectorChoice, AnEpisodeWithTheLearntDetectorRunsToItsEndAndRerunsBitForBit) {
  const VgnFixture f;
  EpisodeSpec spec = naiveSpec(GraspDetectorKind::Vgn);
  const json params{{"max_views", 8}};
  const auto run = [&] {
    const auto session =
        f.runner.open(sceneFor(f.runner, spec), spec, std::nullopt, {params, json::object()});
    EpisodeLog log;
    session->runToEnd(&log);
    EXPECT_TRUE(session->finished());
    return std::make_pair(session->result(), log);
  };
  const auto [first, first_log] = run();
  const auto [second, second_log] = run();
  ASSERT_GT(first.steps, 0);
  EXPECT_EQ(first.spec.detector, GraspDetectorKind::Vgn);
  // The network's grasps reached the policy: qualities near sigmoid(3), not the geometric ones.
  std::size_t grasps = 0;
  for (const auto& step : first_log.steps)
    for (const auto& g : step.grasps) {
      ++grasps;
      EXPECT_NEAR(g.quality, 1.0 / (1.0 + std::exp(-3.0)), 0.02);
    }
  EXPECT_GT(grasps, 0U);
  EXPECT_GT(first.graspAttempts(), 0) << first.detail;
  EXPECT_EQ(first.outcome, second.outcome);
  EXPECT_EQ(first.detail, second.detail);
  EXPECT_EQ(first.steps, second.steps);
  EXPECT_EQ(first.base_distance_m, second.base_distance_m);  // bit for bit
  EXPECT_EQ(first.attempts, second.attempts);
  EXPECT_EQ(first.config_json, second.config_json);
  ASSERT_EQ(first_log.steps.size(), second_log.steps.size());
  for (std::size_t i = 0; i < first_log.steps.size(); ++i) {
    ASSERT_EQ(first_log.steps[i].grasps.size(), second_log.steps[i].grasps.size()) << i;
    for (std::size_t k = 0; k < first_log.steps[i].grasps.size(); ++k)
      EXPECT_EQ(first_log.steps[i].grasps[k].quality, second_log.steps[i].grasps[k].quality);
  }
}

}  // namespace
}  // namespace apm::experiments
