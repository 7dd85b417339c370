#pragma once
// The policy interface behind which ActPerMoMa and the baselines sit: one receding-horizon step is
// a function of (observation, policy state) returning a decision and filling a plain snapshot.
#include <string>

#include "apm/core/decision.hpp"
#include "apm/core/observation.hpp"
#include "apm/core/step_snapshot.hpp"

namespace apm::core {

class Policy {
 public:
  virtual ~Policy() = default;
  // Integrates the observation, plans, decides; `out` is overwritten with what the step saw.
  virtual Decision step(const Observation& observation, StepSnapshot& out) = 0;
  // Forgets everything learnt in the episode (maps, grasp history, momentum, step count); the
  // rough target stays.
  virtual void reset() = 0;
  // After a failed grasp, as the reference: forgets the target's TSDF, the grasp history and the
  // azimuth coverage; the navigation map and the views counted against the budget stay.
  virtual void forgetTarget() = 0;
  [[nodiscard]] virtual std::string name() const = 0;
};

}  // namespace apm::core
