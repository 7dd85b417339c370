// TIAGo++ model benchmarks: FK, IK, reachability queries (and map generation when asked).
//   APM_REACHABILITY_MAP=path   use this cache file for the query benchmark (else a quick map)
// Besides Google Benchmark's means, IK is also timed solve by solve and printed as median / p95.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "apm/core/random.hpp"
#include "apm/robot/arm_planner.hpp"
#include "apm/robot/ik_solver.hpp"
#include "apm/robot/reachability_builder.hpp"
#include "apm/robot/reachability_io.hpp"
#include "apm/robot/tiago_model.hpp"

using namespace apm::robot;

namespace {

const TiagoModel& model() {
  static const auto loaded = TiagoModel::load();
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", loaded.error.c_str());
    std::exit(1);
  }
  return *loaded.model;
}

JointVector randomConfig(const KinematicChain& chain, apm::core::Rng& rng) {
  JointVector q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) q[i] = rng.uniform(chain.lowerLimits()[i], chain.upperLimits()[i]);
  return q;
}

const std::vector<Eigen::Isometry3d>& ikTargets() {
  static const std::vector<Eigen::Isometry3d> targets = [] {
    apm::core::Rng rng(99);
    std::vector<Eigen::Isometry3d> t;
    for (int k = 0; k < 1000; ++k)
      t.push_back(model().armChain(Arm::Right).forward(randomConfig(model().armChain(Arm::Right), rng)));
    return t;
  }();
  return targets;
}

const ReachabilityMap& reachabilityMap() {
  static const ReachabilityMap map = [] {
    if (const char* path = std::getenv("APM_REACHABILITY_MAP")) {
      auto loaded = loadReachabilityMap(path);
      if (!loaded.ok()) {
        std::fprintf(stderr, "%s\n", loaded.error.c_str());
        std::exit(1);
      }
      return loaded.map;
    }
    ReachabilityBuildConfig config;
    config.sampling_budget_s_per_arm = 3.0;
    config.ik_fill_budget_s_per_arm = 0.0;
    return buildReachabilityMap(model(), config).map;
  }();
  return map;
}

void BM_ArmForwardKinematics(benchmark::State& state) {
  const auto& chain = model().armChain(Arm::Left);
  apm::core::Rng rng(1);
  const JointVector q = randomConfig(chain, rng);
  for (auto _ : state) benchmark::DoNotOptimize(chain.forward(q));
}
BENCHMARK(BM_ArmForwardKinematics);

