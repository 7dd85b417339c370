#pragma once
// The perception state every policy shares: the target TSDF (placed on the rough target box as
// the reference does), the navigation map (centred on the target), the grasp-detector port and
// the grasp stability tracker, and the table top under the target (support_plane.hpp).
// integrate() and detect() report their wall time.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apm/core/aabb.hpp"
#include "apm/core/grasp_detector.hpp"
#include "apm/core/grasp_stability.hpp"
#include "apm/core/navigation_map.hpp"
#include "apm/core/observation.hpp"
#include "apm/core/support_plane.hpp"
#include "apm/core/tsdf_volume.hpp"

namespace apm::core {

struct PerceptionConfig {
  TsdfVolumeConfig tsdf;  // tsdf.num_threads: threads of both integrations (TSDF, navigation map)
  NavigationMapConfig navigation;  // centre_W is replaced by the target's xy
  GraspStabilityConfig stability;
  SupportPlaneConfig support_plane;
  // The base's own footprint is free (its floor is hidden from the head camera); 0 = off.
  double base_free_radius_m = 0.27;  // TIAGo++ base radius
  // Detected grasps approaching within this angle of straight down are dropped before the
  // stability check (top_grasp_filter.hpp; the authors' ActPerMoMa: pi/4); 0 keeps every grasp.
  double top_grasp_max_angle_rad = 0.0;

  [[nodiscard]] std::string validate() const;
  bool operator==(const PerceptionConfig&) const = default;
};

struct GraspDetection {
  std::vector<Grasp> detected;  // this step's grasps, best first
  std::vector<bool> stable;     // per detected grasp
  std::vector<Grasp> stable_grasps;  // the stable ones, tracker order (quality descending)
  std::vector<int> stable_to_detected;  // per stable grasp, its index into detected
  double time_ms = 0.0;
};

class Perception {
 public:
  using Config = PerceptionConfig;

  // detector: the port (null -> the default AntipodalGraspDetector, keeping top grasps).
  // Throws std::invalid_argument for a bad config or an empty target box.
  Perception(const Aabb& rough_target_W, std::shared_ptr<const GraspDetector> detector,
             const Config& config = Config{});

  // Integrates the depth image into the TSDF and the navigation map (each with
  // config.tsdf.num_threads threads; the result does not depend on it); returns the time in ms.
  double integrate(const Observation& observation);
  // Views integrated since the last reset() (resetTarget() keeps the count: the view budget
  // spans the episode).
  [[nodiscard]] int viewsIntegrated() const { return views_integrated_; }
  // Detects grasps on the TSDF, drops top grasps (config.top_grasp_max_angle_rad) and updates the
  // stability tracker.
  GraspDetection detect();
  // After a failed grasp: TSDF and grasp history cleared (the navigation map and the table
  // estimate are kept).
  void resetTarget();
  // Everything cleared.
  void reset();

  [[nodiscard]] const Aabb& roughTarget_W() const { return target_W_; }
  [[nodiscard]] Eigen::Vector3d targetCentre_W() const { return target_W_.center(); }
  [[nodiscard]] const TsdfVolume& tsdf() const { return tsdf_; }
  [[nodiscard]] const NavigationMap& navigationMap() const { return navmap_; }
  [[nodiscard]] std::optional<SupportPlane> supportPlane() const { return support_.estimate(); }
  [[nodiscard]] const Config& config() const { return config_; }

 private:
  int views_integrated_ = 0;
  Config config_;
  Aabb target_W_;
  std::shared_ptr<const GraspDetector> detector_;
  TsdfVolume tsdf_;
  NavigationMap navmap_;
  SupportPlaneEstimator support_;
  GraspStabilityTracker stability_;
};

}  // namespace apm::core
