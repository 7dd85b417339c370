// The reachability map: binning, a small build, constant-time queries, the cache file (rejects
// corrupted, truncated and mismatched files) and agreement with IK.
#include <gtest/gtest.h>

#include <iostream>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <unistd.h>

#include "robot_test_util.hpp"
#include "apm/robot/reachability_builder.hpp"
#include "apm/robot/reachability_cache.hpp"
#include "apm/robot/reachability_io.hpp"
#include "apm/robot/reachability_quality.hpp"
#include "apm/robot/tiago_reachability.hpp"

using namespace apm::robot;

namespace {
using apm::robot::test::model;

// The reference ranges on coarser bins (0.1 m, pi/4): a quick build then covers them densely.
ReachabilityGridSpec coarseGrid(Arm arm) {
  ReachabilityGridSpec g;
  g.position_resolution_m = 0.1;
  g.position_bins = {24, 20, 25};
  g.angle_bins = {8, 4, 8};
  if (arm == Arm::Right) g.min_m.y() = -(g.min_m.y() + 20 * 0.1);
  return g;
}

// One small map shared by the tests (a few seconds of sampling plus IK filling).
const ReachabilityMap& smallMap() {
  static const ReachabilityMap map = [] {
    ReachabilityBuildConfig config;
    config.left_grid = coarseGrid(Arm::Left);
    config.right_grid = coarseGrid(Arm::Right);
    config.seed = 5;
    // Bounded by the sample count, not the clock: the same map however slow the build (a
    // sanitizer build runs it several times slower).
    config.max_samples_per_arm = 600'000;
    config.sampling_budget_s_per_arm = 3600.0;
    config.ik_fill_budget_s_per_arm = 0.0;
    auto built = buildReachabilityMap(*model(), config);
    EXPECT_TRUE(built.ok()) << built.error;
    return built.map;
  }();
  return map;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("apm_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

std::vector<char> readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void writeAll(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}
}  // namespace

TEST(ReachabilityGrid, EulerAndCellsRoundTrip) {
  const auto spec = ReachabilityGridSpec::forArm(Arm::Left);
  EXPECT_EQ(spec.voxelCount(), 48u * 39u * 49u);
  EXPECT_EQ(spec.orientationCount(), 2048u);
  const auto right = ReachabilityGridSpec::forArm(Arm::Right);
  EXPECT_NEAR(right.min_m.y(), -1.35, 1e-12);
  const Eigen::Vector3d rpy(0.3, -1.1, 2.5);
  EXPECT_LT((eulerXyzFromRotation(rotationFromEulerXyz(rpy)) - rpy).norm(), 1e-9);
  apm::core::Rng rng(2);
  for (int k = 0; k < 1000; ++k) {
    const auto v = static_cast<std::uint32_t>(rng.uniformInt(0, spec.voxelCount() - 1));
    const auto o = static_cast<std::uint32_t>(rng.uniformInt(0, spec.orientationCount() - 1));
    std::uint32_t v2 = 0, o2 = 0;
    ASSERT_TRUE(spec.locate(spec.cellCentre(v, o), v2, o2));
    EXPECT_EQ(v, v2);
    EXPECT_EQ(o, o2);
  }
  Eigen::Isometry3d outside = Eigen::Isometry3d::Identity();
  outside.translation() = Eigen::Vector3d(5, 0, 1);
  std::uint32_t v = 0, o = 0;
  EXPECT_FALSE(spec.locate(outside, v, o));
}

TEST(ReachabilityMap, SmallBuildIsSparseAndConsistent) {
  const ReachabilityMap& map = smallMap();
  for (Arm arm : kArms) {
    EXPECT_TRUE(map.arm(arm).validate().empty()) << map.arm(arm).validate();
    EXPECT_GT(map.arm(arm).cellCount(), 50000u);
    EXPECT_GT(map.arm(arm).manipulabilityScale(), 0.0);
  }
  EXPECT_LT(map.memoryBytes(), 200u * 1000u * 1000u);
  // The home pose of the right arm is reached by the right arm and, in front of the robot on the
  // right, not by the left one.
  JointVector q(8);
  q << 0.15, -1.1, 1.4679, 2.714, 1.7095, -1.5708, 1.37, 0.0;
  const Eigen::Isometry3d T_B_G = model()->T_B_G(Arm::Right, q);
  const apm::core::Pose2 base{2.0, -1.0, 0.8};
  const Eigen::Isometry3d T_W_G = base.toIsometry() * T_B_G;
  EXPECT_DOUBLE_EQ(map.query(Arm::Right, T_W_G, base), map.arm(Arm::Right).manipulability(T_B_G));
  // A pose far from the robot scores zero for both arms.
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(4.0, 0.0, 1.0);
  EXPECT_EQ(map.queryBest(base.toIsometry() * far, base), 0.0);
  // Cells inside the base are dropped.
  Eigen::Isometry3d inside = Eigen::Isometry3d::Identity();
  inside.translation() = Eigen::Vector3d(0.0, 0.0, 0.15);
  EXPECT_EQ(map.arm(Arm::Left).manipulability(inside), 0.0);
}

TEST(ReachabilityMap, MostSampledPosesAreInTheMap) {
  // FK of random configurations: a small map already covers most of these cells.
  const ReachabilityMap& map = smallMap();
  apm::core::Rng rng(11);
  for (Arm arm : kArms) {
    const auto& chain = model()->armChain(arm);
    int hit = 0, total = 0;
    for (int k = 0; k < 2000; ++k) {
      JointVector q(8);
      for (int i = 0; i < 8; ++i) q[i] = rng.uniform(chain.lowerLimits()[i], chain.upperLimits()[i]);
      const Eigen::Isometry3d T = chain.forward(q);
      if (T.translation().z() <= 0.05) continue;
      ++total;
      hit += map.arm(arm).manipulability(T) > 0.0 ? 1 : 0;
    }
    std::cout << armName(arm) << ": " << hit << "/" << total << " FK poses in occupied cells\n";
    EXPECT_GT(hit, total * 6 / 10);
  }
}

TEST(ReachabilityMap, AgreesWithIk) {
  const ReachabilityMap& map = smallMap();
  apm::core::Rng rng(13);
  ReachabilityQualityConfig config;
  config.poses = 1500;
  config.ik.max_attempts = 10;
  const ReachabilityQuality q = checkReachabilityAgainstIk(*model(), map, Arm::Left, rng, config);
  std::cout << "small map vs IK: high " << q.high_ik_ok << "/" << q.high << " solvable, zero "
            << q.zero_ik_fail << "/" << q.zero << " unsolvable, low " << q.low_ik_ok << "/" << q.low
            << " solvable\n";
  EXPECT_GT(q.high, 20);
  EXPECT_GT(q.highSolvableRate(), 0.5);
  EXPECT_GT(q.zeroUnsolvableRate(), 0.9);
}

TEST(ReachabilityIo, SaveLoadRoundTrip) {
  const ReachabilityMap& map = smallMap();
  const std::string path = tempPath("reach_ok.bin");
  ASSERT_EQ(saveReachabilityMap(map, path), "");
  const auto loaded = loadReachabilityMap(path, std::nullopt);
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  for (Arm arm : kArms) {
    EXPECT_EQ(loaded.map.arm(arm).cellCount(), map.arm(arm).cellCount());
    EXPECT_EQ(loaded.map.arm(arm).manipulabilityScale(), map.arm(arm).manipulabilityScale());
  }
  EXPECT_EQ(loaded.map.info().samples_per_arm, map.info().samples_per_arm);
  apm::core::Rng rng(17);
  const auto& chain = model()->armChain(Arm::Left);
  for (int k = 0; k < 500; ++k) {
    JointVector q(8);
    for (int i = 0; i < 8; ++i) q[i] = rng.uniform(chain.lowerLimits()[i], chain.upperLimits()[i]);
    const Eigen::Isometry3d T = chain.forward(q);
    EXPECT_EQ(loaded.map.arm(Arm::Left).manipulability(T), map.arm(Arm::Left).manipulability(T));
  }
  std::filesystem::remove(path);
}

TEST(ReachabilityIo, RejectsBadFiles) {
  const ReachabilityMap& map = smallMap();
  const std::string path = tempPath("reach_bad.bin");
  ASSERT_EQ(saveReachabilityMap(map, path), "");
  const std::vector<char> good = readAll(path);
  auto expectError = [&](const std::vector<char>& bytes, const std::string& needle) {
    writeAll(path, bytes);
    const auto r = loadReachabilityMap(path, std::nullopt);
    EXPECT_FALSE(r.ok());
    EXPECT_NE(r.error.find(needle), std::string::npos) << r.error;
  };
  std::vector<char> corrupt = good;
  corrupt[corrupt.size() / 2] ^= 0x40;
  expectError(corrupt, "checksum");
  expectError(std::vector<char>(good.begin(), good.begin() + static_cast<long>(good.size() / 3)),
              "checksum");
  expectError(std::vector<char>(good.begin(), good.begin() + 10), "magic");
  std::vector<char> magic = good;
  magic[0] = 'X';
  expectError(magic, "magic");
  std::vector<char> version = good;
  version[8] = 99;
  expectError(version, "version");
  EXPECT_NE(loadReachabilityMap(tempPath("does_not_exist.bin")).error.find("cannot open"),
            std::string::npos);
  // The coarse test grid is not the reference grid: refused unless asked not to check.
  writeAll(path, good);
  EXPECT_NE(loadReachabilityMap(path).error.find("differs"), std::string::npos);
  // A consistent file built on another grid is refused as such.
  ReachabilityGridSpec other = ReachabilityGridSpec::forArm(Arm::Left);
  other.position_bins = {4, 4, 4};
  ArmReachabilityMap tiny(other, 1.0, std::vector<std::int32_t>(64, -1), {}, {});
  ArmReachabilityMap tiny_right(other, 1.0, std::vector<std::int32_t>(64, -1), {}, {});
  ASSERT_EQ(saveReachabilityMap(ReachabilityMap(tiny, tiny_right, {}), path), "");
  const auto r = loadReachabilityMap(path);
  EXPECT_NE(r.error.find("differs"), std::string::npos) << r.error;
  EXPECT_TRUE(loadReachabilityMap(path, std::nullopt).ok());
  // The reference grid round-trips with the check on.
  const auto ref = ReachabilityGridSpec::forArm(Arm::Left);
  const auto ref_right = ReachabilityGridSpec::forArm(Arm::Right);
  ASSERT_EQ(saveReachabilityMap(ReachabilityMap(
                ArmReachabilityMap(ref, 1.0, std::vector<std::int32_t>(ref.voxelCount(), -1), {}, {}),
                ArmReachabilityMap(ref_right, 1.0, std::vector<std::int32_t>(ref.voxelCount(), -1), {}, {}),
                {}), path), "");
  EXPECT_TRUE(loadReachabilityMap(path).ok()) << loadReachabilityMap(path).error;
  std::filesystem::remove(path);
}

TEST(ReachabilityMap, SampleLimitedBuildIsReproducible) {
  ReachabilityBuildConfig config;
  config.left_grid = coarseGrid(Arm::Left);
  config.right_grid = coarseGrid(Arm::Right);
  config.seed = 9;
  config.max_samples_per_arm = 200'000;
  config.sampling_budget_s_per_arm = 60.0;  // never reached: the sample count decides
  config.ik_fill_budget_s_per_arm = 0.0;
  const auto a = buildReachabilityMap(*model(), config);
  config.threads = 1;
  const auto b = buildReachabilityMap(*model(), config);
  ASSERT_TRUE(a.ok() && b.ok());
  for (Arm arm : kArms) {
    ASSERT_EQ(a.map.arm(arm).cellCount(), b.map.arm(arm).cellCount());
    for (std::size_t i = 0; i < a.map.arm(arm).cellCount(); ++i)
      ASSERT_EQ(a.map.arm(arm).cells()[i].packed, b.map.arm(arm).cells()[i].packed);
  }
}

TEST(ReachabilityCache, RebuildsMissingOrCorruptFiles) {
  ReachabilityBuildConfig config;
  config.left_grid = coarseGrid(Arm::Left);
  config.right_grid = coarseGrid(Arm::Right);
  config.max_samples_per_arm = 50'000;
  config.ik_fill_budget_s_per_arm = 0.0;
  const std::string path = tempPath("reach_cache.bin");
  std::filesystem::remove(path);
  auto first = loadOrBuildReachabilityMap(path, *model(), config);
  ASSERT_TRUE(first.ok()) << first.error;
  EXPECT_TRUE(first.rebuilt);
  EXPECT_NE(first.rebuild_reason.find("cannot open"), std::string::npos);
  auto second = loadOrBuildReachabilityMap(path, *model(), config);
  ASSERT_TRUE(second.ok());
  EXPECT_FALSE(second.rebuilt);
  EXPECT_EQ(second.map.arm(Arm::Left).cellCount(), first.map.arm(Arm::Left).cellCount());
  std::vector<char> bytes = readAll(path);
  bytes[bytes.size() - 20] ^= 1;
  writeAll(path, bytes);
  auto third = loadOrBuildReachabilityMap(path, *model(), config);
  ASSERT_TRUE(third.ok());
  EXPECT_TRUE(third.rebuilt);
  EXPECT_NE(third.rebuild_reason.find("checksum"), std::string::npos) << third.rebuild_reason;
  // The reference grid is not the coarse one: a coarse file is rebuilt for a default config.
  EXPECT_NE(loadReachabilityMap(path).error.find("differs"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(TiagoReachability, CoreGraspFrameMapsToTheTiagoGraspingFrame) {
  // A grasp given in core's VGN convention (z = approach, y = closing) scores what the map gives
  // the TIAGo++ grasping frame (x = approach, y = closing) at the same pose, from any base.
  const Eigen::Matrix3d R_G_T = tiagoFromVgnGraspRotation();
  EXPECT_NEAR(R_G_T.determinant(), 1.0, 1e-12);
  auto shared = std::make_shared<const ReachabilityMap>(smallMap());
  const TiagoReachability reach(shared);
  apm::core::Rng rng(21);
  const auto& chain = model()->armChain(Arm::Left);
  int reached = 0;
  for (int k = 0; k < 300; ++k) {
    JointVector q(8);
    for (int i = 0; i < 8; ++i) q[i] = rng.uniform(chain.lowerLimits()[i], chain.upperLimits()[i]);
    const apm::core::Pose2 base{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-3, 3)};
    const Eigen::Isometry3d T_W_T = base.toIsometry() * chain.forward(q);
    Eigen::Isometry3d T_W_G = T_W_T;
    T_W_G.linear() = T_W_T.linear() * R_G_T.transpose();
    // Approach axes agree: the TIAGo x axis is the VGN z axis.
    ASSERT_TRUE(T_W_G.linear().col(2).isApprox(T_W_T.linear().col(0), 1e-12));
    const double s = reach.score(T_W_G, base);
    EXPECT_DOUBLE_EQ(s, shared->queryBest(T_W_T, base));
    reached += s > 0.0 ? 1 : 0;
  }
  EXPECT_GT(reached, 150);
}