void BM_ArmForwardWithJacobian(benchmark::State& state) {
  const auto& chain = model().armChain(Arm::Left);
  apm::core::Rng rng(1);
  const JointVector q = randomConfig(chain, rng);
  Eigen::Isometry3d T;
  Jacobian J;
  for (auto _ : state) {
    chain.forwardWithJacobian(q, T, J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_ArmForwardWithJacobian);

void BM_IkSolve(benchmark::State& state) {
  const auto& chain = model().armChain(Arm::Right);
  const IkSolver solver(chain);
  apm::core::Rng rng(3);
  const JointVector seed = JointVector::Zero(chain.dof());
  std::size_t k = 0, ok = 0, n = 0;
  for (auto _ : state) {
    const IkResult r = solver.solve(ikTargets()[k++ % ikTargets().size()], seed, rng);
    ok += r.ok() ? 1 : 0;
    ++n;
  }
  state.counters["success"] = static_cast<double>(ok) / static_cast<double>(n);
}
BENCHMARK(BM_IkSolve)->Unit(benchmark::kMicrosecond);

void BM_ReachabilityQuery(benchmark::State& state) {
  const ReachabilityMap& map = reachabilityMap();
  const auto& targets = ikTargets();
  const apm::core::Pose2 base{0.5, -0.2, 0.3};
  std::vector<Eigen::Isometry3d> world;
  for (const auto& T : targets) world.push_back(base.toIsometry() * T);
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(map.query(Arm::Right, world[k++ % world.size()], base));
}
BENCHMARK(BM_ReachabilityQuery);

// The planner test's scene: the tucked right arm to a grasp behind a box (RRTConnect + FCL).
struct PlanScene {
  std::unique_ptr<ArmCollisionChecker> checker;
  JointVector start;
  Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
};
const PlanScene& planScene() {
  static const PlanScene scene = [] {
    static const auto loaded = TiagoModel::load();
    PlanScene p;
    CollisionScene boxes;
    boxes.boxes_W.push_back({{0.30, -0.45, 0.40}, {0.55, -0.05, 0.78}});
    p.checker = ArmCollisionChecker::create(loaded.model, Arm::Right, {}, 0.2, boxes).checker;
    p.start.resize(7);
    p.start << -1.1, 1.4679, 2.714, 1.7095, -1.5708, 1.37, 0.0;
    p.grasp.translation() = Eigen::Vector3d(0.70, -0.25, 0.90);
    return p;
  }();
  return scene;
}

void BM_ArmPlan(benchmark::State& state) {
  const PlanScene& p = planScene();
  apm::core::Rng rng(5);
  ArmPlannerConfig config;
  config.time_budget_s = 5.0;
  std::size_t ok = 0, n = 0;
  for (auto _ : state) {
    ok += planArmToGrasp(model(), Arm::Right, {}, *p.checker, p.start, p.grasp, rng, config).ok() ? 1 : 0;
    ++n;
  }
  state.counters["success"] = static_cast<double>(ok) / static_cast<double>(n);
}
BENCHMARK(BM_ArmPlan)->Unit(benchmark::kMillisecond);

void printPlanPercentiles() {
  const PlanScene& p = planScene();
  apm::core::Rng rng(6);
  ArmPlannerConfig config;
  config.time_budget_s = 5.0;
  std::vector<double> ms;
  int ok = 0;
  for (int k = 0; k < 40; ++k) {
    const ArmPlan plan = planArmToGrasp(model(), Arm::Right, {}, *p.checker, p.start, p.grasp, rng, config);
    ok += plan.ok() ? 1 : 0;
    ms.push_back(1e3 * plan.planning_s);
  }
  std::sort(ms.begin(), ms.end());
  std::printf("arm plan (IK + RRTConnect + shortcut, box in the way, 40 runs): success %d/40, median %.1f ms, p95 %.1f ms\n",
              ok, ms[ms.size() / 2], ms[ms.size() * 95 / 100]);
}

// Solve-by-solve IK timing (median and p95 are what matter for a planner's budget).
void printIkPercentiles() {
  const auto& chain = model().armChain(Arm::Right);
  const IkSolver solver(chain);
  apm::core::Rng rng(4);
  const JointVector seed = JointVector::Zero(chain.dof());
  std::vector<double> us;
  int ok = 0;
  for (const auto& T : ikTargets()) {
    const auto t0 = std::chrono::steady_clock::now();
    ok += solver.solve(T, seed, rng).ok() ? 1 : 0;
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(us.begin(), us.end());
  std::printf("IK (right arm, 1000 FK targets, seed zero): success %.1f%%, median %.1f us, p95 %.1f us, max %.1f us\n",
              100.0 * ok / static_cast<double>(us.size()), us[us.size() / 2], us[us.size() * 95 / 100], us.back());
  const ReachabilityMap& map = reachabilityMap();
  std::printf("reachability map: %zu + %zu cells, %.1f MB in memory, %llu + %llu samples, built in %.1f s\n",
              map.arm(Arm::Left).cellCount(), map.arm(Arm::Right).cellCount(),
              static_cast<double>(map.memoryBytes()) / 1e6,
              static_cast<unsigned long long>(map.info().samples_per_arm[0]),
              static_cast<unsigned long long>(map.info().samples_per_arm[1]), map.info().build_seconds);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  printIkPercentiles();
  printPlanPercentiles();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
