#include "apm/core/target_segmentation.hpp"

namespace apm::core {

std::string TargetSegmentationConfig::validate() const {
  std::string err;
  if (min_component_voxels < 1) err += "min_component_voxels ";
  return err;
}

namespace {

struct Component {
  int voxels = 0;
  int inside = 0;  // voxels whose centre lies in the rough box
};

// Labels the 26-connected components of observed occupied voxels (label -1: not occupied).
std::vector<Component> labelComponents(const TsdfVolume& tsdf, const Aabb& box,
                                       std::vector<int>& label) {
  const int r = tsdf.resolution();
  const auto& w = tsdf.weightData();
  const auto& f = tsdf.tsdfData();
  label.assign(tsdf.voxelCount(), -1);
  const auto occupied = [&](std::size_t n) { return w[n] > 0.0f && f[n] < 0.0f; };
  std::vector<Component> comps;
  std::vector<Eigen::Vector3i> stack;
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < r; ++j)
      for (int k = 0; k < r; ++k) {
        const std::size_t n0 = tsdf.index(i, j, k);
        if (!occupied(n0) || label[n0] >= 0) continue;
        const int id = static_cast<int>(comps.size());
        comps.emplace_back();
        label[n0] = id;
        stack.assign(1, Eigen::Vector3i(i, j, k));
        while (!stack.empty()) {
          const Eigen::Vector3i v = stack.back();
          stack.pop_back();
          ++comps.back().voxels;
          if (box.contains(tsdf.voxelCentre_W(v.x(), v.y(), v.z()))) ++comps.back().inside;
          for (int di = -1; di <= 1; ++di)
            for (int dj = -1; dj <= 1; ++dj)
              for (int dk = -1; dk <= 1; ++dk) {
                const Eigen::Vector3i q = v + Eigen::Vector3i(di, dj, dk);
                if (!tsdf.inBounds(q.x(), q.y(), q.z())) continue;
                const std::size_t m = tsdf.index(q.x(), q.y(), q.z());
                if (!occupied(m) || label[m] >= 0) continue;
                label[m] = id;
                stack.push_back(q);
              }
        }
      }
  return comps;
}

}  // namespace

std::vector<std::uint8_t> segmentTarget(const TsdfVolume& tsdf, const Aabb& rough_target_W,
                                        const TargetSegmentationConfig& config) {
  std::vector<int> label;
  const std::vector<Component> comps = labelComponents(tsdf, rough_target_W, label);
  int main = -1;
  for (std::size_t c = 0; c < comps.size(); ++c)
    if (comps[c].voxels >= config.min_component_voxels && comps[c].inside > 0 &&
        (main < 0 || comps[c].inside > comps[static_cast<std::size_t>(main)].inside))
      main = static_cast<int>(c);
  std::vector<std::uint8_t> mask(label.size(), 0);
  for (std::size_t n = 0; n < label.size(); ++n) mask[n] = label[n] == main && main >= 0 ? 1 : 0;
  return mask;
}

}  // namespace apm::core
