#include "apm/robot/reachability_builder.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <thread>

#include "apm/core/random.hpp"
#include "apm/robot/ik_solver.hpp"

namespace apm::robot {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct BodyShape {
  UrdfShape shape;
  Eigen::Isometry3d T_S_B;  // base_footprint -> shape frame
};

bool insideBody(const std::vector<BodyShape>& body, const Eigen::Vector3d& p_B) {
  for (const BodyShape& b : body) {
    const Eigen::Vector3d p = b.T_S_B * p_B;
    switch (b.shape.type) {
      case ShapeType::Box:
        if ((p.cwiseAbs().array() <= 0.5 * b.shape.box_size_m.array()).all()) return true;
        break;
      case ShapeType::Cylinder:
        if (p.head<2>().norm() <= b.shape.radius_m && std::abs(p.z()) <= 0.5 * b.shape.length_m)
          return true;
        break;
      case ShapeType::Sphere:
        if (p.norm() <= b.shape.radius_m) return true;
        break;
    }
  }
  return false;
}

// Dense per-voxel orientation blocks, allocated on first visit and updated lock-free by all
// threads: per orientation, max manipulability as float bits (non-negative floats order like
// their bits) next to the visit count, so one sample touches one cache line.
class Accumulator {
 public:
  explicit Accumulator(const ReachabilityGridSpec& spec)
      : spec_(spec), orientations_(spec.orientationCount()), blocks_(spec.voxelCount()) {}
  ~Accumulator() {
    for (auto& b : blocks_) delete[] b.load();
  }
  Accumulator(const Accumulator&) = delete;
  Accumulator& operator=(const Accumulator&) = delete;

  void add(std::uint32_t voxel, std::uint32_t orientation, double manipulability) {
    std::atomic<std::uint32_t>* block = blocks_[voxel].load(std::memory_order_acquire);
    if (block == nullptr) {
      auto* fresh = new std::atomic<std::uint32_t>[2 * orientations_]();
      if (blocks_[voxel].compare_exchange_strong(block, fresh, std::memory_order_acq_rel)) {
        block = fresh;
      } else {
        delete[] fresh;  // another thread won; block now holds its pointer
      }
    }
    const auto bits = std::bit_cast<std::uint32_t>(static_cast<float>(manipulability));
    std::atomic<std::uint32_t>& m = block[2 * orientation];
    std::uint32_t cur = m.load(std::memory_order_relaxed);
    while (bits > cur && !m.compare_exchange_weak(cur, bits, std::memory_order_relaxed)) {
    }
    block[2 * orientation + 1].fetch_add(1, std::memory_order_relaxed);
  }

  [[nodiscard]] std::uint32_t visits(std::uint32_t voxel, std::uint32_t orientation) const {
    const auto* block = blocks_[voxel].load(std::memory_order_acquire);
    return block == nullptr ? 0 : block[2 * orientation + 1].load(std::memory_order_relaxed);
  }
  [[nodiscard]] bool hasBlock(std::uint32_t voxel) const { return blocks_[voxel].load() != nullptr; }

  [[nodiscard]] ArmReachabilityMap compact() const {
    float scale = 0.0f;
    for (const auto& b : blocks_) {
      const auto* block = b.load();
      if (block == nullptr) continue;
      for (std::uint32_t o = 0; o < orientations_; ++o)
        scale = std::max(scale, std::bit_cast<float>(block[2 * o].load()));
    }
    std::vector<std::int32_t> voxel_block(blocks_.size(), -1);
    std::vector<ArmReachabilityMap::Block> blocks;
    std::vector<ReachabilityCell> cells;
    for (std::size_t v = 0; v < blocks_.size(); ++v) {
      const auto* block = blocks_[v].load();
      if (block == nullptr) continue;
      ArmReachabilityMap::Block out;
      out.first_cell = static_cast<std::uint32_t>(cells.size());
      std::uint16_t in_block = 0;
      for (std::uint32_t o = 0; o < orientations_; ++o) {
        if (o % 64 == 0) out.prefix[o / 64] = in_block;
        const std::uint32_t visits = block[2 * o + 1].load();
        if (visits == 0) continue;
        out.bits[o / 64] |= std::uint64_t{1} << (o % 64);
        ++in_block;
        const float m = std::bit_cast<float>(block[2 * o].load());
        const long level = scale > 0.0f ? std::lround(std::min(1.0f, m / scale) * ReachabilityCell::kMaxLevel) : 0L;
        cells.push_back(ReachabilityCell::make(static_cast<std::uint16_t>(std::max(1L, level)), visits));
      }
      for (std::uint32_t w = (orientations_ + 63) / 64; w < ArmReachabilityMap::kMaxOrientationWords; ++w)
        out.prefix[w] = in_block;
      if (in_block == 0) continue;
      voxel_block[v] = static_cast<std::int32_t>(blocks.size());
      blocks.push_back(out);
    }
    return {spec_, static_cast<double>(scale), std::move(voxel_block), std::move(blocks),
            std::move(cells)};
  }

