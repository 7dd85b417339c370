#include "apm/app/sim_scene_source.hpp"

#include "apm/sim/scene.hpp"
#include "apm/sim/scene_generator.hpp"
#include "apm/sim/scene_json.hpp"

namespace apm::app {

std::vector<std::string> SimSceneSource::kinds() const {
  std::vector<std::string> out;
  for (const sim::SceneKind k :
       {sim::SceneKind::Simple, sim::SceneKind::Complex, sim::SceneKind::ComplexHard,
        sim::SceneKind::ComplexOccluded})
    out.emplace_back(sim::sceneKindName(k));
  return out;
}

nlohmann::json SimSceneSource::generate(const std::string& kind, std::uint64_t seed) const {
  sim::SceneGenConfig c = base_;
  c.kind = sim::sceneKindFromName(kind);  // throws for an unknown kind: callers check kinds()
  c.seed = seed;
  return sim::sceneToJson(sim::generateScene(c));
}

}  // namespace apm::app
