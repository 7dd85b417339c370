#include "apm/experiments/vgn_data_run.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "apm/experiments/build_commit.hpp"
#include "apm/experiments/vgn_data_config_json.hpp"
#include "apm/experiments/vgn_scene_data.hpp"
#include "apm/experiments/vgn_shard.hpp"
#include "apm/io/npy.hpp"

namespace apm::experiments {

const char* vgnKindChoiceName(VgnKindChoice choice) {
  switch (choice) {
    case VgnKindChoice::Pile: return "pile";
    case VgnKindChoice::Packed: return "packed";
    case VgnKindChoice::Both: return "both";
  }
  return "both";
}

VgnKindChoice vgnKindChoiceFromName(const std::string& name) {
  if (name == "pile") return VgnKindChoice::Pile;
  if (name == "packed") return VgnKindChoice::Packed;
  if (name == "both") return VgnKindChoice::Both;
  throw std::invalid_argument("kind: expected pile, packed or both, got '" + name + "'");
}

VgnSceneKind vgnKindOfScene(VgnKindChoice choice, std::uint64_t scene_index) {
  if (choice == VgnKindChoice::Pile) return VgnSceneKind::Pile;
  if (choice == VgnKindChoice::Packed) return VgnSceneKind::Packed;
  return scene_index % 2 == 0 ? VgnSceneKind::Pile : VgnSceneKind::Packed;
}

std::string VgnRunConfig::validate() const {
  std::string err;
  if (out_dir.empty()) err += "out_dir must not be empty; ";
  if (threads < 1) err += "threads must be >= 1; ";
  if (const std::string e = data.validate(); !e.empty()) err.append("data: ").append(e);
  return err;
}

namespace {

constexpr const char* kFormat = "actpermoma-vgn-data/1";

std::string scenesDir(const VgnRunConfig& c) {
  return (std::filesystem::path(c.out_dir) / "scenes").string();
}
std::string manifestPath(const VgnRunConfig& c) {
  return (std::filesystem::path(c.out_dir) / "manifest.json").string();
}

// The part of the manifest a resumed run must match.
nlohmann::json identity(const VgnRunConfig& c) {
  return {{"format", kFormat}, {"seed", c.seed}, {"kind", vgnKindChoiceName(c.kind)},
          {"config", toJson(c.data)}};
}

void checkManifest(const VgnRunConfig& c) {
  const std::string path = manifestPath(c);
  if (!std::filesystem::exists(path)) return;
  nlohmann::json old;
  try {
    old = nlohmann::json::parse(io::readFileBytes(path));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not JSON (" + e.what() + ")");
  }
  const nlohmann::json now = identity(c);
  for (const auto& [key, value] : now.items()) {
    if (!old.contains(key) || old[key] != value)
      throw std::runtime_error(path + ": '" + key + "' differs from this run's (another run's" +
                               " directory? use a new --out)");
  }
}

// a / b, 0 when b is 0.
double ratio(std::uint64_t a, std::uint64_t b) {
  return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct Progress {
  std::mutex mutex;
  VgnRunTotals totals;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
};

void writeManifest(const VgnRunConfig& c, const VgnRunTotals& t) {
  nlohmann::json m = identity(c);
  m["commit"] = buildCommit();
  m["scenes_requested"] = c.scenes;
  m["threads"] = c.threads;
  const double fraction = ratio(t.positives, t.grasps);
  m["counts"] = {{"scenes_finished", t.scenes_finished}, {"grasps", t.grasps},
                 {"positives", t.positives},             {"negatives", t.grasps - t.positives},
                 {"positive_fraction", fraction}};
  writeFileAtomically(manifestPath(c), m.dump(2) + "\n");
}

// Finished scenes in [0, scenes) and their counts (from their JSON files); the rest is to do.
std::vector<std::uint64_t> scanFinished(const VgnRunConfig& c, VgnRunTotals& t) {
  std::vector<std::uint64_t> todo;
  for (std::uint64_t k = 0; k < c.scenes; ++k) {
    const std::string npz = vgnShardNpzPath(scenesDir(c), k);
    if (!std::filesystem::exists(npz)) {
      todo.push_back(k);
      continue;
    }
    const std::string json_path = npz.substr(0, npz.size() - 4) + ".json";
    const nlohmann::json j = nlohmann::json::parse(io::readFileBytes(json_path));
    t.grasps += j.at("grasps").get<std::uint64_t>();
    t.positives += j.at("positives").get<std::uint64_t>();
    ++t.scenes_finished;
    ++t.scenes_skipped;
  }
  return todo;
}

std::string duration(double s) {
  char text[32];
  const auto total = static_cast<long long>(s);
  std::snprintf(text, sizeof text, "%lldh%02lldm%02llds", total / 3600, total / 60 % 60,
                total % 60);
  return text;
}

void report(const VgnRunConfig& c, const VgnSceneData& d, double scene_s, Progress& p,
            std::ostream& log) {
  const std::lock_guard<std::mutex> lock(p.mutex);
  VgnRunTotals& t = p.totals;
  ++t.scenes_finished;
  ++t.scenes_labelled;
  t.grasps += d.grasps.size();
  t.grasps_labelled += d.grasps.size();
  t.positives += static_cast<std::uint64_t>(d.positives());
  t.seconds = secondsSince(p.start);
  writeManifest(c, t);
  const double rate = t.seconds > 0.0 ? static_cast<double>(t.grasps_labelled) / t.seconds : 0.0;
  const double left = static_cast<double>(c.scenes - t.scenes_finished);
  const double eta = left * t.seconds * ratio(1, t.scenes_labelled);
  char line[320];
  std::snprintf(line, sizeof line,
                "scene %s %s: %zu objects, %zu views, %zu grasps (%d positive) in %.1f s | "
                "%llu/%llu scenes, %llu grasps, %.1f%% positive, %.2f grasps/s, eta %s\n",
                vgnShardStem(d.scene_index).c_str(), vgnSceneKindName(d.kind),
                d.workspace.scene.objects.size(), d.views_T_W_C.size(), d.grasps.size(),
                d.positives(), scene_s, static_cast<unsigned long long>(t.scenes_finished),
                static_cast<unsigned long long>(c.scenes),
                static_cast<unsigned long long>(t.grasps),
                100.0 * ratio(t.positives, t.grasps), rate, duration(eta).c_str());
  log << line << std::flush;
}

}  // namespace

VgnRunTotals runVgnData(const VgnRunConfig& config, std::ostream& log) {
  if (const std::string e = config.validate(); !e.empty())
    throw std::invalid_argument("VgnRunConfig: " + e);
  std::filesystem::create_directories(scenesDir(config));
  checkManifest(config);
  Progress progress;
  const std::vector<std::uint64_t> todo = scanFinished(config, progress.totals);
  writeManifest(config, progress.totals);
  log << "vgn-data: " << todo.size() << " of " << config.scenes << " scenes to label ("
      << progress.totals.scenes_skipped << " already finished), seed " << config.seed << ", "
      << config.threads << " threads, into " << config.out_dir << "\n" << std::flush;

  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  const auto worker = [&] {
    try {
      sim::DepthRenderer renderer(config.data.camera);
      for (std::size_t i = next++; i < todo.size() && !failed; i = next++) {
        const auto t0 = std::chrono::steady_clock::now();
        const VgnSceneData d = generateVgnScene(config.data, vgnKindOfScene(config.kind, todo[i]),
                                                config.seed, todo[i], renderer);
        writeVgnShard(scenesDir(config), d, config.data);
        report(config, d, secondsSince(t0), progress, log);
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(progress.mutex);
      if (!failed.exchange(true)) error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  const auto n = std::min<std::size_t>(static_cast<std::size_t>(config.threads), todo.size());
  for (std::size_t t = 0; t < n; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  VgnRunTotals& t = progress.totals;
  t.seconds = secondsSince(progress.start);
  log << "vgn-data: done: " << t.scenes_finished << " scenes, " << t.grasps << " grasps ("
      << t.positives << " positive); this run labelled " << t.grasps_labelled << " grasps in "
      << duration(t.seconds) << "\n" << std::flush;
  return t;
}

}  // namespace apm::experiments
