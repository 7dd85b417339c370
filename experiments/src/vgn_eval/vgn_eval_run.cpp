#include "apm/experiments/vgn_eval_run.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "apm/experiments/vgn_eval_detectors.hpp"
#include "apm/experiments/vgn_eval_judge.hpp"
#include "apm/experiments/vgn_eval_scene.hpp"
#include "apm/io/sha256.hpp"
#include "apm/io/npy.hpp"
#include "apm/io/vgn_weights.hpp"

namespace apm::experiments {

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool needsWeights(const VgnEvalConfig& c) {
  return std::find(c.detectors.begin(), c.detectors.end(), VgnEvalDetector::Vgn) !=
         c.detectors.end();
}

// One line per scene: its outcomes, detector by detector, in the records' order.
void logScene(const VgnEvalConfig& c, const VgnEvalScene& scene,
              const std::vector<VgnEvalRecord>& records, std::size_t done, double scene_s,
              double total_s, std::mutex& mutex, std::ostream& log) {
  std::string outcomes;
  for (const VgnEvalRecord& r : records)
    outcomes.append(" ")
        .append(vgnEvalDetectorName(r.detector))
        .append("/")
        .append(std::to_string(r.views))
        .append("=")
        .append(vgnEvalOutcomeName(r.outcome));
  char line[200];
  const double eta = total_s / static_cast<double>(done) * static_cast<double>(c.scenes - done);
  std::snprintf(line, sizeof line, "scene %llu %s, %zu objects:",
                static_cast<unsigned long long>(scene.index), vgnSceneKindName(scene.kind),
                scene.workspace.scene.objects.size());
  char tail[160];
  std::snprintf(tail, sizeof tail, " | %.1f s | %zu/%llu scenes, eta %.0f s\n", scene_s, done,
                static_cast<unsigned long long>(c.scenes), eta);
  const std::lock_guard<std::mutex> lock(mutex);
  log << line << outcomes << tail << std::flush;
}

}  // namespace

VgnEvalRun runVgnEval(const VgnEvalConfig& config, std::ostream& log) {
  if (const std::string e = config.validate(); !e.empty())
    throw std::invalid_argument("VgnEvalConfig: " + e);
  VgnEvalRun run;
  std::shared_ptr<const core::VgnWeights> weights;
  if (needsWeights(config)) {
    const std::string bytes = io::readFileBytes(config.weights_path);  // hashed and decoded once
    run.weights_sha256 = io::sha256Hex(bytes);
    try {
      weights = std::make_shared<const core::VgnWeights>(io::decodeVgnWeights(bytes));
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(config.weights_path + ": " + e.what());
    }
  }
  const std::vector<VgnEvalDetectorEntry> detectors = makeVgnEvalDetectors(config, weights);
  log << "vgn-eval: " << config.scenes << " scenes, seed " << config.seed << ", kind "
      << vgnKindChoiceName(config.kind) << ", q_th " << config.quality_threshold << ", "
      << config.threads << " threads\n" << std::flush;

  const auto start = std::chrono::steady_clock::now();
  std::vector<std::vector<VgnEvalRecord>> by_scene(config.scenes);
  std::atomic<std::uint64_t> next{0};
  std::atomic<std::size_t> done{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::exception_ptr error;
  const auto worker = [&] {
    try {
      sim::DepthRenderer renderer(config.data.camera);
      for (std::uint64_t k = next++; k < config.scenes && !failed; k = next++) {
        const auto t0 = std::chrono::steady_clock::now();
        const VgnEvalScene scene = makeVgnEvalScene(config.data, config.kind, config.seed, k,
                                                    config.maxViewCount());
        by_scene[k] = evaluateVgnEvalScene(config, detectors, scene, renderer);
        logScene(config, scene, by_scene[k], ++done, secondsSince(t0), secondsSince(start), mutex,
                 log);
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!failed.exchange(true)) error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  const auto n = std::min<std::uint64_t>(static_cast<std::uint64_t>(config.threads), config.scenes);
  for (std::uint64_t t = 0; t < n; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  for (std::vector<VgnEvalRecord>& records : by_scene)
    run.records.insert(run.records.end(), records.begin(), records.end());
  run.seconds = secondsSince(start);
  return run;
}

}  // namespace apm::experiments
