#include "vgn_network_cache.hpp"

#include <mutex>
#include <stdexcept>
#include <system_error>
#include <tuple>
#include <vector>

#include "apm/io/npy.hpp"  // readFileBytes
#include "apm/io/sha256.hpp"
#include "apm/io/vgn_weights.hpp"

namespace apm::experiments {
namespace fs = std::filesystem;

namespace {

// Networks kept alive between episodes: a sweep compares a handful of weights files at most.
constexpr std::size_t kCachedNetworks = 8;

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

struct Entry {
  std::string path;
  std::string digest;
  int num_threads;
  core::VgnGemmKernel kernel;
  std::shared_ptr<const core::VgnNetwork> network;
};

struct Cache {
  std::mutex mutex;
  std::vector<Entry> entries;  // most recently used last
};

Cache& cache() {
  static Cache c;
  return c;
}

}  // namespace

fs::path resolveVgnWeightsPath(const std::string& given, const fs::path& models_dir) {
  const fs::path p = given.empty() ? fs::path(kDefaultVgnWeights) : fs::path(given);
  std::vector<fs::path> candidates;
  if (p.is_absolute()) {
    candidates.push_back(p);
  } else {
    if (!models_dir.empty()) candidates.push_back(models_dir / p);
    if (!given.empty() || models_dir.empty()) {
      std::error_code ec;
      candidates.push_back(fs::absolute(p, ec));
    }
  }
  for (const fs::path& c : candidates)
    if (isFile(c)) return c.lexically_normal();
  std::string looked;
  for (const fs::path& c : candidates) looked.append(looked.empty() ? "" : ", ").append(c.string());
  throw std::runtime_error("no weights file '" + p.string() + "' (looked at " + looked + ")");
}

SharedVgnNetwork sharedVgnNetwork(const fs::path& path, const core::VgnNetworkConfig& config) {
  const std::string bytes = io::readFileBytes(path.string());
  SharedVgnNetwork out{nullptr, io::sha256Hex(bytes)};
  const std::string key = path.lexically_normal().string();
  const auto same = [&](const Entry& e) {
    return std::tie(e.path, e.digest, e.num_threads, e.kernel) ==
           std::tie(key, out.digest, config.num_threads, config.kernel);
  };
  Cache& c = cache();
  const std::lock_guard lock(c.mutex);
  for (auto it = c.entries.begin(); it != c.entries.end(); ++it) {
    if (!same(*it)) continue;
    Entry hit = std::move(*it);
    c.entries.erase(it);
    out.network = hit.network;
    c.entries.push_back(std::move(hit));
    return out;
  }
  core::VgnWeights weights;
  try {
    weights = io::decodeVgnWeights(bytes);
  } catch (const std::exception& e) {
    throw std::runtime_error("weights file " + key + ": " + e.what());
  }
  out.network = std::make_shared<const core::VgnNetwork>(weights, config);
  if (c.entries.size() >= kCachedNetworks) c.entries.erase(c.entries.begin());
  c.entries.push_back({key, out.digest, config.num_threads, config.kernel, out.network});
  return out;
}

}  // namespace apm::experiments