 private:
  ReachabilityGridSpec spec_;
  std::uint32_t orientations_;
  std::vector<std::atomic<std::atomic<std::uint32_t>*>> blocks_;
};

// Empty in-grid 6D neighbours (+-1 bin along each axis; roll and yaw wrap) of occupied cells,
// not in the body and above the floor, as (voxel << 32 | orientation).
std::vector<std::uint64_t> gapCandidates(const Accumulator& acc, const ReachabilityGridSpec& spec,
                                         const std::vector<BodyShape>& body) {
  const auto& pb = spec.position_bins;
  const auto& ab = spec.angle_bins;
  std::vector<std::uint64_t> out;
  for (std::uint32_t v = 0; v < spec.voxelCount(); ++v) {
    if (!acc.hasBlock(v)) continue;
    const int iv = static_cast<int>(v);
    const int p[3] = {iv / (pb[2] * pb[1]), (iv / pb[2]) % pb[1], iv % pb[2]};
    for (std::uint32_t o = 0; o < spec.orientationCount(); ++o) {
      if (acc.visits(v, o) == 0) continue;
      const int io = static_cast<int>(o);
      const int a[3] = {io / (ab[2] * ab[1]), (io / ab[2]) % ab[1], io % ab[2]};
      for (int axis = 0; axis < 6; ++axis) {
        for (int d : {-1, 1}) {
          int np[3] = {p[0], p[1], p[2]};
          int na[3] = {a[0], a[1], a[2]};
          if (axis < 3) {
            np[axis] += d;
            if (np[axis] < 0 || np[axis] >= pb[static_cast<std::size_t>(axis)]) continue;
          } else {
            const int k = axis - 3;
            const int n = ab[static_cast<std::size_t>(k)];
            na[k] += d;
            if (k == 1) {
              if (na[k] < 0 || na[k] >= n) continue;
            } else {
              na[k] = (na[k] + n) % n;
            }
          }
          const auto nv = static_cast<std::uint32_t>((np[0] * pb[1] + np[1]) * pb[2] + np[2]);
          const auto no = static_cast<std::uint32_t>((na[0] * ab[1] + na[1]) * ab[2] + na[2]);
          if (acc.visits(nv, no) != 0) continue;
          if (axis < 3) {
            const Eigen::Vector3d c = spec.voxelCentre(nv);
            if (c.z() <= 0.0 || insideBody(body, c)) continue;
          }
          out.push_back((std::uint64_t{nv} << 32) | no);
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

std::string ReachabilityBuildConfig::validate() const {
  std::ostringstream err;
  if (threads < 1 || threads > 256) err << "threads must be in [1, 256]; ";
  if (!(sampling_budget_s_per_arm >= 0.0)) err << "sampling_budget_s_per_arm must be >= 0; ";
  if (!(ik_fill_budget_s_per_arm >= 0.0)) err << "ik_fill_budget_s_per_arm must be >= 0; ";
  if (ik_fill_rounds < 0) err << "ik_fill_rounds must be >= 0; ";
  for (const auto* grid : {&left_grid, &right_grid}) {
    if (std::string e = grid->validate(); !e.empty()) err << "grid: " << e;
    if (grid->orientationCount() > 64U * ArmReachabilityMap::kMaxOrientationWords)
      err << "grid: at most " << 64 * ArmReachabilityMap::kMaxOrientationWords << " orientation bins; ";
  }
  return err.str();
}

ReachabilityBuildResult buildReachabilityMap(const TiagoModel& model,
                                             const ReachabilityBuildConfig& config,
                                             const ReachabilityProgress& progress) {
  ReachabilityBuildResult result;
  if (std::string err = config.validate(); !err.empty()) {
    result.error = "ReachabilityBuildConfig: " + err;
    return result;
  }
  std::vector<BodyShape> body;
  for (const std::string& link : config.body_links) {
    const auto chain = KinematicChain::fromUrdf(model.urdf(), model.headChain().rootLink(), link);
    if (!chain.ok() || chain.chain.dof() != 0) {
      result.error = "body link \"" + link + "\" must be fixed to " + model.headChain().rootLink() +
                     (chain.ok() ? "" : ": " + chain.error);
      return result;
    }
    const Eigen::Isometry3d T_B_L = chain.chain.forward(JointVector(0));
    for (const UrdfShape& s : model.urdf().findLink(link)->collisions)
      body.push_back({s, (T_B_L * s.T_link_shape).inverse()});
  }

  const auto t_start = Clock::now();
  core::Rng master(config.seed);
  ReachabilityBuildInfo info;
  info.seed = config.seed;
  std::array<ArmReachabilityMap, 2> maps;
  for (Arm arm : kArms) {
    const KinematicChain& chain = model.armChain(arm);
    const ReachabilityGridSpec& spec = arm == Arm::Left ? config.left_grid : config.right_grid;
    Accumulator acc(spec);
    const JointVector lower = chain.lowerLimits(), upper = chain.upperLimits();

    // Phase 1: uniform joint samples. Each batch has its own stream derived from its index, so
    // the samples (and, max and count being order-free, the map) do not depend on which thread
    // ran which batch: a sample-count-limited build is reproducible.
    const std::uint64_t sample_seed = master.nextU64();
    std::atomic<std::uint64_t> drawn{0};
    const auto t_arm = Clock::now();
    auto sampler = [&](int t) {
      constexpr std::uint64_t kBatch = 4096;
      JointVector q(chain.dof());
      Eigen::Isometry3d T;
      Jacobian J;
      double next_report = 1.0;
      while (true) {
        const std::uint64_t start = drawn.fetch_add(kBatch);
        if (start >= config.max_samples_per_arm) break;
        const double elapsed = secondsSince(t_arm);
        if (elapsed >= config.sampling_budget_s_per_arm) break;
        if (t == 0 && progress && elapsed >= next_report) {
          progress(arm, "sampling", elapsed / config.sampling_budget_s_per_arm);
          next_report += 5.0;
        }
        const std::uint64_t n = std::min(kBatch, config.max_samples_per_arm - start);
        core::Rng rng(sample_seed ^ (start * 0x9e3779b97f4a7c15ULL));
        for (std::uint64_t k = 0; k < n; ++k) {
          for (int i = 0; i < chain.dof(); ++i) q[i] = rng.uniform(lower[i], upper[i]);
          chain.forwardWithJacobian(q, T, J);
          if (T.translation().z() <= 0.0 || insideBody(body, T.translation())) continue;
          std::uint32_t voxel = 0, orientation = 0;
          if (!spec.locate(T, voxel, orientation)) continue;
          acc.add(voxel, orientation, yoshikawaManipulability(J));
        }
      }
    };
    {
      std::vector<std::thread> workers;
      for (int t = 1; t < config.threads; ++t) workers.emplace_back(sampler, t);
      sampler(0);
      for (auto& w : workers) w.join();
    }
    info.samples_per_arm[static_cast<std::size_t>(arm)] = std::min(drawn.load(), config.max_samples_per_arm);

    // Phase 2: IK into empty neighbours of reached cells.
    IkConfig ik;
    ik.position_tolerance_m = 0.4 * spec.position_resolution_m;
    ik.orientation_tolerance_rad = 0.15;
    ik.max_attempts = 3;
    const auto t_fill = Clock::now();
    std::atomic<std::uint64_t> filled{0};
    for (int round = 0; round < config.ik_fill_rounds; ++round) {
      if (config.ik_fill_budget_s_per_arm <= 0.0 ||
          secondsSince(t_fill) >= config.ik_fill_budget_s_per_arm)
        break;
      std::vector<std::uint64_t> candidates = gapCandidates(acc, spec, body);
      core::Rng shuffle_rng = master.fork();
      for (std::size_t i = candidates.size(); i > 1; --i)
        std::swap(candidates[i - 1], candidates[static_cast<std::size_t>(
                                         shuffle_rng.uniformInt(0, static_cast<std::int64_t>(i) - 1))]);
      std::atomic<std::size_t> next{0};
      const std::uint64_t fill_seed = master.nextU64();
      auto filler = [&]() {
        IkSolver solver(chain, ik);
        JointVector seed(chain.dof());
        Eigen::Isometry3d T;
        Jacobian J;
        while (secondsSince(t_fill) < config.ik_fill_budget_s_per_arm) {
          const std::size_t i = next.fetch_add(1);
          if (i >= candidates.size()) break;
          core::Rng rng(fill_seed ^ (i * 0x9e3779b97f4a7c15ULL));  // per candidate, as above
          const auto voxel = static_cast<std::uint32_t>(candidates[i] >> 32);
          const auto orientation = static_cast<std::uint32_t>(candidates[i] & 0xffffffffULL);
          for (int j = 0; j < chain.dof(); ++j) seed[j] = rng.uniform(lower[j], upper[j]);
          const IkResult r = solver.solve(spec.cellCentre(voxel, orientation), seed, rng);
          if (!r.ok()) continue;
          chain.forwardWithJacobian(r.q, T, J);
          std::uint32_t v = 0, o = 0;
          if (T.translation().z() <= 0.0 || insideBody(body, T.translation()) ||
              !spec.locate(T, v, o))
            continue;
          if (acc.visits(v, o) == 0) filled.fetch_add(1);
          acc.add(v, o, yoshikawaManipulability(J));
        }
      };
      std::vector<std::thread> workers;
      for (int t = 1; t < config.threads; ++t) workers.emplace_back(filler);
      filler();
      for (auto& w : workers) w.join();
      if (progress) progress(arm, "ik-fill", static_cast<double>(round + 1) / config.ik_fill_rounds);
    }
    info.ik_filled_cells += filled.load();
    maps[static_cast<std::size_t>(arm)] = acc.compact();
  }
  info.build_seconds = secondsSince(t_start);
  result.map = ReachabilityMap(std::move(maps[0]), std::move(maps[1]), info);
  return result;
}

}  // namespace apm::robot
